// systemd integration of ssrbiasd: readiness, status and watchdog
// notifications (sd_notify, Type=notify units) and journald priorities.
// Outside systemd (no NOTIFY_SOCKET, no JOURNAL_STREAM) every call is a no-op
// and the log is plain text: the daemon runs the same from a terminal.
#pragma once

#include "ssrbias/ops/metrics.hpp"

#include <spdlog/formatter.h>

#include <chrono>
#include <memory>
#include <string>

namespace ssrbias::ops {

class SystemdNotifier {
 public:
  /// Reads the watchdog interval the unit asked for (WatchdogSec=, via
  /// WATCHDOG_USEC/WATCHDOG_PID); status_period_s: how often STATUS= is
  /// refreshed from the metrics.
  SystemdNotifier(const Metrics& metrics, double status_period_s);

  /// Before the processing loop starts (the DDS entities exist): READY=1,
  /// with a first STATUS=, goes out on the loop's first Tick, so that
  /// "started" means processing and /health already sees the loop alive.
  void Ready();
  /// STOPPING=1 (SIGTERM received).
  void Stopping();

  /// From the processing loop, every iteration (≥ 10 Hz). Pings the watchdog
  /// (WATCHDOG=1, at most every half interval) only while the loop keeps up:
  /// `backlog`, how long the oldest sample of this iteration waited in the
  /// input queue, is below half the watchdog interval. A loop that hangs (a
  /// block solve, a write, a lock) or crawls stops the pings and systemd
  /// restarts the service. Missing inputs are not the watchdog's business
  /// (a restart would not bring them back): /health reports them.
  void Tick(Clock::time_point now, Clock::duration backlog);

  [[nodiscard]] bool under_systemd() const { return notify_; }
  [[nodiscard]] Clock::duration watchdog_interval() const { return watchdog_; }
  [[nodiscard]] std::int64_t pings() const { return pings_; }

 private:
  const Metrics& metrics_;
  bool notify_ = false;
  Clock::duration watchdog_{};  ///< zero: no watchdog
  Clock::duration status_period_{};
  Clock::time_point last_ping_{};
  Clock::time_point last_status_{};
  std::int64_t pings_ = 0;
  bool ready_pending_ = false;
};

/// True when stderr is the journal's stream: JOURNAL_STREAM ("dev:inode")
/// names the device and inode of fd 2 (systemd.exec(5)); a child that
/// inherited the variable but not the stream gets false.
bool StderrIsJournal();

/// The daemon's log format: under journald "<N>level: message" with N the
/// syslog priority of the level (journald parses the prefix, SyslogLevelPrefix=
/// is on by default) and no time stamp (the journal stamps each line);
/// elsewhere "2026-01-01 12:00:00.000 <name> level: message".
std::unique_ptr<spdlog::formatter> DaemonLogFormatter(bool journal);

/// Syslog priority of an spdlog level (trace/debug 7, info 6, warn 4, error 3, critical 2).
int SyslogPriority(int spdlog_level);

}  // namespace ssrbias::ops
