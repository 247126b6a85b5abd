// YAML service configuration → ServiceConfig (DESIGN "Configuration").
//
// Every rejection is one line "<file>: <key> = <value>: <rule>" (or
// "<file>: <key>: <rule>" when there is no value), thrown as ConfigError at
// start-up. Unknown keys are refused so that a typo cannot silently fall back
// to a default.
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

namespace ssrbias::io {
namespace {

using Handler = std::function<void(const YAML::Node& value, const std::string& key)>;
using Handlers = std::vector<std::pair<std::string, Handler>>;

// Value as written, for messages. Scalars verbatim (cut if very long).
std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "(empty)";
    case YAML::NodeType::Scalar: {
      const std::string& s = node.Scalar();
      if (s.empty()) return "\"\"";
      const bool printable = std::all_of(s.begin(), s.end(), [](char c) {
        return static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f;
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
  void Map(const YAML::Node& node, const std::string& prefix, const Handlers& handlers) const {
    if (node.IsNull()) return;  // "estimation:" with nothing below: all defaults
    if (!node.IsMap()) Fail(prefix, node, "must be a mapping");
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) FailKey(prefix + "." + Describe(it->first), "keys must be plain names");
      const std::string name = it->first.Scalar();
      const std::string key = prefix.empty() ? name : prefix + "." + name;
      if (!seen.insert(name).second) FailKey(key, "duplicate key");
      const auto h = std::find_if(handlers.begin(), handlers.end(),
                                  [&](const auto& entry) { return entry.first == name; });
      if (h == handlers.end()) FailKey(key, "unknown key" + Suggestion(name, handlers, prefix));
      h->second(it->second, key);
    }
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
  [[nodiscard]] double Positive(const YAML::Node& node, const std::string& key) const {
    const double v = Number(node, key);
    if (!(v > 0.0)) Fail(key, node, "must be > 0");
    return v;
  }
  [[nodiscard]] double NonNegative(const YAML::Node& node, const std::string& key) const {
    const double v = Number(node, key);
    if (!(v >= 0.0)) Fail(key, node, "must be >= 0");
    return v;
  }
  [[nodiscard]] double InRange(const YAML::Node& node, const std::string& key, double lo, double hi) const {
    const double v = Number(node, key);
    if (!(v >= lo && v <= hi)) Fail(key, node, "must be in [" + Num(lo) + ", " + Num(hi) + "]");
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
  template <typename Enum>
  [[nodiscard]] Enum Choice(const YAML::Node& node, const std::string& key,
                            const std::vector<std::pair<const char*, Enum>>& choices) const {
    const std::string s = node.IsScalar() ? node.Scalar() : std::string();
    for (const auto& [name, value] : choices) {
      if (s == name) return value;
    }
    std::string rule = "must be one of ";
    for (std::size_t i = 0; i < choices.size(); ++i) {
      if (i > 0) rule += '|';
      rule += choices[i].first;
    }
    Fail(key, node, rule);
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

void ParseSystem(const Parser& p, const YAML::Node& node, SystemConfig* s) {
  p.Map(node, "system",
        {{"projection",
          [&](const YAML::Node& v, const std::string& k) {
            s->projection = p.Choice<Projection>(v, k, {{"flat", Projection::kFlat}, {"wgs84", Projection::kWgs84}});
          }},
         {"origin",
          [&](const YAML::Node& v, const std::string& k) {
            p.Map(v, k,
                  {{"lat_deg", [&](const YAML::Node& x, const std::string& kk) { s->origin_lat_deg = p.InRange(x, kk, -90, 90); }},
                   {"lon_deg", [&](const YAML::Node& x, const std::string& kk) { s->origin_lon_deg = p.InRange(x, kk, -180, 180); }}});
          }},
         {"default_height_m",
          [&](const YAML::Node& v, const std::string& k) { s->default_height_m = p.InRange(v, k, -1000, 100000); }}});
}

void ParseRadar(const Parser& p, const YAML::Node& node, const std::string& prefix, Projection projection,
                RadarSite* r) {
  bool has_id = false;
  bool has_sac = false;
  bool has_sic = false;
  bool has_position = false;
  p.Map(node, prefix,
        {{"id",
          [&](const YAML::Node& v, const std::string& k) {
            r->id = p.String(v, k);
            if (!IsValidRadarId(r->id)) {
              p.Fail(k, v, "must be 1 to 64 characters of A-Z a-z 0-9 _ - .");
            }
            has_id = true;
          }},
         {"sac", [&](const YAML::Node& v, const std::string& k) { r->sac = p.Integer(v, k, 0, 255); has_sac = true; }},
         {"sic", [&](const YAML::Node& v, const std::string& k) { r->sic = p.Integer(v, k, 0, 255); has_sic = true; }},
         {"position",
          [&](const YAML::Node& v, const std::string& k) {
            has_position = true;
            bool x = false, y = false, lat = false, lon = false, alt = false;
            const auto only = [&](const char* mode, const char* expects) {
              return [&p, mode, expects](const YAML::Node&, const std::string& kk) {
                p.FailKey(kk, std::string("not valid with system.projection ") + mode + " (expects " + expects + ")");
              };
            };
            if (projection == Projection::kFlat) {
              p.Map(v, k,
                    {{"x_m", [&](const YAML::Node& n, const std::string& kk) { r->x_m = p.Number(n, kk); x = true; }},
                     {"y_m", [&](const YAML::Node& n, const std::string& kk) { r->y_m = p.Number(n, kk); y = true; }},
                     {"lat_deg", only("flat", "x_m, y_m")},
                     {"lon_deg", only("flat", "x_m, y_m")},
                     {"alt_m", only("flat", "x_m, y_m")}});
              if (!x) p.FailKey(k + ".x_m", "required with system.projection flat");
              if (!y) p.FailKey(k + ".y_m", "required with system.projection flat");
            } else {
              p.Map(v, k,
                    {{"lat_deg", [&](const YAML::Node& n, const std::string& kk) { r->lat_deg = p.InRange(n, kk, -90, 90); lat = true; }},
                     {"lon_deg", [&](const YAML::Node& n, const std::string& kk) { r->lon_deg = p.InRange(n, kk, -180, 180); lon = true; }},
                     {"alt_m", [&](const YAML::Node& n, const std::string& kk) { r->alt_m = p.InRange(n, kk, -1000, 10000); alt = true; }},
                     {"x_m", only("wgs84", "lat_deg, lon_deg, alt_m")},
                     {"y_m", only("wgs84", "lat_deg, lon_deg, alt_m")}});
              if (!lat) p.FailKey(k + ".lat_deg", "required with system.projection wgs84");
              if (!lon) p.FailKey(k + ".lon_deg", "required with system.projection wgs84");
              if (!alt) p.FailKey(k + ".alt_m", "required with system.projection wgs84");
            }
          }},
         {"sigma_range_m", [&](const YAML::Node& v, const std::string& k) { r->sigma_range_m = p.Positive(v, k); }},
         {"sigma_azimuth_deg",
          [&](const YAML::Node& v, const std::string& k) { r->sigma_azimuth_rad = p.Positive(v, k) * kDegToRad; }},
         {"max_range_m", [&](const YAML::Node& v, const std::string& k) { r->max_range_m = p.Positive(v, k); }},
         {"scan_period_s", [&](const YAML::Node& v, const std::string& k) { r->scan_period_s = p.Positive(v, k); }}});
  if (!node.IsMap()) p.Fail(prefix, node, "must be a mapping");
  if (!has_id) p.FailKey(prefix + ".id", "required");
  if (!has_position) {
    p.FailKey(prefix + ".position", projection == Projection::kFlat
                                        ? "required ({x_m, y_m} with system.projection flat)"
                                        : "required ({lat_deg, lon_deg, alt_m} with system.projection wgs84)");
  }
  // ASTERIX identifies a source by the pair: half of it is a mistake.
  if (has_sac != has_sic) p.FailKey(prefix + (has_sac ? ".sic" : ".sac"), "required when " + std::string(has_sac ? "sac" : "sic") + " is given");
}

void ParseRadars(const Parser& p, const YAML::Node& node, Projection projection, std::vector<RadarSite>* radars) {
  if (!node.IsSequence()) p.Fail("radars", node, "must be a list of radars");
  if (node.size() == 0) p.Fail("radars", node, "must list at least one radar");
  std::map<std::string, std::size_t> ids;
  std::map<std::pair<int, int>, std::size_t> sources;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string prefix = "radars[" + std::to_string(i) + "]";
    RadarSite r;
    ParseRadar(p, node[i], prefix, projection, &r);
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
void ParseFixedTransponders(const Parser& p, const YAML::Node& node, Projection projection,
                            std::vector<FixedTransponderSite>* sites, std::vector<GeodeticPoint>* geodetic) {
  if (node.IsNull()) return;
  if (!node.IsSequence()) p.Fail("fixed_transponders", node, "must be a list");
  std::map<std::string, std::size_t> ids;
  std::map<std::string, std::size_t> identities;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string prefix = "fixed_transponders[" + std::to_string(i) + "]";
    FixedTransponderSite f;
    GeodeticPoint g;
    bool has_id = false;
    bool has_position = false;
    std::string identity_key;
    const auto identity = [&](const char* which) {
      return [&, which](const YAML::Node& v, const std::string& k) {
        if (!identity_key.empty()) p.FailKey(k, "give one of track_id, mode_s, mode_3a (also " + identity_key + ")");
        identity_key = which;
        const std::string text = p.NonEmptyString(v, k);
        const std::string_view w = which;
        if (w == "mode_s" && !IsHexDigits(text, 6)) p.Fail(k, v, "must be 6 hex digits");
        if (w == "mode_3a" && !IsOctalDigits(text, 4)) p.Fail(k, v, "must be 4 octal digits");
        f.identity = w == "track_id" ? AircraftIdentity(text, {}, {})
                     : w == "mode_s" ? AircraftIdentity({}, text, {})
                                     : AircraftIdentity({}, {}, text);
      };
    };
    p.Map(node[i], prefix,
          {{"id",
            [&](const YAML::Node& v, const std::string& k) {
              f.id = p.NonEmptyString(v, k);
              has_id = true;
            }},
           {"track_id", identity("track_id")},
           {"mode_s", identity("mode_s")},
           {"mode_3a", identity("mode_3a")},
           {"position",
            [&](const YAML::Node& v, const std::string& k) {
              has_position = true;
              bool x = false, y = false, lat = false, lon = false;
              if (projection == Projection::kFlat) {
                p.Map(v, k,
                      {{"x_m", [&](const YAML::Node& n, const std::string& kk) { f.x_m = p.Number(n, kk); x = true; }},
                       {"y_m", [&](const YAML::Node& n, const std::string& kk) { f.y_m = p.Number(n, kk); y = true; }},
                       {"height_m", [&](const YAML::Node& n, const std::string& kk) { f.height_m = p.InRange(n, kk, -1000, 10000); }}});
                if (!x) p.FailKey(k + ".x_m", "required with system.projection flat");
                if (!y) p.FailKey(k + ".y_m", "required with system.projection flat");
              } else {
                p.Map(v, k,
                      {{"lat_deg", [&](const YAML::Node& n, const std::string& kk) { g.lat_deg = p.InRange(n, kk, -90, 90); lat = true; }},
                       {"lon_deg", [&](const YAML::Node& n, const std::string& kk) { g.lon_deg = p.InRange(n, kk, -180, 180); lon = true; }},
                       {"alt_m", [&](const YAML::Node& n, const std::string& kk) { f.height_m = p.InRange(n, kk, -1000, 10000); }}});
                if (!lat) p.FailKey(k + ".lat_deg", "required with system.projection wgs84");
                if (!lon) p.FailKey(k + ".lon_deg", "required with system.projection wgs84");
              }
            }},
           {"delay_m", [&](const YAML::Node& v, const std::string& k) { f.delay_m = p.Number(v, k); }},
           {"sigma_delay_m", [&](const YAML::Node& v, const std::string& k) { f.sigma_delay_m = p.Positive(v, k); }},
           {"sigma_position_m", [&](const YAML::Node& v, const std::string& k) { f.sigma_position_m = p.NonNegative(v, k); }}});
    if (!node[i].IsMap()) p.Fail(prefix, node[i], "must be a mapping");
    if (!has_id) p.FailKey(prefix + ".id", "required");
    if (identity_key.empty()) p.FailKey(prefix, "needs the identity of its plots: one of track_id, mode_s, mode_3a");
    if (!has_position) p.FailKey(prefix + ".position", "required");
    if (const auto [it, fresh] = ids.emplace(f.id, i); !fresh) {
      p.Fail(prefix + ".id", node[i]["id"], "duplicate fixed transponder id (also fixed_transponders[" +
                                               std::to_string(it->second) + "])");
    }
    if (const auto [it, fresh] = identities.emplace(f.identity, i); !fresh) {
      p.Fail(prefix + "." + identity_key, node[i][identity_key],
             "duplicate fixed transponder identity (also fixed_transponders[" + std::to_string(it->second) + "])");
    }
    sites->push_back(std::move(f));
    geodetic->push_back(g);
  }
}

void ParseEstimation(const Parser& p, const YAML::Node& node, EstimationOptions* e) {
  const auto positive = [&](double* field) {
    return [&p, field](const YAML::Node& v, const std::string& k) { *field = p.Positive(v, k); };
  };
  const auto non_negative = [&](double* field) {
    return [&p, field](const YAML::Node& v, const std::string& k) { *field = p.NonNegative(v, k); };
  };
  p.Map(node, "estimation",
        {{"block_period_s", positive(&e->block_period_s)},
         {"estimator",
          [&](const YAML::Node& v, const std::string& k) {
            e->estimator = p.Choice<Estimator>(v, k, {{"lse", Estimator::kLse}, {"mse", Estimator::kMse}, {"ekf", Estimator::kEkf}});
          }},
         {"scheme", [&](const YAML::Node& v, const std::string& k) { e->scheme = p.Integer(v, k, 1, 4); }},
         {"combination",
          [&](const YAML::Node& v, const std::string& k) {
            e->combination = p.Choice<Combination>(v, k, {{"mean", Combination::kMean}, {"bayes", Combination::kBayes}});
          }},
         {"pairs",
          [&](const YAML::Node& v, const std::string& k) {
            e->pairs = p.Choice<PairSelection>(
                v, k, {{"all", PairSelection::kAll}, {"disjoint", PairSelection::kDisjoint}, {"adjacent", PairSelection::kAdjacent}});
          }},
         {"coupling",
          [&](const YAML::Node& v, const std::string& k) {
            e->coupling = p.Choice<Coupling>(
                v, k, {{"auto", Coupling::kAuto}, {"network", Coupling::kNetwork}, {"pair", Coupling::kPair}});
          }},
         {"pair_max_gap_s", non_negative(&e->pair_max_gap_s)},
         {"gate_chi2", positive(&e->gate_chi2)},
         {"min_pairs_per_block",
          [&](const YAML::Node& v, const std::string& k) { e->min_pairs_per_block = p.Integer(v, k, 1, 1000000000); }},
         {"max_condition_number",
          [&](const YAML::Node& v, const std::string& k) {
            e->max_condition_number = p.Number(v, k);
            if (!(e->max_condition_number > 1.0)) p.Fail(k, v, "must be > 1");
          }},
         {"track_velocity_sigma_mps", non_negative(&e->track_velocity_sigma_mps)},
         {"manoeuvre_sigma_mps2", non_negative(&e->manoeuvre_sigma_mps2)},
         {"transponder_nuisance", [&](const YAML::Node& v, const std::string& k) { e->transponder_nuisance = p.Bool(v, k); }},
         {"transponder_prior_sigma_m", positive(&e->transponder_prior_sigma_m)},
         {"prior_sigma_range_bias_m", positive(&e->prior_sigma_range_bias_m)},
         {"prior_sigma_range_gain", positive(&e->prior_sigma_range_gain)},
         {"prior_sigma_azimuth_deg", positive(&e->prior_sigma_azimuth_deg)},
         {"process_noise_range_bias_m", non_negative(&e->process_noise_range_bias_m)},
         {"process_noise_range_gain", non_negative(&e->process_noise_range_gain)},
         {"process_noise_azimuth_deg", non_negative(&e->process_noise_azimuth_deg)},
         {"ekf_plant_noise_range_bias_m", non_negative(&e->ekf_plant_noise_range_bias_m)},
         {"ekf_plant_noise_range_gain", non_negative(&e->ekf_plant_noise_range_gain)},
         {"ekf_plant_noise_azimuth_deg", non_negative(&e->ekf_plant_noise_azimuth_deg)},
         {"bootstrap_iterations",
          [&](const YAML::Node& v, const std::string& k) { e->bootstrap_iterations = p.Integer(v, k, 0, 50); }},
         {"aircraft_timeout_s", positive(&e->aircraft_timeout_s)},
         {"stale_after_blocks",
          [&](const YAML::Node& v, const std::string& k) { e->stale_after_blocks = p.Integer(v, k, 1, 1000000000); }},
         {"clock_window_s",
          [&](const YAML::Node& v, const std::string& k) { e->clock_window_s = p.InRange(v, k, 10, 86400); }},
         {"late_tolerance_s",
          [&](const YAML::Node& v, const std::string& k) { e->late_tolerance_s = p.InRange(v, k, 0, 86400); }},
         {"fixed_transponder_mode",
          [&](const YAML::Node& v, const std::string& k) {
            e->fixed_transponder_mode = p.Choice<FixedTransponderMode>(
                v, k, {{"centralised", FixedTransponderMode::kCentralised}, {"distributed", FixedTransponderMode::kDistributed}});
          }},
         {"fixed_transponder_range_gain_sigma", positive(&e->fixed_transponder_range_gain_sigma)}});
}

void ParseTransponder(const Parser& p, const YAML::Node& node, TransponderOptions* t) {
  p.Map(node, "transponder",
        {{"enabled", [&](const YAML::Node& v, const std::string& k) { t->enabled = p.Bool(v, k); }},
         {"prior_sigma_m", [&](const YAML::Node& v, const std::string& k) { t->prior_sigma_m = p.Positive(v, k); }},
         {"apply_below_sigma_m",
          [&](const YAML::Node& v, const std::string& k) { t->apply_below_sigma_m = p.Positive(v, k); }}});
}

void ParseDds(const Parser& p, const YAML::Node& node, DdsConfig* d) {
  const auto non_empty = [&](std::string* field) {
    return [&p, field](const YAML::Node& v, const std::string& k) { *field = p.NonEmptyString(v, k); };
  };
  const auto any_string = [&](std::string* field) {
    return [&p, field](const YAML::Node& v, const std::string& k) { *field = p.String(v, k); };
  };
  p.Map(node, "dds",
        {// Fast DDS maps a domain to UDP ports; 232 is the largest that fits.
         {"domain_id", [&](const YAML::Node& v, const std::string& k) { d->domain_id = p.Integer(v, k, 0, 232); }},
         {"profiles_file", non_empty(&d->profiles_file)},
         {"participant_profile", non_empty(&d->participant_profile)},
         {"plots_topic_prefix", any_string(&d->plots_topic_prefix)},
         {"tracks_topic", non_empty(&d->tracks_topic)},
         {"corrected_topic", non_empty(&d->corrected_topic)},
         {"bias_topic_prefix", any_string(&d->bias_topic_prefix)},
         {"status_topic", non_empty(&d->status_topic)},
         {"control_topic", non_empty(&d->control_topic)}});
}

void ParseState(const Parser& p, const YAML::Node& node, StateConfig* s) {
  p.Map(node, "state",
        {{"checkpoint", [&](const YAML::Node& v, const std::string& k) {
            s->checkpoint = v.IsNull() ? std::string() : p.String(v, k);  // empty = no checkpoint
          }}});
}

void ParseOps(const Parser& p, const YAML::Node& node, OpsConfig* o) {
  p.Map(node, "ops",
        {{"metrics_listen",
          [&](const YAML::Node& v, const std::string& k) {
            o->metrics_listen = v.IsNull() ? std::string() : p.String(v, k);  // empty = off
            std::string host, error;
            int port = 0;
            if (!o->metrics_listen.empty() && !ParseListenAddress(o->metrics_listen, &host, &port, &error)) p.Fail(k, v, error);
          }},
         {"health_input_timeout_s", [&](const YAML::Node& v, const std::string& k) { o->health_input_timeout_s = p.Positive(v, k); }},
         {"health_block_timeout_s", [&](const YAML::Node& v, const std::string& k) { o->health_block_timeout_s = p.NonNegative(v, k); }}});
}

void ParseLogging(const Parser& p, const YAML::Node& node, LoggingConfig* l) {
  p.Map(node, "logging",
        {{"level",
          [&](const YAML::Node& v, const std::string& k) {
            l->level = p.String(v, k);
            if (!IsValidLogLevel(l->level)) p.Fail(k, v, "must be one of trace|debug|info|warn|error|critical|off");
          }},
         {"status_period_s", [&](const YAML::Node& v, const std::string& k) { l->status_period_s = p.Positive(v, k); }}});
}

// ---- writer ------------------------------------------------------------------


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

bool SameDouble(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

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
    std::string msg;
    for (const char ch : e.msg) {
      const auto c = static_cast<unsigned char>(ch);
      if (c >= 0x20 && c < 0x7f) {
        msg += ch;
      } else {
        static constexpr char kHex[] = "0123456789abcdef";
        msg += "\\x";
        msg += kHex[c >> 4];
        msg += kHex[c & 0xf];
      }
    }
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
           {"transponder", keep}, {"dds", keep}, {"state", keep}, {"ops", keep}, {"logging", keep}});
    const auto section = [&](const char* name) {
      const auto it = sections.find(name);
      return it == sections.end() ? YAML::Node(YAML::NodeType::Null) : it->second;
    };
    ParseSystem(p, section("system"), &config.system);
    if (sections.count("radars") == 0) p.FailKey("radars", "required (a list of at least one radar)");
    ParseRadars(p, section("radars"), config.system.projection, &config.pipeline.network.radars);
    ParseFixedTransponders(p, section("fixed_transponders"), config.system.projection,
                           &config.pipeline.network.fixed_transponders, &config.fixed_transponder_geodetic);
    ParseEstimation(p, section("estimation"), &config.pipeline.estimation);
    ParseTransponder(p, section("transponder"), &config.pipeline.transponder);
    ParseDds(p, section("dds"), &config.dds);
    ParseState(p, section("state"), &config.state);
    ParseOps(p, section("ops"), &config.ops);
    ParseLogging(p, section("logging"), &config.logging);
  } catch (const YAML::Exception& e) {
    // Should not happen (every access above is type-checked); keep it one line.
    throw ConfigError(path + ": " + e.msg);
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

std::string ConfigToYaml(const ServiceConfig& c) {
  std::ostringstream y;
  const SystemConfig& s = c.system;
  const EstimationOptions& e = c.pipeline.estimation;
  const TransponderOptions& t = c.pipeline.transponder;
  y << "# ssrbias service configuration\n";
  y << "system:\n";
  y << "  projection: " << (s.projection == Projection::kFlat ? "flat" : "wgs84") << "\n";
  y << "  origin: {lat_deg: " << Num(s.origin_lat_deg) << ", lon_deg: " << Num(s.origin_lon_deg) << "}\n";
  y << "  default_height_m: " << Num(s.default_height_m) << "\n";
  y << "radars:\n";
  for (const RadarSite& r : c.pipeline.network.radars) {
    y << "  - id: " << Quoted(r.id) << "\n";
    if (r.sac >= 0) y << "    sac: " << r.sac << "\n    sic: " << r.sic << "\n";
    if (s.projection == Projection::kFlat) {
      y << "    position: {x_m: " << Num(r.x_m) << ", y_m: " << Num(r.y_m) << "}\n";
    } else {
      y << "    position: {lat_deg: " << Num(r.lat_deg) << ", lon_deg: " << Num(r.lon_deg)
        << ", alt_m: " << Num(r.alt_m) << "}\n";
    }
    y << "    sigma_range_m: " << Num(r.sigma_range_m) << "\n";
    y << "    sigma_azimuth_deg: " << DegreesFor(r.sigma_azimuth_rad) << "\n";
    y << "    max_range_m: " << Num(r.max_range_m) << "\n";
    y << "    scan_period_s: " << Num(r.scan_period_s) << "\n";
  }
  const auto& fts = c.pipeline.network.fixed_transponders;
  if (!fts.empty()) y << "fixed_transponders:\n";
  for (std::size_t i = 0; i < fts.size(); ++i) {
    const FixedTransponderSite& f = fts[i];
    y << "  - id: " << Quoted(f.id) << "\n";
    // Back from the identity AircraftIdentity() built to the column it came from.
    const std::string_view identity = f.identity;
    for (const auto& [prefix, key] : {std::pair<std::string_view, const char*>{"track:", "track_id"},
                                      {"mode_s:", "mode_s"},
                                      {"mode_3a:", "mode_3a"}}) {
      if (identity.substr(0, prefix.size()) == prefix) {
        y << "    " << key << ": " << Quoted(std::string(identity.substr(prefix.size()))) << "\n";
        break;
      }
    }
    if (s.projection == Projection::kFlat) {
      y << "    position: {x_m: " << Num(f.x_m) << ", y_m: " << Num(f.y_m);
      if (std::isfinite(f.height_m)) y << ", height_m: " << Num(f.height_m);
      y << "}\n";
    } else {
      const GeodeticPoint g = i < c.fixed_transponder_geodetic.size() ? c.fixed_transponder_geodetic[i] : GeodeticPoint{};
      y << "    position: {lat_deg: " << Num(g.lat_deg) << ", lon_deg: " << Num(g.lon_deg);
      if (std::isfinite(f.height_m)) y << ", alt_m: " << Num(f.height_m);
      y << "}\n";
    }
    y << "    delay_m: " << Num(f.delay_m) << "\n";
    y << "    sigma_delay_m: " << Num(f.sigma_delay_m) << "\n";
    y << "    sigma_position_m: " << Num(f.sigma_position_m) << "\n";
  }
  y << "estimation:\n";
  y << "  block_period_s: " << Num(e.block_period_s) << "\n";
  y << "  estimator: " << ToString(e.estimator) << "\n";
  y << "  scheme: " << e.scheme << "\n";
  y << "  combination: " << ToString(e.combination) << "\n";
  y << "  pairs: " << ToString(e.pairs) << "\n";
  y << "  coupling: " << ToString(e.coupling) << "\n";
  y << "  pair_max_gap_s: " << Num(e.pair_max_gap_s) << "\n";
  y << "  gate_chi2: " << Num(e.gate_chi2) << "\n";
  y << "  min_pairs_per_block: " << e.min_pairs_per_block << "\n";
  y << "  max_condition_number: " << Num(e.max_condition_number) << "\n";
  y << "  track_velocity_sigma_mps: " << Num(e.track_velocity_sigma_mps) << "\n";
  y << "  manoeuvre_sigma_mps2: " << Num(e.manoeuvre_sigma_mps2) << "\n";
  y << "  transponder_nuisance: " << (e.transponder_nuisance ? "true" : "false") << "\n";
  y << "  transponder_prior_sigma_m: " << Num(e.transponder_prior_sigma_m) << "\n";
  y << "  prior_sigma_range_bias_m: " << Num(e.prior_sigma_range_bias_m) << "\n";
  y << "  prior_sigma_range_gain: " << Num(e.prior_sigma_range_gain) << "\n";
  y << "  prior_sigma_azimuth_deg: " << Num(e.prior_sigma_azimuth_deg) << "\n";
  y << "  process_noise_range_bias_m: " << Num(e.process_noise_range_bias_m) << "\n";
  y << "  process_noise_range_gain: " << Num(e.process_noise_range_gain) << "\n";
  y << "  process_noise_azimuth_deg: " << Num(e.process_noise_azimuth_deg) << "\n";
  y << "  ekf_plant_noise_range_bias_m: " << Num(e.ekf_plant_noise_range_bias_m) << "\n";
  y << "  ekf_plant_noise_range_gain: " << Num(e.ekf_plant_noise_range_gain) << "\n";
  y << "  ekf_plant_noise_azimuth_deg: " << Num(e.ekf_plant_noise_azimuth_deg) << "\n";
  y << "  bootstrap_iterations: " << e.bootstrap_iterations << "\n";
  y << "  aircraft_timeout_s: " << Num(e.aircraft_timeout_s) << "\n";
  y << "  stale_after_blocks: " << e.stale_after_blocks << "\n";
  y << "  clock_window_s: " << Num(e.clock_window_s) << "\n";
  y << "  late_tolerance_s: " << Num(e.late_tolerance_s) << "\n";
  y << "  fixed_transponder_mode: " << ToString(e.fixed_transponder_mode) << "\n";
  y << "  fixed_transponder_range_gain_sigma: " << Num(e.fixed_transponder_range_gain_sigma) << "\n";
  y << "transponder:\n";
  y << "  enabled: " << (t.enabled ? "true" : "false") << "\n";
  y << "  prior_sigma_m: " << Num(t.prior_sigma_m) << "\n";
  y << "  apply_below_sigma_m: " << Num(t.apply_below_sigma_m) << "\n";
  y << "dds:\n";
  y << "  domain_id: " << c.dds.domain_id << "\n";
  y << "  profiles_file: " << Quoted(c.dds.profiles_file) << "\n";
  y << "  participant_profile: " << Quoted(c.dds.participant_profile) << "\n";
  y << "  plots_topic_prefix: " << Quoted(c.dds.plots_topic_prefix) << "\n";
  y << "  tracks_topic: " << Quoted(c.dds.tracks_topic) << "\n";
  y << "  corrected_topic: " << Quoted(c.dds.corrected_topic) << "\n";
  y << "  bias_topic_prefix: " << Quoted(c.dds.bias_topic_prefix) << "\n";
  y << "  status_topic: " << Quoted(c.dds.status_topic) << "\n";
  y << "  control_topic: " << Quoted(c.dds.control_topic) << "\n";
  y << "state:\n";
  y << "  checkpoint: " << Quoted(c.state.checkpoint) << "\n";
  y << "ops:\n";
  y << "  metrics_listen: " << Quoted(c.ops.metrics_listen) << "\n";
  y << "  health_input_timeout_s: " << Num(c.ops.health_input_timeout_s) << "\n";
  y << "  health_block_timeout_s: " << Num(c.ops.health_block_timeout_s) << "\n";
  y << "logging:\n";
  y << "  level: " << c.logging.level << "\n";
  y << "  status_period_s: " << Num(c.logging.status_period_s) << "\n";
  return y.str();
}

bool SameConfig(const ServiceConfig& a, const ServiceConfig& b, std::string* difference) {
  std::string diff;
  const auto num = [&](const char* key, double x, double y) {
    if (diff.empty() && !SameDouble(x, y)) diff = std::string(key) + ": " + Num(x) + " != " + Num(y);
  };
  const auto str = [&](const char* key, const std::string& x, const std::string& y) {
    if (diff.empty() && x != y) diff = std::string(key) + ": \"" + x + "\" != \"" + y + "\"";
  };
  num("system.projection", static_cast<int>(a.system.projection), static_cast<int>(b.system.projection));
  num("system.origin.lat_deg", a.system.origin_lat_deg, b.system.origin_lat_deg);
  num("system.origin.lon_deg", a.system.origin_lon_deg, b.system.origin_lon_deg);
  num("system.default_height_m", a.system.default_height_m, b.system.default_height_m);
  const auto& ra = a.pipeline.network.radars;
  const auto& rb = b.pipeline.network.radars;
  num("radars (count)", static_cast<double>(ra.size()), static_cast<double>(rb.size()));
  for (std::size_t i = 0; i < std::min(ra.size(), rb.size()) && diff.empty(); ++i) {
    str("radars[].id", ra[i].id, rb[i].id);
    num("radars[].sac", ra[i].sac, rb[i].sac);
    num("radars[].sic", ra[i].sic, rb[i].sic);
    num("radars[].position.x_m", ra[i].x_m, rb[i].x_m);
    num("radars[].position.y_m", ra[i].y_m, rb[i].y_m);
    num("radars[].position.lat_deg", ra[i].lat_deg, rb[i].lat_deg);
    num("radars[].position.lon_deg", ra[i].lon_deg, rb[i].lon_deg);
    num("radars[].position.alt_m", ra[i].alt_m, rb[i].alt_m);
    num("radars[].sigma_range_m", ra[i].sigma_range_m, rb[i].sigma_range_m);
    num("radars[].sigma_azimuth_rad", ra[i].sigma_azimuth_rad, rb[i].sigma_azimuth_rad);
    num("radars[].max_range_m", ra[i].max_range_m, rb[i].max_range_m);
    num("radars[].scan_period_s", ra[i].scan_period_s, rb[i].scan_period_s);
    if (!diff.empty()) diff = "radars[" + std::to_string(i) + "]: " + diff;
  }
  const auto& fa = a.pipeline.network.fixed_transponders;
  const auto& fb = b.pipeline.network.fixed_transponders;
  num("fixed_transponders (count)", static_cast<double>(fa.size()), static_cast<double>(fb.size()));
  for (std::size_t i = 0; i < std::min(fa.size(), fb.size()) && diff.empty(); ++i) {
    str("fixed_transponders[].id", fa[i].id, fb[i].id);
    str("fixed_transponders[].identity", fa[i].identity, fb[i].identity);
    num("fixed_transponders[].position.x_m", fa[i].x_m, fb[i].x_m);
    num("fixed_transponders[].position.y_m", fa[i].y_m, fb[i].y_m);
    num("fixed_transponders[].position.height_m", fa[i].height_m, fb[i].height_m);
    num("fixed_transponders[].delay_m", fa[i].delay_m, fb[i].delay_m);
    num("fixed_transponders[].sigma_delay_m", fa[i].sigma_delay_m, fb[i].sigma_delay_m);
    num("fixed_transponders[].sigma_position_m", fa[i].sigma_position_m, fb[i].sigma_position_m);
    if (i < a.fixed_transponder_geodetic.size() && i < b.fixed_transponder_geodetic.size()) {
      num("fixed_transponders[].position.lat_deg", a.fixed_transponder_geodetic[i].lat_deg,
          b.fixed_transponder_geodetic[i].lat_deg);
      num("fixed_transponders[].position.lon_deg", a.fixed_transponder_geodetic[i].lon_deg,
          b.fixed_transponder_geodetic[i].lon_deg);
    }
    if (!diff.empty()) diff = "fixed_transponders[" + std::to_string(i) + "]: " + diff;
  }
  const EstimationOptions& x = a.pipeline.estimation;
  const EstimationOptions& z = b.pipeline.estimation;
  num("estimation.block_period_s", x.block_period_s, z.block_period_s);
  num("estimation.estimator", static_cast<int>(x.estimator), static_cast<int>(z.estimator));
  num("estimation.scheme", x.scheme, z.scheme);
  num("estimation.combination", static_cast<int>(x.combination), static_cast<int>(z.combination));
  num("estimation.pairs", static_cast<int>(x.pairs), static_cast<int>(z.pairs));
  num("estimation.coupling", static_cast<int>(x.coupling), static_cast<int>(z.coupling));
  num("estimation.pair_max_gap_s", x.pair_max_gap_s, z.pair_max_gap_s);
  num("estimation.gate_chi2", x.gate_chi2, z.gate_chi2);
  num("estimation.min_pairs_per_block", x.min_pairs_per_block, z.min_pairs_per_block);
  num("estimation.max_condition_number", x.max_condition_number, z.max_condition_number);
  num("estimation.track_velocity_sigma_mps", x.track_velocity_sigma_mps, z.track_velocity_sigma_mps);
  num("estimation.manoeuvre_sigma_mps2", x.manoeuvre_sigma_mps2, z.manoeuvre_sigma_mps2);
  num("estimation.transponder_nuisance", x.transponder_nuisance, z.transponder_nuisance);
  num("estimation.transponder_prior_sigma_m", x.transponder_prior_sigma_m, z.transponder_prior_sigma_m);
  num("estimation.prior_sigma_range_bias_m", x.prior_sigma_range_bias_m, z.prior_sigma_range_bias_m);
  num("estimation.prior_sigma_range_gain", x.prior_sigma_range_gain, z.prior_sigma_range_gain);
  num("estimation.prior_sigma_azimuth_deg", x.prior_sigma_azimuth_deg, z.prior_sigma_azimuth_deg);
  num("estimation.process_noise_range_bias_m", x.process_noise_range_bias_m, z.process_noise_range_bias_m);
  num("estimation.process_noise_range_gain", x.process_noise_range_gain, z.process_noise_range_gain);
  num("estimation.process_noise_azimuth_deg", x.process_noise_azimuth_deg, z.process_noise_azimuth_deg);
  num("estimation.ekf_plant_noise_range_bias_m", x.ekf_plant_noise_range_bias_m, z.ekf_plant_noise_range_bias_m);
  num("estimation.ekf_plant_noise_range_gain", x.ekf_plant_noise_range_gain, z.ekf_plant_noise_range_gain);
  num("estimation.ekf_plant_noise_azimuth_deg", x.ekf_plant_noise_azimuth_deg, z.ekf_plant_noise_azimuth_deg);
  num("estimation.aircraft_timeout_s", x.aircraft_timeout_s, z.aircraft_timeout_s);
  num("estimation.stale_after_blocks", x.stale_after_blocks, z.stale_after_blocks);
  num("estimation.clock_window_s", x.clock_window_s, z.clock_window_s);
  num("estimation.late_tolerance_s", x.late_tolerance_s, z.late_tolerance_s);
  num("estimation.bootstrap_iterations", x.bootstrap_iterations, z.bootstrap_iterations);
  num("estimation.fixed_transponder_mode", static_cast<int>(x.fixed_transponder_mode),
      static_cast<int>(z.fixed_transponder_mode));
  num("estimation.fixed_transponder_range_gain_sigma", x.fixed_transponder_range_gain_sigma,
      z.fixed_transponder_range_gain_sigma);
  const TransponderOptions& ta = a.pipeline.transponder;
  const TransponderOptions& tb = b.pipeline.transponder;
  num("transponder.enabled", ta.enabled, tb.enabled);
  num("transponder.prior_sigma_m", ta.prior_sigma_m, tb.prior_sigma_m);
  num("transponder.apply_below_sigma_m", ta.apply_below_sigma_m, tb.apply_below_sigma_m);
  num("dds.domain_id", a.dds.domain_id, b.dds.domain_id);
  str("dds.profiles_file", a.dds.profiles_file, b.dds.profiles_file);
  str("dds.participant_profile", a.dds.participant_profile, b.dds.participant_profile);
  str("dds.plots_topic_prefix", a.dds.plots_topic_prefix, b.dds.plots_topic_prefix);
  str("dds.tracks_topic", a.dds.tracks_topic, b.dds.tracks_topic);
  str("dds.corrected_topic", a.dds.corrected_topic, b.dds.corrected_topic);
  str("dds.bias_topic_prefix", a.dds.bias_topic_prefix, b.dds.bias_topic_prefix);
  str("dds.status_topic", a.dds.status_topic, b.dds.status_topic);
  str("dds.control_topic", a.dds.control_topic, b.dds.control_topic);
  str("state.checkpoint", a.state.checkpoint, b.state.checkpoint);
  str("ops.metrics_listen", a.ops.metrics_listen, b.ops.metrics_listen);
  num("ops.health_input_timeout_s", a.ops.health_input_timeout_s, b.ops.health_input_timeout_s);
  num("ops.health_block_timeout_s", a.ops.health_block_timeout_s, b.ops.health_block_timeout_s);
  str("logging.level", a.logging.level, b.logging.level);
  num("logging.status_period_s", a.logging.status_period_s, b.logging.status_period_s);
  if (difference != nullptr) *difference = diff;
  return diff.empty();
}

}  // namespace ssrbias::io
