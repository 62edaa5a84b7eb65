#include "agent_links.hpp"

#include "wire/type_support.hpp"

namespace swirl {

std::string onTheOtherWire(bool robots) {
  return std::string("it writes ") + wire::commandTopic(!robots) + ", the other wire's command topic: this scene " +
         (robots ? "has robots or shapes" : "has neither robots nor shapes") + " (start the agent with the world's scenario)";
}

AgentLinks::AgentLinks(wire::Node& node, bool robots)
    : node_(node),
      robots_(robots),
      admission_type_(new wire::Guarded<msg::AdmissionPubSubType>()),
      sensing_type_(wire::sensingType(robots)) {}

void AgentLinks::prepareWriters(int id) {
  admissionWriter(id);
  sensingWriter(id);
}

Link& AgentLinks::add(int id, int slot, std::uint64_t incarnation, const std::string& participant) {
  Link link;
  link.slot = slot;
  link.incarnation = incarnation;
  link.participant = participant;
  link.sensing_writer = sensingWriter(id);
  return links_[id] = link;
}

AgentLinks::Map::iterator AgentLinks::drop(Map::iterator it) {
  const int id = it->first;
  sent_.erase(id);
  node_.destroy(it->second.sensing_writer);
  sensing_writers_.erase(id);
  if (auto a = admission_writers_.find(id); a != admission_writers_.end()) {
    node_.destroy(a->second);
    admission_writers_.erase(a);
  }
  node_.destroyTopic(sensingTopic(id));
  node_.destroyTopic(wire::admissionTopic(id));
  return links_.erase(it);
}

void AgentLinks::remakeSensingWriter(int id) {
  Link& link = links_.at(id);
  node_.destroy(link.sensing_writer);
  sensing_writers_.erase(id);
  link.sensing_writer = sensingWriter(id);
}

void AgentLinks::reply(int id, std::uint64_t incarnation, msg::AdmissionState state, const std::string& reason) {
  msg::Admission m;
  m.agent_id(id);
  m.incarnation(incarnation);
  m.state(state);
  wire::assign(m.reason(), reason);
  admissionWriter(id)->write(&m);
}

void AgentLinks::awaitReplies(double seconds) {
  for (const auto& [id, writer] : admission_writers_)
    writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(seconds));
}

void AgentLinks::resendSensing(int id) {
  const auto kept = sent_.find(id);
  if (kept != sent_.end()) std::visit([&](auto& m) { links_.at(id).sensing_writer->write(&m); }, kept->second);
}

wire::dds::DataWriter* AgentLinks::admissionWriter(int id) {
  auto it = admission_writers_.find(id);
  if (it != admission_writers_.end()) return it->second;
  return admission_writers_[id] = node_.writer(node_.topic(wire::admissionTopic(id), admission_type_),
                                               node_.stateWriterQos(wire::Durability::TransientLocal, wire::kAdmissionDepth));
}

wire::dds::DataWriter* AgentLinks::sensingWriter(int id) {
  auto it = sensing_writers_.find(id);
  if (it != sensing_writers_.end()) return it->second;
  return sensing_writers_[id] = node_.writer(node_.topic(sensingTopic(id), sensing_type_), node_.stepWriterQos());
}

std::string AgentLinks::sensingTopic(int id) const { return wire::sensingTopic(id, robots_); }

}  // namespace swirl
