#pragma once
// One DDS participant with its publisher and subscriber, RAII: the constructor throws, the destructor deletes
// every entity it made. Topic names and QoS are those of docs/interface.md.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace swirl::wire {

namespace dds = eprosima::fastdds::dds;

/// Topic names (docs/interface.md).
inline const char* const kAnnounceTopic = "swirl/announce";
inline const char* const kCommandTopic = "swirl/command";
inline const char* const kWorldStateTopic = "swirl/world_state";
inline std::string admissionTopic(int id) { return "swirl/admission/" + std::to_string(id); }
/// The answers kept per id on swirl/admission/<id> (keyed by the id): several processes that announce one id at
/// once are each answered, and one answer must not replace another's before it is delivered.
inline constexpr int kAdmissionDepth = 8;
inline std::string sensingTopic(int id) { return "swirl/sensing/" + std::to_string(id); }
/// In a scene with robots or shapes every agent's sensing and commands go here instead, as RobotSensingSample and
/// RobotCommandSample: the single-integrator messages stay as they are.
inline const char* const kRobotCommandTopic = "swirl/robot_command";
inline std::string robotSensingTopic(int id) { return "swirl/robot_sensing/" + std::to_string(id); }
/// A scene's sensing topic for agent `id`, and its command topic: the robot wire's with `robots`.
inline std::string sensingTopic(int id, bool robots) { return robots ? robotSensingTopic(id) : sensingTopic(id); }
inline const char* commandTopic(bool robots) { return robots ? kRobotCommandTopic : kCommandTopic; }
/// The reason the world gives with an admission in a scene with robots or shapes: an agent that is not on the robot wire
/// learns from it that it was started with another scenario, or none.
inline const char* const kRobotWireAdmission = "robot wire";

struct NodeOptions {
  int domain = 0;
  std::string name = "swirl";
  double liveliness_lease = 1.0;  ///< participant lease and command writers' liveliness lease [s]: a killed
                                  ///< process is noticed about this long after it dies
  /// DDS Security (docs/security.md): the folder of scripts/make-security, and this participant's identity in it
  /// (world, agent_<id>, observer). Empty: no security.
  std::string security_dir;
  std::string identity;
  std::string publish_partition;    ///< the publisher's partition (secure agents: agent_<id>); empty: none
  std::string subscribe_partition;  ///< the subscriber's partition (the secure world: agent_*); empty: none
  /// The Fast DDS Discovery Server(s) to discover through, "IP:PORT[;IP:PORT...]" in the ROS_DISCOVERY_SERVER
  /// form (position k is server id k, `fastdds discovery -i k`). Empty: simple discovery (multicast), unless
  /// ROS_DISCOVERY_SERVER is set, which Fast DDS then honours.
  std::string discovery_server;
};

/// Empty when `list` is a valid --discovery-server value, else why not.
std::string checkDiscoveryServer(const std::string& list);

/// The usual identity and partitions of a secure swirl participant (docs/security.md).
inline std::string agentIdentity(int id) { return "agent_" + std::to_string(id); }

/// Wakes the main thread. Listeners only signal it; no controller code runs on a DDS thread.
class Wakeup {
 public:
  void notify() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++count_;
    }
    cv_.notify_all();
  }
  /// Waits until notified after `seen`, or until the deadline; returns the new count.
  unsigned long waitFor(unsigned long seen, std::chrono::steady_clock::time_point deadline) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_until(lock, deadline, [&] { return count_ != seen; });
    return count_;
  }
  unsigned long count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  unsigned long count_ = 0;
};

/// A reader listener that signals data and records lost writers (unmatched).
class SignallingListener : public dds::DataReaderListener {
 public:
  /// `track_lost_writers`: keep the writers lost (takeLostWriters), for a reader whose writers' loss means a death.
  explicit SignallingListener(Wakeup& wakeup, bool track_lost_writers = false)
      : wakeup_(wakeup), track_lost_writers_(track_lost_writers) {}
  void on_data_available(dds::DataReader*) override { wakeup_.notify(); }
  /// A writer unmatched (deleted, or its participant's lease ran out) is a lost writer.
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& status) override;
  /// A writer that cannot match this reader because of its QoS.
  void on_requested_incompatible_qos(dds::DataReader*, const dds::RequestedIncompatibleQosStatus& status) override;
  /// A writer lost since the last call: deleted, or its participant's lease ended (its process may still run: a
  /// starved process misses its lease too, and is discovered again when it runs).
  struct LostWriter {
    dds::InstanceHandle_t handle;
    std::chrono::steady_clock::time_point at;  ///< when the reader noticed
  };
  std::vector<LostWriter> takeLostWriters();
  /// How many incompatible writers were seen since the last call, and the policy of the last one.
  std::pair<int, dds::QosPolicyId_t> takeIncompatible();

 private:
  Wakeup& wakeup_;
  const bool track_lost_writers_;
  std::mutex mutex_;
  std::vector<LostWriter> lost_;
  int incompatible_ = 0;
  dds::QosPolicyId_t incompatible_policy_ = dds::INVALID_QOS_POLICY_ID;
};

/// What discovery says about the remote participants and writers: each participant's lease, each writer's data
/// representation, and the partitions of each writer's publisher, by the writer's handle (a sample's
/// publication_handle). DDS Security's access control admits a writer in partition agent_<k> only from an identity
/// allowed to publish there, so in secure mode the world takes an id only from its partition.
class RemoteDiscovery : public dds::DomainParticipantListener {
 public:
  void on_participant_discovery(dds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void on_publisher_discovery(dds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  /// The partitions of the remote writer with this handle, or nullopt when discovery never reported it.
  std::optional<std::vector<std::string>> partitionsOf(const dds::InstanceHandle_t& writer) const;
  /// The lease [s] of the participant of the remote writer with this handle, or nullopt when discovery never
  /// reported it.
  std::optional<double> leaseOf(const dds::InstanceHandle_t& writer) const;
  /// The topics of the remote writers discovered since the last call whose data representation is not XCDR1.
  std::vector<std::string> takeNotXcdr1();
  /// The participants (participantOf()'s 12 bytes) whose lease ran out or that left, since the last call.
  std::vector<std::string> takeDroppedParticipants();
  /// From now on, notes the participant of every remote writer discovered on `topic`.
  void watchWritersOn(const std::string& topic);
  /// True when a writer of this participant (participantOf()'s 12 bytes) was discovered on the watched topic.
  bool wroteOnWatchedTopic(const std::string& participant) const;
  /// True once any writer was discovered on the watched topic (none, in a run where every agent is on its wire).
  bool anyOnWatchedTopic() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::vector<std::string>> partitions_;  ///< by the writer's 16 GUID bytes
  std::map<std::string, double> leases_;                        ///< by the participant's 12 GUID prefix bytes [s]
  std::vector<std::string> not_xcdr1_;
  std::vector<std::string> dropped_;
  std::string watched_topic_;
  std::set<std::string> watched_writers_;  ///< participants, by their 12 GUID prefix bytes
};

/// When to make again a secure participant that nothing has matched: Fast DDS 2.9 does not start a failed
/// authentication handshake again, so only a new participant brings a new one. Every 10 s, three times (a second
/// handshake can fail too, and the world's default --start-timeout is 30 s), then after 20 s, 40 s and every 60 s.
class HandshakeRetry {
 public:
  using Clock = std::chrono::steady_clock;
  /// A participant was made at `now`; its wait starts.
  void made(Clock::time_point now) { made_at_ = now; }
  /// True once the participant made last has waited its turn unmatched.
  bool due(Clock::time_point now) const { return now - made_at_ >= wait_; }
  /// How long the participant made last has waited [s].
  double waited(Clock::time_point now) const { return std::chrono::duration<double>(now - made_at_).count(); }
  /// It went unmatched: the next participant waits the next turn of the schedule.
  void failed() {
    if (++failures_ >= 3) wait_ = std::min(2 * wait_, std::chrono::seconds(60));
  }

 private:
  Clock::time_point made_at_ = Clock::now();
  std::chrono::seconds wait_{10};
  int failures_ = 0;
};

/// Whether a late-joining reader gets the samples written before it came (DDS durability).
enum class Durability { Volatile, TransientLocal };

class Node {
 public:
  explicit Node(const NodeOptions& options);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  /// The topic of that name, made once; the type is registered once.
  dds::Topic* topic(const std::string& name, const dds::TypeSupport& type);

  dds::DataWriter* writer(dds::Topic* topic, const dds::DataWriterQos& qos);
  dds::DataReader* reader(dds::Topic* topic, const dds::DataReaderQos& qos, dds::DataReaderListener* listener);
  /// Deletes a topic made by topic(), once no endpoint of this node uses it; false while one does.
  bool destroyTopic(const std::string& name);
  void destroy(dds::DataWriter* writer);
  void destroy(dds::DataReader* reader);

  /// QoS of each kind of endpoint (docs/interface.md).
  dds::DataWriterQos stateWriterQos(Durability durability, int depth) const;
  dds::DataReaderQos stateReaderQos(Durability durability, int depth) const;
  /// Per-step traffic (sensing and commands) is best-effort: the world re-sends a step's sensing to an agent that
  /// has not answered, so a lost sample costs one re-send instead of reliable delivery's CPU on every sample.
  dds::DataWriterQos stepWriterQos() const;
  dds::DataReaderQos stepReaderQos() const;
  dds::DataWriterQos commandWriterQos() const;
  dds::DataReaderQos commandReaderQos() const;

  const NodeOptions& options() const { return options_; }
  /// The partitions of the remote writers this participant discovered.
  /// What discovery reported about the remote participants and writers.
  const RemoteDiscovery& discovery() const { return discovery_; }
  RemoteDiscovery& discovery() { return discovery_; }

 private:
  NodeOptions options_;
  RemoteDiscovery discovery_;  ///< the participant's listener: outlives the participant
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, dds::Topic*> topics_;
};

/// The 12-byte participant prefix of a writer's handle: every endpoint of one process shares it.
std::string participantOf(const dds::InstanceHandle_t& handle);

}  // namespace swirl::wire
