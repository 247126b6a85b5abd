// Every key the configuration parser accepts, taken from its key tables
// (ConfigKeys), so that a new key is covered without editing this file:
//  - set to another valid value, it round-trips exactly through
//    ConfigToYaml → ParseConfig, and SameConfig sees the change and names it;
//  - every value the table says is bad is refused, with a message naming the key;
//  - the core's numeric option rows (core/option_fields.hpp) are all keys;
//  - the configuration reference lists exactly these keys, with their
//    defaults and rules (docs/reference/configuration.md).
#include "ssrbias/core/option_fields.hpp"
#include "ssrbias/io/config.hpp"
#include "ssrbias/io/config_keys.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace ssrbias::io {
namespace {

// Every optional block present (so that each of its keys can be changed
// alone); every value the struct default, except the required ones.
constexpr const char* kFlatBase = R"(system:
  projection: flat
radars:
  - id: R1
    sac: 1
    sic: 2
    position: {x_m: 0, y_m: 0}
  - id: R2
    position: {x_m: 150000, y_m: 0}
dds:
  security: {identity_ca: ca.pem, certificate: c.pem, private_key: k.pem, permissions_ca: pca.pem,
             governance: g.p7s, permissions: p.p7s}
state:
  checkpoint: ckpt.bin
)";

constexpr const char* kWgs84Base = R"(system:
  projection: wgs84
  origin: {lat_deg: 40, lon_deg: -3.5}
radars:
  - id: R1
    sac: 1
    sic: 2
    position: {lat_deg: 40.2, lon_deg: -3.1, alt_m: 100}
  - id: R2
    position: {lat_deg: 41, lon_deg: -3, alt_m: 100}
)";

// A fixed transponder needs the network filter (fixed_transponder_mode
// centralised): only the keys of fixed_transponders[] are tried with one, so
// that every estimation key can take a value that leaves the network filter.
constexpr const char* kFlatFixed = "fixed_transponders:\n  - {id: P1, mode_s: \"3C0F01\", position: {x_m: 5000, y_m: 5000}}\n";
constexpr const char* kWgs84Fixed =
    "fixed_transponders:\n  - {id: P1, mode_s: \"3C0F01\", position: {lat_deg: 40.5, lon_deg: -3.2, alt_m: 50}}\n";

std::string BaseFor(const ConfigKeyInfo& k) {
  const bool wgs84 = k.projection == "wgs84";
  std::string base = wgs84 ? kWgs84Base : kFlatBase;
  if (k.path.rfind("fixed_transponders[]", 0) == 0) base += wgs84 ? kWgs84Fixed : kFlatFixed;
  return base;
}

// "radars[].position.x_m" → "radars[0].position.x_m" (the key as messages name it).
std::string Concrete(const std::string& path) {
  std::string out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    out += path[i];
    if (path[i] == '[' && i + 1 < path.size() && path[i + 1] == ']') out += '0';
  }
  return out;
}

std::vector<std::string> Split(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream in(path);
  std::string part;
  while (std::getline(in, part, '.')) parts.push_back(part);
  return parts;
}

// `base` with the key at `path` set to the YAML value `value` (its
// `exclusive` siblings removed).
std::string With(const std::string& base, const ConfigKeyInfo& k, const std::string& value) {
  YAML::Node root = YAML::Load(base);
  const std::vector<std::string> parts = Split(k.path);
  YAML::Node node = root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& p = parts[i];
    const bool list = p.size() > 2 && p.compare(p.size() - 2, 2, "[]") == 0;
    YAML::Node next = node[list ? p.substr(0, p.size() - 2) : p];
    node.reset(list ? YAML::Node(next[0]) : next);
  }
  for (const std::string& sibling : k.exclusive) node.remove(sibling);
  node[parts.back()] = YAML::Load(value);
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

std::string Error(const std::string& yaml) {
  try {
    (void)ParseConfig(yaml, "keys.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigKeys, EverySectionHasKeysAndEveryKeyItsTestValues) {
  const std::vector<ConfigKeyInfo> keys = ConfigKeys();
  const std::vector<std::string> sections = ConfigSections();
  EXPECT_EQ(sections, (std::vector<std::string>{"system", "radars", "fixed_transponders", "estimation", "transponder",
                                                "adsb", "dds", "state", "ops", "logging"}));
  std::set<std::string> seen;
  for (const ConfigKeyInfo& k : keys) {
    EXPECT_TRUE(seen.insert(k.path + "/" + k.projection).second) << "listed twice: " << k.path;
    EXPECT_FALSE(k.type.empty()) << k.path;
    EXPECT_FALSE(k.rule.empty()) << k.path;
    EXPECT_FALSE(k.bad.empty()) << k.path << ": no value the parser must refuse";
    EXPECT_EQ(k.example.empty(), k.type == "mapping") << k.path << ": a key needs another valid value";
  }
  for (const std::string& s : sections) {
    EXPECT_TRUE(std::any_of(keys.begin(), keys.end(), [&](const ConfigKeyInfo& k) { return k.path.rfind(s, 0) == 0; }))
        << "section " << s << " has no key";
  }
}

TEST(ConfigKeys, EveryKeyRoundTripsAndSameConfigSeesItsChange) {
  int tried = 0;
  for (const ConfigKeyInfo& k : ConfigKeys()) {
    if (k.example.empty()) continue;  // a mapping: its own keys are tried
    if (k.path == "system.projection") continue;  // changes how every site is read: ProjectionIsWrittenAndCompared
    SCOPED_TRACE(k.path + (k.projection.empty() ? "" : " (" + k.projection + ")") + " = " + k.example);
    const std::string base_text = BaseFor(k);
    const std::string text = With(base_text, k, k.example);
    ServiceConfig base, changed;
    ASSERT_NO_THROW(base = ParseConfig(base_text, "base.yaml"));
    ASSERT_NO_THROW(changed = ParseConfig(text, "changed.yaml")) << Error(text) << "\n" << text;
    std::string diff;
    EXPECT_FALSE(SameConfig(base, changed, &diff)) << text;
    // The difference names the key (or the mapping it is written in), or a
    // sibling it replaced (one identity of a fixed transponder for another).
    const std::string named = diff.substr(0, diff.find(':'));
    const std::string parent = Concrete(k.path.substr(0, k.path.rfind('.') + 1));
    const bool names_key = !named.empty() && Concrete(k.path).rfind(named, 0) == 0;
    const bool names_sibling = std::any_of(k.exclusive.begin(), k.exclusive.end(),
                                           [&](const std::string& sibling) { return named == parent + sibling; });
    EXPECT_TRUE(names_key || names_sibling) << "difference \"" << diff << "\" does not name the key";
    const std::string written = ConfigToYaml(changed);
    ServiceConfig back;
    ASSERT_NO_THROW(back = ParseConfig(written, "written.yaml")) << Error(written) << "\n" << written;
    EXPECT_TRUE(SameConfig(changed, back, &diff)) << diff << "\n" << written;
    EXPECT_EQ(ConfigToYaml(back), written);
    ++tried;
  }
  EXPECT_GT(tried, 100);
}

TEST(ConfigKeys, EveryKeyRefusesItsBadValuesNamingTheKey) {
  for (const ConfigKeyInfo& k : ConfigKeys()) {
    for (const std::string& bad : k.bad) {
      SCOPED_TRACE(k.path + (k.projection.empty() ? "" : " (" + k.projection + ")") + " = " + bad);
      const std::string text = With(BaseFor(k), k, bad);
      const std::string error = Error(text);
      ASSERT_FALSE(error.empty()) << "accepted:\n" << text;
      EXPECT_EQ(error.rfind("keys.yaml: " + Concrete(k.path), 0), 0u) << error;
      EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    }
  }
}

// The core's rows are the config's keys: a core option cannot lack its key.
TEST(ConfigKeys, EveryCoreOptionRowIsAKey) {
  std::set<std::string> paths;
  for (const ConfigKeyInfo& k : ConfigKeys()) paths.insert(k.path);
  std::vector<std::string> core;
  const auto add = [&core](const std::string& prefix, const auto& rows) {
    for (const auto& row : rows) core.push_back(prefix + row.key);
  };
  add("estimation.", fields::estimation::kReals);
  add("estimation.", fields::estimation::kIntegers);
  add("transponder.", fields::transponder::kReals);
  add("adsb.", fields::adsb::kReals);
  add("adsb.", fields::adsb::kIntegers);
  add("radars[].", fields::radar::kReals);
  add("radars[].position.", fields::radar::kPosition);
  add("radars[].", std::array{fields::radar::kSac, fields::radar::kSic});
  add("fixed_transponders[].", fields::fixed::kReals);
  add("fixed_transponders[].position.", fields::fixed::kPosition);
  for (const std::string& p : core) EXPECT_EQ(paths.count(p), 1u) << p;
}

// The one key whose other value makes the others' meaning change: the flat
// and the wgs84 bases differ in it first, and each round-trips.
TEST(ConfigKeys, ProjectionIsWrittenAndCompared) {
  const ServiceConfig flat = ParseConfig(kFlatBase, "flat.yaml");
  const ServiceConfig wgs84 = ParseConfig(kWgs84Base, "wgs84.yaml");
  std::string diff;
  EXPECT_FALSE(SameConfig(flat, wgs84, &diff));
  EXPECT_EQ(diff, "system.projection: flat != wgs84");
  for (const ServiceConfig* c : {&flat, &wgs84}) {
    const std::string written = ConfigToYaml(*c);
    EXPECT_TRUE(SameConfig(*c, ParseConfig(written, "written.yaml"), &diff)) << diff << "\n" << written;
  }
}

// system.origin is written only when the file gave it: a flat config
// without one round-trips without one (geodetic inputs stay unplaceable), one
// with it keeps it, and the two are different configs.
TEST(ConfigKeys, FlatOriginRoundTripsAsGiven) {
  const ServiceConfig without = ParseConfig(kFlatBase, "flat.yaml");
  ASSERT_FALSE(without.system.origin_given);
  const std::string text = ConfigToYaml(without);
  EXPECT_EQ(text.find("origin"), std::string::npos) << text;
  const ServiceConfig back = ParseConfig(text, "written.yaml");
  EXPECT_FALSE(back.system.origin_given);
  std::string diff;
  EXPECT_TRUE(SameConfig(without, back, &diff)) << diff;

  std::string with_text = kFlatBase;
  with_text.insert(with_text.find("radars:"), "  origin: {lat_deg: 41.5, lon_deg: 2.25}\n");
  const ServiceConfig with = ParseConfig(with_text, "with.yaml");
  ASSERT_TRUE(with.system.origin_given);
  const ServiceConfig with_back = ParseConfig(ConfigToYaml(with), "written.yaml");
  EXPECT_TRUE(with_back.system.origin_given);
  EXPECT_EQ(with_back.system.origin_lat_deg, 41.5);
  EXPECT_EQ(with_back.system.origin_lon_deg, 2.25);
  EXPECT_TRUE(SameConfig(with, with_back, &diff)) << diff;
  EXPECT_FALSE(SameConfig(without, with, &diff));
  EXPECT_EQ(diff.rfind("system.origin: (absent) != ", 0), 0u) << diff;
}

TEST(ConfigKeys, AdsbSectionIsWrittenAndCompared) {
  ServiceConfig a = ParseConfig(kFlatBase, "a.yaml");
  ServiceConfig b = a;
  b.pipeline.adsb.min_nacp = 9;
  std::string diff;
  EXPECT_FALSE(SameConfig(a, b, &diff));
  EXPECT_EQ(diff, "adsb.min_nacp: 7 != 9");
  const std::string text = ConfigToYaml(b);
  EXPECT_NE(text.find("\nadsb:\n"), std::string::npos) << text;
  EXPECT_EQ(ParseConfig(text, "b.yaml").pipeline.adsb.min_nacp, 9);
}

TEST(ConfigReference, DocMatchesTheKeyTables) {
  const std::string path = std::string(SSRBIAS_SOURCE_DIR) + "/docs/reference/configuration.md";
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << path;
  std::ostringstream doc;
  doc << in.rdbuf();
  std::vector<std::string> problems;
  const std::string updated = UpdateConfigReference(doc.str(), &problems);
  for (const std::string& p : problems) ADD_FAILURE() << p;
  EXPECT_TRUE(updated == doc.str()) << path
                                    << " is out of date: cmake --build build --target config-reference";
}

TEST(ConfigReference, ReportsMissingAndUnknownRows) {
  const std::string doc = "# x\n<!-- keys: state -->\n| key | default | rule | meaning |\n|---|---|---|---|\n"
                          "| `state.nothing` | — | string | gone |\n<!-- end keys -->\n";
  std::vector<std::string> problems;
  const std::string updated = UpdateConfigReference(doc, &problems);
  EXPECT_NE(updated.find("| `state.checkpoint` | — | string: file path; empty = no checkpoint | TODO |"),
            std::string::npos)
      << updated;
  EXPECT_EQ(updated.find("state.nothing"), std::string::npos);
  auto has = [&](const std::string& s) {
    return std::any_of(problems.begin(), problems.end(), [&](const std::string& p) { return p == s; });
  };
  EXPECT_TRUE(has("state: no row for `state.checkpoint`"));
  EXPECT_TRUE(has("state: row `state.nothing` names no key"));
  EXPECT_TRUE(has("no table of section estimation"));
}

}  // namespace
}  // namespace ssrbias::io
