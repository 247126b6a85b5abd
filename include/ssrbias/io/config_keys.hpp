// Every key the configuration parser accepts, as its key tables hold it
// (src/io/config_table.hpp): for the configuration reference
// (docs/reference/configuration.md, kept equal to these rows by
// UpdateConfigReference and its test) and for the tests that walk every key.
#pragma once

#include <string>
#include <vector>

namespace ssrbias::io {

struct ConfigKeyInfo {
  /// "estimation.block_period_s", "radars[].position.x_m", "dds.security.governance".
  std::string path;
  /// "" = any projection; "flat" or "wgs84" = a key of that system.projection only.
  std::string projection;
  std::string type;           ///< number, integer, boolean, choice, string, mapping, …
  std::string rule;           ///< "[1, 86400]", "lse|mse|ekf", "non-empty string", …
  std::string default_value;  ///< as written by ConfigToYaml; "" = absent by default
  /// A valid YAML value other than the default ("" for a mapping: its own keys have one).
  std::string example;
  /// YAML values the parser must refuse with a message naming the key.
  std::vector<std::string> bad;
  /// Sibling keys that must be absent when this one is given (one identity of a fixed transponder).
  std::vector<std::string> exclusive;
  bool required = false;  ///< the parser refuses a file without it
};

/// Every section's keys, in the order ConfigToYaml writes them.
std::vector<ConfigKeyInfo> ConfigKeys();
/// The top-level section names, in order.
std::vector<std::string> ConfigSections();

/// `doc` (the configuration reference) with the key, default and rule
/// columns of each generated table rewritten from ConfigKeys(), the meaning
/// column kept. A table is the block between "<!-- keys: SECTION -->" and
/// "<!-- end keys -->". A key of the tables with no row in the doc, or a row
/// naming no key, is reported in *problems (the row is added with meaning
/// "TODO", or dropped).
std::string UpdateConfigReference(const std::string& doc, std::vector<std::string>* problems);

}  // namespace ssrbias::io
