#include "wire/node.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <stdexcept>

namespace swirl::wire {

void SignallingListener::on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& status) {
  if (track_lost_writers_ && status.current_count_change < 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    lost_.push_back({status.last_publication_handle, std::chrono::steady_clock::now()});
  }
  wakeup_.notify();
}

std::vector<SignallingListener::LostWriter> SignallingListener::takeLostWriters() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<LostWriter> out;
  out.swap(lost_);
  return out;
}

void SignallingListener::on_requested_incompatible_qos(dds::DataReader*,
                                                       const dds::RequestedIncompatibleQosStatus& status) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    incompatible_ += status.total_count_change;
    incompatible_policy_ = status.last_policy_id;
  }
  wakeup_.notify();
}

std::pair<int, dds::QosPolicyId_t> SignallingListener::takeIncompatible() {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto out = std::make_pair(incompatible_, incompatible_policy_);
  incompatible_ = 0;
  return out;
}

std::string participantOf(const dds::InstanceHandle_t& handle) {
  const eprosima::fastrtps::rtps::octet* bytes = handle.value;
  return std::string(reinterpret_cast<const char*>(bytes), 12);
}

namespace {
std::string guidBytes(const eprosima::fastrtps::rtps::GUID_t& guid) {
  return std::string(reinterpret_cast<const char*>(guid.guidPrefix.value), 12) +
         std::string(reinterpret_cast<const char*>(guid.entityId.value), 4);
}
}  // namespace

void RemoteDiscovery::on_publisher_discovery(dds::DomainParticipant*,
                                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
  const std::string key = guidBytes(info.info.guid());
  const std::lock_guard<std::mutex> lock(mutex_);
  if (info.status == Status::REMOVED_WRITER) {
    partitions_.erase(key);
    return;
  }
  partitions_[key] = info.info.m_qos.m_partition.names();
  // A writer on one of swirl's topics that offers no XCDR1 cannot be read (and another vendor may not match it).
  const auto& offered = info.info.m_qos.representation.m_value;
  const bool xcdr1 = offered.empty() || std::find(offered.begin(), offered.end(),
                                                  dds::XCDR_DATA_REPRESENTATION) != offered.end();
  const std::string topic = info.info.topicName().to_string();
  if (!xcdr1 && topic.rfind("swirl/", 0) == 0) not_xcdr1_.push_back(topic);
  if (!watched_topic_.empty() && topic == watched_topic_) watched_writers_.insert(key.substr(0, 12));
}

std::vector<std::string> RemoteDiscovery::takeDroppedParticipants() {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  out.swap(dropped_);
  return out;
}

void RemoteDiscovery::watchWritersOn(const std::string& topic) {
  const std::lock_guard<std::mutex> lock(mutex_);
  watched_topic_ = topic;
}

bool RemoteDiscovery::anyOnWatchedTopic() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return !watched_writers_.empty();
}

bool RemoteDiscovery::wroteOnWatchedTopic(const std::string& participant) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return watched_writers_.count(participant) > 0;
}

std::vector<std::string> RemoteDiscovery::takeNotXcdr1() {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  out.swap(not_xcdr1_);
  return out;
}

void RemoteDiscovery::on_participant_discovery(dds::DomainParticipant*,
                                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
  const std::string key(reinterpret_cast<const char*>(info.info.m_guid.guidPrefix.value), 12);
  const std::lock_guard<std::mutex> lock(mutex_);
  if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) {
    leases_.erase(key);
    dropped_.push_back(key);
    return;
  }
  leases_[key] = static_cast<double>(info.info.m_leaseDuration.to_ns()) * 1e-9;
}

std::optional<double> RemoteDiscovery::leaseOf(const dds::InstanceHandle_t& writer) const {
  const std::string key = participantOf(writer);
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = leases_.find(key);
  if (it == leases_.end()) return std::nullopt;
  return it->second;
}

std::optional<std::vector<std::string>> RemoteDiscovery::partitionsOf(const dds::InstanceHandle_t& writer) const {
  const eprosima::fastrtps::rtps::octet* bytes = writer.value;
  const std::string key(reinterpret_cast<const char*>(bytes), 16);
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = partitions_.find(key);
  if (it == partitions_.end()) return std::nullopt;
  return it->second;
}

std::string checkDiscoveryServer(const std::string& list) {
  eprosima::fastdds::rtps::RemoteServerList_t servers;
  if (list.empty() || !eprosima::fastdds::rtps::load_environment_server_info(list, servers) || servers.empty())
    return "'" + list + "' is not a list of ADDRESS:PORT (IPv4 or a host name), separated by ';' (e.g. 127.0.0.1:11811)";
  return "";
}

Node::Node(const NodeOptions& options) : options_(options) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name(options.name);
  // UDP only: shared memory leaves segments behind when a process is killed (docs/design.md), and UDP is what
  // crosses hosts.
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  // A participant that vanishes is dropped after the lease (the 20 s default is far too slow to notice a kill).
  qos.wire_protocol().builtin.discovery_config.leaseDuration = eprosima::fastrtps::Duration_t(options.liveliness_lease);
  qos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod =
      eprosima::fastrtps::Duration_t(options.liveliness_lease / 4.0);
  if (!options.discovery_server.empty()) {
    // A client of the Discovery Server: discovery goes through the server instead of to every participant, which
    // is what lets a hundred processes join (docs/deployment.md). Data still flows peer to peer.
    auto& discovery = qos.wire_protocol().builtin.discovery_config;
    if (const std::string why = checkDiscoveryServer(options.discovery_server); !why.empty())
      throw std::runtime_error("--discovery-server " + why);
    eprosima::fastdds::rtps::load_environment_server_info(options.discovery_server, discovery.m_DiscoveryServers);
    discovery.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
    // How often a client pings a server it has not yet matched (Fast DDS: 450 ms).
    discovery.discoveryServer_client_syncperiod = eprosima::fastrtps::Duration_t(0, 100000000);
  }
  if (!options.security_dir.empty()) {
    // PKI-DH authentication, access control by the signed governance and permissions, AES-GCM encryption.
    const std::string dir = "file://" + std::filesystem::absolute(options.security_dir).string() + "/";
    for (const char* file : {"ca.pem", "governance.p7s"})
      if (!std::filesystem::exists(options.security_dir + "/" + file))
        throw std::runtime_error("--secure " + options.security_dir + ": no " + file + " (run scripts/make-security)");
    for (const std::string& file : {options.identity + ".pem", options.identity + ".key", "permissions_" + options.identity + ".p7s"})
      if (!std::filesystem::exists(options.security_dir + "/" + file))
        throw std::runtime_error("--secure " + options.security_dir + ": no " + file + " for identity '" +
                                 options.identity + "' (run scripts/make-security with its id)");
    auto& p = qos.properties().properties();
    p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
    p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", dir + "ca.pem");
    p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", dir + options.identity + ".pem");
    p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", dir + options.identity + ".key");
    p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
    p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", dir + "ca.pem");
    p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", dir + "governance.p7s");
    p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", dir + "permissions_" + options.identity + ".p7s");
    p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  }
  participant_ = factory->create_participant(options.domain, qos, &discovery_, dds::StatusMask::none());
  if (!participant_) eprosima::fastdds::dds::Log::Flush();  // Fast DDS logs why, asynchronously
  if (!participant_)
    throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(options.domain) +
                             (options.security_dir.empty() ? "" : " with the identity '" + options.identity + "' of " +
                                                                      options.security_dir + " (see Fast DDS's log)"));
  dds::PublisherQos pub = dds::PUBLISHER_QOS_DEFAULT;
  if (!options.publish_partition.empty()) pub.partition().push_back(options.publish_partition.c_str());
  dds::SubscriberQos sub = dds::SUBSCRIBER_QOS_DEFAULT;
  if (!options.subscribe_partition.empty()) sub.partition().push_back(options.subscribe_partition.c_str());
  publisher_ = participant_->create_publisher(pub);
  subscriber_ = participant_->create_subscriber(sub);
  if (!publisher_ || !subscriber_) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw std::runtime_error("cannot create a DDS publisher or subscriber");
  }
}

Node::~Node() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

dds::Topic* Node::topic(const std::string& name, const dds::TypeSupport& type) {
  auto it = topics_.find(name);
  if (it != topics_.end()) return it->second;
  if (!participant_->find_type(type.get_type_name())) type.register_type(participant_);
  dds::Topic* t = participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (!t) throw std::runtime_error("cannot create topic " + name);
  topics_[name] = t;
  return t;
}

dds::DataWriter* Node::writer(dds::Topic* topic, const dds::DataWriterQos& qos) {
  dds::DataWriter* w = publisher_->create_datawriter(topic, qos);
  if (!w) throw std::runtime_error("cannot create a writer on " + topic->get_name());
  return w;
}

dds::DataReader* Node::reader(dds::Topic* topic, const dds::DataReaderQos& qos, dds::DataReaderListener* listener) {
  const dds::StatusMask mask = dds::StatusMask::data_available() << dds::StatusMask::liveliness_changed()
                               << dds::StatusMask::subscription_matched()
                               << dds::StatusMask::requested_incompatible_qos();
  dds::DataReader* r = subscriber_->create_datareader(topic, qos, listener, mask);
  if (!r) throw std::runtime_error("cannot create a reader on " + topic->get_name());
  return r;
}

bool Node::destroyTopic(const std::string& name) {
  auto it = topics_.find(name);
  if (it == topics_.end()) return true;
  if (participant_->delete_topic(it->second) != ReturnCode_t::RETCODE_OK) return false;
  topics_.erase(it);
  return true;
}

void Node::destroy(dds::DataWriter* writer) {
  if (writer) publisher_->delete_datawriter(writer);
}

void Node::destroy(dds::DataReader* reader) {
  if (reader) subscriber_->delete_datareader(reader);
}

namespace {

template <class Qos>
void limits(Qos& qos, int depth) {
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  // Keyed topics allow only 10 instances by default; the 11th key would make write() fail silently.
  qos.resource_limits().max_instances = 10000;
  qos.resource_limits().max_samples_per_instance = depth;
  qos.resource_limits().max_samples = 10000 * depth;
  // Preallocate only what one instance needs: Fast DDS preallocates allocated_samples (default 100) payloads of
  // the type's largest size, and a sensing sample can be 217 KB: that would be about 6 MiB per joining agent in
  // the world (scripts/soak bounds the world's RSS). The history grows on demand beyond this.
  qos.resource_limits().allocated_samples = depth;
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

}  // namespace

dds::DataWriterQos Node::stateWriterQos(Durability durability, int depth) const {
  const bool transient_local = durability == Durability::TransientLocal;
  dds::DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  q.data_sharing().off();
  // A lost sample is repaired after the next heartbeat: 0.1 s instead of Fast DDS's 3 s.
  q.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100000000);
  limits(q, depth);
  return q;
}

dds::DataReaderQos Node::stateReaderQos(Durability durability, int depth) const {
  const bool transient_local = durability == Durability::TransientLocal;
  dds::DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  q.data_sharing().off();
  limits(q, depth);
  return q;
}

dds::DataWriterQos Node::stepWriterQos() const {
  dds::DataWriterQos q = stateWriterQos(Durability::Volatile, 1);
  q.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
  return q;
}

dds::DataReaderQos Node::stepReaderQos() const {
  dds::DataReaderQos q = stateReaderQos(Durability::Volatile, 1);
  q.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
  return q;
}

dds::DataWriterQos Node::commandWriterQos() const {
  dds::DataWriterQos q = stepWriterQos();
  q.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = eprosima::fastrtps::Duration_t(options_.liveliness_lease);
  q.liveliness().announcement_period = eprosima::fastrtps::Duration_t(options_.liveliness_lease / 4.0);
  return q;
}

dds::DataReaderQos Node::commandReaderQos() const {
  // Several samples per agent id: a burst from another writer of the same key must not overwrite the agent's own.
  dds::DataReaderQos q = stateReaderQos(Durability::Volatile, 16);
  q.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
  // No liveliness lease asked of the writers: a dead process is noticed when its participant's lease ends, which
  // unmatches its writers (on_subscription_matched). A lease here restarts a timer on every sample received, which
  // took 30 % of the world's CPU in a lockstep step with 10 agent processes (docs/performance.md).
  return q;
}

}  // namespace swirl::wire
