// spdlog level from the config and Fast DDS's log routed into spdlog, so the
// daemon has one log stream (journald when run by systemd), rate-limited like
// the service's own messages (log_rate_limiter.hpp).
#include "ssrbias/dds/log_rate_limiter.hpp"
#include "ssrbias/dds/service.hpp"

#include <fastdds/dds/log/Log.hpp>
#include <spdlog/spdlog.h>

#include <memory>
#include <mutex>

namespace ssrbias::dds {
namespace {

namespace flog = eprosima::fastdds::dds;

class SpdlogConsumer final : public flog::LogConsumer {
 public:
  void Consume(const flog::Log::Entry& entry) override {
    const char* category = entry.context.category != nullptr ? entry.context.category : "";
    // Fast DDS 2.x logs this whenever it recycles a shared-memory buffer, also
    // when nothing is lost (eProsima/Fast-DDS#6206): noise at warning level.
    // Lost samples would show in our own counters (gaps, missing outputs).
    // Likewise a KEEP_ALL writer whose history is full: write() returns false
    // and our caller retries and counts it (WriteReliable).
    if (entry.message.find("Buffer is being invalidated") != std::string::npos ||
        entry.message.find("Attempting to add Data to Full WriterCache") != std::string::npos) {
      spdlog::debug("fastdds [{}] {}", category, entry.message);
      return;
    }
    std::int64_t suppressed = 0;
    {
      // Fast DDS calls consumers from its one logging thread; the lock is
      // for safety only and never contended.
      std::lock_guard<std::mutex> lock(mutex_);
      if (!limiter_.Allow(category, entry.message, LogRateLimiter::Clock::now(), &suppressed)) return;
    }
    switch (entry.kind) {
      case flog::Log::Kind::Error:
        spdlog::error("fastdds [{}] {} ({} similar suppressed)", category, entry.message, suppressed);
        break;
      case flog::Log::Kind::Warning:
        spdlog::warn("fastdds [{}] {} ({} similar suppressed)", category, entry.message, suppressed);
        break;
      default:
        spdlog::debug("fastdds [{}] {} ({} similar suppressed)", category, entry.message, suppressed);
        break;
    }
  }

 private:
  std::mutex mutex_;
  LogRateLimiter limiter_{10.0, 20};  // the service's own period (service.cpp RateLimiter)
};

}  // namespace

void SetLogLevel(const std::string& level) {
  spdlog::set_level(spdlog::level::from_str(level));
}

void RouteFastDdsLogToSpdlog() {
  flog::Log::ClearConsumers();
  flog::Log::RegisterConsumer(std::make_unique<SpdlogConsumer>());
  flog::Log::SetVerbosity(flog::Log::Kind::Warning);
}

}  // namespace ssrbias::dds
