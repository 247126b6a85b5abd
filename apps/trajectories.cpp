// ssrbias-trajectories: a recording's CAT062 system tracks (or a CSV
// list of time-stamped positions) → a scenario
// file's `aircraft:` list (docs/design.md "Command lines"), so that
// ssrbias-sim puts real departures, arrivals, holds and vectoring in front of
// simulated radars. Each track is smoothed and flown again as closed-form
// legs (sim/recorded_track.hpp); the fit's error against the recording is
// reported. Exit 0 on success, 2 on bad usage or input, 1 on an I/O failure.
#include "ssrbias/geo/oblique_stereographic.hpp"
#include "ssrbias/io/csv_reader.hpp"
#include "ssrbias/sim/recorded_track_io.hpp"

#include "cli.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace ssrbias;

struct Args {
  std::string asterix;
  std::string positions;  // a CSV position list instead of a recording
  std::string out;
  std::string scenario;
  std::vector<double> origin;  // lat, lon (empty: the recording's mean position)
  sim::TrackFitOptions fit;
  double transponder_sigma_m = 0.0;
  std::uint64_t seed = 1;
  double max_error_m = 500.0;
  bool cartesian = false;
};

void AddOptions(apps::CommandLine* cli, Args* a) {
  CLI::App& app = cli->app();
  CLI::Option* asterix =
      app.add_option("--asterix", a->asterix, "recording with CAT062 system tracks (raw blocks, final format, pcap or pcapng)")
          ->check(apps::NonEmpty())->option_text("FILE");
  CLI::Option* positions =
      app.add_option("--positions", a->positions, "a time-stamped position list instead: CSV with time_s,track_id,"
                                                  "lat_deg,lon_deg (x_m,y_m with --cartesian), optional flight_level,"
                                                  "mode_s,mode_3a")
          ->check(apps::NonEmpty())->excludes(asterix)->option_text("P.csv");
  asterix->excludes(positions);
  app.add_option("--out", a->out, "the scenario file to write: --scenario's text followed by the aircraft list "
                                  "(without --scenario: the aircraft list alone)")
      ->required()->check(apps::NonEmpty())->option_text("S.yaml");
  app.add_option("--scenario", a->scenario, "scenario without aircraft (radars, duration, service) to put them in")
      ->check(CLI::ExistingFile)->option_text("BASE.yaml");
  app.add_option("--origin", a->origin, "system plane's tangent point (default: the recording's mean position)")
      ->expected(2)->delimiter(',')->option_text("LAT,LON");
  app.add_flag("--cartesian", a->cartesian, "take I062/100 x/y (or the list's x_m,y_m) as the system plane (a recording of "
                                            "ssrbias-sim, or an SDPS whose plane is the site's) instead of latitude and "
                                            "longitude through --origin")
      ->excludes("--origin");
  app.add_option("--leg-s", a->fit.leg_s, "length of a flown leg (default 4: every update of a 4–5 s track)")
      ->check(CLI::Range(2.0, 600.0))->option_text("S");
  app.add_option("--min-duration-s", a->fit.min_duration_s, "shortest track kept (default 120)")
      ->check(apps::NonNegativeNumber())->option_text("S");
  app.add_option("--max-gap-s", a->fit.max_gap_s, "a longer gap splits a track (default 30)")
      ->check(CLI::Range(1.0, 3600.0))->option_text("S");
  app.add_option("--max-error-m", a->max_error_m, "drop a track whose flown trajectory strays farther from the "
                                                  "smoothed recording (default 500)")
      ->check(CLI::Range(1.0, 1e6))->option_text("M");
  app.add_option("--transponder-sigma-m", a->transponder_sigma_m,
                 "draw each aircraft's transponder delay from N(0, S²) (default 0)")
      ->check(apps::NonNegativeNumber())->option_text("S");
  app.add_option("--seed", a->seed, "seed of the transponder delays (default 1)")->option_text("N");
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

// What was flown, and how closely.
struct Flown {
  std::vector<sim::AircraftSpec> aircraft;
  std::vector<double> rms, rms_fit;
  std::size_t pieces = 0, too_far = 0;
  double end_s = 0.0;
};

const std::string& Input(const Args& a) { return a.asterix.empty() ? a.positions : a.asterix; }

sim::RecordingTracks Read(const Args& a, const sim::GeodeticProjection& project) {
  const sim::TrackPosition kind = a.cartesian ? sim::TrackPosition::kCartesian : sim::TrackPosition::kGeodetic;
  if (!a.asterix.empty()) return sim::ReadCat062Tracks(a.asterix, kind, project);
  const bool report = static_cast<bool>(project) || a.cartesian;  // each bad line once, in the pass that keeps samples
  return sim::ReadPositionCsv(a.positions, kind, project, [report](const io::LineIssue& issue) {
    if (report) std::fprintf(stderr, "ssrbias-trajectories: %s\n", issue.message.c_str());
  });
}

Flown Fly(const sim::RecordingTracks& rec, const Args& a) {
  Flown f;
  std::mt19937_64 g(a.seed);
  std::normal_distribution<double> delay(0.0, 1.0);
  for (const sim::RecordedTrack& t : rec.tracks) {
    for (const sim::RecordedTrack& piece : sim::SplitTrack(t, a.fit)) {
      ++f.pieces;
      sim::TrackFit fit = sim::FitTrack(piece, a.fit);
      if (!(fit.max_fit_m <= a.max_error_m)) {
        ++f.too_far;
        continue;
      }
      if (a.transponder_sigma_m > 0.0) fit.aircraft.transponder_bias_m = a.transponder_sigma_m * delay(g);
      f.rms.push_back(fit.rms_error_m);
      f.rms_fit.push_back(fit.rms_fit_m);
      f.end_s = std::max(f.end_s, fit.aircraft.end_s);
      f.aircraft.push_back(std::move(fit.aircraft));
    }
  }
  sim::MakeIdentitiesUnique(&f.aircraft);
  return f;
}

std::string ScenarioText(const Args& a, const sim::RecordingTracks& rec, const Flown& f, double lat, double lon) {
  std::ostringstream text;
  if (!a.scenario.empty()) {
    std::ifstream base(a.scenario);
    text << base.rdbuf() << "\n";
  }
  char line[512];
  std::snprintf(line, sizeof line, "# %zu aircraft flown from the %s of %s (ssrbias-trajectories):\n",
                f.aircraft.size(), a.asterix.empty() ? "tracks" : "CAT062 tracks", Input(a).c_str());
  text << line;
  if (a.cartesian) {
    text << (a.asterix.empty() ? "# positions: the list's x_m, y_m plane;" : "# positions: the recording's I062/100 plane;");
  } else {
    std::snprintf(line, sizeof line, "# system plane tangent at %.6f, %.6f;", lat, lon);
    text << line;
  }
  std::snprintf(line, sizeof line, " time 0 = data time %.3f s; last aircraft ends at %.0f s.\n", rec.first_time_s,
                f.end_s);
  text << line;
  sim::WriteAircraftYaml(text, f.aircraft);
  return text.str();
}

void Report(const Args& a, const sim::RecordingTracks& rec, const Flown& f) {
  std::printf("%s: %llu %s (%llu without a usable position), %zu tracks, %zu pieces kept by length "
              "and speed, %zu flown (%zu strayed over %.0f m)\n",
              Input(a).c_str(), static_cast<unsigned long long>(rec.records),
              a.asterix.empty() ? "lines" : "CAT062 records",
              static_cast<unsigned long long>(rec.records_without_position), rec.tracks.size(), f.pieces,
              f.aircraft.size(), f.too_far, a.max_error_m);
  std::printf("flown vs recorded position, RMS per track: median %.1f m, 95%% %.1f m, max %.1f m\n",
              Quantile(f.rms, 0.5), Quantile(f.rms, 0.95), Quantile(f.rms, 1.0));
  std::printf("flown vs smoothed position, RMS per track: median %.1f m, 95%% %.1f m, max %.1f m\n",
              Quantile(f.rms_fit, 0.5), Quantile(f.rms_fit, 0.95), Quantile(f.rms_fit, 1.0));
  std::printf("wrote %s\n", a.out.c_str());
}

int Run(const Args& a, const apps::CommandLine& cli) {
  if (a.asterix.empty() && a.positions.empty()) {
    cli.PrintError("one of --asterix FILE or --positions P.csv is required (see --help)");
    return apps::kExitBadInput;
  }
  if (!a.origin.empty() && !(std::abs(a.origin[0]) < 90.0 && std::abs(a.origin[1]) <= 180.0)) {
    cli.PrintError("--origin: latitude must be within (-90, 90) and longitude within [-180, 180] (see --help)");
    return apps::kExitBadInput;
  }
  // The geodetic path reads twice: the mean position (the default origin), then the samples.
  const sim::RecordingTracks first = Read(a, {});
  if (first.records == first.records_without_position) {
    const char* what = a.asterix.empty() ? (a.cartesian ? "x_m, y_m" : "lat_deg, lon_deg")
                                         : (a.cartesian ? "I062/100" : "I062/105");
    cli.PrintError(Input(a) + ": no " + (a.asterix.empty() ? "line" : "CAT062 record") +
                   " with a track, a time and an " + what + " position");
    return apps::kExitBadInput;
  }
  const double lat = a.origin.empty() ? first.mean_lat_deg : a.origin[0];
  const double lon = a.origin.empty() ? first.mean_lon_deg : a.origin[1];
  const geo::ObliqueStereographic plane(lat, lon);
  const sim::RecordingTracks rec = a.cartesian ? first : Read(a, [&plane](double la, double lo, Vec2* p) {
    *p = plane.Forward(la, lo);
    return p->allFinite();
  });
  const Flown f = Fly(rec, a);
  std::ofstream out(a.out, std::ios::binary);
  out << ScenarioText(a, rec, f, lat, lon);
  out.close();
  if (!out) {
    cli.PrintError(a.out + ": cannot write");
    return apps::kExitInternal;
  }
  Report(a, rec, f);
  return apps::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  apps::CommandLine cli("ssrbias-trajectories",
                        "(--asterix FILE | --positions P.csv) --out S.yaml [--scenario BASE.yaml] [options]",
                        "Turns the CAT062 system tracks of a recording, or a time-stamped position list, into a "
                        "scenario file's aircraft: each track is "
                        "smoothed and flown again as legs of constant turn rate, acceleration and climb rate, so "
                        "ssrbias-sim can observe real trajectories with simulated radars.",
                        "Exit status: 0 success, 2 bad usage or unusable input, 1 internal error.");
  Args a;
  AddOptions(&cli, &a);
  if (const int rc = cli.Parse(argc, argv); rc >= 0) return rc;
  try {
    return Run(a, cli);
  } catch (const io::IoError& e) {
    cli.PrintError(e.what());
    return apps::kExitBadInput;
  } catch (const std::exception& e) {
    cli.PrintError(std::string("internal error: ") + e.what());
    return apps::kExitInternal;
  }
}
