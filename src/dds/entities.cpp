// Fast DDS entities from XML profiles, every creation checked.
#include "ssrbias/dds/entities.hpp"

#include "ssrbias/dds/log_rate_limiter.hpp"
#include "ssrbias/ops/security.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/attributes/PropertyPolicy.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <mutex>

#include <filesystem>
#include <system_error>
#include <thread>

namespace ssrbias::dds {

using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

ParticipantOptions ParticipantOptionsFrom(const io::ServiceConfig& config, std::string name) {
  ParticipantOptions o;
  o.domain_id = config.dds.domain_id;
  o.profiles_file = io::ResolveDdsProfilesFile(config);
  o.participant_profile = config.dds.participant_profile;
  o.name = std::move(name);
  o.ownership_strength = config.dds.ownership_strength;
  o.liveliness_lease_s = config.dds.liveliness_lease_s;
  if (config.dds.security.enabled) o.security = io::ResolveSecurityFiles(config);
  return o;
}

namespace {
std::atomic<std::int64_t> g_authenticated{0};
std::atomic<std::int64_t> g_rejected{0};
std::atomic<std::int64_t> g_denied{0};
}  // namespace

SecurityCounts SecurityCountsNow() {
  SecurityCounts c;
  c.participants_authenticated = g_authenticated.load(std::memory_order_relaxed);
  c.participants_rejected = g_rejected.load(std::memory_order_relaxed);
  c.denied = g_denied.load(std::memory_order_relaxed);
  return c;
}

void CountSecurityDenial() { g_denied.fetch_add(1, std::memory_order_relaxed); }
void CountRejectedParticipant() { g_rejected.fetch_add(1, std::memory_order_relaxed); }

// Authentication outcomes of remote participants (Fast DDS calls it from its
// discovery thread). A rejected one is logged, rate-limited (a flood of rogue
// participants must not flood the journal): its GUID prefix is all a failed
// handshake tells (no certificate subject was validated).
class Participant::SecurityListener final : public fdds::DomainParticipantListener {
 public:
  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using Info = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo;
    if (info.status == Info::AUTHORIZED_PARTICIPANT) {
      g_authenticated.fetch_add(1, std::memory_order_relaxed);
      spdlog::debug("dds.security: participant {} authenticated", Guid(info.guid));
    } else {
      g_rejected.fetch_add(1, std::memory_order_relaxed);
      std::int64_t suppressed = 0;
      bool allow = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        allow = limiter_.Allow("dds.security", "participant rejected", LogRateLimiter::Clock::now(), &suppressed);
      }
      if (allow) {
        spdlog::warn("dds.security: participant {} rejected (authentication or permissions failed) "
                     "({} similar suppressed)", Guid(info.guid), suppressed);
      }
    }
  }

 private:
  std::mutex mutex_;
  LogRateLimiter limiter_{10.0, 20};

  static std::string Guid(const eprosima::fastrtps::rtps::GUID_t& g) {
    std::string s;
    char b[4];
    for (const auto o : g.guidPrefix.value) {
      std::snprintf(b, sizeof b, "%02x", static_cast<unsigned>(o));
      s += b;
    }
    return s;
  }
};

namespace {
std::string FileUri(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(path, ec);
  return "file://" + (ec ? path : abs.lexically_normal().string());
}

// DDS Security 1.1 through Fast DDS's PropertyPolicy (Fast DDS docs,
// "Security"): the builtin plugins, each file as a file:// URI.
void ApplySecurity(const io::DdsSecurityConfig& s, fdds::DomainParticipantQos* qos) {
  auto& props = qos->properties().properties();
  const auto set = [&props](const char* name, std::string value) {
    props.emplace_back(name, std::move(value));
  };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", FileUri(s.identity_ca));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", FileUri(s.certificate));
  set("dds.sec.auth.builtin.PKI-DH.private_key", FileUri(s.private_key));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", FileUri(s.permissions_ca));
  set("dds.sec.access.builtin.Access-Permissions.governance", FileUri(s.governance));
  set("dds.sec.access.builtin.Access-Permissions.permissions", FileUri(s.permissions));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}
}  // namespace

namespace {
eprosima::fastrtps::Duration_t Seconds(double s) {
  const auto sec = static_cast<std::int32_t>(s);
  return {sec, static_cast<std::uint32_t>((s - sec) * 1e9)};
}
}  // namespace

Participant::Participant(const ParticipantOptions& options)
    : ownership_strength_(options.ownership_strength),
      liveliness_lease_s_(options.liveliness_lease_s),
      secured_(options.security.enabled) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (options.profiles_file.empty()) {
    throw DdsError("dds.profiles_file is empty: a QoS profile file is required");
  }
  std::error_code ec;
  const std::filesystem::path file = std::filesystem::canonical(options.profiles_file, ec);
  if (ec) {
    throw DdsError("dds.profiles_file \"" + options.profiles_file + "\": " + ec.message());
  }
  // The same file may already be loaded (FASTRTPS_DEFAULT_PROFILES_FILE, or a
  // second participant of this process): Fast DDS skips a file it knows by
  // name, hence the canonical path.
  if (factory->load_XML_profiles_file(file.string()) != ReturnCode::RETCODE_OK) {
    throw DdsError("dds.profiles_file \"" + file.string() + "\": not a valid Fast DDS XML profile file");
  }
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options.participant_profile, qos) !=
      ReturnCode::RETCODE_OK) {
    throw DdsError("dds.participant_profile \"" + options.participant_profile +
                   "\": no such participant profile in " + file.string());
  }
  if (!options.name.empty()) qos.name(options.name);
  if (options.ownership_strength > 0) {
    // Hot standby: a killed daemon must lose ownership of its outputs within
    // dds.liveliness_lease_s. Fast DDS 2.9 notices a dead remote writer only
    // when its participant's lease expires (eProsima/Fast-DDS#4373: the
    // writer liveliness lease alone does not end ownership), so the
    // participant announces the same lease, asserted three times in it.
    auto& discovery = qos.wire_protocol().builtin.discovery_config;
    discovery.leaseDuration = Seconds(options.liveliness_lease_s);
    discovery.leaseDuration_announcementperiod = Seconds(options.liveliness_lease_s / 3.0);
  }
  if (options.domain_id < 0 || options.domain_id > 232) {
    throw DdsError("dds.domain_id " + std::to_string(options.domain_id) + ": must be in [0, 232]");
  }
  if (options.security.enabled) {
    // Checked here, before Fast DDS sees them: a bad file is one line naming
    // it and the reason, not "cannot create the DDS participant".
    try {
      ops::CheckSecurityFiles(options.security);
    } catch (const ops::SecurityError& e) {
      throw DdsError(e.what());
    }
    ApplySecurity(options.security, &qos);
    security_listener_ = std::make_unique<SecurityListener>();
  }
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(options.domain_id), qos,
                                             security_listener_.get(), fdds::StatusMask::none());
  if (participant_ == nullptr) {
    throw DdsError("cannot create the DDS participant (domain " + std::to_string(options.domain_id) +
                   ", profile \"" + options.participant_profile + "\" of " + file.string() +
                   (options.security.enabled ? ", dds.security on: see the Fast DDS error above" : "") + ")");
  }
  if (options.security.enabled) {
    spdlog::info("dds.security: participant \"{}\" as {} (DDS Security: PKI-DH, Access-Permissions, AES-GCM-GMAC)",
                 options.name, ops::CertificateSubject(options.security.certificate));
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    participant_ = nullptr;
    throw DdsError("cannot create the DDS publisher/subscriber");
  }
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

void Participant::DeleteEndpoints() {
  if (publisher_ != nullptr) publisher_->delete_contained_entities();
  if (subscriber_ != nullptr) subscriber_->delete_contained_entities();
}

fdds::Topic* Participant::TopicImpl(const std::string& name, fdds::TopicDataType* (*make)()) {
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  fdds::TypeSupport type(make());
  const std::string type_name = type.get_type_name();
  // Registering a type twice is fine (same name, same type): RETCODE_OK.
  if (type.register_type(participant_) != ReturnCode::RETCODE_OK) {
    throw DdsError("cannot register DDS type " + type_name);
  }
  fdds::Topic* topic = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw DdsError("cannot create DDS topic \"" + name + "\" of type " + type_name);
  }
  topics_.emplace(name, topic);
  return topic;
}

fdds::DataWriter* Participant::CreateWriter(fdds::Topic* topic, const std::string& profile,
                                            fdds::DataWriterListener* listener, const fdds::StatusMask& mask) {
  return MakeWriter(topic, profile, listener, mask, false);
}
fdds::DataWriter* Participant::CreateOutputWriter(fdds::Topic* topic, const std::string& profile,
                                                  fdds::DataWriterListener* listener, const fdds::StatusMask& mask) {
  return MakeWriter(topic, profile, listener, mask, true);
}
fdds::DataReader* Participant::CreateReader(fdds::Topic* topic, const std::string& profile,
                                            fdds::DataReaderListener* listener, const fdds::StatusMask& mask) {
  return MakeReader(topic, profile, listener, mask, false);
}
fdds::DataReader* Participant::CreateOutputReader(fdds::Topic* topic, const std::string& profile,
                                                  fdds::DataReaderListener* listener, const fdds::StatusMask& mask) {
  return MakeReader(topic, profile, listener, mask, true);
}

fdds::DataWriter* Participant::MakeWriter(fdds::Topic* topic, const std::string& profile,
                                          fdds::DataWriterListener* listener, const fdds::StatusMask& mask,
                                          bool output) {
  fdds::DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode::RETCODE_OK) {
    throw DdsError("no data_writer profile \"" + profile + "\" in the DDS profile file (topic \"" +
                   topic->get_name() + "\")");
  }
  if (output && ownership_strength_ > 0) {
    // docs/design.md "Redundancy": the tracker reads the strongest live daemon. The
    // lease bounds the failover: a writer that stops asserting (its process
    // died) loses ownership after it; assertions three times per lease.
    qos.ownership().kind = fdds::EXCLUSIVE_OWNERSHIP_QOS;
    qos.ownership_strength().value = static_cast<std::uint32_t>(ownership_strength_);
    qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = Seconds(liveliness_lease_s_);
    qos.liveliness().announcement_period = Seconds(liveliness_lease_s_ / 3.0);
  }
  fdds::DataWriter* writer = publisher_->create_datawriter(topic, qos, listener, mask);
  if (writer == nullptr) {
    throw DdsError("cannot create the DDS writer of \"" + topic->get_name() + "\" (profile \"" + profile +
                   (secured_ ? "\"; dds.security on: are its permissions allowed to publish it?)" : "\")"));
  }
  return writer;
}

fdds::DataReader* Participant::MakeReader(fdds::Topic* topic, const std::string& profile,
                                          fdds::DataReaderListener* listener, const fdds::StatusMask& mask,
                                          bool output) {
  fdds::DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode::RETCODE_OK) {
    throw DdsError("no data_reader profile \"" + profile + "\" in the DDS profile file (topic \"" +
                   topic->get_name() + "\")");
  }
  if (output && ownership_strength_ > 0) {
    // The reader monitors each writer's liveliness with its own requested
    // lease (≥ the writer's offered one): the same lease, so the owner's
    // death is seen within it and ownership passes to the standby.
    qos.ownership().kind = fdds::EXCLUSIVE_OWNERSHIP_QOS;
    qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = Seconds(liveliness_lease_s_);
  }
  fdds::DataReader* reader = subscriber_->create_datareader(topic, qos, listener, mask);
  if (reader == nullptr) {
    throw DdsError("cannot create the DDS reader of \"" + topic->get_name() + "\" (profile \"" + profile +
                   (secured_ ? "\"; dds.security on: are its permissions allowed to subscribe it?)" : "\")"));
  }
  return reader;
}

WriteResult WriteReliable(fdds::DataWriter* writer, void* sample, const std::atomic<bool>* stop,
                          std::chrono::milliseconds give_up) {
  WriteResult result;
  const auto start = std::chrono::steady_clock::now();
  while (true) {
    if (writer->write(sample)) {
      result.ok = true;
      return result;
    }
    ++result.retries;
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) return result;
    if (give_up.count() > 0 && std::chrono::steady_clock::now() - start > give_up) return result;
    std::this_thread::sleep_for(std::chrono::microseconds{200});
  }
}

namespace {
template <class Entity, class Status, class Get>
bool WaitFor(Entity* entity, int count, std::chrono::milliseconds timeout,
             const std::atomic<bool>* stop, Get get) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    Status status;
    if (get(entity, status) == ReturnCode::RETCODE_OK && status.current_count >= count) return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    if (stop != nullptr && stop->load()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds{10});
  }
}
}  // namespace

bool WaitForReaders(fdds::DataWriter* writer, int count, std::chrono::milliseconds timeout,
                    const std::atomic<bool>* stop) {
  return WaitFor<fdds::DataWriter, fdds::PublicationMatchedStatus>(
      writer, count, timeout, stop,
      [](fdds::DataWriter* w, fdds::PublicationMatchedStatus& s) { return w->get_publication_matched_status(s); });
}

bool WaitForWriters(fdds::DataReader* reader, int count, std::chrono::milliseconds timeout,
                    const std::atomic<bool>* stop) {
  return WaitFor<fdds::DataReader, fdds::SubscriptionMatchedStatus>(
      reader, count, timeout, stop,
      [](fdds::DataReader* r, fdds::SubscriptionMatchedStatus& s) { return r->get_subscription_matched_status(s); });
}

}  // namespace ssrbias::dds
