// libFuzzer harness of the config loader (io/config.hpp): any bytes as the
// YAML text of a service config. ParseConfig must return a config or throw
// ConfigError — never crash, hang, leak or throw anything else — and:
//  - a refusal is one line naming the file;
//  - an accepted config passes the core's own Validate() and builds a
//    Pipeline (flat projection; the wgs84 one needs the geo layer);
//  - it round-trips: ConfigToYaml → ParseConfig gives the same config.
#include "fuzz_util.hpp"
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/io/config.hpp"

#include <string>

namespace {

using namespace ssrbias;
using namespace ssrbias::io;
using fuzz::Require;

const char* const kPath = "fuzz.yaml";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ServiceConfig config;
  try {
    config = ParseConfig(text, kPath);
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    Require(what.rfind(kPath, 0) == 0, "a refusal names the file");
    Require(what.find('\n') == std::string::npos && what.find('\r') == std::string::npos,
            "a refusal is one line");
    return 0;
  }
  std::string error;
  Require(config.pipeline.Validate(&error), "an accepted config is valid for the core");
  if (config.system.projection == Projection::kFlat && config.pipeline.network.radars.size() <= 8) {
    try {
      Pipeline pipeline(config.pipeline);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      Require(false, "the core accepts an accepted config");
    }
  }
  const std::string yaml = ConfigToYaml(config);
  ServiceConfig back;
  try {
    back = ParseConfig(yaml, kPath);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s\n--- written:\n%s\n", e.what(), yaml.c_str());
    Require(false, "a written config loads");
  }
  std::string difference;
  if (!SameConfig(config, back, &difference)) {
    std::fprintf(stderr, "differs at %s\n--- written:\n%s\n", difference.c_str(), yaml.c_str());
    Require(false, "a config round-trips through ConfigToYaml");
  }
  return 0;
}
