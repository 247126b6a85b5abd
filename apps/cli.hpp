// What ssrbiasd, ssrbias-replay and ssrbias-sim share at the command line
// (docs/design.md "Command lines"): one CLI11 set-up with GNU conventions
// (`--opt value` and `--opt=value`), the same --help layout, --version, and
// exit 2 with one line on stderr for any usage error.
#pragma once

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

namespace ssrbias::apps {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;

/// "ssrbias-replay 0.1.0 (git 40cbad2)": the CMake project version and the
/// git revision captured at build time ("unknown" without git).
std::string VersionLine(const std::string& program);

/// A program's command line. Add options to app(), then Parse().
class CommandLine {
 public:
  /// `synopsis` is the usage line after the program name; `description` the
  /// paragraph under it; `footer` closes --help (exit status, notes).
  CommandLine(std::string program, std::string synopsis, std::string description, std::string footer);

  CLI::App& app() { return app_; }
  [[nodiscard]] const std::string& program() const { return program_; }

  /// Parses argv. Returns -1 when the program should run; otherwise the exit
  /// code: 0 after --help (usage on stdout) or --version (one line on
  /// stdout), 2 after a usage error ("<program>: <what> (see --help)", one
  /// line on stderr).
  [[nodiscard]] int Parse(int argc, char** argv);

  /// One line "<program>: <message>" on stderr.
  void PrintError(const std::string& message) const;

 private:
  std::string program_;
  CLI::App app_;
};

/// Refuses an empty value ("--config=").
CLI::Validator NonEmpty();
/// One of trace|debug|info|warn|error|critical|off.
CLI::Validator LogLevel();
/// A finite number >= 0 (`what_zero_means` is appended to the rule).
CLI::Validator NonNegativeNumber(const std::string& what_zero_means = "");

/// Decimal digits only, within int64 (a seed, a count); > 0 unless allow_zero.
CLI::Validator Count(bool allow_zero);

}  // namespace ssrbias::apps
