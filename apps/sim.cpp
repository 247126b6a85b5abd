// ssrbias-sim: scenario → DIR/{config.yaml, plots.csv, tracks.csv, truth.json}
// (docs/design.md "Command lines"). Exit 0 on success, 2 on bad usage or input, 1 on
// an I/O failure. The command line is the programs' shared one (apps/cli.hpp).
#include "ssrbias/sim/scenario_yaml.hpp"
#include "ssrbias/sim/adsb_sim.hpp"
#ifdef SSRBIAS_HAVE_GEO
#include "ssrbias/geo/oblique_stereographic.hpp"
#include "ssrbias/sim/wgs84_scenario_yaml.hpp"
#endif
#include "ssrbias/sim/simulate.hpp"
#include "ssrbias/sim/writers.hpp"

#include "cli.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
namespace sim = ssrbias::sim;

struct Args {
  std::string scenario;
  std::string out;
  std::optional<std::uint64_t> seed;
  std::optional<std::uint64_t> plots_only;
  std::string asterix;
  std::string adsb;  ///< --adsb A.csv
  sim::AdsbSimOptions adsb_options;
};

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// The options of ssrbias-sim into *args; the optional ones are read after Parse.
struct Options {
  std::uint64_t seed = 0;
  std::uint64_t plots_only = 0;
  CLI::Option* seed_opt = nullptr;
  CLI::Option* plots_opt = nullptr;
};

void AddOptions(CLI::App& app, Args* args, Options* o) {
  app.add_option("--scenario", args->scenario, "scenario file (e.g. config/scenarios/paper_2radar.yaml)")
      ->required()->type_name("S.yaml")->check(ssrbias::apps::NonEmpty());
  app.add_option("--out", args->out, "output directory (created if missing)")
      ->required()->type_name("DIR")->check(ssrbias::apps::NonEmpty());
  o->seed_opt = app.add_option("--seed", o->seed, "run seed (default: the scenario's seed)")
                    ->type_name("N")
                    ->check(ssrbias::apps::Count(true));
  o->plots_opt = app.add_option("--plots-only", o->plots_only,
                                "throughput input: exactly N plots (the scenario is run for as long as it takes); "
                                "writes config.yaml and plots.csv only")
                     ->type_name("N")
                     ->check(ssrbias::apps::Count(false));
  app.add_option("--asterix", args->asterix,
                 "also write the run as an ASTERIX recording (CAT048 plots, CAT062 tracks); radars without "
                 "sac/sic get SAC 25, SIC 1, 2, ... in config.yaml")
      ->type_name("FILE")->check(ssrbias::apps::NonEmpty());
  sim::AdsbSimOptions& ao = args->adsb_options;
  ao.nacp = 9;
  ao.period_s = 1.0;
  ao.error_tau_s = 0.0;
  app.add_option("--adsb", args->adsb,
                 "also write simulated ADS-B reports (every aircraft with a Mode S address, its true position "
                 "with the noise of --adsb-nacp, every --adsb-period s) as an ADS-B CSV for ssrbias-replay --adsb")
      ->type_name("A.csv")->check(ssrbias::apps::NonEmpty());
  app.add_option("--adsb-nacp", ao.nacp, "stated (and simulated) NACp of those reports (default 9: σ 12 m)")
      ->type_name("N")->check(CLI::Range(1, 11));
  app.add_option("--adsb-period", ao.period_s, "seconds between an aircraft's reports (default 1)")
      ->type_name("S")->check(CLI::Range(0.05, 60.0));
  app.add_option("--adsb-error-tau", ao.error_tau_s,
                 "correlation time of the ADS-B position error, s (first-order Gauss-Markov, same sigma; "
                 "default 0: white, the filter's model)")
      ->type_name("S")->check(CLI::Range(0.0, 86400.0));
}

// The run; with --plots-only N, long enough for N plots (the duration scaled
// by the plot rate).
sim::SimOutput Run(sim::Scenario& sc, std::uint64_t seed, const std::optional<std::uint64_t>& plots_only) {
  if (!plots_only) return sim::Simulate(sc, seed);
  sc.generate_tracks = false;
  const double target = static_cast<double>(*plots_only);
  double previous = 0.0;
  sim::SimOutput out;
  for (int attempt = 0; attempt < 8; ++attempt) {
    out = sim::Simulate(sc, seed);
    const double n = static_cast<double>(out.plots.size());
    if (n >= target || n <= 1.01 * previous) break;  // reached, or traffic left coverage
    previous = n;
    sc.duration_s *= std::max(1.05 * target / std::max(n, 1.0), 1.1);
  }
  if (out.plots.size() < *plots_only)
    throw std::invalid_argument("--plots-only " + std::to_string(*plots_only) +
                                ": the traffic leaves coverage after " + std::to_string(out.plots.size()) +
                                " plots; use manoeuvring random_aircraft (config/scenarios/throughput_4radar.yaml)");
  return out;
}

// --adsb: the reports as an ADS-B CSV (plane positions).
std::vector<ssrbias::AdsbReport> WriteAdsb(const Args& args, const sim::Scenario& sc, const sim::SimOutput& out,
                                           std::uint64_t seed) {
  sim::AdsbSimOptions ao = args.adsb_options;
  ao.seed = seed;
  std::vector<ssrbias::AdsbReport> reports = sim::SimulateAdsb(sc, out, ao);
  std::string text = "time_s,mode_s,x_m,y_m,nacp\n";
  char line[160];
  for (const ssrbias::AdsbReport& r : reports) {
    std::snprintf(line, sizeof line, "%.3f,%06X,%.2f,%.2f,%d\n", r.time_s, r.address, r.p.x(), r.p.y(), r.nacp);
    text += line;
  }
  sim::WriteTextFile(args.adsb, text);
  std::printf("ssrbias-sim: %zu ADS-B reports -> %s\n", reports.size(), args.adsb.c_str());
  return reports;
}

// --asterix: the plots (at most n_plots) and tracks, and with --adsb its
// reports as CAT021, placed on WGS-84 by the inverse of the plane the service
// places them with (the oblique stereographic plane tangent at
// system.origin, which config.yaml then gives).
void WriteAsterix(const Args& args, const ssrbias::io::ServiceConfig& service,
                  const std::vector<ssrbias::AdsbReport>& adsb_reports, std::size_t n_plots, sim::SimOutput* out) {
  if (args.plots_only) out->plots.resize(std::min<std::size_t>(out->plots.size(), n_plots));
  sim::AsterixAdsb adsb;
  if (!args.adsb.empty()) {
#ifdef SSRBIAS_HAVE_GEO
    const ssrbias::geo::ObliqueStereographic plane(service.system.origin_lat_deg, service.system.origin_lon_deg);
    adsb.reports = &adsb_reports;
    adsb.plane_to_geodetic = [plane](const ssrbias::Vec2& p, double* lat, double* lon) {
      plane.Reverse(p, lat, lon);
      return std::isfinite(*lat) && std::isfinite(*lon);
    };
#else
    (void)service;
    (void)adsb_reports;
    throw std::runtime_error("--asterix with --adsb needs the geo layer (CAT021 positions are WGS-84)");
#endif
  }
  const auto [n48, n62] = sim::WriteAsterixRecording(*out, args.asterix, 25, 100, &adsb);
  std::printf("ssrbias-sim: %zu CAT048 plots, %zu CAT062 tracks, %zu CAT021 ADS-B reports -> %s\n", n48, n62,
              adsb.written, args.asterix.c_str());
}

// Every file of a flat run into args.out; returns the plots written.
std::size_t WriteRun(const Args& args, sim::ScenarioFile& file, std::uint64_t seed, sim::SimOutput* out) {
  const fs::path dir(args.out);
  const sim::Scenario& sc = file.scenario;
  // Geodetic ADS-B (CAT021, the DDS topic) is placed through system.origin:
  // with --adsb, config.yaml gives the origin the reports were placed with.
  if (!args.adsb.empty()) file.service.system.origin_given = true;
  sim::WriteTextFile((dir / "config.yaml").string(),
                     sim::ServiceConfigYaml(sc, &file.service, sim::GeneratedComment("", args.scenario, seed)));
  std::size_t n_plots = out->plots.size();
  if (args.plots_only) {
    n_plots = static_cast<std::size_t>(*args.plots_only);
    sim::WritePlotsCsv(*out, (dir / "plots.csv").string(), n_plots);
  } else {
    sim::WritePlotsCsv(*out, (dir / "plots.csv").string());
    sim::WriteTracksCsv(*out, (dir / "tracks.csv").string());
    sim::WriteTextFile((dir / "truth.json").string(), sim::TruthJson(*out));
  }
  std::vector<ssrbias::AdsbReport> adsb_reports;
  if (!args.adsb.empty()) adsb_reports = WriteAdsb(args, sc, *out, seed);
  if (!args.asterix.empty()) WriteAsterix(args, file.service, adsb_reports, n_plots, out);
  return n_plots;
}

// An ASTERIX source needs a data source identity; the simulation itself
// never reads it, so the plots are the same as without --asterix.
void AssignDataSources(sim::Scenario* sc) {
  for (std::size_t r = 0; r < sc->radars.size(); ++r) {
    ssrbias::RadarSite& site = sc->radars[r].site;
    if (site.sac < 0 || site.sic < 0) {
      site.sac = 25;
      site.sic = static_cast<int>(r) + 1;
    }
  }
}

// A flat scenario: simulate, write, check the written config loads.
int RunFlat(const Args& args) {
  sim::ScenarioFile file;
  try {
    file = sim::LoadScenarioFile(args.scenario);
  } catch (const std::exception& e) {
    std::cerr << "ssrbias-sim: " << e.what() << "\n";
    return ssrbias::apps::kExitBadInput;
  }
  sim::Scenario& sc = file.scenario;
  const std::uint64_t seed = args.seed.value_or(sc.seed);
  if (!args.asterix.empty()) AssignDataSources(&sc);

  const auto t0 = std::chrono::steady_clock::now();
  sim::SimOutput out;
  try {
    out = Run(sc, seed, args.plots_only);
  } catch (const std::exception& e) {
    std::cerr << "ssrbias-sim: " << args.scenario << ": " << e.what() << "\n";
    return ssrbias::apps::kExitBadInput;
  }
  const double t_sim = Seconds(t0);

  const auto t1 = std::chrono::steady_clock::now();
  if (!sim::MakeOutputDirectory(args.out, std::cerr)) return ssrbias::apps::kExitBadInput;
  std::size_t n_plots = 0;
  try {
    n_plots = WriteRun(args, file, seed, &out);
  } catch (const std::exception& e) {
    std::cerr << "ssrbias-sim: " << e.what() << "\n";
    return 1;
  }
  const double t_write = Seconds(t1);
  if (const int rc = sim::CheckConfigLoads((fs::path(args.out) / "config.yaml").string(), std::cerr); rc != 0)
    return rc;

  std::printf("ssrbias-sim: %zu plots, %zu tracks, %zu aircraft, %zu radars, %.0f s of data, seed %llu"
              " -> %s (simulate %.3f s, write %.3f s)\n",
              n_plots, out.tracks.size(), out.aircraft.size(), out.options.network.radars.size(), sc.duration_s,
              static_cast<unsigned long long>(seed), args.out.c_str(), t_sim, t_write);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  ssrbias::apps::CommandLine cli(
      "ssrbias-sim", "--scenario S.yaml --out DIR [--seed N] [--plots-only N] [--asterix FILE] [--help] [--version]",
      "Simulates an SSR network scenario (radar biases, transponder delays, noise)\n"
      "and writes the service's inputs and the truth:\n"
      "  DIR/config.yaml   service config for the scenario (ssrbias-replay --config, ssrbiasd --config)\n"
      "  DIR/plots.csv     time_s,radar,range_m,azimuth_deg,track_id,mode_s,mode_3a,flight_level\n"
      "  DIR/tracks.csv    time_s,track_id,mode_s,mode_3a,vx_mps,vy_mps,x_m,y_m\n"
      "  DIR/truth.json    true radar biases and transponder delays (summary JSON shape)\n"
      "  --asterix FILE    the same plots (and tracks) as an ASTERIX recording: CAT048, CAT062\n"
      "                    (FILE.pcap / FILE.pcapng: UDP datagrams in a capture; else raw data blocks);\n"
      "                    with --adsb, the ADS-B reports too, as CAT021 (WGS-84 through system.origin)",
      "Scenario format: include/ssrbias/sim/scenario_yaml.hpp; examples in config/scenarios/.\n"
      "Exit status: 0 success, 2 bad usage or input, 1 I/O failure.");
  Options o;
  AddOptions(cli.app(), &args, &o);
  if (const int rc = cli.Parse(argc, argv); rc >= 0) return rc;
  if (o.seed_opt->count() > 0) args.seed = o.seed;
  if (o.plots_opt->count() > 0) args.plots_only = o.plots_only;

#ifdef SSRBIAS_HAVE_GEO
  // system: {projection: wgs84} scenarios run the exact ECEF forward model.
  if (sim::IsWgs84ScenarioFile(args.scenario)) {
    const char* unsupported = args.plots_only         ? "--plots-only is not supported for wgs84 scenarios"
                              : !args.asterix.empty() ? "--asterix is not supported for wgs84 scenarios yet"
                              : !args.adsb.empty()    ? "--adsb is not supported for wgs84 scenarios yet"
                                                      : nullptr;
    if (unsupported != nullptr) {
      cli.PrintError(std::string(unsupported) + " (see --help)");
      return ssrbias::apps::kExitBadInput;
    }
    return sim::RunWgs84Simulator(args.scenario, args.out, args.seed, std::cout, std::cerr);
  }
#endif
  return RunFlat(args);
}
