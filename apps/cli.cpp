// The shared command line of the three programs (cli.hpp).
#include "cli.hpp"

#include "ssrbias/io/config.hpp"
#include "ssrbias/io/text.hpp"
#include "ssrbias_version.h"

#include <cstdint>
#include <cstdio>
#include <iostream>
#include <utility>

namespace ssrbias::apps {
namespace {

// --help: "usage: <program> <synopsis>", the description, the options
// (CLI11's list, from the option definitions), the footer.
class Formatter final : public CLI::Formatter {
 public:
  Formatter(std::string synopsis, std::string description)
      : synopsis_(std::move(synopsis)), description_(std::move(description)) {
    column_width(26);
  }
  std::string make_usage(const CLI::App* app, std::string) const override {
    return "usage: " + app->get_name() + " " + synopsis_ + "\n\n" + description_ + "\n";
  }
  std::string make_description(const CLI::App*) const override { return ""; }

 private:
  std::string synopsis_;
  std::string description_;
};

}  // namespace

std::string VersionLine(const std::string& program) {
  return program + " " + SSRBIAS_VERSION + " (git " + SSRBIAS_GIT_REVISION + ")";
}

CommandLine::CommandLine(std::string program, std::string synopsis, std::string description, std::string footer)
    : program_(std::move(program)), app_("", program_) {
  app_.formatter(std::make_shared<Formatter>(std::move(synopsis), std::move(description)));
  app_.footer(std::move(footer));
  app_.set_help_flag("-h,--help", "this text");
  app_.set_version_flag("--version", VersionLine(program_), "program version and git revision");
}

int CommandLine::Parse(int argc, char** argv) {
  try {
    app_.parse(argc, argv);
    return -1;
  } catch (const CLI::CallForHelp&) {
    std::cout << app_.help();
    return kExitOk;
  } catch (const CLI::CallForVersion& e) {
    std::cout << e.what() << "\n";
    return kExitOk;
  } catch (const CLI::ExtrasError&) {
    std::string extras;
    for (const std::string& a : app_.remaining()) extras += (extras.empty() ? "" : " ") + a;
    PrintError("unknown argument " + io::EscapeForMessage(extras, 80) + " (see --help)");
  } catch (const CLI::ParseError& e) {
    PrintError(io::EscapeForMessage(e.what(), 200) + " (see --help)");
  }
  return kExitBadInput;
}

void CommandLine::PrintError(const std::string& message) const {
  std::fprintf(stderr, "%s: %s\n", program_.c_str(), message.c_str());
}

CLI::Validator NonEmpty() {
  return CLI::Validator([](std::string& value) { return value.empty() ? std::string("needs a non-empty value") : ""; },
                        "", "NONEMPTY");
}

CLI::Validator LogLevel() {
  return CLI::Validator(
      [](std::string& value) {
        return io::IsValidLogLevel(value)
                   ? std::string()
                   : io::EscapeForMessage(value) + ": must be one of trace|debug|info|warn|error|critical|off";
      },
      "", "LOGLEVEL");
}

CLI::Validator NonNegativeNumber(const std::string& what_zero_means) {
  return CLI::Validator(
      [what_zero_means](std::string& value) {
        double v = 0.0;
        if (io::ParseDouble(io::Trim(value), &v) == io::NumberParse::kOk && v >= 0.0) return std::string();
        return io::EscapeForMessage(value) + ": must be a number >= 0" +
               (what_zero_means.empty() ? "" : " (" + what_zero_means + ")");
      },
      "", "NONNEGATIVE");
}

CLI::Validator Count(bool allow_zero) {
  return CLI::Validator(
      [allow_zero](std::string& value) {
        std::int64_t v = 0;
        const bool digits = !value.empty() && value.find_first_not_of("0123456789") == std::string::npos;
        if (digits && io::ParseInt64(value, &v) && (allow_zero || v > 0)) return std::string();
        return io::EscapeForMessage(value) + (allow_zero ? ": must be an integer >= 0" : ": must be an integer > 0");
      },
      "", allow_zero ? "COUNT" : "POSITIVE_COUNT");
}

}  // namespace ssrbias::apps
