// sd_notify and journald priorities (systemd.hpp).
#include "ssrbias/ops/systemd.hpp"

#include <spdlog/pattern_formatter.h>
#include <systemd/sd-daemon.h>
#include <sys/stat.h>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>

namespace ssrbias::ops {
namespace {

// %* → "<N>" with N the syslog priority of the message's level.
class PriorityFlag final : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& msg, const std::tm&, spdlog::memory_buf_t& dest) override {
    char buf[8];
    const int n = std::snprintf(buf, sizeof buf, "<%d>", SyslogPriority(static_cast<int>(msg.level)));
    dest.append(buf, buf + n);
  }
  [[nodiscard]] std::unique_ptr<custom_flag_formatter> clone() const override {
    return std::make_unique<PriorityFlag>();
  }
};

}  // namespace

int SyslogPriority(int level) {
  switch (static_cast<spdlog::level::level_enum>(level)) {
    case spdlog::level::trace:
    case spdlog::level::debug:
      return 7;  // LOG_DEBUG
    case spdlog::level::info:
      return 6;  // LOG_INFO
    case spdlog::level::warn:
      return 4;  // LOG_WARNING
    case spdlog::level::err:
      return 3;  // LOG_ERR
    case spdlog::level::critical:
      return 2;  // LOG_CRIT
    default:
      return 6;
  }
}

bool StderrIsJournal() {
  const char* js = std::getenv("JOURNAL_STREAM");
  if (js == nullptr) return false;
  std::uintmax_t dev = 0;
  std::uintmax_t ino = 0;
  if (std::sscanf(js, "%" SCNuMAX ":%" SCNuMAX, &dev, &ino) != 2) return false;
  struct stat st {};
  if (fstat(2, &st) != 0) return false;
  return static_cast<std::uintmax_t>(st.st_dev) == dev && static_cast<std::uintmax_t>(st.st_ino) == ino;
}

std::unique_ptr<spdlog::formatter> DaemonLogFormatter(bool journal) {
  auto f = std::make_unique<spdlog::pattern_formatter>();
  if (journal) {
    f->add_flag<PriorityFlag>('*').set_pattern("%*%l: %v");
  } else {
    f->set_pattern("%Y-%m-%d %H:%M:%S.%e %n %l: %v");
  }
  return f;
}

SystemdNotifier::SystemdNotifier(const Metrics& metrics, double status_period_s) : metrics_(metrics) {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  notify_ = socket != nullptr && socket[0] != '\0';
  std::uint64_t usec = 0;
  // unset_environment 0: the Fast DDS threads do not exec, nothing to hide.
  if (sd_watchdog_enabled(0, &usec) > 0 && usec > 0) watchdog_ = std::chrono::microseconds{usec};
  status_period_ = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::max(1.0, status_period_s)));
}

void SystemdNotifier::Ready() { ready_pending_ = notify_; }

void SystemdNotifier::Stopping() {
  if (notify_) sd_notify(0, "STOPPING=1\nSTATUS=stopping");
}

void SystemdNotifier::Tick(Clock::time_point now, Clock::duration backlog) {
  if (!notify_) return;
  if (ready_pending_) {
    const std::string msg = "READY=1\nSTATUS=running: " + metrics_.StatusLine();
    sd_notify(0, msg.c_str());
    last_status_ = now;
    ready_pending_ = false;
  }
  if (watchdog_ > Clock::duration::zero() && now - last_ping_ >= watchdog_ / 2 && backlog < watchdog_ / 2) {
    sd_notify(0, "WATCHDOG=1");
    last_ping_ = now;
    ++pings_;
  }
  if (now - last_status_ >= status_period_) {
    const std::string msg = "STATUS=" + metrics_.StatusLine();
    sd_notify(0, msg.c_str());
    last_status_ = now;
  }
}

}  // namespace ssrbias::ops
