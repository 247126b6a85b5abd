// ssrbias-trajectories: a recording's CAT062 system tracks → a scenario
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
  app.add_option("--asterix", a->asterix, "recording with CAT062 system tracks (raw blocks, final format, pcap or pcapng)")
      ->required()->check(apps::NonEmpty())->option_text("FILE");
  app.add_option("--out", a->out, "the scenario file to write: --scenario's text followed by the aircraft list "
                                  "(without --scenario: the aircraft list alone)")
      ->required()->check(apps::NonEmpty())->option_text("S.yaml");
  app.add_option("--scenario", a->scenario, "scenario without aircraft (radars, duration, service) to put them in")
      ->check(CLI::ExistingFile)->option_text("BASE.yaml");
  app.add_option("--origin", a->origin, "system plane's tangent point (default: the recording's mean position)")
      ->expected(2)->delimiter(',')->option_text("LAT,LON");
  app.add_flag("--cartesian", a->cartesian, "take I062/100 x/y as the system plane (a recording of ssrbias-sim, or "
                                            "an SDPS whose plane is the site's) instead of I062/105 through --origin")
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

int Run(const Args& a, const apps::CommandLine& cli) {
  if (!a.origin.empty() && !(std::abs(a.origin[0]) < 90.0 && std::abs(a.origin[1]) <= 180.0)) {
    cli.PrintError("--origin: latitude must be within (-90, 90) and longitude within [-180, 180] (see --help)");
    return apps::kExitBadInput;
  }
  const sim::TrackPosition kind = a.cartesian ? sim::TrackPosition::kCartesian : sim::TrackPosition::kGeodetic;
  const sim::RecordingTracks first = sim::ReadCat062Tracks(a.asterix, kind, {});
  if (first.records == first.records_without_position) {
    cli.PrintError(a.asterix + ": no CAT062 record with a track number, a time and an " +
                   (a.cartesian ? "I062/100" : "I062/105") + " position");
    return apps::kExitBadInput;
  }
  const double lat = a.origin.empty() ? first.mean_lat_deg : a.origin[0];
  const double lon = a.origin.empty() ? first.mean_lon_deg : a.origin[1];
  const geo::ObliqueStereographic plane(lat, lon);
  const sim::RecordingTracks rec =
      a.cartesian ? first : sim::ReadCat062Tracks(a.asterix, kind, [&plane](double la, double lo, Vec2* p) {
        *p = plane.Forward(la, lo);
        return p->allFinite();
      });
  std::vector<sim::AircraftSpec> aircraft;
  std::vector<double> rms, rms_fit;
  std::size_t pieces = 0, too_far = 0;
  double end_s = 0.0;
  std::mt19937_64 g(a.seed);
  std::normal_distribution<double> delay(0.0, 1.0);
  for (const sim::RecordedTrack& t : rec.tracks) {
    for (const sim::RecordedTrack& piece : sim::SplitTrack(t, a.fit)) {
      ++pieces;
      sim::TrackFit fit = sim::FitTrack(piece, a.fit);
      if (!(fit.max_fit_m <= a.max_error_m)) {
        ++too_far;
        continue;
      }
      if (a.transponder_sigma_m > 0.0) fit.aircraft.transponder_bias_m = a.transponder_sigma_m * delay(g);
      rms.push_back(fit.rms_error_m);
      rms_fit.push_back(fit.rms_fit_m);
      end_s = std::max(end_s, fit.aircraft.end_s);
      aircraft.push_back(std::move(fit.aircraft));
    }
  }
  sim::MakeIdentitiesUnique(&aircraft);
  std::ostringstream text;
  if (!a.scenario.empty()) {
    std::ifstream base(a.scenario);
    text << base.rdbuf() << "\n";
  }
  char line[512];
  std::snprintf(line, sizeof line, "# %zu aircraft flown from the CAT062 tracks of %s (ssrbias-trajectories):\n",
                aircraft.size(), a.asterix.c_str());
  text << line;
  if (a.cartesian) {
    text << "# positions: the recording's I062/100 plane;";
  } else {
    std::snprintf(line, sizeof line, "# system plane tangent at %.6f, %.6f;", lat, lon);
    text << line;
  }
  std::snprintf(line, sizeof line, " time 0 = data time %.3f s; last aircraft ends at %.0f s.\n", rec.first_time_s,
                end_s);
  text << line;
  sim::WriteAircraftYaml(text, aircraft);
  std::ofstream out(a.out, std::ios::binary);
  out << text.str();
  out.close();
  if (!out) {
    cli.PrintError(a.out + ": cannot write");
    return apps::kExitInternal;
  }
  std::printf("%s: %llu CAT062 records (%llu without a usable position), %zu tracks, %zu pieces kept by length "
              "and speed, %zu flown (%zu strayed over %.0f m)\n",
              a.asterix.c_str(), static_cast<unsigned long long>(rec.records),
              static_cast<unsigned long long>(rec.records_without_position), rec.tracks.size(), pieces,
              aircraft.size(), too_far, a.max_error_m);
  std::printf("flown vs recorded position, RMS per track: median %.1f m, 95%% %.1f m, max %.1f m\n",
              Quantile(rms, 0.5), Quantile(rms, 0.95), Quantile(rms, 1.0));
  std::printf("flown vs smoothed position, RMS per track: median %.1f m, 95%% %.1f m, max %.1f m\n",
              Quantile(rms_fit, 0.5), Quantile(rms_fit, 0.95), Quantile(rms_fit, 1.0));
  std::printf("wrote %s\n", a.out.c_str());
  return apps::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  apps::CommandLine cli("ssrbias-trajectories", "--asterix FILE --out S.yaml [--scenario BASE.yaml] [options]",
                        "Turns the CAT062 system tracks of a recording into a scenario file's aircraft: each track is "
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
