// ssrbias-replay: runs the bias-correction pipeline offline over a plot file,
// deterministically (docs/design.md "Command lines"), or with --dds publishes the file
// onto DDS. Exit 0 on success, 2 on bad usage or unusable input, 1 on an
// internal error.
#include "cli.hpp"
#include "plane_projection.hpp"
#include "replay_args.hpp"

#include "ssrbias/io/config.hpp"
#include "ssrbias/io/csv_reader.hpp"
#include "ssrbias/io/offline.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

namespace {

using ssrbias::apps::kExitBadInput;
using ssrbias::apps::kExitInternal;
using ssrbias::apps::kExitOk;
using ssrbias::apps::ReplayArgs;

constexpr const char* kProgram = "ssrbias-replay";

// One-line error on stderr, independent of the log level (--quiet included).
void PrintError(const std::string& message) { std::fprintf(stderr, "%s: %s\n", kProgram, message.c_str()); }

// The command line (docs/design.md "Command lines"); the options as apps/replay_args.hpp.
void DefineOptions(ssrbias::apps::CommandLine* cli, ReplayArgs* args) {
  using ssrbias::apps::NonEmpty;
  CLI::App& app = cli->app();
  app.add_option("--config", args->config, "service configuration (radars, estimation options)")
      ->required()->type_name("C.yaml")->check(NonEmpty());
  CLI::Option* plots =
      app.add_option("--plots", args->plots, "plots: time_s,radar,range_m,azimuth_deg[,track_id,mode_s,mode_3a,flight_level]")
          ->type_name("P.csv")->check(NonEmpty());
  CLI::Option* tracks =
      app.add_option("--tracks", args->tracks, "tracker velocities: time_s,track_id,vx_mps,vy_mps (optional)")
          ->type_name("T.csv")->check(NonEmpty());
  app.add_option("--adsb", args->adsb,
                 "ADS-B reports: time_s,mode_s,x_m,y_m (flat) or lat_deg,lon_deg (wgs84)[,nacp,nic]: an absolute "
                 "reference estimated beside the radar pairs (summary \"adsb\")")
      ->type_name("A.csv")->check(NonEmpty())->needs(plots);
  CLI::Option* asterix =
      app.add_option("--asterix", args->asterix,
                     "an ASTERIX recording instead of --plots/--tracks: CAT048 plots, CAT062 tracks "
                     "(raw data blocks, final format, pcap or pcapng; radars by their sac/sic)")
          ->type_name("FILE")->check(NonEmpty())->excludes(plots)->excludes(tracks);
  app.callback([plots, asterix] {
    if (plots->count() == 0 && asterix->count() == 0) throw CLI::RequiredError("--plots or --asterix");
  });
  app.add_option("--summary", args->summary, "final radar and transponder estimates and counts")
      ->type_name("S.json")->check(NonEmpty());
  app.add_option("--estimates", args->estimates, "one row per radar per block")->type_name("E.csv")->check(NonEmpty());
  app.add_option("--corrected", args->corrected,
                 "every plot + range_corrected_m,azimuth_corrected_deg,transponder_bias_m,x_m,y_m,status")
      ->type_name("X.csv")->check(NonEmpty());
  CLI::Option* asterix_out =
      app.add_option("--asterix-out", args->asterix_out,
                     "ASTERIX output: the corrected plots as CAT048 (the input record with I048/040 replaced, "
                     "or encoded from CSV) and a CAT063 sensor status per radar per block (raw data blocks)")
          ->type_name("FILE")->check(NonEmpty());
  app.add_option("--asterix-source", args->asterix_source,
                 "with --asterix-out: the data source (I063/010) ssrbias reports under (default 0/0)")
      ->type_name("SAC/SIC")->needs(asterix_out)->check(CLI::Validator(
          [](std::string& s) {
            ssrbias::io::asterix::DataSource d;
            return ssrbias::io::asterix::ParseDataSource(s, &d) ? std::string() : std::string("expected SAC/SIC, each 0..255");
          },
          "SAC/SIC"));
  CLI::Option* dds =
      app.add_flag("--dds", args->dds, "publish the plots (and tracks) onto DDS instead")->disable_flag_override();
  asterix_out->excludes(dds);
  app.add_option("--speed", args->speed, "with --dds: F x real time, 0 = as fast as possible (default 1)")
      ->type_name("F")->check(ssrbias::apps::NonNegativeNumber("0 = as fast as possible"))->needs(dds);
  app.add_option("--batch", args->batch,
                 "with --dds: plots per PlotBatch sample on ssr/plot_batches/<radar>, the corrected plots recorded "
                 "from tracker/corrected_plot_batches; 0 = one sample per plot on ssr/plots/<radar> (default 256)")
      ->type_name("N")->check(CLI::Range(0, 256))->needs(dds);
  app.add_option("--batch-span", args->batch_span_s,
                 "with --dds: a radar's batch is written once the data time is S past its first plot "
                 "(default 0.5 with --speed F > 0, where a batch waits S/F of wall time, at most 1 s; none at --speed 0)")
      ->type_name("S")->check(ssrbias::apps::NonNegativeNumber())->needs(dds);
  app.add_option("--log-level", args->log_level, "trace|debug|info|warn|error|critical|off (default: the config's)")
      ->type_name("L")->check(ssrbias::apps::LogLevel());
  app.add_flag("--quiet", args->quiet, "errors only, no progress bar")->disable_flag_override();
}

// Progress on stderr for long runs at a terminal; redrawn at most 5 times a second.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled) {}
  void Update(const ssrbias::io::OfflineProgress& p) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (shown_ && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double fraction =
        p.bytes_total ? std::min(1.0, static_cast<double>(p.bytes_read) / static_cast<double>(p.bytes_total)) : 0.0;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    const double seconds = std::chrono::duration<double>(now - start_).count();
    const double rate = seconds > 0 ? static_cast<double>(p.plots) / seconds : 0.0;
    std::fprintf(stderr, "\r%3d%% [%.*s%*s] %.2f M plots, %.2f M plots/s ", static_cast<int>(fraction * 100),
                 filled, "##############################", kWidth - filled, "",
                 static_cast<double>(p.plots) / 1e6, rate / 1e6);
    std::fflush(stderr);
    shown_ = true;
  }
  void Clear() {
    if (!shown_) return;
    std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
    shown_ = false;
  }

 private:
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
};

std::shared_ptr<spdlog::logger> MakeLogger(const std::string& level) {
  auto logger = spdlog::stderr_color_mt(kProgram);
  logger->set_pattern("%n: %l: %v");
  logger->set_level(spdlog::level::from_str(level));
  return logger;
}

// ---- the offline path's outputs: what the run counted, decoded and estimated

// Plots in, accepted and rejected (the reader's skipped lines with the
// pipeline's refusals), and the rejections by reason.
void LogCounts(const ssrbias::io::OfflineResult& result, spdlog::logger& log) {
  const ssrbias::io::Summary& s = result.summary;
  const auto reader_skipped = static_cast<std::int64_t>(s.plot_file.total_skipped());
  const std::int64_t plots = s.counters.plots_in + reader_skipped;
  const std::int64_t rejected = s.counters.plots_rejected() + reader_skipped;
  log.info("{} plots ({} accepted, {} rejected), {} pairs, {} blocks, {} transponders in {:.3f} s ({:.0f} plots/s)",
           plots, s.counters.plots_accepted, rejected, s.counters.pairs, s.counters.blocks, s.transponders.size(),
           result.wall_seconds, result.wall_seconds > 0 ? static_cast<double>(plots) / result.wall_seconds : 0.0);
  if (rejected == 0) return;
  std::string by_reason;
  for (int e = 0; e < static_cast<int>(ssrbias::io::LineError::kCount); ++e) {
    if (const auto n = s.plot_file.skipped[e]) {
      by_reason += std::string(by_reason.empty() ? "" : ", ") +
                   ssrbias::io::ToString(static_cast<ssrbias::io::LineError>(e)) + " " + std::to_string(n);
    }
  }
  for (int r = 1; r < static_cast<int>(ssrbias::Reject::kCount); ++r) {
    if (const auto n = s.counters.rejected[r]) {
      by_reason += std::string(by_reason.empty() ? "" : ", ") + ssrbias::ToString(static_cast<ssrbias::Reject>(r)) +
                   " " + std::to_string(n);
    }
  }
  log.warn("rejected plots by reason: {}", by_reason);
}

// --asterix: the decode counters (records per category, malformed input)
// and what the CAT021 records gave; --asterix-out: what was written.
void LogAsterix(const ReplayArgs& args, const ssrbias::io::OfflineResult& result, spdlog::logger& log) {
  if (!args.asterix.empty()) {
    const auto& d = result.asterix_decode;
    const auto& f = result.asterix_feed;
    log.info("{}: {} data blocks, {} records (CAT048 {}, CAT062 {}, CAT021 {}, CAT034 {}, CAT063 {}), {} malformed",
             args.asterix, d.blocks, d.records, d.records_by_category[48], d.records_by_category[62],
             d.records_by_category[21], d.records_by_category[34], d.records_by_category[63], d.total_errors());
    if (d.bytes_skipped_at_start > 0) {
      log.warn("{}: byte 0: {} byte(s) before the first run of data blocks (byte {}) skipped", args.asterix,
               d.bytes_skipped_at_start, d.bytes_skipped_at_start);
    }
    if (f.cat021 > 0) {
      std::string skipped;
      for (int k = static_cast<int>(ssrbias::io::AsterixSkip::kAdsbNoPosition);
           k < static_cast<int>(ssrbias::io::AsterixSkip::kCount); ++k) {
        if (const auto n = f.skipped[k]) {
          skipped += std::string(skipped.empty() ? ", skipped: " : ", ") +
                     ssrbias::io::ToString(static_cast<ssrbias::io::AsterixSkip>(k)) + " " + std::to_string(n);
        }
      }
      log.info("{}: CAT021: {} ADS-B reports{}", args.asterix, f.adsb, skipped);
    }
  }
  if (!args.asterix_out.empty()) {
    const auto& o = result.asterix_out;
    log.info("{}: {} corrected CAT048, {} CAT048 copied unchanged, {} CAT063, {} data blocks, {} bytes", args.asterix_out,
             o.cat048, o.cat048_copied, o.cat063, o.blocks, o.bytes);
    log.info("{}: {} input data blocks passed through unchanged (by category {})", args.asterix_out, o.passed,
             ssrbias::io::asterix::FormatByCategory(o.passed_by_category));
    if (o.unencodable > 0) {
      log.warn("{}: {} plot(s) not writable as CAT048 (a value outside its item), forwarded unchanged or left out",
               args.asterix_out, o.unencodable);
    }
  }
}

// Each radar's final estimate, and the bias jumps detected.
void LogEstimates(const ssrbias::io::Summary& s, spdlog::logger& log) {
  for (const auto& r : s.radars) {
    const auto& e = r.estimate;
    log.info("radar {}: {} range_bias_m {:.2f} range_gain {:.3e} azimuth_bias_deg {:.4f}", r.id,
             ssrbias::ToString(e.status), e.bias.range_bias_m, e.bias.range_gain,
             e.bias.azimuth_bias_rad * ssrbias::kRadToDeg);
  }
  for (std::size_t i = 0; i < s.radars.size() && i < s.health.size(); ++i) {
    const ssrbias::RadarHealth& h = s.health[i];
    if (h.jumps > 0)
      log.warn("radar {}: {} bias jump(s) detected, the last at t={:.1f} s (the estimate re-converged from the new "
               "data; summary radars.{}.bias_jumps)", s.radars[i].id, h.jumps, h.last_jump_s, s.radars[i].id);
  }
}

// ---- the offline path

// Large files only, at a terminal: a bar that flashes for 50 ms is noise.
bool ShowProgress(const ReplayArgs& args) {
  constexpr std::uintmax_t kProgressMinBytes = 64u << 20;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(args.asterix.empty() ? args.plots : args.asterix, ec);
  return !args.quiet && ::isatty(STDERR_FILENO) && !ec && size >= kProgressMinBytes;
}

// The run's files, as the command line names them.
ssrbias::io::OfflineFiles OfflineFilesOf(const ReplayArgs& args) {
  ssrbias::io::OfflineFiles files;
  files.plots = args.plots;
  files.tracks = args.tracks;
  files.adsb = args.adsb;
  files.summary = args.summary;
  files.estimates = args.estimates;
  files.corrected = args.corrected;
  files.asterix = args.asterix;
  files.asterix_out = args.asterix_out;
  (void)ssrbias::io::asterix::ParseDataSource(args.asterix_source, &files.asterix_system);  // checked by the parser
  return files;
}

int RunOfflinePath(const ReplayArgs& args, ssrbias::io::ServiceConfig* config, spdlog::logger& log) {
  ProgressBar bar(ShowProgress(args));
  // Every bad line is counted in the summary; the log shows the first ones
  // only, so a garbage file cannot flood the terminal.
  constexpr std::uint64_t kMaxIssueMessages = 100;
  std::uint64_t issues = 0;
  ssrbias::io::OfflineHooks hooks;
  hooks.on_issue = [&](const ssrbias::io::LineIssue& issue) {
    ++issues;
    if (issues > kMaxIssueMessages || !log.should_log(spdlog::level::warn)) return;
    bar.Clear();
    log.warn("{}", issue.message);
    if (issues == kMaxIssueMessages) log.warn("further bad-line messages suppressed; the summary counts them all");
  };
  hooks.on_progress = [&](const ssrbias::io::OfflineProgress& p) { bar.Update(p); };

  std::shared_ptr<const ssrbias::PlaneProjection> projection;  // null: the core's flat one
  try {
    projection = ssrbias::apps::MakePlaneProjection(config);
  } catch (const ssrbias::io::ConfigError& e) {
    PrintError(e.what());
    return kExitBadInput;
  }
  if (const std::string note = config->pipeline.estimation.PairRobustnessNote(); !note.empty()) log.info("{}", note);
  // wgs84, or flat with system.origin: geodetic ADS-B (lat_deg/lon_deg, CAT021) is placed.
  hooks.geodetic_to_plane = ssrbias::apps::MakeGeodeticToPlane(*config);
  ssrbias::io::OfflineResult result;
  try {
    result = ssrbias::io::RunOffline(*config, OfflineFilesOf(args), hooks, projection);
  } catch (const ssrbias::io::IoError& e) {
    bar.Clear();
    PrintError(e.what());
    return kExitBadInput;
  } catch (const ssrbias::io::ConfigError& e) {
    bar.Clear();
    PrintError(e.what());
    return kExitBadInput;
  }
  bar.Clear();
  LogCounts(result, log);
  LogAsterix(args, result, log);
  LogEstimates(result.summary, log);
  return kExitOk;
}

// ---- the run: the config, the logger, then the DDS path or the offline one

int Run(const ReplayArgs& args) {
  ssrbias::io::ServiceConfig config;
  try {
    config = ssrbias::io::LoadConfig(args.config);
  } catch (const ssrbias::io::ConfigError& e) {
    PrintError(e.what());
    return kExitBadInput;
  }
  const std::string level = args.quiet ? "error" : (args.log_level.empty() ? config.logging.level : args.log_level);
  const auto log = MakeLogger(level);
  if (args.dds) {
#ifdef SSRBIAS_HAVE_DDS
    return ssrbias::apps::RunReplayDds(args, config);
#else
    PrintError("--dds: built without DDS");
    return kExitBadInput;
#endif
  }
  return RunOfflinePath(args, &config, *log);
}

}  // namespace

int main(int argc, char** argv) {
  ReplayArgs args;
  ssrbias::apps::CommandLine cli(
      kProgram,
      "--config C.yaml (--plots P.csv [--tracks T.csv] [--adsb A.csv] | --asterix FILE)\n"
      "                      [--summary S.json] [--estimates E.csv] [--corrected X.csv]\n"
      "                      [--asterix-out FILE [--asterix-source SAC/SIC]]\n"
      "                      [--dds [--speed F] [--batch N] [--batch-span S]] [--log-level L] [--quiet] [--help] [--version]",
      "Runs the SSR bias-estimation pipeline offline over a plot file, in data time,\n"
      "deterministically, and writes the final estimates and the corrected plots;\n"
      "with --dds publishes the file onto DDS for ssrbiasd and records its outputs.",
      "Bad plot lines are skipped, reported with file:line and counted in the summary.\n"
      "Exit status: 0 success, 2 bad usage or unusable input, 1 internal error.");
  DefineOptions(&cli, &args);
  if (const int rc = cli.Parse(argc, argv); rc >= 0) return rc;
  try {
    return Run(args);
  } catch (const std::exception& e) {
    PrintError(std::string("internal error: ") + e.what());
    return kExitInternal;
  }
}
