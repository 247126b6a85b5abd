// YAML service configuration → ServiceConfig (docs/design.md "Configuration").
//
// One key table per section (config_table.hpp; the rows in
// config_sites.cpp and config_sections.cpp): the section list below drives
// parsing (ParseConfig), writing (ConfigToYaml), comparison (SameConfig)
// and the key list (ConfigKeys) that the configuration reference is checked
// against. A default is the field's initialiser in the struct a row points
// into; a numeric range of the core is its row in core/option_fields.hpp.
//
// Every rejection is one line "<file>: <key> = <value>: <rule>" (or
// "<file>: <key>: <rule>" when there is no value), thrown as ConfigError at
// start-up, with user text escaped (EscapeForMessage). Unknown keys are
// refused so that a typo cannot silently fall back to a default.
#include "ssrbias/io/config.hpp"

#include "config_table.hpp"
#include "ssrbias/io/config_keys.hpp"
#include "ssrbias/io/text.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#ifndef SSRBIAS_INSTALLED_DDS_PROFILES
#define SSRBIAS_INSTALLED_DDS_PROFILES ""
#endif
#ifndef SSRBIAS_SOURCE_DDS_PROFILES
#define SSRBIAS_SOURCE_DDS_PROFILES ""
#endif

namespace ssrbias::io {
namespace {

using config_detail::Context;
using config_detail::Parser;
using config_detail::Section;

constexpr const char* kLogLevels[] = {"trace", "debug", "info", "warn", "error", "critical", "off"};

// Every section, in the order they are parsed and written: system first
// (the sites are read and written by its projection).
const std::vector<Section>& Sections() {
  static const std::vector<Section> all = [] {
    std::vector<Section> s = config_detail::SiteSections();
    for (Section& o : config_detail::OptionSections()) s.push_back(std::move(o));
    return s;
  }();
  return all;
}

YAML::Node LoadYaml(const std::string& yaml_text, const std::string& path) {
  try {
    return YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    // yaml-cpp may quote the offending byte: keep the message one printable line.
    const std::string msg = EscapeForMessage(e.msg, 200);
    if (e.mark.is_null()) throw ConfigError(path + ": YAML syntax error: " + msg);
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": YAML syntax error: " + msg);
  }
}

// Checks the section names first, then parses them in the fixed order.
void ParseSections(const Parser& p, const YAML::Node& root, ServiceConfig* config) {
  if (!root.IsMap() && !root.IsNull()) p.Fail("(top level)", root, "must be a mapping");
  std::map<std::string, YAML::Node> given;
  config_detail::Handlers names;
  for (const Section& s : Sections()) {
    names.emplace_back(s.name, [&given](const YAML::Node& v, const std::string& k) { given[k] = v; });
  }
  p.Map(root, "", names);
  Context ctx;
  for (const Section& s : Sections()) {
    const auto it = given.find(s.name);
    if (it == given.end() && !s.required.empty()) p.FailKey(s.name, s.required);
    s.parse(p, it == given.end() ? YAML::Node(YAML::NodeType::Null) : it->second, &ctx, config);
  }
}

}  // namespace

bool IsValidLogLevel(const std::string& level) {
  return std::any_of(std::begin(kLogLevels), std::end(kLogLevels), [&](const char* l) { return level == l; });
}

ServiceConfig ParseConfig(const std::string& yaml_text, const std::string& path) {
  const Parser p(path);
  const YAML::Node root = LoadYaml(yaml_text, path);
  ServiceConfig config;
  config.path = path;
  try {
    ParseSections(p, root, &config);
  } catch (const YAML::Exception& e) {
    // Should not happen (every access is type-checked); keep it one line.
    throw ConfigError(path + ": " + EscapeForMessage(e.msg, 200));
  }
  // The ranges of the core's options, and its cross-field rules: checked
  // once, here (the same rules a programmatic user gets).
  std::string error;
  if (!config.pipeline.Validate(&error)) throw ConfigError(path + ": " + error);
  return config;
}

ServiceConfig LoadConfig(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path + ": cannot read: is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot read: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(path + ": cannot read: " + std::strerror(errno));
  return ParseConfig(text.str(), path);
}

std::string ResolveConfigPath(const ServiceConfig& config, const std::string& file) {
  if (file.empty()) return file;
  const std::filesystem::path p(file);
  if (p.is_absolute() || config.path.empty() || config.path.front() == '<') return file;
  return (std::filesystem::path(config.path).parent_path() / p).lexically_normal().string();
}

std::string DefaultDdsProfilesFile() {
  // Both paths come from src/io/CMakeLists.txt. The installed file wins; the
  // source tree's copy serves programs run from the build tree (tests, trials
  // before `cmake --install`), so the default works in both places.
  const std::string installed = SSRBIAS_INSTALLED_DDS_PROFILES;
  const std::string source = SSRBIAS_SOURCE_DDS_PROFILES;
  std::error_code ec;
  if (!installed.empty() && std::filesystem::exists(installed, ec)) return installed;
  if (!source.empty() && std::filesystem::exists(source, ec)) return source;
  return installed;  // neither exists: name the one a deployment should have
}

DdsSecurityConfig ResolveSecurityFiles(const ServiceConfig& config) {
  DdsSecurityConfig s = config.dds.security;
  for (std::string* f : {&s.identity_ca, &s.certificate, &s.private_key, &s.permissions_ca, &s.governance,
                         &s.permissions}) {
    *f = ResolveConfigPath(config, *f);
  }
  return s;
}

std::string ResolveDdsProfilesFile(const ServiceConfig& config) {
  if (config.dds.profiles_file.empty()) return DefaultDdsProfilesFile();
  return ResolveConfigPath(config, config.dds.profiles_file);
}

std::string ConfigToYaml(const ServiceConfig& c) {
  std::ostringstream y;
  const Context ctx{c.system.projection};
  y << "# ssrbias service configuration\n";
  for (const Section& s : Sections()) s.write(&y, c, ctx);
  return y.str();
}

bool SameConfig(const ServiceConfig& a, const ServiceConfig& b, std::string* difference) {
  std::string diff;
  // system.projection is compared first: it decides how positions are written (and compared).
  const Context ctx{a.system.projection};
  for (const Section& s : Sections()) s.compare(a, b, ctx, &diff);
  if (difference != nullptr) *difference = diff;
  return diff.empty();
}

std::vector<ConfigKeyInfo> ConfigKeys() {
  std::vector<ConfigKeyInfo> keys;
  for (const Section& s : Sections()) s.describe(&keys);
  return keys;
}

std::vector<std::string> ConfigSections() {
  std::vector<std::string> names;
  for (const Section& s : Sections()) names.push_back(s.name);
  return names;
}

}  // namespace ssrbias::io
