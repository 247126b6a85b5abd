// ssrbias-asterix-bridge: live ASTERIX over UDP in, the service's DDS topics
// out — and, optionally, the service's outputs back out as ASTERIX.
//
//  in:  UDP datagrams (one or more endpoints: per-radar ports or one shared
//       port, unicast or a multicast group; io/udp.hpp) → data blocks decoded
//       by the io decoder (asterix.hpp) → A/B duplicates dropped, time of day
//       unwrapped (asterix_reader.hpp) → io::AsterixFeed::Take: CAT048 plots
//       of configured SAC/SIC → one PlotBatch per data block and radar on
//       `ssr/plot_batches/<radar>` (batch > 0, the default; or one Plot per
//       plot on `ssr/plots/<radar>`), CAT062 tracks →
//       `tracker/tracks`, CAT021 ADS-B reports → `ssr/adsb` (AdsbReport,
//       geodetic: dds.adsb_topic), as live samples (stream 0: the daemon processes
//       them in arrival order). The azimuth travels as the decoded degrees, so
//       the daemon's deg → rad gives the offline --asterix run's bits.
//  out (optional): `tracker/corrected_plot_batches` (batch > 0; else
//       `tracker/corrected_plots`) → CAT048, the input record with
//       I048/040 replaced (the bridge keeps the last `remember_records`
//       input records, keyed by radar, time, range and azimuth); a corrected
//       plot whose input is no longer remembered is encoded fully. Each
//       `ssr/bias/<radar>` sample → one CAT063 (asterix_out.hpp). Sent as UDP
//       datagrams of whole data blocks.
//  pass-through (with a corrected output): every data block of a category
//       other than CAT048 (CAT034, CAT021, CAT062, CAT001/002, CAT008, ...)
//       goes to the corrected output whole and byte-identical, whatever port
//       it came on (one output for all input ports); it and each CAT048
//       record forwarded unchanged wait until the corrected plots of the
//       plots received before it have gone out (at most pass_hold_s), so
//       north markers keep their place among the plots. A block
//       byte-identical to one seen within duplicate_window_s is an A/B
//       duplicate: dropped once.
// A malformed datagram (any decoder error) is counted and its bad part
// skipped; the rest of the datagram and the stream go on.
//
// No Fast DDS header here: apps/bridge.cpp needs none.
#pragma once

#include "ssrbias/io/asterix.hpp"
#include "ssrbias/io/config.hpp"
#include "ssrbias/io/udp.hpp"

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ssrbias::dds {

struct BridgeOptions {
  io::ServiceConfig config;
  std::vector<io::UdpEndpoint> listen;     ///< at least one
  std::string multicast_interface = "0.0.0.0";
  io::UdpEndpoint corrected_to;            ///< port 0 = corrected plots not sent
  io::UdpEndpoint status_to;               ///< port 0 = CAT063 not sent
  int multicast_ttl = 1;
  io::asterix::DataSource system{};        ///< I063/010 of the CAT063 sent
  double duplicate_window_s = 1.0;         ///< A/B duplicates (0 = keep all)
  std::size_t remember_records = 65536;    ///< input records kept for the corrected output
  /// What leaves unchanged (a data block of another category than CAT048, a
  /// CAT048 record that is no plot) waits for the corrected plots of the
  /// plots before it at most this long (the daemon's round trip).
  double pass_hold_s = 1.0;
  double wait_for_daemon_s = 0.0;          ///< at start: wait this long for ssrbiasd's endpoints (0 = don't)
  double stats_period_s = 10.0;            ///< a counters line in the log (0 = never)
  /// Plots per PlotBatch (1..256): the plots of one data block and radar go
  /// out as one sample (a block with more is split). 0 = one Plot sample per
  /// plot on ssr/plots/<radar> and the corrected plots read from
  /// tracker/corrected_plots.
  int batch = 256;
};

struct BridgeStats {
  std::uint64_t datagrams = 0;
  std::uint64_t bytes = 0;
  std::uint64_t datagrams_malformed = 0;  ///< datagrams in which the decoder skipped something
  std::uint64_t datagrams_truncated = 0;  ///< longer than 65535 bytes (cut)
  std::uint64_t decode_errors = 0;        ///< DecodeStats::total_errors()
  std::uint64_t records = 0;
  std::uint64_t duplicates = 0;
  std::uint64_t plots_published = 0;
  std::uint64_t batches_published = 0;     ///< PlotBatch samples (batch > 0)
  std::uint64_t tracks_published = 0;
  std::uint64_t adsb_published = 0;         ///< CAT021 → ssr/adsb
  std::uint64_t records_not_published = 0;  ///< no plot/track (AsterixSkip), other categories, SIM/TST
  std::uint64_t records_forwarded = 0;      ///< of those, CAT048 sent to the corrected output unchanged
  std::uint64_t publish_failures = 0;
  std::uint64_t corrected_in = 0;
  std::uint64_t corrected_sent = 0;         ///< CAT048 records sent
  std::uint64_t corrected_without_input = 0;  ///< input record forgotten: encoded fully
  std::uint64_t estimates_in = 0;
  std::uint64_t status_sent = 0;            ///< CAT063 records sent
  std::uint64_t datagrams_sent = 0;
  std::uint64_t send_failures = 0;
  std::uint64_t unencodable = 0;
  std::uint64_t duplicate_blocks = 0;       ///< whole blocks dropped as A/B duplicates (byte-identical)
  std::uint64_t blocks_passed = 0;          ///< data blocks of other categories sent whole
  std::uint64_t held_timeouts = 0;          ///< ... or CAT048 forwarded, released by pass_hold_s, not by their plots
  std::array<std::uint64_t, 256> passed_by_category{};  ///< ... per category (OutputStats')
};

/// A DDS entity could not be created (DdsError, without its Fast DDS header).
class BridgeSetupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs until `stop` becomes true. Throws BridgeSetupError (entities), io::IoError
/// (sockets), io::ConfigError. `on_stats` (may be empty) gets the counters
/// every stats_period_s and once at the end.
BridgeStats RunBridge(const BridgeOptions& options, const std::atomic<bool>* stop,
                      const std::function<void(const BridgeStats&)>& on_stats = {});

}  // namespace ssrbias::dds
