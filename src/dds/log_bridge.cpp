// spdlog level from the config and Fast DDS's log routed into spdlog, so the
// daemon has one log stream (journald when run by systemd), rate-limited like
// the service's own messages (log_rate_limiter.hpp).
#include "ssrbias/dds/entities.hpp"
#include "ssrbias/dds/log_rate_limiter.hpp"
#include "ssrbias/dds/service.hpp"

#include <fastdds/dds/log/Log.hpp>
#include <spdlog/spdlog.h>

#include <cstring>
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
    // DDS Security: Fast DDS 2.9 warns "No key material yet" for every local
    // endpoint that has no matched remote one yet, on every secure submessage
    // received (AESGCMGMAC_Transform::preprocess_secure_submsg): no refusal,
    // nothing lost — not counted as a denial.
    if (entry.message.find("No key material yet") != std::string::npos) {
      spdlog::debug("fastdds [{}] {}", category, entry.message);
      return;
    }
    if (entry.message.find("Buffer is being invalidated") != std::string::npos ||
        entry.message.find("Attempting to add Data to Full WriterCache") != std::string::npos) {
      spdlog::debug("fastdds [{}] {}", category, entry.message);
      return;
    }
    // DDS Security: the plugins report a refusal (a remote
    // endpoint its permissions do not allow, a failed handshake or message
    // check) only through this log, category SECURITY: count each one,
    // before the rate limiter.
    // A remote participant that authenticated but whose permissions do not
    // verify (signed by another CA, not its subject's) is refused here, not
    // through onParticipantAuthentication: count it as rejected too.
    if (std::strncmp(category, "SECURITY", 8) == 0 && entry.kind != flog::Log::Kind::Info) {
      CountSecurityDenial();
      if (entry.message.rfind("Error validating remote permissions", 0) == 0) CountRejectedParticipant();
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
  LogRateLimiter limiter_{10.0, 20};  // the service's own period (service_impl.hpp)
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
