// Command line of ssrbias-replay as a plain struct (docs/design.md "Command lines"):
//   ssrbias-replay --config C.yaml --plots P.csv [--tracks T.csv]
//                  [--summary S.json] [--estimates E.csv] [--corrected X.csv]
//                  [--asterix-out FILE [--asterix-source SAC/SIC]]
//                  [--dds [--speed F] [--batch N] [--batch-span S]] [--log-level L] [--quiet] [--help] [--version]
// parsed with CLI11 (apps/replay.cpp, apps/cli.hpp).
#pragma once

#include "ssrbias/io/config.hpp"

#include <string>

namespace ssrbias::apps {

struct ReplayArgs {
  std::string config;     ///< --config (required)
  std::string plots;      ///< --plots (required unless --asterix)
  std::string asterix;    ///< --asterix: a recording instead of --plots/--tracks
  std::string tracks;     ///< --tracks ("" = none)
  std::string adsb;       ///< --adsb: ADS-B reports, an absolute reference ("" = none)
  std::string summary;    ///< --summary ("" = not written)
  std::string estimates;  ///< --estimates
  std::string corrected;  ///< --corrected
  std::string asterix_out;     ///< --asterix-out: corrected CAT048 + CAT063 per radar per block
  std::string asterix_source = "0/0";  ///< --asterix-source: I063/010 of that output
  std::string log_level;  ///< --log-level ("" = the config's logging.level)
  bool quiet = false;     ///< --quiet: errors only, no progress bar
  bool dds = false;       ///< --dds: publish the file onto DDS instead of running offline
  double speed = 1.0;     ///< --speed: F× real time with --dds (0 = as fast as possible)
  int batch = 256;        ///< --batch: plots per PlotBatch with --dds (0 = one Plot sample each)
  double batch_span_s = -1.0;  ///< --batch-span: data-time span of a batch with --dds (< 0: the default)
};

/// The --dds mode, implemented in apps/replay_dds.cpp when the build has DDS
/// (SSRBIAS_HAVE_DDS), with the config apps/replay.cpp loaded. Returns the
/// process exit code (0; 2 on bad input; 1 when the daemon did not answer).
int RunReplayDds(const ReplayArgs& args, const io::ServiceConfig& config);

}  // namespace ssrbias::apps
