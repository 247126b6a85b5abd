// ssrbias-replay --dds (docs/design.md "Command lines"): publishes the plot file (and
// tracks) onto DDS at --speed F× real time and, with --summary / --estimates /
// --corrected, records ssrbiasd's outputs into the same files as the offline
// mode. The work is in the dds layer (ssrbias/dds/replay.hpp).
#include "cli.hpp"
#include "plane_projection.hpp"
#include "replay_args.hpp"

#include "ssrbias/dds/entities.hpp"
#include "ssrbias/dds/replay.hpp"
#include "ssrbias/dds/service.hpp"
#include "ssrbias/io/config.hpp"
#include "ssrbias/io/csv_reader.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <string>

namespace ssrbias::apps {
namespace {

constexpr int kExitFailed = kExitInternal;  // the daemon did not answer: a run-time failure, not bad input

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }

void PrintError(const std::string& message) { std::fprintf(stderr, "ssrbias-replay: %s\n", message.c_str()); }

dds::ReplayDdsOptions OptionsOf(const ReplayArgs& args, const io::ServiceConfig& config, std::uint64_t* issues) {
  dds::ReplayDdsOptions options;
  options.config = config;
  options.plots = args.plots;
  options.tracks = args.tracks;
  options.asterix = args.asterix;
  options.adsb = args.adsb;
  options.geodetic_to_plane = MakeGeodeticToPlane(config);
  options.plane_to_geodetic = MakePlaneToGeodetic(config);
  options.summary = args.summary;
  options.estimates = args.estimates;
  options.corrected = args.corrected;
  options.speed = args.speed;
  options.batch = args.batch;
  options.batch_span_s = args.batch_span_s;
  options.on_issue = [issues](const io::LineIssue& issue) {
    if (++*issues <= 100) spdlog::warn("{}", issue.message);
    if (*issues == 100) spdlog::warn("further bad-line messages suppressed; the summary counts them all");
  };
  return options;
}

// One machine-readable line (tests and the benchmark read it).
void PrintResultLine(const dds::ReplayDdsResult& r) {
  std::printf(
      "dds-replay: stream %08x plots_published %llu tracks_published %llu adsb_published %llu plots_not_published %llu "
      "batches_published %llu "
      "corrected_expected %lld "
      "corrected_received %lld corrected_duplicates %lld blocks %lld estimates_missing %lld "
      "daemon_gaps %lld daemon_dropped %lld publish_s %.3f loop_s %.3f wall_s %.3f complete %d\n",
      r.stream, static_cast<unsigned long long>(r.plots_published),
      static_cast<unsigned long long>(r.tracks_published), static_cast<unsigned long long>(r.adsb_published),
      static_cast<unsigned long long>(r.plots_not_published),
      static_cast<unsigned long long>(r.batches_published),
      static_cast<long long>(r.corrected_expected),
      static_cast<long long>(r.corrected_received), static_cast<long long>(r.corrected_duplicates),
      static_cast<long long>(r.blocks_expected), static_cast<long long>(r.estimates_missing),
      static_cast<long long>(r.daemon_gaps), static_cast<long long>(r.daemon_dropped), r.publish_seconds,
      r.loop_seconds, r.wall_seconds, r.complete ? 1 : 0);
  std::fflush(stdout);
}

}  // namespace

int RunReplayDds(const ReplayArgs& args, const io::ServiceConfig& config) {
  // apps/replay.cpp made the program's logger: the dds layer logs through it.
  if (auto logger = spdlog::get("ssrbias-replay")) spdlog::set_default_logger(logger);
  dds::RouteFastDdsLogToSpdlog();
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);

  std::uint64_t issues = 0;
  dds::ReplayDdsResult r;
  try {
    r = dds::RunReplayOverDds(OptionsOf(args, config, &issues), &g_stop);
  } catch (const io::IoError& e) {
    PrintError(e.what());
    return kExitBadInput;
  } catch (const io::ConfigError& e) {
    PrintError(e.what());
    return kExitBadInput;
  } catch (const dds::DdsError& e) {
    PrintError(e.what());
    return kExitBadInput;
  } catch (const dds::NoDaemonError& e) {
    PrintError(e.what());
    return kExitFailed;
  }
  if (g_stop.load()) {
    PrintError("interrupted");
    return kExitFailed;
  }
  PrintResultLine(r);
  if (!r.complete) {
    PrintError("the daemon's outputs are incomplete: " + std::to_string(r.corrected_received) + "/" +
               std::to_string(r.corrected_expected) + " corrected plots, " +
               std::to_string(r.estimates_missing) + " block(s) missing, " + std::to_string(r.daemon_gaps) +
               " sample(s) lost on the way in, " + std::to_string(r.corrected_duplicates) + " duplicate(s)");
    return kExitFailed;
  }
  return kExitOk;
}

}  // namespace ssrbias::apps
