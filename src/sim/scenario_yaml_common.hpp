// What the flat (scenario_yaml.cpp) and WGS-84 (wgs84_scenario_yaml.cpp)
// scenario parsers share: reading the text, YAML syntax and structure errors
// as one ScenarioError line "<file>: <key> = <value>: <rule>".
#pragma once

#include "ssrbias/sim/scenario_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <string>

namespace ssrbias::sim::scenario_yaml {

[[noreturn]] void Throw(const std::string& source, const std::string& path, const std::string& value,
                        const std::string& rule);

/// A node as an error message shows it: 'scalar', [...], {...} or null.
std::string Show(const YAML::Node& n);

/// "<key>[i]".
std::string Index(const std::string& key, std::size_t i);

/// The parsed text; a syntax error is "<file>:<line>:<column>: YAML syntax: ...".
YAML::Node Load(const std::string& yaml_text, const std::string& source);

/// A structure error of yaml-cpp (a bad conversion) as "<file>:<line>: ...".
[[noreturn]] void Rethrow(const YAML::Exception& ex, const std::string& source);

/// The whole file; "<path>: cannot open scenario file" when it cannot be read.
std::string ReadScenarioText(const std::string& path);

}  // namespace ssrbias::sim::scenario_yaml
