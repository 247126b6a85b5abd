// The machinery of the configuration key tables (docs/design.md
// "Configuration"), private to src/io/config_*.cpp.
//
// A section is a Table<S> of Key<S> rows over the struct S it fills. A row
// names its key and says how it is read (parse), how it is written (write:
// the YAML text of the value, "" = not written) and how the reference and
// the key tests see it (info: type, rule, a different valid value, values
// that must be refused). Parsing, writing, comparison (SameConfig compares
// the written text, which is exact: numbers are written in their shortest
// round-trip form) and the key list (ConfigKeys) all walk the same rows.
//
// The numeric rows of the core options are made from the core's own rows
// (core/option_fields.hpp): the parser checks their type, their range is
// checked once, by PipelineOptions::Validate, after the whole file is read.
#pragma once

#include "ssrbias/core/option_fields.hpp"
#include "ssrbias/io/config.hpp"
#include "ssrbias/io/config_keys.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace ssrbias::io::config_detail {

using Handler = std::function<void(const YAML::Node& value, const std::string& key)>;
using Handlers = std::vector<std::pair<std::string, Handler>>;

/// Value as written, for messages (printable, short, escaped).
std::string Describe(const YAML::Node& node);
/// Shortest round-trip text, whole numbers as integers ("100000").
std::string Num(double v);
/// Degrees text whose parse (× kDegToRad) gives back exactly `rad`.
std::string DegreesFor(double rad);
/// YAML double-quoted string.
std::string Quoted(const std::string& s);

class Parser {
 public:
  explicit Parser(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& key, const YAML::Node& value, const std::string& rule) const;
  [[noreturn]] void FailKey(const std::string& key, const std::string& rule) const;

  /// Visits every entry of a mapping; refuses unknown and repeated keys.
  /// Returns the names seen (for the required-key checks).
  std::set<std::string> Map(const YAML::Node& node, const std::string& prefix, const Handlers& handlers) const;

  [[nodiscard]] double Number(const YAML::Node& node, const std::string& key) const;
  [[nodiscard]] double Real(const YAML::Node& node, const std::string& key, const Range& range) const;
  /// A whole number in `range` (check_range false: the range is checked
  /// later, by Validate(); the number must still fit an int).
  [[nodiscard]] int Integer(const YAML::Node& node, const std::string& key, const Range& range,
                            bool check_range) const;
  [[nodiscard]] bool Bool(const YAML::Node& node, const std::string& key) const;
  [[nodiscard]] std::string String(const YAML::Node& node, const std::string& key) const;
  [[nodiscard]] std::string NonEmptyString(const YAML::Node& node, const std::string& key) const;

 private:
  std::string file_;
};

/// What a row may depend on besides its own struct: positions are read and
/// written by system.projection.
struct Context {
  Projection projection = Projection::kFlat;
};

/// How a row appears in ConfigKeys (path, default and projection are filled
/// by the walk).
struct KeyInfo {
  std::string type;
  std::string rule;
  std::string example;
  std::vector<std::string> bad;
  std::vector<std::string> exclusive;
  bool hidden = false;    ///< a key of the other projection: refused, not listed
  bool required = false;  ///< the parser refuses its absence
};

/// One configuration key: its name, how it is read into S, how it is written.
template <class S>
struct Key {
  std::string name;
  std::function<void(const Parser&, const YAML::Node&, const std::string& key, const Context&, S*)> parse;
  /// The YAML text of the value; "" = the key is not written (absent).
  std::function<std::string(const S&, const Context&)> write;
  KeyInfo info;
  /// A mapping's own keys (origin, position, security) for ConfigKeys.
  std::function<void(const std::string& prefix, std::vector<ConfigKeyInfo>*)> nested;
};
template <class S>
using Table = std::vector<Key<S>>;

// ---- row info from a range ---------------------------------------------------------

/// "[1, 86400]" (the rule without "must be in ").
std::string RangeText(const Range& range);
/// A valid value other than `current`, and values below and above the range.
std::string OtherInRange(const Range& range, double current, bool integer);
std::vector<std::string> OutOfRange(const Range& range, bool integer);
KeyInfo NumberInfo(const Range& range, double current, bool integer);

// ---- row makers --------------------------------------------------------------------

/// A real checked here against `range` (a key of the service, not of the core).
template <class S>
Key<S> RealKey(const char* name, double S::*field, Range range) {
  return {name,
          [field, range](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, S* s) {
            s->*field = p.Real(v, k, range);
          },
          [field](const S& s, const Context&) { return Num(s.*field); }, NumberInfo(range, S{}.*field, false), {}};
}
template <class S>
Key<S> IntKey(const char* name, int S::*field, Range range) {
  return {name,
          [field, range](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, S* s) {
            s->*field = p.Integer(v, k, range, true);
          },
          [field](const S& s, const Context&) { return std::to_string(s.*field); },
          NumberInfo(range, S{}.*field, true), {}};
}
/// A core option: the row's key and member; its range is Validate()'s.
template <class S>
Key<S> CoreKey(const fields::Real<S>& f) {
  const auto field = f.member;
  return {f.key,
          [field](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, S* s) {
            s->*field = p.Number(v, k);
          },
          [field](const S& s, const Context&) { return Num(s.*field); }, NumberInfo(f.range, S{}.*field, false), {}};
}
template <class S>
Key<S> CoreKey(const fields::Integer<S>& f) {
  const auto field = f.member;
  const Range range = f.range;
  return {f.key,
          [field, range](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, S* s) {
            s->*field = p.Integer(v, k, range, false);
          },
          [field](const S& s, const Context&) { return std::to_string(s.*field); },
          NumberInfo(f.range, S{}.*field, true), {}};
}

template <class S>
Key<S> BoolKey(const char* name, bool S::*field) {
  return {name,
          [field](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, S* s) {
            s->*field = p.Bool(v, k);
          },
          [field](const S& s, const Context&) { return std::string(s.*field ? "true" : "false"); },
          KeyInfo{"boolean", "true or false", S{}.*field ? "false" : "true", {"maybe", "[1, 2]"}, {}},
          {}};
}

/// An enumeration: the names are the YAML spellings, in the order the rule lists them.
template <class S, class E>
Key<S> ChoiceKey(const char* name, E S::*field, std::vector<std::pair<const char*, E>> choices) {
  std::string rule;
  std::string other;
  for (const auto& [spelling, value] : choices) {
    rule += (rule.empty() ? "" : "|") + std::string(spelling);
    if (other.empty() && value != S{}.*field) other = spelling;
  }
  return {name,
          [field, choices, rule](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, S* s) {
            const std::string text = v.IsScalar() ? v.Scalar() : std::string();
            for (const auto& [spelling, value] : choices) {
              if (text == spelling) {
                s->*field = value;
                return;
              }
            }
            p.Fail(k, v, "must be one of " + rule);
          },
          [field, choices](const S& s, const Context&) {
            for (const auto& [spelling, value] : choices) {
              if (s.*field == value) return std::string(spelling);
            }
            return std::string("?");
          },
          KeyInfo{"choice", rule, other, {"no_such_choice", "[1, 2]"}, {}},
          {}};
}

/// A string; `non_empty` refuses "" and an empty one is not written; else it
/// is always written (a "" prefix must not fall back to the default).
template <class S>
Key<S> StringKey(const char* name, std::string S::*field, bool non_empty) {
  KeyInfo info{"string", non_empty ? "non-empty string" : "string", "\"other/value\"", {"[1, 2]"}, {}};
  if (non_empty) info.bad.push_back("\"\"");
  return {name,
          [field, non_empty](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, S* s) {
            s->*field = non_empty ? p.NonEmptyString(v, k) : p.String(v, k);
          },
          [field, non_empty](const S& s, const Context&) {
            return non_empty && (s.*field).empty() ? std::string() : Quoted(s.*field);
          },
          std::move(info), {}};
}

/// A key that exists in the other projection only.
template <class S>
Key<S> NotWith(const char* name, const char* mode, const char* expects) {
  KeyInfo info;
  info.hidden = true;
  return {name,
          [mode, expects](const Parser& p, const YAML::Node&, const std::string& k, const Context&, S*) {
            p.FailKey(k, std::string("not valid with system.projection ") + mode + " (expects " + expects + ")");
          },
          [](const S&, const Context&) { return std::string(); }, std::move(info), {}};
}

// ---- walking a table ---------------------------------------------------------------

template <class S>
Handlers Bind(const Parser& p, const Table<S>& table, const Context& ctx, S* s) {
  Handlers handlers;
  handlers.reserve(table.size());
  for (const Key<S>& key : table) {
    handlers.emplace_back(key.name, [&p, &key, &ctx, s](const YAML::Node& v, const std::string& k) {
      key.parse(p, v, k, ctx, s);
    });
  }
  return handlers;
}

/// "{a: 1, b: 2}" of the keys that are written.
template <class S>
std::string Inline(const Table<S>& table, const S& s, const Context& ctx) {
  std::string out;
  for (const Key<S>& key : table) {
    const std::string v = key.write(s, ctx);
    if (v.empty()) continue;
    out += (out.empty() ? "{" : ", ") + key.name + ": " + v;
  }
  return out.empty() ? "{}" : out + "}";
}

/// One "key: value" line per written key; `first` replaces the indent of the
/// first line (the "- " of a list item).
template <class S>
void WriteBlock(std::ostringstream* y, const Table<S>& table, const S& s, const Context& ctx, const std::string& indent,
                const std::string& first) {
  bool is_first = true;
  for (const Key<S>& key : table) {
    const std::string v = key.write(s, ctx);
    if (v.empty()) continue;
    *y << (is_first ? first : indent) << key.name << ": " << v << "\n";
    is_first = false;
  }
}

/// The first key whose written value differs, as "<prefix><key>: a != b".
template <class S>
void Compare(const Table<S>& table, const S& a, const S& b, const Context& ctx, const std::string& prefix,
             std::string* diff) {
  for (const Key<S>& key : table) {
    if (!diff->empty()) return;
    const std::string x = key.write(a, ctx);
    const std::string z = key.write(b, ctx);
    if (x != z) *diff = prefix + key.name + ": " + (x.empty() ? "(absent)" : x) + " != " + (z.empty() ? "(absent)" : z);
  }
}

/// The rows as ConfigKeys lists them, under `prefix` ("estimation.").
template <class S>
void ListKeys(const Table<S>& table, const std::string& prefix, const std::string& projection,
              std::vector<ConfigKeyInfo>* out) {
  const S defaults{};
  const Context ctx{projection == "wgs84" ? Projection::kWgs84 : Projection::kFlat};
  for (const Key<S>& key : table) {
    if (key.info.hidden) continue;
    ConfigKeyInfo k;
    k.path = prefix + key.name;
    k.projection = projection;
    k.type = key.info.type;
    k.rule = key.info.rule;
    k.default_value = key.write(defaults, ctx);
    k.example = key.info.example;
    k.bad = key.info.bad;
    k.exclusive = key.info.exclusive;
    k.required = key.info.required;
    out->push_back(std::move(k));
    if (key.nested) key.nested(prefix + key.name + ".", out);
  }
}

// ---- the sections (config_sites.cpp, config_sections.cpp) --------------------------

/// A top-level section: how it is parsed, written, compared and listed.
struct Section {
  std::string name;
  std::function<void(const Parser&, const YAML::Node&, Context*, ServiceConfig*)> parse;
  std::function<void(std::ostringstream*, const ServiceConfig&, const Context&)> write;
  std::function<void(const ServiceConfig&, const ServiceConfig&, const Context&, std::string*)> compare;
  std::function<void(std::vector<ConfigKeyInfo>*)> describe;
  std::string required;  ///< the rule when the section is absent; "" = optional
};

/// A section that is one mapping of a Table<S>; `get` gives the struct in a
/// ServiceConfig (const or not).
template <class S, class Get>
Section MappingSection(const std::string& name, const Table<S>& (*table)(), Get get) {
  return {name,
          [name, table, get](const Parser& p, const YAML::Node& v, Context* ctx, ServiceConfig* c) {
            p.Map(v, name, Bind(p, table(), *ctx, &get(*c)));
          },
          [name, table, get](std::ostringstream* y, const ServiceConfig& c, const Context& ctx) {
            *y << name << ":\n";
            WriteBlock(y, table(), get(c), ctx, "  ", "  ");
          },
          [name, table, get](const ServiceConfig& a, const ServiceConfig& b, const Context& ctx, std::string* diff) {
            Compare(table(), get(a), get(b), ctx, name + ".", diff);
          },
          [name, table](std::vector<ConfigKeyInfo>* out) { ListKeys(table(), name + ".", "", out); },
          ""};
}

/// system, radars, fixed_transponders (config_sites.cpp).
std::vector<Section> SiteSections();
/// estimation, transponder, adsb, dds, state, ops, logging (config_sections.cpp).
std::vector<Section> OptionSections();

}  // namespace ssrbias::io::config_detail
