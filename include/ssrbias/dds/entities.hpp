// Fast DDS entities of one process, created from the XML profile file and
// checked one by one (Fast DDS examples): any failure throws DdsError, which
// main() reports as one line and exit code 2. Destruction deletes every
// contained entity before the participant.
#pragma once

#include "ssrbias/io/config.hpp"

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

namespace ssrbias::dds {

namespace fdds = eprosima::fastdds::dds;

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ParticipantOptions {
  int domain_id = 0;
  std::string profiles_file;        ///< XML profiles; empty = Fast DDS defaults (not for tests)
  std::string participant_profile;  ///< participant profile in that file
  std::string name;                 ///< participant name shown by discovery tools
  /// Hot standby (dds.ownership_strength, dds.liveliness_lease_s): > 0 makes
  /// the service's outputs EXCLUSIVE-ownership writers of this strength with
  /// an AUTOMATIC liveliness lease, and the readers of those outputs
  /// EXCLUSIVE (ownership kinds must match for a reader to match a writer).
  int ownership_strength = 0;
  double liveliness_lease_s = 0.5;
  /// dds.security, paths resolved. enabled: the files are checked
  /// (ops::CheckSecurityFiles) and the participant is created with the
  /// builtin PKI-DH, Access-Permissions and AES-GCM-GMAC plugins.
  io::DdsSecurityConfig security;
};

/// Process-wide DDS Security counters (every secured participant of the
/// process): remote participants authenticated and rejected (Fast DDS's
/// onParticipantAuthentication), and refusals the security plugins logged
/// (a remote reader or writer that its permissions do not allow, a failed
/// handshake, a message that does not decrypt or verify: category SECURITY
/// of Fast DDS's log, counted by RouteFastDdsLogToSpdlog's consumer).
struct SecurityCounts {
  std::int64_t participants_authenticated = 0;
  std::int64_t participants_rejected = 0;
  std::int64_t denied = 0;
};
SecurityCounts SecurityCountsNow();
/// The log consumer's hooks (log_bridge.cpp).
void CountSecurityDenial();
void CountRejectedParticipant();

/// The participant options of a service config (profiles file resolved
/// against the config's directory).
ParticipantOptions ParticipantOptionsFrom(const io::ServiceConfig& config, std::string name);

class Participant {
 public:
  /// Loads the profiles file and creates the participant, one publisher and
  /// one subscriber. Throws DdsError.
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// The topic `name` of type T (a fastddsgen PubSubType), registering the
  /// type on first use. Throws DdsError.
  template <class PubSubType>
  fdds::Topic* Topic(const std::string& name) {
    return TopicImpl(name, [] () -> fdds::TopicDataType* { return new PubSubType(); });
  }

  /// A DataWriter / DataReader from a QoS profile of the file. Throws DdsError
  /// naming the topic and profile.
  fdds::DataWriter* CreateWriter(fdds::Topic* topic, const std::string& profile,
                                 fdds::DataWriterListener* listener = nullptr,
                                 const fdds::StatusMask& mask = fdds::StatusMask::all());
  fdds::DataReader* CreateReader(fdds::Topic* topic, const std::string& profile,
                                 fdds::DataReaderListener* listener = nullptr,
                                 const fdds::StatusMask& mask = fdds::StatusMask::all());

  /// A writer / reader of one of the service's outputs (corrected plots,
  /// estimates, status): as CreateWriter/CreateReader, with the ownership
  /// and liveliness of ParticipantOptions applied over the profile.
  fdds::DataWriter* CreateOutputWriter(fdds::Topic* topic, const std::string& profile,
                                       fdds::DataWriterListener* listener = nullptr,
                                       const fdds::StatusMask& mask = fdds::StatusMask::all());
  fdds::DataReader* CreateOutputReader(fdds::Topic* topic, const std::string& profile,
                                       fdds::DataReaderListener* listener = nullptr,
                                       const fdds::StatusMask& mask = fdds::StatusMask::all());

  /// Deletes every reader and writer (and so detaches their listeners). Call
  /// before destroying listener objects that outlive nothing else.
  void DeleteEndpoints();

  [[nodiscard]] fdds::DomainParticipant* get() const { return participant_; }

 private:
  fdds::Topic* TopicImpl(const std::string& name, fdds::TopicDataType* (*make)());
  fdds::DataWriter* MakeWriter(fdds::Topic* topic, const std::string& profile, fdds::DataWriterListener* listener,
                               const fdds::StatusMask& mask, bool output);
  fdds::DataReader* MakeReader(fdds::Topic* topic, const std::string& profile, fdds::DataReaderListener* listener,
                               const fdds::StatusMask& mask, bool output);

  class SecurityListener;

  int ownership_strength_ = 0;
  double liveliness_lease_s_ = 0.5;
  bool secured_ = false;

  std::unique_ptr<SecurityListener> security_listener_;  ///< outlives participant_ (declared first)
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, fdds::Topic*> topics_;
};

/// Outcome of WriteReliable.
struct WriteResult {
  bool ok = false;
  int retries = 0;  ///< write() calls that returned false before success
};

/// write() that never loses a sample silently: a RELIABLE KEEP_ALL writer
/// returns false when its history is full (readers behind) after
/// max_blocking_time; retry after a short sleep until it succeeds, `stop`
/// becomes true, or `give_up` elapses (zero = never). Never call it from a
/// listener (it may block the DDS thread that would drain the history).
WriteResult WriteReliable(fdds::DataWriter* writer, void* sample, const std::atomic<bool>* stop,
                          std::chrono::milliseconds give_up = std::chrono::milliseconds{0});

/// Waits until `writer` has at least `count` matched readers (or timeout).
bool WaitForReaders(fdds::DataWriter* writer, int count, std::chrono::milliseconds timeout,
                    const std::atomic<bool>* stop = nullptr);
/// Waits until `reader` has at least `count` matched writers (or timeout).
bool WaitForWriters(fdds::DataReader* reader, int count, std::chrono::milliseconds timeout,
                    const std::atomic<bool>* stop = nullptr);

}  // namespace ssrbias::dds
