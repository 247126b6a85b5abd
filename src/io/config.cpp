// YAML service configuration → ServiceConfig (DESIGN "Configuration").
//
// One key table per section (system, radars[], fixed_transponders[],
// estimation, transponder, dds, state, logging): each row names the key, the
// field it sets, its rule (the numeric ranges are the core's limits::, the
// same ones PipelineOptions::Validate checks) and how its value is written.
// The table alone drives parsing (ParseConfig), writing (ConfigToYaml) and
// comparison (SameConfig compares the written text of every key, which is
// exact: numbers are written in their shortest round-trip form). A default is
// the field's initialiser in the struct the row points into.
//
// Every rejection is one line "<file>: <key> = <value>: <rule>" (or
// "<file>: <key>: <rule>" when there is no value), thrown as ConfigError at
// start-up, with user text escaped (EscapeForMessage). Unknown keys are
// refused so that a typo cannot silently fall back to a default.
#include "ssrbias/io/config.hpp"

#include "ssrbias/core/aircraft_registry.hpp"
#include "ssrbias/io/listen_address.hpp"
#include "ssrbias/io/text.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#ifndef SSRBIAS_INSTALLED_DDS_PROFILES
#define SSRBIAS_INSTALLED_DDS_PROFILES ""
#endif
#ifndef SSRBIAS_SOURCE_DDS_PROFILES
#define SSRBIAS_SOURCE_DDS_PROFILES ""
#endif

namespace ssrbias::io {
namespace {

using Handler = std::function<void(const YAML::Node& value, const std::string& key)>;
using Handlers = std::vector<std::pair<std::string, Handler>>;

// Value as written, for messages: scalars verbatim when plain and short,
// else quoted and escaped (a newline or an ESC never reaches the log).
std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "(empty)";
    case YAML::NodeType::Scalar: {
      const std::string& s = node.Scalar();
      if (s.empty()) return "\"\"";
      const bool printable = std::all_of(s.begin(), s.end(), [](char c) {
        return static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f && c != '\\';
      });
      if (printable && s.size() <= 60) return s;
      return QuoteForMessage(s, 60);
    }
    case YAML::NodeType::Sequence:
      return "(a list)";
    case YAML::NodeType::Map:
      return "(a mapping)";
    case YAML::NodeType::Undefined:
      break;
  }
  return "(missing)";
}

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

bool IsValidRadarId(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  return std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
  });
}

// Shortest round-trip text, but whole numbers as integers ("100000", not
// "1e+05"): this is text people read.
std::string Num(double v) {
  if (std::isfinite(v) && v == std::trunc(v) && std::fabs(v) < 1e15) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  return FormatDouble(v);
}

// Degrees text whose parse (× kDegToRad) gives back exactly `rad`: the plain
// conversion can be one ulp off, which would break the round trip.
std::string DegreesFor(double rad) {
  const double deg = rad * kRadToDeg;
  if (deg * kDegToRad == rad) return Num(deg);
  double up = deg;
  double down = deg;
  for (int i = 0; i < 8; ++i) {
    up = std::nextafter(up, HUGE_VAL);
    if (up * kDegToRad == rad) return Num(up);
    down = std::nextafter(down, -HUGE_VAL);
    if (down * kDegToRad == rad) return Num(down);
  }
  return Num(deg);  // not reachable for a value that came from degrees
}

// YAML double-quoted string.
std::string Quoted(const std::string& s) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20 || c == 0x7f) {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    } else {
      out += ch;  // UTF-8 passes through
    }
  }
  return out + "\"";
}

constexpr const char* kLogLevels[] = {"trace", "debug", "info", "warn", "error", "critical", "off"};

class Parser {
 public:
  explicit Parser(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& key, const YAML::Node& value, const std::string& rule) const {
    throw ConfigError(file_ + ": " + key + " = " + Describe(value) + ": " + rule);
  }
  [[noreturn]] void FailKey(const std::string& key, const std::string& rule) const {
    throw ConfigError(file_ + ": " + key + ": " + rule);
  }

  // Visits every entry of a mapping; refuses unknown and repeated keys.
  // Returns the names seen (for the required-key checks).
  std::set<std::string> Map(const YAML::Node& node, const std::string& prefix, const Handlers& handlers) const {
    std::set<std::string> seen;
    if (node.IsNull()) return seen;  // "estimation:" with nothing below: all defaults
    if (!node.IsMap()) Fail(prefix, node, "must be a mapping");
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) FailKey(prefix + "." + Describe(it->first), "keys must be plain names");
      const std::string name = it->first.Scalar();
      const std::string shown = EscapeForMessage(name);
      const std::string key = prefix.empty() ? shown : prefix + "." + shown;
      if (!seen.insert(name).second) FailKey(key, "duplicate key");
      const auto h = std::find_if(handlers.begin(), handlers.end(),
                                  [&](const auto& entry) { return entry.first == name; });
      if (h == handlers.end()) FailKey(key, "unknown key" + Suggestion(name, handlers, prefix));
      h->second(it->second, key);
    }
    return seen;
  }

  [[nodiscard]] double Number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) Fail(key, node, "must be a number");
    double v = 0.0;
    switch (ParseDouble(Trim(node.Scalar()), &v)) {
      case NumberParse::kOk:
        return v;
      case NumberParse::kNotFinite:
        Fail(key, node, "must be a finite number");
      case NumberParse::kNotANumber:
        break;
    }
    Fail(key, node, "must be a number");
  }
  [[nodiscard]] double Real(const YAML::Node& node, const std::string& key, const Range& range) const {
    const double v = Number(node, key);
    if (!range.Contains(v)) Fail(key, node, range.Rule());
    return v;
  }
  [[nodiscard]] int Integer(const YAML::Node& node, const std::string& key, std::int64_t lo, std::int64_t hi) const {
    std::int64_t v = 0;
    if (!node.IsScalar() || !ParseInt64(Trim(node.Scalar()), &v)) Fail(key, node, "must be an integer");
    if (v < lo || v > hi) {
      Fail(key, node, "must be in " + std::to_string(lo) + ".." + std::to_string(hi));
    }
    return static_cast<int>(v);
  }
  [[nodiscard]] bool Bool(const YAML::Node& node, const std::string& key) const {
    bool v = false;
    if (!node.IsScalar() || !YAML::convert<bool>::decode(node, v)) Fail(key, node, "must be true or false");
    return v;
  }
  [[nodiscard]] std::string String(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) Fail(key, node, "must be a string");
    return node.Scalar();
  }
  [[nodiscard]] std::string NonEmptyString(const YAML::Node& node, const std::string& key) const {
    std::string s = String(node, key);
    if (s.empty()) Fail(key, node, "must not be empty");
    return s;
  }

 private:
  static std::string Suggestion(const std::string& name, const Handlers& handlers, const std::string& prefix) {
    std::string best;
    std::size_t best_distance = 3;  // suggest only close misspellings
    for (const auto& entry : handlers) {
      const std::size_t d = EditDistance(name, entry.first);
      if (d < best_distance) {
        best_distance = d;
        best = entry.first;
      }
    }
    if (best.empty()) return {};
    return " (did you mean " + (prefix.empty() ? best : prefix + "." + best) + "?)";
  }

  std::string file_;
};

// ---- key tables ----------------------------------------------------------------

// What a row may depend on besides its own struct: radar and transponder
// positions are read and written by system.projection.
struct Context {
  Projection projection = Projection::kFlat;
};

/// One configuration key: its name, how it is read into S, how it is written.
template <class S>
struct Key {
  std::string name;
  std::function<void(const Parser&, const YAML::Node&, const std::string& key, const Context&, S*)> parse;
  /// The YAML text of the value; "" = the key is not written (absent).
  std::function<std::string(const S&, const Context&)> write;
};
template <class S>
using Table = std::vector<Key<S>>;

template <class S>
Key<S> RealKey(const char* name, double S::*field, Range range) {
  return {name,
          [field, range](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, S* s) {
            s->*field = p.Real(v, k, range);
          },
          [field](const S& s, const Context&) { return Num(s.*field); }};
}

template <class S>
Key<S> IntKey(const char* name, int S::*field, std::int64_t lo, std::int64_t hi) {
  return {name,
          [field, lo, hi](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, S* s) {
            s->*field = p.Integer(v, k, lo, hi);
          },
          [field](const S& s, const Context&) { return std::to_string(s.*field); }};
}

template <class S>
Key<S> BoolKey(const char* name, bool S::*field) {
  return {name,
          [field](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, S* s) {
            s->*field = p.Bool(v, k);
          },
          [field](const S& s, const Context&) { return std::string(s.*field ? "true" : "false"); }};
}

// An enumeration: the names are the YAML spellings, in the order the rule lists them.
template <class S, class E>
Key<S> ChoiceKey(const char* name, E S::*field, std::vector<std::pair<const char*, E>> choices) {
  return {name,
          [field, choices](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, S* s) {
            const std::string text = v.IsScalar() ? v.Scalar() : std::string();
            for (const auto& [spelling, value] : choices) {
              if (text == spelling) {
                s->*field = value;
                return;
              }
            }
            std::string rule = "must be one of ";
            for (std::size_t i = 0; i < choices.size(); ++i) {
              if (i > 0) rule += '|';
              rule += choices[i].first;
            }
            p.Fail(k, v, rule);
          },
          [field, choices](const S& s, const Context&) {
            for (const auto& [spelling, value] : choices) {
              if (s.*field == value) return std::string(spelling);
            }
            return std::string("?");
          }};
}

// A string; `non_empty` refuses "". Written quoted; an empty one is not written.
template <class S>
Key<S> StringKey(const char* name, std::string S::*field, bool non_empty) {
  return {name,
          [field, non_empty](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, S* s) {
            s->*field = non_empty ? p.NonEmptyString(v, k) : p.String(v, k);
          },
          [field](const S& s, const Context&) { return (s.*field).empty() ? std::string() : Quoted(s.*field); }};
}

// A key that exists in the other projection only.
template <class S>
Key<S> NotWith(const char* name, const char* mode, const char* expects) {
  return {name,
          [mode, expects](const Parser& p, const YAML::Node&, const std::string& k, const Context&, S*) {
            p.FailKey(k, std::string("not valid with system.projection ") + mode + " (expects " + expects + ")");
          },
          [](const S&, const Context&) { return std::string(); }};
}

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

// "{a: 1, b: 2}" of the keys that are written.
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

// One "key: value" line per written key; `first` replaces the indent of the
// first line (the "- " of a list item).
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

// The first key whose written value differs, as "<prefix><key>: a != b".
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

// -- system --

const Table<SystemConfig>& OriginTable() {
  static const Table<SystemConfig> t = {
      RealKey("lat_deg", &SystemConfig::origin_lat_deg, Range{-90.0, 90.0}),
      RealKey("lon_deg", &SystemConfig::origin_lon_deg, Range{-180.0, 180.0}),
  };
  return t;
}

const Table<SystemConfig>& SystemTable() {
  static const Table<SystemConfig> t = {
      ChoiceKey<SystemConfig, Projection>("projection", &SystemConfig::projection,
                                          {{"flat", Projection::kFlat}, {"wgs84", Projection::kWgs84}}),
      {"origin",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context& ctx, SystemConfig* s) {
         p.Map(v, k, Bind(p, OriginTable(), ctx, s));
         s->origin_given = true;
       },
       [](const SystemConfig& s, const Context& ctx) { return Inline(OriginTable(), s, ctx); }},
      RealKey("default_height_m", &SystemConfig::default_height_m, Range{-1000.0, 100000.0}),
  };
  return t;
}

// -- radars[] --

const Table<RadarSite>& RadarFlatPositionTable() {
  static const Table<RadarSite> t = {
      RealKey("x_m", &RadarSite::x_m, limits::kPlaneCoordinateM),
      RealKey("y_m", &RadarSite::y_m, limits::kPlaneCoordinateM),
      NotWith<RadarSite>("lat_deg", "flat", "x_m, y_m"),
      NotWith<RadarSite>("lon_deg", "flat", "x_m, y_m"),
      NotWith<RadarSite>("alt_m", "flat", "x_m, y_m"),
  };
  return t;
}

const Table<RadarSite>& RadarWgs84PositionTable() {
  static const Table<RadarSite> t = {
      RealKey("lat_deg", &RadarSite::lat_deg, Range{-90.0, 90.0}),
      RealKey("lon_deg", &RadarSite::lon_deg, Range{-180.0, 180.0}),
      RealKey("alt_m", &RadarSite::alt_m, Range{-1000.0, 10000.0}),
      NotWith<RadarSite>("x_m", "wgs84", "lat_deg, lon_deg, alt_m"),
      NotWith<RadarSite>("y_m", "wgs84", "lat_deg, lon_deg, alt_m"),
  };
  return t;
}

const Table<RadarSite>& RadarPositionTable(Projection projection) {
  return projection == Projection::kFlat ? RadarFlatPositionTable() : RadarWgs84PositionTable();
}

// The keys a position needs, by projection (the NotWith rows are never required).
std::vector<std::string> RequiredPositionKeys(Projection projection, bool fixed_transponder) {
  if (projection == Projection::kFlat) return {"x_m", "y_m"};
  if (fixed_transponder) return {"lat_deg", "lon_deg"};  // alt_m optional: a monitor's height may be unknown
  return {"lat_deg", "lon_deg", "alt_m"};
}

void RequirePosition(const Parser& p, const std::set<std::string>& seen, const std::string& key, Projection projection,
                     bool fixed_transponder) {
  for (const std::string& name : RequiredPositionKeys(projection, fixed_transponder)) {
    if (seen.count(name) == 0) {
      p.FailKey(key + "." + name, std::string("required with system.projection ") +
                                      (projection == Projection::kFlat ? "flat" : "wgs84"));
    }
  }
}

const Table<RadarSite>& RadarTable() {
  static const Table<RadarSite> t = {
      {"id",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, RadarSite* r) {
         r->id = p.String(v, k);
         if (!IsValidRadarId(r->id)) p.Fail(k, v, "must be 1 to 64 characters of A-Z a-z 0-9 _ - .");
       },
       [](const RadarSite& r, const Context&) { return Quoted(r.id); }},
      // ASTERIX data source; -1 (not configured) is not written.
      {"sac",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, RadarSite* r) {
         r->sac = p.Integer(v, k, 0, 255);
       },
       [](const RadarSite& r, const Context&) { return r.sac >= 0 ? std::to_string(r.sac) : std::string(); }},
      {"sic",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, RadarSite* r) {
         r->sic = p.Integer(v, k, 0, 255);
       },
       [](const RadarSite& r, const Context&) { return r.sic >= 0 ? std::to_string(r.sic) : std::string(); }},
      {"position",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context& ctx, RadarSite* r) {
         const std::set<std::string> seen = p.Map(v, k, Bind(p, RadarPositionTable(ctx.projection), ctx, r));
         RequirePosition(p, seen, k, ctx.projection, false);
       },
       [](const RadarSite& r, const Context& ctx) { return Inline(RadarPositionTable(ctx.projection), r, ctx); }},
      RealKey("sigma_range_m", &RadarSite::sigma_range_m, limits::kSigmaRangeM),
      // Degrees in the file, radians inside; written so that it reads back to the same bits.
      {"sigma_azimuth_deg",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, RadarSite* r) {
         r->sigma_azimuth_rad = p.Real(v, k, limits::kSigmaAzimuthDeg) * kDegToRad;
       },
       [](const RadarSite& r, const Context&) { return DegreesFor(r.sigma_azimuth_rad); }},
      RealKey("max_range_m", &RadarSite::max_range_m, limits::kMaxRangeM),
      RealKey("scan_period_s", &RadarSite::scan_period_s, limits::kScanPeriodS),
  };
  return t;
}

// -- fixed_transponders[] --

/// A fixed transponder as the file gives it: the core's site, and its lat/lon
/// in wgs84 mode (the plane position is filled by the application).
struct FixedEntry {
  FixedTransponderSite site;
  GeodeticPoint geodetic;
};

// track_id | mode_s | mode_3a: exactly one, stored as the identity the plot
// reader builds ("mode_s:3C0F01"), written back to the key it came from.
Key<FixedEntry> IdentityKey(const char* name) {
  const std::string which = name;
  const std::string prefix = which == "track_id" ? "track:" : which + ":";
  return {name,
          [which](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, FixedEntry* f) {
            if (!f->site.identity.empty()) {
              const std::string& id = f->site.identity;
              const std::string also = id.rfind("track:", 0) == 0 ? "track_id" : id.substr(0, id.find(':'));
              p.FailKey(k, "give one of track_id, mode_s, mode_3a (also " + also + ")");
            }
            const std::string text = p.NonEmptyString(v, k);
            if (which == "mode_s" && !IsHexDigits(text, 6)) p.Fail(k, v, "must be 6 hex digits");
            if (which == "mode_3a" && !IsOctalDigits(text, 4)) p.Fail(k, v, "must be 4 octal digits");
            f->site.identity = which == "track_id" ? AircraftIdentity(text, {}, {})
                               : which == "mode_s" ? AircraftIdentity({}, text, {})
                                                   : AircraftIdentity({}, {}, text);
          },
          [prefix](const FixedEntry& f, const Context&) {
            const std::string& id = f.site.identity;
            return id.rfind(prefix, 0) == 0 ? Quoted(id.substr(prefix.size())) : std::string();
          }};
}

// Optional height: NaN (unknown) is not written.
Key<FixedEntry> HeightKey(const char* name) {
  return {name,
          [](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, FixedEntry* f) {
            f->site.height_m = p.Real(v, k, Range{-1000.0, 10000.0});
          },
          [](const FixedEntry& f, const Context&) {
            return std::isfinite(f.site.height_m) ? Num(f.site.height_m) : std::string();
          }};
}

Key<FixedEntry> SiteRealKey(const char* name, double FixedTransponderSite::*field, Range range) {
  return {name,
          [field, range](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, FixedEntry* f) {
            f->site.*field = p.Real(v, k, range);
          },
          [field](const FixedEntry& f, const Context&) { return Num(f.site.*field); }};
}

Key<FixedEntry> GeodeticKey(const char* name, double GeodeticPoint::*field, Range range) {
  return {name,
          [field, range](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, FixedEntry* f) {
            f->geodetic.*field = p.Real(v, k, range);
          },
          [field](const FixedEntry& f, const Context&) { return Num(f.geodetic.*field); }};
}

const Table<FixedEntry>& FixedPositionTable(Projection projection) {
  static const Table<FixedEntry> flat = {
      SiteRealKey("x_m", &FixedTransponderSite::x_m, limits::kPlaneCoordinateM),
      SiteRealKey("y_m", &FixedTransponderSite::y_m, limits::kPlaneCoordinateM),
      HeightKey("height_m"),
  };
  static const Table<FixedEntry> wgs84 = {
      GeodeticKey("lat_deg", &GeodeticPoint::lat_deg, Range{-90.0, 90.0}),
      GeodeticKey("lon_deg", &GeodeticPoint::lon_deg, Range{-180.0, 180.0}),
      HeightKey("alt_m"),
  };
  return projection == Projection::kFlat ? flat : wgs84;
}

const Table<FixedEntry>& FixedTable() {
  static const Table<FixedEntry> t = {
      {"id",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, FixedEntry* f) {
         f->site.id = p.NonEmptyString(v, k);
       },
       [](const FixedEntry& f, const Context&) { return Quoted(f.site.id); }},
      IdentityKey("track_id"),
      IdentityKey("mode_s"),
      IdentityKey("mode_3a"),
      {"position",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context& ctx, FixedEntry* f) {
         const std::set<std::string> seen = p.Map(v, k, Bind(p, FixedPositionTable(ctx.projection), ctx, f));
         RequirePosition(p, seen, k, ctx.projection, true);
       },
       [](const FixedEntry& f, const Context& ctx) { return Inline(FixedPositionTable(ctx.projection), f, ctx); }},
      SiteRealKey("delay_m", &FixedTransponderSite::delay_m, limits::kFixedDelayM),
      SiteRealKey("sigma_delay_m", &FixedTransponderSite::sigma_delay_m, limits::kFixedSigmaDelayM),
      SiteRealKey("sigma_position_m", &FixedTransponderSite::sigma_position_m, limits::kFixedSigmaPositionM),
  };
  return t;
}

// -- estimation, transponder --

const Table<EstimationOptions>& EstimationTable() {
  using E = EstimationOptions;
  static const Table<E> t = {
      RealKey("block_period_s", &E::block_period_s, limits::kBlockPeriodS),
      ChoiceKey<E, Estimator>("estimator", &E::estimator,
                              {{"lse", Estimator::kLse}, {"mse", Estimator::kMse}, {"ekf", Estimator::kEkf}}),
      IntKey("scheme", &E::scheme, 1, 4),
      ChoiceKey<E, Combination>("combination", &E::combination,
                                {{"mean", Combination::kMean}, {"bayes", Combination::kBayes}}),
      ChoiceKey<E, PairSelection>("pairs", &E::pairs,
                                  {{"all", PairSelection::kAll},
                                   {"disjoint", PairSelection::kDisjoint},
                                   {"adjacent", PairSelection::kAdjacent}}),
      ChoiceKey<E, Coupling>("coupling", &E::coupling,
                             {{"auto", Coupling::kAuto}, {"network", Coupling::kNetwork}, {"pair", Coupling::kPair}}),
      RealKey("pair_max_gap_s", &E::pair_max_gap_s, limits::kPairMaxGapS),
      RealKey("gate_chi2", &E::gate_chi2, limits::kGateChi2),
      IntKey("min_pairs_per_block", &E::min_pairs_per_block, 1, 1000000000),
      RealKey("max_condition_number", &E::max_condition_number, limits::kMaxConditionNumber),
      RealKey("track_velocity_sigma_mps", &E::track_velocity_sigma_mps, limits::kTrackVelocitySigmaMps),
      RealKey("manoeuvre_sigma_mps2", &E::manoeuvre_sigma_mps2, limits::kManoeuvreSigmaMps2),
      ChoiceKey<E, OwnKinematics>("own_kinematics", &E::own_kinematics,
                                  {{"imm", OwnKinematics::kImm}, {"cv", OwnKinematics::kCv}}),
      BoolKey("manoeuvre_exclusion", &E::manoeuvre_exclusion),
      BoolKey("transponder_nuisance", &E::transponder_nuisance),
      RealKey("transponder_prior_sigma_m", &E::transponder_prior_sigma_m, limits::kTransponderPriorSigmaM),
      BoolKey("time_bias", &E::time_bias),
      RealKey("time_bias_prior_sigma_s", &E::time_bias_prior_sigma_s, limits::kTimeBiasPriorSigmaS),
      RealKey("prior_sigma_range_bias_m", &E::prior_sigma_range_bias_m, limits::kPriorSigmaRangeBiasM),
      RealKey("prior_sigma_range_gain", &E::prior_sigma_range_gain, limits::kPriorSigmaRangeGain),
      RealKey("prior_sigma_azimuth_deg", &E::prior_sigma_azimuth_deg, limits::kPriorSigmaAzimuthDeg),
      RealKey("process_noise_range_bias_m", &E::process_noise_range_bias_m, limits::kNoiseRangeBiasM),
      RealKey("process_noise_range_gain", &E::process_noise_range_gain, limits::kNoiseRangeGain),
      RealKey("process_noise_azimuth_deg", &E::process_noise_azimuth_deg, limits::kNoiseAzimuthDeg),
      RealKey("ekf_plant_noise_range_bias_m", &E::ekf_plant_noise_range_bias_m, limits::kNoiseRangeBiasM),
      RealKey("ekf_plant_noise_range_gain", &E::ekf_plant_noise_range_gain, limits::kNoiseRangeGain),
      RealKey("ekf_plant_noise_azimuth_deg", &E::ekf_plant_noise_azimuth_deg, limits::kNoiseAzimuthDeg),
      IntKey("bootstrap_iterations", &E::bootstrap_iterations, 0, 50),
      RealKey("aircraft_timeout_s", &E::aircraft_timeout_s, limits::kAircraftTimeoutS),
      IntKey("stale_after_blocks", &E::stale_after_blocks, 1, 1000000000),
      RealKey("clock_window_s", &E::clock_window_s, limits::kClockWindowS),
      RealKey("late_tolerance_s", &E::late_tolerance_s, limits::kLateToleranceS),
      ChoiceKey<E, FixedTransponderMode>(
          "fixed_transponder_mode", &E::fixed_transponder_mode,
          {{"centralised", FixedTransponderMode::kCentralised}, {"distributed", FixedTransponderMode::kDistributed}}),
      RealKey("fixed_transponder_range_gain_sigma", &E::fixed_transponder_range_gain_sigma,
              limits::kFixedRangeGainSigma),
      RealKey("plot_check_chi2", &E::plot_check_chi2, limits::kPlotCheckChi2),
      RealKey("plot_check_floor_m", &E::plot_check_floor_m, limits::kPlotCheckFloorM),
      BoolKey("one_plot_per_scan", &E::one_plot_per_scan),
      BoolKey("identity_check", &E::identity_check),
      RealKey("identity_window_s", &E::identity_window_s, limits::kIdentityWindowS),
      ChoiceKey<E, E::RobustLoss>("robust_loss", &E::robust_loss,
                                  {{"none", E::RobustLoss::kNone}, {"huber", E::RobustLoss::kHuber}}),
      RealKey("huber_k", &E::huber_k, limits::kHuberK),
      BoolKey("jump_detection", &E::jump_detection),
      RealKey("jump_threshold", &E::jump_threshold, limits::kJumpThreshold),
      RealKey("jump_inflation", &E::jump_inflation, limits::kJumpInflation),
      BoolKey("jump_sized", &E::jump_sized),
      IntKey("consistency_blocks", &E::consistency_blocks, 1, 1000),
  };
  return t;
}

// adsb: ADS-B as a reference (core/adsb.hpp, adsb_stage.hpp).
const Table<AdsbOptions>& AdsbTable() {
  using A = AdsbOptions;
  static const Table<A> t = {
      BoolKey("enabled", &A::enabled),
      IntKey("min_nacp", &A::min_nacp, 1, 11),
      IntKey("min_nic", &A::min_nic, 0, 11),
      IntKey("assumed_nacp", &A::assumed_nacp, -1, 11),
      RealKey("max_gap_s", &A::max_gap_s, limits::kAdsbMaxGapS),
      RealKey("bad_chi2_per_dof", &A::bad_chi2_per_dof, limits::kAdsbBadChi2PerDof),
      IntKey("bad_min_plots", &A::bad_min_plots, 2, 1000000),
      RealKey("bad_delay_sigmas", &A::bad_delay_sigmas, limits::kAdsbBadDelaySigmas),
      BoolKey("in_filter", &A::in_filter),
      RealKey("judge_window_s", &A::judge_window_s, limits::kAdsbJudgeWindowS),
  };
  return t;
}

const Table<TransponderOptions>& TransponderTable() {
  using T = TransponderOptions;
  static const Table<T> t = {
      BoolKey("enabled", &T::enabled),
      RealKey("prior_sigma_m", &T::prior_sigma_m, limits::kTransponderSigmaM),
      RealKey("apply_below_sigma_m", &T::apply_below_sigma_m, limits::kApplyBelowSigmaM),
  };
  return t;
}

// -- dds, state, logging --

// dds.security: a mapping of six file paths, all required when the block is
// present (a half-configured security is refused, never silently off).
const Table<DdsSecurityConfig>& SecurityTable() {
  using S = DdsSecurityConfig;
  static const Table<S> t = {
      StringKey("identity_ca", &S::identity_ca, true),
      StringKey("certificate", &S::certificate, true),
      StringKey("private_key", &S::private_key, true),
      StringKey("permissions_ca", &S::permissions_ca, true),
      StringKey("governance", &S::governance, true),
      StringKey("permissions", &S::permissions, true),
  };
  return t;
}

const Table<DdsConfig>& DdsTable() {
  using D = DdsConfig;
  static const Table<D> t = {
      // Fast DDS maps a domain to UDP ports; 232 is the largest that fits.
      IntKey("domain_id", &D::domain_id, 0, 232),
      ChoiceKey<D, DaemonMode>("mode", &D::mode, {{"live", DaemonMode::kLive}, {"replay", DaemonMode::kReplay}}),
      IntKey("ownership_strength", &D::ownership_strength, 0, 1000000000),
      // Below 50 ms the liveliness assertions themselves become a load.
      RealKey("liveliness_lease_s", &D::liveliness_lease_s, Range{0.05, 3600.0}),
      IntKey("input_queue_capacity", &D::input_queue_capacity, 16, 16777216),
      RealKey("shed_backlog_s", &D::shed_backlog_s, Range{0.001, 3600.0}),
      // Absent = the installed profile (DefaultDdsProfilesFile); "" is refused.
      StringKey("profiles_file", &D::profiles_file, true),
      StringKey("participant_profile", &D::participant_profile, true),
      // A topic prefix may be "": written as "" so that it does not fall back to the default.
      {"plots_topic_prefix",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, D* d) {
         d->plots_topic_prefix = p.String(v, k);
       },
       [](const D& d, const Context&) { return Quoted(d.plots_topic_prefix); }},
      StringKey("tracks_topic", &D::tracks_topic, true),
      StringKey("adsb_topic", &D::adsb_topic, true),
      StringKey("corrected_topic", &D::corrected_topic, true),
      StringKey("plot_batches_topic_prefix", &D::plot_batches_topic_prefix, true),
      StringKey("corrected_batches_topic", &D::corrected_batches_topic, true),
      {"bias_topic_prefix",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, D* d) {
         d->bias_topic_prefix = p.String(v, k);
       },
       [](const D& d, const Context&) { return Quoted(d.bias_topic_prefix); }},
      StringKey("status_topic", &D::status_topic, true),
      StringKey("control_topic", &D::control_topic, true),
      {"security",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context& ctx, D* d) {
         if (!v.IsMap()) p.Fail(k, v, "must be a mapping of identity_ca, certificate, private_key, "
                                      "permissions_ca, governance, permissions");
         d->security = DdsSecurityConfig{};
         const std::set<std::string> seen = p.Map(v, k, Bind(p, SecurityTable(), ctx, &d->security));
         for (const Key<DdsSecurityConfig>& key : SecurityTable()) {
           if (seen.count(key.name) == 0) p.FailKey(k + "." + key.name, "required when dds.security is given");
         }
         d->security.enabled = true;
       },
       [](const D& d, const Context& ctx) {
         return d.security.enabled ? Inline(SecurityTable(), d.security, ctx) : std::string();
       }},
  };
  return t;
}

const Table<OpsConfig>& OpsTable() {
  static const Table<OpsConfig> t = {
      // "host:port" of the HTTP endpoint (/metrics, /health); "" = off.
      {"metrics_listen",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, OpsConfig* o) {
         o->metrics_listen = v.IsNull() ? std::string() : p.String(v, k);
         std::string host, error;
         int port = 0;
         if (!o->metrics_listen.empty() && !ParseListenAddress(o->metrics_listen, &host, &port, &error))
           p.Fail(k, v, error);
       },
       [](const OpsConfig& o, const Context&) { return Quoted(o.metrics_listen); }},
      RealKey("health_input_timeout_s", &OpsConfig::health_input_timeout_s, Range{0.1, 86400.0}),
      RealKey("health_block_timeout_s", &OpsConfig::health_block_timeout_s, Range{0.0, 86400.0}),
  };
  return t;
}

const Table<StateConfig>& StateTable() {
  static const Table<StateConfig> t = {
      {"checkpoint",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, StateConfig* s) {
         s->checkpoint = v.IsNull() ? std::string() : p.String(v, k);  // empty = no checkpoint
       },
       [](const StateConfig& s, const Context&) { return s.checkpoint.empty() ? std::string() : Quoted(s.checkpoint); }},
  };
  return t;
}

const Table<LoggingConfig>& LoggingTable() {
  static const Table<LoggingConfig> t = {
      {"level",
       [](const Parser& p, const YAML::Node& v, const std::string& k, const Context&, LoggingConfig* l) {
         l->level = p.String(v, k);
         if (!IsValidLogLevel(l->level)) p.Fail(k, v, "must be one of trace|debug|info|warn|error|critical|off");
       },
       [](const LoggingConfig& l, const Context&) { return l.level; }},
      RealKey("status_period_s", &LoggingConfig::status_period_s, Range{0.1, 86400.0}),
  };
  return t;
}

// ---- the lists ---------------------------------------------------------------------

void ParseRadars(const Parser& p, const YAML::Node& node, const Context& ctx, std::vector<RadarSite>* radars) {
  if (!node.IsSequence()) p.Fail("radars", node, "must be a list of radars");
  if (node.size() == 0) p.Fail("radars", node, "must list at least one radar");
  std::map<std::string, std::size_t> ids;
  std::map<std::pair<int, int>, std::size_t> sources;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string prefix = "radars[" + std::to_string(i) + "]";
    RadarSite r;
    const std::set<std::string> seen = p.Map(node[i], prefix, Bind(p, RadarTable(), ctx, &r));
    if (!node[i].IsMap()) p.Fail(prefix, node[i], "must be a mapping");
    if (seen.count("id") == 0) p.FailKey(prefix + ".id", "required");
    if (seen.count("position") == 0) {
      p.FailKey(prefix + ".position", ctx.projection == Projection::kFlat
                                          ? "required ({x_m, y_m} with system.projection flat)"
                                          : "required ({lat_deg, lon_deg, alt_m} with system.projection wgs84)");
    }
    // ASTERIX identifies a source by the pair: half of it is a mistake.
    const bool has_sac = seen.count("sac") > 0;
    if (has_sac != (seen.count("sic") > 0)) {
      p.FailKey(prefix + (has_sac ? ".sic" : ".sac"), std::string("required when ") + (has_sac ? "sac" : "sic") + " is given");
    }
    if (const auto [it, fresh] = ids.emplace(r.id, i); !fresh) {
      p.Fail(prefix + ".id", node[i]["id"], "duplicate radar id (also radars[" + std::to_string(it->second) + "])");
    }
    if (r.sac >= 0) {
      if (const auto [it, fresh] = sources.emplace(std::make_pair(r.sac, r.sic), i); !fresh) {
        p.FailKey(prefix + ".sac/sic = " + std::to_string(r.sac) + "/" + std::to_string(r.sic),
                  "duplicate ASTERIX data source (also radars[" + std::to_string(it->second) + "])");
      }
    }
    radars->push_back(std::move(r));
  }
}

// Fixed transponders (site monitors): a surveyed position and the identity
// their plots carry, given as exactly one of track_id, mode_s, mode_3a.
void ParseFixedTransponders(const Parser& p, const YAML::Node& node, const Context& ctx,
                            std::vector<FixedTransponderSite>* sites, std::vector<GeodeticPoint>* geodetic) {
  if (node.IsNull()) return;
  if (!node.IsSequence()) p.Fail("fixed_transponders", node, "must be a list");
  std::map<std::string, std::size_t> ids;
  std::map<std::string, std::size_t> identities;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string prefix = "fixed_transponders[" + std::to_string(i) + "]";
    FixedEntry f;
    const std::set<std::string> seen = p.Map(node[i], prefix, Bind(p, FixedTable(), ctx, &f));
    if (!node[i].IsMap()) p.Fail(prefix, node[i], "must be a mapping");
    if (seen.count("id") == 0) p.FailKey(prefix + ".id", "required");
    std::string identity_key;
    for (const char* k : {"track_id", "mode_s", "mode_3a"}) {
      if (seen.count(k) > 0) identity_key = k;
    }
    if (identity_key.empty()) p.FailKey(prefix, "needs the identity of its plots: one of track_id, mode_s, mode_3a");
    if (seen.count("position") == 0) p.FailKey(prefix + ".position", "required");
    if (const auto [it, fresh] = ids.emplace(f.site.id, i); !fresh) {
      p.Fail(prefix + ".id", node[i]["id"], "duplicate fixed transponder id (also fixed_transponders[" +
                                               std::to_string(it->second) + "])");
    }
    if (const auto [it, fresh] = identities.emplace(f.site.identity, i); !fresh) {
      p.Fail(prefix + "." + identity_key, node[i][identity_key],
             "duplicate fixed transponder identity (also fixed_transponders[" + std::to_string(it->second) + "])");
    }
    sites->push_back(std::move(f.site));
    geodetic->push_back(f.geodetic);
  }
}

// The i-th fixed transponder as a table row (its lat/lon when known).
FixedEntry FixedEntryOf(const ServiceConfig& c, std::size_t i) {
  FixedEntry f;
  f.site = c.pipeline.network.fixed_transponders[i];
  if (i < c.fixed_transponder_geodetic.size()) f.geodetic = c.fixed_transponder_geodetic[i];
  return f;
}

}  // namespace

bool IsValidLogLevel(const std::string& level) {
  return std::any_of(std::begin(kLogLevels), std::end(kLogLevels), [&](const char* l) { return level == l; });
}

ServiceConfig ParseConfig(const std::string& yaml_text, const std::string& path) {
  const Parser p(path);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    // yaml-cpp may quote the offending byte: keep the message one printable line.
    const std::string msg = EscapeForMessage(e.msg, 200);
    if (e.mark.is_null()) throw ConfigError(path + ": YAML syntax error: " + msg);
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": YAML syntax error: " + msg);
  }

  ServiceConfig config;
  config.path = path;
  try {
    if (!root.IsMap() && !root.IsNull()) p.Fail("(top level)", root, "must be a mapping");
    // Check names first, then parse in a fixed order: radars need system.projection.
    std::map<std::string, YAML::Node> sections;
    const auto keep = [&](const YAML::Node& v, const std::string& k) { sections[k] = v; };
    p.Map(root, "",
          {{"system", keep}, {"radars", keep}, {"fixed_transponders", keep}, {"estimation", keep},
           {"transponder", keep}, {"adsb", keep}, {"dds", keep}, {"state", keep}, {"ops", keep}, {"logging", keep}});
    const auto section = [&](const char* name) {
      const auto it = sections.find(name);
      return it == sections.end() ? YAML::Node(YAML::NodeType::Null) : it->second;
    };
    Context ctx;
    p.Map(section("system"), "system", Bind(p, SystemTable(), ctx, &config.system));
    ctx.projection = config.system.projection;
    if (sections.count("radars") == 0) p.FailKey("radars", "required (a list of at least one radar)");
    ParseRadars(p, section("radars"), ctx, &config.pipeline.network.radars);
    ParseFixedTransponders(p, section("fixed_transponders"), ctx, &config.pipeline.network.fixed_transponders,
                           &config.fixed_transponder_geodetic);
    p.Map(section("estimation"), "estimation", Bind(p, EstimationTable(), ctx, &config.pipeline.estimation));
    p.Map(section("transponder"), "transponder", Bind(p, TransponderTable(), ctx, &config.pipeline.transponder));
    p.Map(section("adsb"), "adsb", Bind(p, AdsbTable(), ctx, &config.pipeline.adsb));
    p.Map(section("dds"), "dds", Bind(p, DdsTable(), ctx, &config.dds));
    p.Map(section("state"), "state", Bind(p, StateTable(), ctx, &config.state));
    p.Map(section("ops"), "ops", Bind(p, OpsTable(), ctx, &config.ops));
    p.Map(section("logging"), "logging", Bind(p, LoggingTable(), ctx, &config.logging));
  } catch (const YAML::Exception& e) {
    // Should not happen (every access above is type-checked); keep it one line.
    throw ConfigError(path + ": " + EscapeForMessage(e.msg, 200));
  }

  // Cross-field rules owned by the core (the same ones a programmatic user gets).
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
  Context ctx;
  ctx.projection = c.system.projection;
  y << "# ssrbias service configuration\n";
  y << "system:\n";
  WriteBlock(&y, SystemTable(), c.system, ctx, "  ", "  ");
  y << "radars:\n";
  for (const RadarSite& r : c.pipeline.network.radars) WriteBlock(&y, RadarTable(), r, ctx, "    ", "  - ");
  const auto& fts = c.pipeline.network.fixed_transponders;
  if (!fts.empty()) y << "fixed_transponders:\n";
  for (std::size_t i = 0; i < fts.size(); ++i) WriteBlock(&y, FixedTable(), FixedEntryOf(c, i), ctx, "    ", "  - ");
  y << "estimation:\n";
  WriteBlock(&y, EstimationTable(), c.pipeline.estimation, ctx, "  ", "  ");
  y << "transponder:\n";
  WriteBlock(&y, TransponderTable(), c.pipeline.transponder, ctx, "  ", "  ");
  y << "dds:\n";
  WriteBlock(&y, DdsTable(), c.dds, ctx, "  ", "  ");
  y << "state:\n";
  WriteBlock(&y, StateTable(), c.state, ctx, "  ", "  ");
  y << "ops:\n";
  WriteBlock(&y, OpsTable(), c.ops, ctx, "  ", "  ");
  y << "logging:\n";
  WriteBlock(&y, LoggingTable(), c.logging, ctx, "  ", "  ");
  return y.str();
}

bool SameConfig(const ServiceConfig& a, const ServiceConfig& b, std::string* difference) {
  std::string diff;
  // system.projection first: it decides how positions are written (and compared).
  Context ctx;
  ctx.projection = a.system.projection;
  Compare(SystemTable(), a.system, b.system, ctx, "system.", &diff);
  const auto& ra = a.pipeline.network.radars;
  const auto& rb = b.pipeline.network.radars;
  if (diff.empty() && ra.size() != rb.size()) {
    diff = "radars (count): " + std::to_string(ra.size()) + " != " + std::to_string(rb.size());
  }
  for (std::size_t i = 0; i < ra.size() && diff.empty(); ++i) {
    Compare(RadarTable(), ra[i], rb[i], ctx, "radars[].", &diff);
    if (!diff.empty()) diff = "radars[" + std::to_string(i) + "]: " + diff;
  }
  const auto& fa = a.pipeline.network.fixed_transponders;
  const auto& fb = b.pipeline.network.fixed_transponders;
  if (diff.empty() && fa.size() != fb.size()) {
    diff = "fixed_transponders (count): " + std::to_string(fa.size()) + " != " + std::to_string(fb.size());
  }
  for (std::size_t i = 0; i < fa.size() && diff.empty(); ++i) {
    Compare(FixedTable(), FixedEntryOf(a, i), FixedEntryOf(b, i), ctx, "fixed_transponders[].", &diff);
    if (!diff.empty()) diff = "fixed_transponders[" + std::to_string(i) + "]: " + diff;
  }
  Compare(EstimationTable(), a.pipeline.estimation, b.pipeline.estimation, ctx, "estimation.", &diff);
  Compare(TransponderTable(), a.pipeline.transponder, b.pipeline.transponder, ctx, "transponder.", &diff);
  Compare(DdsTable(), a.dds, b.dds, ctx, "dds.", &diff);
  Compare(StateTable(), a.state, b.state, ctx, "state.", &diff);
  Compare(OpsTable(), a.ops, b.ops, ctx, "ops.", &diff);
  Compare(LoggingTable(), a.logging, b.logging, ctx, "logging.", &diff);
  if (difference != nullptr) *difference = diff;
  return diff.empty();
}

}  // namespace ssrbias::io
