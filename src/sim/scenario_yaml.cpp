// Scenario YAML → Scenario (format in scenario_yaml.hpp). yaml-cpp lives here
// only; the generator (simulate.cpp) never sees YAML.
#include "ssrbias/sim/scenario_yaml.hpp"

#include "scenario_yaml_common.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

namespace ssrbias::sim {
namespace scenario_yaml {

void Throw(const std::string& source, const std::string& path, const std::string& value, const std::string& rule) {
  throw ScenarioError(source + ": " + path + " = " + value + ": " + rule);
}

std::string Show(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "null";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "[...]";
  return "{...}";
}

std::string Index(const std::string& key, std::size_t i) { return key + "[" + std::to_string(i) + "]"; }

YAML::Node Load(const std::string& yaml_text, const std::string& source) {
  try {
    return YAML::Load(yaml_text);
  } catch (const YAML::Exception& ex) {
    throw ScenarioError(source + ":" + std::to_string(ex.mark.line + 1) + ":" + std::to_string(ex.mark.column + 1) +
                        ": YAML syntax: " + ex.msg);
  }
}

void Rethrow(const YAML::Exception& ex, const std::string& source) {
  throw ScenarioError(source + ":" + std::to_string(ex.mark.line + 1) + ": " + ex.msg);
}

std::string ReadScenarioText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot open scenario file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace scenario_yaml

namespace {

using scenario_yaml::Index;
using scenario_yaml::Show;
using scenario_yaml::Throw;

// One YAML mapping with its key path; remembers which keys were read so that
// Done() can refuse the unknown ones (typos must not silently become defaults).
class Map {
 public:
  Map(const YAML::Node& node, std::string path, const std::string* source)
      : node_(node), path_(std::move(path)), source_(source) {
    if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap())
      Throw(*source_, path_.empty() ? "<top>" : path_, Show(node_), "must be a mapping");
  }

  [[nodiscard]] std::string Key(const std::string& k) const {
    return path_.empty() ? k : path_ + "." + k;
  }
  bool Has(const std::string& k) { return Get(k).IsDefined(); }
  /// The value of k, or an undefined node (YAML::Node() would be a null one).
  YAML::Node Get(const std::string& k) {
    seen_.insert(k);
    const YAML::Node& c = node_;  // const lookup never inserts
    if (!c.IsDefined() || !c.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    return c[k];
  }

  double Num(const std::string& k, double def) {
    const YAML::Node n = Get(k);
    return n.IsDefined() ? ToNum(n, Key(k)) : def;
  }
  double NumReq(const std::string& k) {
    const YAML::Node n = Get(k);
    if (!n.IsDefined()) Throw(*source_, Key(k), "<missing>", "required");
    return ToNum(n, Key(k));
  }
  long long Int(const std::string& k, long long def, long long lo, long long hi) {
    const YAML::Node n = Get(k);
    if (!n.IsDefined()) return def;
    long long v = 0;
    if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v))
      Throw(*source_, Key(k), Show(n), "must be an integer");
    if (v < lo || v > hi)
      Throw(*source_, Key(k), Show(n),
            "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }
  std::uint64_t U64(const std::string& k, std::uint64_t def) {
    const YAML::Node n = Get(k);
    if (!n.IsDefined()) return def;
    std::uint64_t v = 0;
    if (!n.IsScalar() || n.Scalar().find('-') != std::string::npos ||
        !YAML::convert<std::uint64_t>::decode(n, v))
      Throw(*source_, Key(k), Show(n), "must be a non-negative integer");
    return v;
  }
  bool Bool(const std::string& k, bool def) {
    const YAML::Node n = Get(k);
    if (!n.IsDefined()) return def;
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v))
      Throw(*source_, Key(k), Show(n), "must be true or false");
    return v;
  }
  /// nullopt when absent; "" when null or empty (column explicitly absent).
  std::optional<std::string> Str(const std::string& k) {
    const YAML::Node n = Get(k);
    if (!n.IsDefined()) return std::nullopt;
    if (n.IsNull()) return std::string();
    if (!n.IsScalar()) Throw(*source_, Key(k), Show(n), "must be a string");
    return n.Scalar();
  }
  std::string StrReq(const std::string& k) {
    const auto s = Str(k);
    if (!s) Throw(*source_, Key(k), "<missing>", "required");
    return *s;
  }
  /// [lo, hi] pair of numbers.
  void Range(const std::string& k, double* lo, double* hi) {
    const YAML::Node n = Get(k);
    if (!n.IsDefined()) return;
    if (!n.IsSequence() || n.size() != 2) Throw(*source_, Key(k), Show(n), "must be [min, max]");
    *lo = ToNum(n[0], Key(k) + "[0]");
    *hi = ToNum(n[1], Key(k) + "[1]");
  }
  Map Sub(const std::string& k) { return Map(Get(k), Key(k), source_); }
  /// Sequence items (empty when absent or null).
  std::vector<YAML::Node> Seq(const std::string& k) {
    const YAML::Node n = Get(k);
    std::vector<YAML::Node> out;
    if (!n.IsDefined() || n.IsNull()) return out;
    if (!n.IsSequence()) Throw(*source_, Key(k), Show(n), "must be a list");
    for (const auto& item : n) out.push_back(item);
    return out;
  }

  /// Refuses every key that was never read.
  void Done() const {
    if (!node_.IsDefined() || !node_.IsMap()) return;
    for (const auto& kv : node_) {
      const std::string k = kv.first.Scalar();
      if (seen_.count(k) == 0) Throw(*source_, Key(k), Show(kv.second), "unknown key");
    }
  }

  [[nodiscard]] const std::string& source() const { return *source_; }

 private:
  double ToNum(const YAML::Node& n, const std::string& key) const {
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v))
      Throw(*source_, key, Show(n), "must be a number");
    if (!std::isfinite(v)) Throw(*source_, key, Show(n), "must be finite");
    return v;
  }

  YAML::Node node_;
  std::string path_;
  const std::string* source_;
  std::set<std::string> seen_;
};

void ParseRadar(Map& m, SimRadar* r) {
  RadarSite& s = r->site;
  s.id = m.StrReq("id");
  s.sac = static_cast<int>(m.Int("sac", -1, 0, 255));
  s.sic = static_cast<int>(m.Int("sic", -1, 0, 255));
  if (!m.Has("position")) Throw(m.source(), m.Key("position"), "<missing>", "required");
  Map pos = m.Sub("position");
  s.x_m = pos.NumReq("x_m");
  s.y_m = pos.NumReq("y_m");
  pos.Done();
  s.sigma_range_m = m.Num("sigma_range_m", s.sigma_range_m);
  s.sigma_azimuth_rad = m.Num("sigma_azimuth_deg", s.sigma_azimuth_rad * kRadToDeg) * kDegToRad;
  s.max_range_m = m.Num("max_range_m", s.max_range_m);
  s.scan_period_s = m.Num("scan_period_s", s.scan_period_s);
  Map bias = m.Sub("bias");
  r->bias.range_bias_m = bias.Num("range_bias_m", 0.0);
  r->bias.range_gain = bias.Num("range_gain", 0.0);
  r->bias.azimuth_bias_rad = bias.Num("azimuth_bias_deg", 0.0) * kDegToRad;
  bias.Done();
  if (m.Has("noise")) {
    Map noise = m.Sub("noise");
    if (noise.Has("sigma_range_m")) r->noise_sigma_range_m = noise.Num("sigma_range_m", 0.0);
    if (noise.Has("sigma_azimuth_deg"))
      r->noise_sigma_azimuth_rad = noise.Num("sigma_azimuth_deg", 0.0) * kDegToRad;
    noise.Done();
  }
  r->detection_probability = m.Num("detection_probability", r->detection_probability);
  r->min_range_m = m.Num("min_range_m", r->min_range_m);
  r->time_bias_s = m.Num("time_bias_s", r->time_bias_s);
  if (m.Has("antenna_phase")) r->antenna_phase = m.Num("antenna_phase", 0.0);
  if (m.Has("bias_rate")) {
    Map rate = m.Sub("bias_rate");
    r->bias_rate.range_bias_m = rate.Num("range_bias_m_per_s", 0.0);
    r->bias_rate.range_gain = rate.Num("range_gain_per_s", 0.0);
    r->bias_rate.azimuth_bias_rad = rate.Num("azimuth_bias_deg_per_s", 0.0) * kDegToRad;
    rate.Done();
  }
  const auto steps = m.Seq("bias_steps");
  for (std::size_t k = 0; k < steps.size(); ++k) {
    Map o(steps[k], Index(m.Key("bias_steps"), k), &m.source());
    SimRadar::BiasStep st;
    st.time_s = o.NumReq("time_s");
    st.delta.range_bias_m = o.Num("range_bias_m", 0.0);
    st.delta.range_gain = o.Num("range_gain", 0.0);
    st.delta.azimuth_bias_rad = o.Num("azimuth_bias_deg", 0.0) * kDegToRad;
    o.Done();
    r->bias_steps.push_back(st);
  }
  const auto outages = m.Seq("outages");
  for (std::size_t k = 0; k < outages.size(); ++k) {
    Map o(outages[k], Index(m.Key("outages"), k), &m.source());
    r->outages.push_back({o.NumReq("start_s"), o.NumReq("end_s")});
    o.Done();
  }
  m.Done();
}

void ParseAircraft(Map& m, std::size_t i, AircraftSpec* a) {
  // Defaults: distinct identities per list position.
  char buf[16];
  a->track_id = m.Str("track_id").value_or(std::to_string(1001 + i));
  std::snprintf(buf, sizeof buf, "%06X", static_cast<unsigned>(0x3C6500 + i + 1) & 0xFFFFFFu);
  a->mode_s = m.Str("mode_s").value_or(buf);
  std::snprintf(buf, sizeof buf, "%04o", static_cast<unsigned>(01001 + i) & 07777u);
  a->mode_3a = m.Str("mode_3a").value_or(buf);
  if (m.Has("flight_level") && m.Get("flight_level").IsNull()) {
    a->flight_level = kNaN;
  } else {
    a->flight_level = m.Num("flight_level", a->flight_level);
  }
  if (!m.Has("start")) Throw(m.source(), m.Key("start"), "<missing>", "required");
  Map start = m.Sub("start");
  a->start_m = Vec2(start.NumReq("x_m"), start.NumReq("y_m"));
  start.Done();
  a->heading_rad = m.NumReq("heading_deg") * kDegToRad;
  a->speed_mps = m.NumReq("speed_mps");
  a->transponder_bias_m = m.Num("transponder_bias_m", 0.0);
  a->start_s = m.Num("start_s", 0.0);
  a->end_s = m.Num("end_s", kNaN);
  const auto legs = m.Seq("legs");
  double speed = a->speed_mps;  // at the start of each leg
  for (std::size_t k = 0; k < legs.size(); ++k) {
    Map l(legs[k], Index(m.Key("legs"), k), &m.source());
    Leg leg;
    const double rate_deg = l.Num("turn_rate_deg_s", 0.0);
    leg.turn_rate_rad_s = rate_deg * kDegToRad;
    leg.acceleration_mps2 = l.Num("acceleration_mps2", 0.0);
    leg.climb_rate_mps = l.Num("climb_rate_mps", 0.0);
    const bool has_d = l.Has("duration_s");
    const bool has_turn = l.Has("turn_deg");
    const bool has_to = l.Has("to_speed_mps");
    if (int(has_d) + int(has_turn) + int(has_to) != 1)
      Throw(m.source(), l.Key("duration_s"), has_d ? "(with turn_deg or to_speed_mps)" : "<missing>",
            "give exactly one of duration_s, turn_deg or to_speed_mps");
    if (has_to) {
      // Accelerate (or decelerate) from the speed the legs so far leave.
      const double to = l.NumReq("to_speed_mps");
      const double d = (to - speed) / leg.acceleration_mps2;
      if (!(leg.acceleration_mps2 != 0.0) || !(d > 0.0))
        Throw(m.source(), l.Key("to_speed_mps"), std::to_string(to),
              "needs a non-zero acceleration_mps2 that reaches it from " + std::to_string(speed) + " m/s");
      leg.duration_s = d;
    } else if (has_d) {
      leg.duration_s = l.NumReq("duration_s");
    } else {
      const double turn_deg = l.NumReq("turn_deg");
      if (!(rate_deg != 0.0) || !(turn_deg * rate_deg > 0.0))
        Throw(m.source(), l.Key("turn_deg"), std::to_string(turn_deg),
              "needs a non-zero turn_rate_deg_s of the same sign");
      leg.duration_s = turn_deg / rate_deg;
    }
    l.Done();
    speed += leg.acceleration_mps2 * leg.duration_s;
    a->legs.push_back(leg);
  }
  m.Done();
}

void ParseRandom(Map& m, RandomAircraft* ra) {
  ra->count = static_cast<int>(m.Int("count", 0, 0, 1000000));
  if (m.Has("seed")) ra->seed = m.U64("seed", 0);
  Map area = m.Sub("area");
  ra->x_min_m = area.Num("x_min_m", ra->x_min_m);
  ra->x_max_m = area.Num("x_max_m", ra->x_max_m);
  ra->y_min_m = area.Num("y_min_m", ra->y_min_m);
  ra->y_max_m = area.Num("y_max_m", ra->y_max_m);
  area.Done();
  m.Range("speed_mps", &ra->speed_min_mps, &ra->speed_max_mps);
  m.Range("flight_level", &ra->flight_level_min, &ra->flight_level_max);
  ra->transponder_sigma_m = m.Num("transponder_sigma_m", ra->transponder_sigma_m);
  ra->manoeuvres = m.Bool("manoeuvres", ra->manoeuvres);
  ra->mode_ac_fraction = m.Num("mode_ac_fraction", ra->mode_ac_fraction);
  double lo = ra->turn_rate_min_rad_s * kRadToDeg, hi = ra->turn_rate_max_rad_s * kRadToDeg;
  m.Range("turn_rate_deg_s", &lo, &hi);
  ra->turn_rate_min_rad_s = lo * kDegToRad;
  ra->turn_rate_max_rad_s = hi * kDegToRad;
  ra->first_track_id = static_cast<int>(m.Int("first_track_id", ra->first_track_id, 0, 999999999));
  m.Done();
}

void ParseTerminal(Map& m, TerminalArea* ta) {
  ta->departures = static_cast<int>(m.Int("departures", 0, 0, 10000));
  ta->arrivals = static_cast<int>(m.Int("arrivals", 0, 0, 10000));
  ta->holding = static_cast<int>(m.Int("holding", 0, 0, 10000));
  if (m.Has("seed")) ta->seed = m.U64("seed", 0);
  Map rwy = m.Sub("runway");
  ta->runway_m = Vec2(rwy.Num("x_m", 0.0), rwy.Num("y_m", 0.0));
  ta->runway_heading_rad = rwy.Num("heading_deg", 0.0) * kDegToRad;
  rwy.Done();
  Map fix = m.Sub("hold_fix");
  ta->hold_fix_m = Vec2(fix.Num("x_m", ta->hold_fix_m.x()), fix.Num("y_m", ta->hold_fix_m.y()));
  fix.Done();
  ta->interval_s = m.Num("interval_s", ta->interval_s);
  m.Range("acceleration_mps2", &ta->accel_min_mps2, &ta->accel_max_mps2);
  ta->turn_rate_rad_s = m.Num("turn_rate_deg_s", ta->turn_rate_rad_s * kRadToDeg) * kDegToRad;
  ta->arrival_radius_m = m.Num("arrival_radius_m", ta->arrival_radius_m);
  ta->first_track_id = static_cast<int>(m.Int("first_track_id", ta->first_track_id, 0, 999999999));
  m.Done();
}

// The service sections of config.yaml, as the service itself reads them.
constexpr const char* kServiceSections[] = {"estimation", "transponder", "state", "logging", "dds"};

// config.yaml's `system` and `radars` from the scenario: flat projection, the
// sites and σ the service is configured with (never the truth).
YAML::Node NetworkNode(const Scenario& sc) {
  YAML::Node radars(YAML::NodeType::Sequence);
  for (const SimRadar& r : sc.radars) {
    YAML::Node n;
    n["id"] = r.site.id;
    if (r.site.sac >= 0 && r.site.sic >= 0) {
      n["sac"] = r.site.sac;
      n["sic"] = r.site.sic;
    }
    n["position"]["x_m"] = r.site.x_m;
    n["position"]["y_m"] = r.site.y_m;
    n["sigma_range_m"] = r.site.sigma_range_m;
    n["sigma_azimuth_deg"] = r.site.sigma_azimuth_rad * kRadToDeg;
    n["max_range_m"] = r.site.max_range_m;
    n["scan_period_s"] = r.site.scan_period_s;
    radars.push_back(n);
  }
  return radars;
}

// `service` → io::ServiceConfig through io::ParseConfig; its messages name
// "estimation.x", ours "service.estimation.x".
io::ServiceConfig ParseService(Map& m, const Scenario& sc) {
  YAML::Node doc;
  doc["system"]["projection"] = "flat";
  doc["radars"] = NetworkNode(sc);
  for (const char* section : kServiceSections) {
    if (m.Has(section)) doc[section] = m.Get(section);
  }
  m.Done();
  // σ_v of eq. (31): the feed's actual σ unless the file says otherwise.
  if (!doc["estimation"].IsDefined() || doc["estimation"].IsNull())
    doc["estimation"] = YAML::Node(YAML::NodeType::Map);
  if (doc["estimation"].IsMap() && !doc["estimation"]["track_velocity_sigma_mps"].IsDefined())
    doc["estimation"]["track_velocity_sigma_mps"] = sc.track_velocity_sigma_mps;
  YAML::Emitter y;
  y.SetDoublePrecision(17);
  y << doc;
  try {
    return io::ParseConfig(y.c_str(), m.source());
  } catch (const io::ConfigError& e) {
    std::string what = e.what();
    const std::string prefix = m.source() + ": ";
    if (what.rfind(prefix, 0) == 0) what.insert(prefix.size(), "service.");
    throw ScenarioError(what);
  }
}

// The run's own keys: times, the track feed, the identity columns.
void ParseRun(Map& top, Scenario* sc) {
  top.Str("name");
  top.Str("description");
  sc->seed = top.U64("seed", sc->seed);
  sc->duration_s = top.Num("duration_s", sc->duration_s);
  sc->start_time_s = top.Num("start_time_s", sc->start_time_s);
  sc->track_period_s = top.Num("track_period_s", sc->track_period_s);
  sc->track_velocity_sigma_mps = top.Num("track_velocity_sigma_mps", sc->track_velocity_sigma_mps);
  sc->track_velocity_correlation_s = top.Num("track_velocity_correlation_s", sc->track_velocity_correlation_s);
  sc->track_position_sigma_m = top.Num("track_position_sigma_m", sc->track_position_sigma_m);
  sc->generate_tracks = top.Bool("generate_tracks", sc->generate_tracks);
  Map cols = top.Sub("columns");
  sc->columns.track_id = cols.Bool("track_id", true);
  sc->columns.mode_s = cols.Bool("mode_s", true);
  sc->columns.mode_3a = cols.Bool("mode_3a", true);
  sc->columns.flight_level = cols.Bool("flight_level", true);
  cols.Done();
}

void ParseFixedTransponder(Map& m, SimFixedTransponder* f) {
  f->id = m.StrReq("id");
  f->mode_s = m.Str("mode_s").value_or("");
  f->mode_3a = m.Str("mode_3a").value_or("");
  if (!m.Has("position")) Throw(m.source(), m.Key("position"), "<missing>", "required");
  Map pos = m.Sub("position");
  f->position_m = Vec2(pos.NumReq("x_m"), pos.NumReq("y_m"));
  pos.Done();
  f->delay_m = m.Num("delay_m", 0.0);
  if (m.Has("configured_delay_m")) f->configured_delay_m = m.Num("configured_delay_m", 0.0);
  f->sigma_delay_m = m.Num("sigma_delay_m", f->sigma_delay_m);
  m.Done();
}

void ParseFaults(Map& f, FaultOptions* fo) {
  fo->reflection_rate = f.Num("reflection_rate", fo->reflection_rate);
  f.Range("reflection_azimuth_deg", &fo->reflection_azimuth_min_deg, &fo->reflection_azimuth_max_deg);
  fo->reflection_range_m = f.Num("reflection_range_m", fo->reflection_range_m);
  fo->misassociation_rate = f.Num("misassociation_rate", fo->misassociation_rate);
  fo->range_garble_rate = f.Num("range_garble_rate", fo->range_garble_rate);
  f.Range("range_garble_m", &fo->range_garble_min_m, &fo->range_garble_max_m);
  fo->split_rate = f.Num("split_rate", fo->split_rate);
  f.Range("split_range_m", &fo->split_range_min_m, &fo->split_range_max_m);
  fo->split_azimuth_max_deg = f.Num("split_azimuth_max_deg", fo->split_azimuth_max_deg);
  fo->identity_swap_rate = f.Num("identity_swap_rate", fo->identity_swap_rate);
  fo->duplicate_squawk_rate = f.Num("duplicate_squawk_rate", fo->duplicate_squawk_rate);
  f.Done();
}

// Each item of the list `key` as a Map, through parse(map, index, item).
template <class T, class Parse>
void ParseList(Map& top, const char* key, const std::string& source, std::vector<T>* out, Parse parse) {
  const auto items = top.Seq(key);
  for (std::size_t i = 0; i < items.size(); ++i) {
    Map m(items[i], Index(key, i), &source);
    T item;
    parse(m, i, &item);
    out->push_back(std::move(item));
  }
}

// Every section but `service`, which is returned unread.
Map ParseSections(Map& top, const std::string& source, Scenario* sc) {
  ParseRun(top, sc);
  if (!top.Has("radars")) throw ScenarioError(source + ": radars = <missing>: required");
  ParseList(top, "radars", source, &sc->radars, [](Map& m, std::size_t, SimRadar* r) { ParseRadar(m, r); });
  ParseList(top, "aircraft", source, &sc->aircraft, ParseAircraft);
  ParseList(top, "fixed_transponders", source, &sc->fixed_transponders,
            [](Map& m, std::size_t, SimFixedTransponder* f) { ParseFixedTransponder(m, f); });
  Map random = top.Sub("random_aircraft");
  ParseRandom(random, &sc->random_aircraft);
  Map terminal = top.Sub("terminal_area");
  ParseTerminal(terminal, &sc->terminal_area);
  if (top.Has("faults")) {
    Map f = top.Sub("faults");
    ParseFaults(f, &sc->faults);
  }
  Map service = top.Sub("service");
  top.Done();
  return service;
}

}  // namespace

ScenarioFile ParseScenarioFile(const std::string& yaml_text, const std::string& source) {
  ScenarioFile file;
  file.source = source;
  const YAML::Node root = scenario_yaml::Load(yaml_text, source);
  if (!root.IsDefined() || root.IsNull()) throw ScenarioError(source + ": empty scenario file");
  Scenario& sc = file.scenario;
  try {
    Map top(root, "", &file.source);
    Map service = ParseSections(top, file.source, &sc);
    // Scenario rules first: the service's loader would name radar errors
    // after config.yaml's keys, not the scenario's.
    std::string error;
    if (!sc.Validate(&error)) throw ScenarioError(source + ": " + error);
    file.service = ParseService(service, sc);
  } catch (const YAML::Exception& ex) {
    scenario_yaml::Rethrow(ex, source);
  }
  sc.estimation = file.service.pipeline.estimation;
  sc.transponder = file.service.pipeline.transponder;
  std::string error;
  if (!sc.Validate(&error)) throw ScenarioError(source + ": " + error);
  return file;
}

ScenarioFile LoadScenarioFile(const std::string& path) {
  return ParseScenarioFile(scenario_yaml::ReadScenarioText(path), path);
}

Scenario LoadScenario(const std::string& path) { return LoadScenarioFile(path).scenario; }

Scenario ParseScenario(const std::string& yaml_text, const std::string& source) {
  return ParseScenarioFile(yaml_text, source).scenario;
}

}  // namespace ssrbias::sim
