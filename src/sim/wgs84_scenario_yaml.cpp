// WGS-84 scenario files (format in wgs84_scenario_yaml.hpp) and the wgs84 run
// of ssrbias-sim.
#include "ssrbias/sim/wgs84_scenario_yaml.hpp"

#include "ssrbias/geo/oblique_stereographic.hpp"
#include "ssrbias/geo/wgs84_projection.hpp"
#include "ssrbias/sim/writers.hpp"

#include "scenario_yaml_common.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <set>
#include <sstream>

namespace ssrbias::sim {
namespace {

constexpr double kFpmToFlPerS = 1.0 / 6000.0;  // 1 ft/min = 0.01 FL/min

using scenario_yaml::Index;
using scenario_yaml::Show;
using scenario_yaml::Throw;

double Number(const YAML::Node& n, const std::string& source, const std::string& key) {
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
    Throw(source, key, Show(n), "must be a finite number");
  return v;
}

// Refuses keys of a mapping outside `allowed`.
void OnlyKeys(const YAML::Node& n, const std::string& source, const std::string& key,
              const std::set<std::string>& allowed) {
  if (!n.IsMap()) Throw(source, key, Show(n), "must be a mapping");
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    if (allowed.count(k) == 0) Throw(source, key + "." + k, Show(kv.second), "unknown key");
  }
}

void ParseSystem(const YAML::Node& sys, const std::string& source, Wgs84Settings* w) {
  OnlyKeys(sys, source, "system",
           {"projection", "origin", "default_height_m", "geoid_undulation_m", "mode_c_resolution_fl", "radar_horizon_k"});
  if (!sys["projection"].IsDefined() || !sys["projection"].IsScalar() || sys["projection"].Scalar() != "wgs84")
    Throw(source, "system.projection", Show(sys["projection"]), "must be wgs84 in a wgs84 scenario");
  const YAML::Node o = sys["origin"];
  if (!o.IsDefined()) Throw(source, "system.origin", "<missing>", "required with system.projection wgs84");
  OnlyKeys(o, source, "system.origin", {"lat_deg", "lon_deg"});
  if (!o["lat_deg"].IsDefined()) Throw(source, "system.origin.lat_deg", "<missing>", "required");
  if (!o["lon_deg"].IsDefined()) Throw(source, "system.origin.lon_deg", "<missing>", "required");
  w->origin_lat_deg = Number(o["lat_deg"], source, "system.origin.lat_deg");
  w->origin_lon_deg = Number(o["lon_deg"], source, "system.origin.lon_deg");
  auto opt = [&](const char* k, double* v) {
    if (sys[k].IsDefined()) *v = Number(sys[k], source, std::string("system.") + k);
  };
  opt("default_height_m", &w->default_height_m);
  opt("geoid_undulation_m", &w->geoid_undulation_m);
  opt("mode_c_resolution_fl", &w->mode_c_resolution_fl);
  opt("radar_horizon_k", &w->radar_horizon_k);
  std::string error;
  if (!w->Validate(&error)) throw ScenarioError(source + ": " + error);
}

std::vector<VerticalLeg> ParseVertical(const YAML::Node& v, const std::string& source, const std::string& key) {
  if (!v.IsSequence()) Throw(source, key, Show(v), "must be a list of {rate_fpm, duration_s | to_flight_level}");
  std::vector<VerticalLeg> legs;
  for (std::size_t j = 0; j < v.size(); ++j) {
    const std::string k = key + "[" + std::to_string(j) + "]";
    OnlyKeys(v[j], source, k, {"rate_fpm", "duration_s", "to_flight_level"});
    VerticalLeg l;
    if (!v[j]["rate_fpm"].IsDefined()) Throw(source, k + ".rate_fpm", "<missing>", "required");
    l.rate_fl_per_s = Number(v[j]["rate_fpm"], source, k + ".rate_fpm") * kFpmToFlPerS;
    if (v[j]["duration_s"].IsDefined()) l.duration_s = Number(v[j]["duration_s"], source, k + ".duration_s");
    if (v[j]["to_flight_level"].IsDefined())
      l.to_flight_level = Number(v[j]["to_flight_level"], source, k + ".to_flight_level");
    legs.push_back(l);
  }
  return legs;
}

// Converts a {lat_deg, lon_deg} start to {x_m, y_m} in place.
void PlaneStart(YAML::Node start, const geo::ObliqueStereographic& plane, const std::string& source,
                const std::string& key) {
  if (!start.IsMap() || !start["lat_deg"].IsDefined()) return;  // x_m, y_m: the flat parser checks them
  OnlyKeys(start, source, key, {"lat_deg", "lon_deg"});
  if (!start["lon_deg"].IsDefined()) Throw(source, key + ".lon_deg", "<missing>", "required with lat_deg");
  const double lat = Number(start["lat_deg"], source, key + ".lat_deg");
  const double lon = Number(start["lon_deg"], source, key + ".lon_deg");
  if (!(std::abs(lat) < 90.0)) Throw(source, key + ".lat_deg", Show(start["lat_deg"]), "must be in (-90, 90)");
  const Vec2 p = plane.Forward(lat, lon);
  start.remove("lat_deg");
  start.remove("lon_deg");
  start["x_m"] = p.x();
  start["y_m"] = p.y();
}

// Radars: {lat_deg, lon_deg, alt_m} → {x_m, y_m} of the system plane, in
// place; returns (lat, lon, alt) per radar.
std::vector<std::array<double, 3>> PlaneRadars(YAML::Node radars, const geo::ObliqueStereographic& plane,
                                               const std::string& source) {
  std::vector<std::array<double, 3>> geodetic;
  if (!radars.IsDefined() || !radars.IsSequence()) return geodetic;
  for (std::size_t i = 0; i < radars.size(); ++i) {
    YAML::Node r = radars[i];
    const std::string k = Index("radars", i) + ".position";
    if (!r.IsMap() || !r["position"].IsDefined()) continue;  // the flat parser names it
    YAML::Node pos = r["position"];
    OnlyKeys(pos, source, k, {"lat_deg", "lon_deg", "alt_m"});
    for (const char* f : {"lat_deg", "lon_deg", "alt_m"})
      if (!pos[f].IsDefined()) Throw(source, k + "." + f, "<missing>", "required with system.projection wgs84");
    const double lat = Number(pos["lat_deg"], source, k + ".lat_deg");
    const double lon = Number(pos["lon_deg"], source, k + ".lon_deg");
    const double alt = Number(pos["alt_m"], source, k + ".alt_m");
    if (!(std::abs(lat) < 90.0)) Throw(source, k + ".lat_deg", Show(pos["lat_deg"]), "must be in (-90, 90)");
    if (!(std::abs(lon) <= 180.0)) Throw(source, k + ".lon_deg", Show(pos["lon_deg"]), "must be in [-180, 180]");
    if (!(alt >= -500.0 && alt <= 9000.0)) Throw(source, k + ".alt_m", Show(pos["alt_m"]), "must be in [-500, 9000]");
    geodetic.push_back({lat, lon, alt});
    const Vec2 p = plane.Forward(lat, lon);
    YAML::Node xy;
    xy["x_m"] = p.x();
    xy["y_m"] = p.y();
    r["position"] = xy;
  }
  return geodetic;
}

// Aircraft: vertical profiles and the Mode C switch taken out, geodetic
// starts converted in place.
void Wgs84Aircraft(YAML::Node aircraft, const geo::ObliqueStereographic& plane, const std::string& source,
                   Wgs84Scenario* sc) {
  if (!aircraft.IsDefined() || !aircraft.IsSequence()) return;
  for (std::size_t i = 0; i < aircraft.size(); ++i) {
    YAML::Node a = aircraft[i];
    if (!a.IsMap()) continue;
    const std::string k = Index("aircraft", i);
    std::vector<VerticalLeg> legs;
    if (a["vertical"].IsDefined()) {
      legs = ParseVertical(a["vertical"], source, k + ".vertical");
      a.remove("vertical");
    }
    sc->vertical.push_back(std::move(legs));
    bool mode_c = true;
    if (a["mode_c"].IsDefined()) {
      if (!a["mode_c"].IsScalar() || !YAML::convert<bool>::decode(a["mode_c"], mode_c))
        Throw(source, k + ".mode_c", Show(a["mode_c"]), "must be true or false");
      a.remove("mode_c");
    }
    sc->mode_c.push_back(mode_c);
    if (a["start"].IsDefined()) PlaneStart(a["start"], plane, source, k + ".start");
  }
}

// random_aircraft.vertical, taken out.
void ParseRandomVertical(YAML::Node random, const std::string& source, RandomVertical* rv) {
  if (!random.IsDefined() || !random.IsMap() || !random["vertical"].IsDefined()) return;
  const YAML::Node v = random["vertical"];
  OnlyKeys(v, source, "random_aircraft.vertical", {"climbing", "descending", "rate_fpm"});
  if (v["climbing"].IsDefined()) rv->climbing_fraction = Number(v["climbing"], source, "random_aircraft.vertical.climbing");
  if (v["descending"].IsDefined())
    rv->descending_fraction = Number(v["descending"], source, "random_aircraft.vertical.descending");
  if (v["rate_fpm"].IsDefined()) {
    const YAML::Node r = v["rate_fpm"];
    if (!r.IsSequence() || r.size() != 2) Throw(source, "random_aircraft.vertical.rate_fpm", Show(r), "must be [min, max]");
    rv->rate_min_fl_per_s = Number(r[0], source, "random_aircraft.vertical.rate_fpm[0]") * kFpmToFlPerS;
    rv->rate_max_fl_per_s = Number(r[1], source, "random_aircraft.vertical.rate_fpm[1]") * kFpmToFlPerS;
  }
  random.remove("vertical");
}

// The service config of a wgs84 run: the flat parser's, on the wgs84
// projection at the scenario's origin, the radars with their geodetic sites.
void Wgs84Service(const Wgs84Scenario& sc, io::ServiceConfig* service) {
  service->system.projection = io::Projection::kWgs84;
  service->system.origin_lat_deg = sc.wgs84.origin_lat_deg;
  service->system.origin_lon_deg = sc.wgs84.origin_lon_deg;
  service->system.origin_given = true;  // required with wgs84, so always written
  service->system.default_height_m = sc.wgs84.default_height_m;
  service->pipeline.network.radars.clear();
  for (const SimRadar& r : sc.base.radars) service->pipeline.network.radars.push_back(r.site);
}

}  // namespace

bool IsWgs84ScenarioText(const std::string& yaml_text) {
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    if (!root.IsMap()) return false;
    const YAML::Node sys = root["system"];
    return sys.IsMap() && sys["projection"].IsScalar() && sys["projection"].Scalar() == "wgs84";
  } catch (const YAML::Exception&) {
    return false;  // the flat parser reports the syntax error
  }
}

bool IsWgs84ScenarioFile(const std::string& path) {
  try {
    return IsWgs84ScenarioText(scenario_yaml::ReadScenarioText(path));
  } catch (const ScenarioError&) {
    return false;  // the flat parser reports it
  }
}

Wgs84ScenarioFile ParseWgs84ScenarioFile(const std::string& yaml_text, const std::string& source) {
  Wgs84ScenarioFile file;
  file.source = source;
  Wgs84Scenario& sc = file.scenario;
  YAML::Node root = scenario_yaml::Load(yaml_text, source);
  if (!root.IsMap()) throw ScenarioError(source + ": empty scenario file");
  std::vector<std::array<double, 3>> geodetic;  // lat, lon, alt per radar
  try {
    if (!root["system"].IsDefined()) Throw(source, "system", "<missing>", "required (projection: wgs84)");
    ParseSystem(root["system"], source, &sc.wgs84);
    root.remove("system");
    const geo::ObliqueStereographic plane(sc.wgs84.origin_lat_deg, sc.wgs84.origin_lon_deg);
    geodetic = PlaneRadars(root["radars"], plane, source);
    Wgs84Aircraft(root["aircraft"], plane, source, &sc);
    ParseRandomVertical(root["random_aircraft"], source, &sc.random_vertical);
  } catch (const YAML::Exception& ex) {
    scenario_yaml::Rethrow(ex, source);
  }

  // Everything else: the flat parser.
  YAML::Emitter y;
  y.SetDoublePrecision(17);
  y << root;
  ScenarioFile flat = ParseScenarioFile(y.c_str(), source);
  sc.base = std::move(flat.scenario);
  file.service = std::move(flat.service);
  if (geodetic.size() != sc.base.radars.size())
    throw ScenarioError(source + ": radars: every radar needs position {lat_deg, lon_deg, alt_m}");
  for (std::size_t i = 0; i < geodetic.size(); ++i) {
    RadarSite& s = sc.base.radars[i].site;
    s.lat_deg = geodetic[i][0];
    s.lon_deg = geodetic[i][1];
    s.alt_m = geodetic[i][2];
  }
  Wgs84Service(sc, &file.service);
  std::string error;
  if (!sc.Validate(&error)) throw ScenarioError(source + ": " + error);
  return file;
}

Wgs84ScenarioFile LoadWgs84ScenarioFile(const std::string& path) {
  return ParseWgs84ScenarioFile(scenario_yaml::ReadScenarioText(path), path);
}

std::string Wgs84ServiceConfigYaml(const Wgs84ScenarioFile& file, const std::string& header_comment) {
  std::string text;
  if (!header_comment.empty()) text = "# " + header_comment + "\n";
  return text + io::ConfigToYaml(file.service);
}

void WriteWgs84PlotsCsv(const Wgs84SimOutput& out, const std::string& path, std::size_t max_plots) {
  PlotsCsvStyle style;
  style.plot_mode_c = true;
  style.general_numbers = true;
  WritePlotsCsv(out.sim, path, max_plots, style);
}

int RunWgs84Simulator(const std::string& scenario_path, const std::string& out_dir, std::optional<std::uint64_t> seed,
                      std::ostream& log, std::ostream& err) {
  namespace fs = std::filesystem;
  Wgs84ScenarioFile file;
  try {
    file = LoadWgs84ScenarioFile(scenario_path);
  } catch (const std::exception& e) {
    err << "ssrbias-sim: " << e.what() << "\n";
    return 2;
  }
  const std::uint64_t s = seed.value_or(file.scenario.base.seed);
  const auto t0 = std::chrono::steady_clock::now();
  Wgs84SimOutput out;
  try {
    out = SimulateWgs84(file.scenario, s);
  } catch (const std::exception& e) {
    err << "ssrbias-sim: " << scenario_path << ": " << e.what() << "\n";
    return 2;
  }
  const double t_sim = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const fs::path dir(out_dir);
  if (!MakeOutputDirectory(out_dir, err)) return 2;
  try {
    WriteTextFile((dir / "config.yaml").string(),
                  Wgs84ServiceConfigYaml(file, GeneratedComment("wgs84", scenario_path, s)));
    WriteWgs84PlotsCsv(out, (dir / "plots.csv").string());
    WriteTracksCsv(out.sim, (dir / "tracks.csv").string());
    WriteTextFile((dir / "truth.json").string(), TruthJson(out.sim));
  } catch (const std::exception& e) {
    err << "ssrbias-sim: " << e.what() << "\n";
    return 1;
  }
  if (const int rc = CheckConfigLoads((dir / "config.yaml").string(), err); rc != 0) return rc;
  char line[512];
  std::snprintf(line, sizeof line,
                "ssrbias-sim: wgs84, %zu plots, %zu tracks, %zu aircraft, %zu radars, %.0f s of data, seed %llu"
                " -> %s (simulate %.3f s)\n",
                out.sim.plots.size(), out.sim.tracks.size(), out.sim.aircraft.size(),
                out.sim.options.network.radars.size(), file.scenario.base.duration_s,
                static_cast<unsigned long long>(s), out_dir.c_str(), t_sim);
  log << line;
  return 0;
}

}  // namespace ssrbias::sim
