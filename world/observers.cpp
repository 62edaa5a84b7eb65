#include "observers.hpp"

#include "swirl/sensing.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <map>

#include <unistd.h>

namespace swirl {
namespace {

/// True at most once every `interval` wall seconds (and always when `last`); `next` keeps the time.
bool due(Clock::time_point& next, double interval, bool last) {
  const Clock::time_point now = Clock::now();
  if (!last && now < next) return false;
  next = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(interval));
  return true;
}

}  // namespace

Observers::Observers(const WorldOptions& options, const Scenario& scenario, const WorldModel& model,
                     wire::Node& node)
    : options_(options), scenario_(scenario), model_(model), on_terminal_(isatty(STDOUT_FILENO)) {
  if (options.ros2) {  // ROS 2's default publisher QoS: reliable, volatile, keep last 10
    poses_type_ = wire::dds::TypeSupport(new wire::ros2::PoseArrayType());
    markers_type_ = wire::dds::TypeSupport(new wire::ros2::MarkerArrayType());
    poses_writer_ = node.writer(node.topic(wire::ros2::kPosesTopic, poses_type_),
                                node.stateWriterQos(wire::Durability::Volatile, 10));
    markers_writer_ = node.writer(node.topic(wire::ros2::kMarkersTopic, markers_type_),
                                  node.stateWriterQos(wire::Durability::Volatile, 10));
  }
  if (options.http_port > 0) live_ = std::make_unique<LiveView>(options.http_bind, options.http_port, sceneJson());
}

void Observers::show(const std::vector<Command>& commands, bool last) {
  const bool mirror_due = poses_writer_ && due(next_mirror_, 1.0 / options_.ros2_rate, last);
  const bool live_due = live_ && due(next_live_, 0.05, last);  // at most 20 times a second
  if (!mirror_due && !live_due) return;
  const std::vector<wire::MirroredBody> bodies = presentBodies(commands);
  if (mirror_due) mirror(bodies);
  if (live_due) live(bodies, last);
}

/// The bodies in the workspace now, with the control applied to each.
std::vector<wire::MirroredBody> Observers::presentBodies(const std::vector<Command>& commands) const {
  std::vector<wire::MirroredBody> bodies;
  for (std::size_t s = 0; s < model_.agents().size(); ++s) {
    const AgentRecord& a = model_.agents()[s];
    if (!a.present()) continue;
    wire::MirroredBody b;
    b.id = a.params.id;
    b.position = a.position;
    // A robot's own velocity, and a unicycle's heading; a single integrator's velocity is its command.
    if (hasInertia(a.params)) b.velocity = a.motion.velocity;
    else if (s < commands.size()) b.velocity = commands[s].u;
    if (a.params.dynamics.kind == DynamicsKind::Unicycle) b.heading = a.motion.heading;
    b.radius = a.params.radius;
    b.ring_radius = a.params.radius + a.params.sensing_range;
    if (a.params.shape.kind != ShapeKind::Disc)
      b.outline = outlinePoints(outlineOf(bodyOf(a.params, a.position, a.motion.heading)));
    b.status = a.status;
    bodies.push_back(b);
  }
  return bodies;
}

/// The present bodies as a PoseArray and a MarkerArray.
void Observers::mirror(const std::vector<wire::MirroredBody>& bodies) {
  wire::ros2::PoseArray poses = wire::toPoseArray(model_.time(), bodies);
  poses_writer_->write(&poses);
  wire::ros2::MarkerArray markers = wire::toMarkerArray(model_.time(), scenario_.dimension, scenario_.workspace_min,
                                                        scenario_.workspace_max, scenario_.obstacles, bodies);
  markers_writer_->write(&markers);
}

std::string Observers::sceneJson() const {
  nlohmann::json j;
  j["name"] = scenario_.name;
  j["dimension"] = scenario_.dimension;
  j["workspace"] = {{"min", {scenario_.workspace_min.x(), scenario_.workspace_min.y()}},
                    {"max", {scenario_.workspace_max.x(), scenario_.workspace_max.y()}}};
  j["obstacles"] = nlohmann::json::array();
  for (const Obstacle& ob : scenario_.obstacles) {
    if (const auto* c = std::get_if<Sphere>(&ob))
      j["obstacles"].push_back({{"type", "circle"}, {"center", {c->center.x(), c->center.y()}}, {"radius", c->radius}});
    else if (const auto* b = std::get_if<Box>(&ob))
      j["obstacles"].push_back({{"type", "box"}, {"min", {b->min.x(), b->min.y()}}, {"max", {b->max.x(), b->max.y()}}});
    else if (const auto* p = std::get_if<ConvexPolygon>(&ob)) {
      nlohmann::json v = nlohmann::json::array();
      for (const Vec3& q : p->vertices) v.push_back({q.x(), q.y()});
      j["obstacles"].push_back({{"type", "polygon"}, {"vertices", v}});
    }
  }
  return j.dump();
}

/// Hands the live view the present bodies and the last events.
void Observers::live(const std::vector<wire::MirroredBody>& bodies, bool last) {
  nlohmann::json j;
  j["time"] = model_.time();
  j["step"] = model_.stepIndex();
  j["finished"] = last;
  j["agents"] = nlohmann::json::array();
  for (const wire::MirroredBody& b : bodies) {
    const double speed = b.velocity.norm();
    j["agents"].push_back({{"id", b.id}, {"x", b.position.x()}, {"y", b.position.y()}, {"z", b.position.z()},
                           {"radius", b.radius}, {"ring", b.ring_radius}, {"status", toString(b.status)},
                           {"speed", std::isfinite(speed) ? speed : 0.0}});
  }
  j["events"] = nlohmann::json::array();
  for (const auto& [seq, e] : live_events_)
    j["events"].push_back({{"seq", seq}, {"time", e.time}, {"id", e.id}, {"kind", toString(e.kind)}, {"detail", e.detail}});
  live_->publish(j.dump());
}

void Observers::onEvents(const std::vector<Event>& events) {
  for (const Event& e : events) {
    if (live_ && e.kind != EventKind::Contact) {  // the last 100 events for the live view's log
      live_events_.emplace_back(live_seq_++, e);
      if (live_events_.size() > 100) live_events_.pop_front();
      next_live_ = Clock::now();  // show it now
    }
    if (!options_.quiet && e.kind != EventKind::Arrive && e.kind != EventKind::Join)
      std::printf("swirl_world: t = %.3f s: agent %d %s%s%s\n", e.time, e.id, toString(e.kind),
                  e.detail.empty() ? "" : ": ", e.detail.c_str());
  }
}

void Observers::progress() {
  if (options_.quiet || !on_terminal_) return;
  const Clock::time_point now = Clock::now();
  if (now < next_progress_) return;
  next_progress_ = now + std::chrono::milliseconds(250);
  std::map<std::string, int> counts;
  for (const AgentRecord& a : model_.agents()) ++counts[toString(a.status)];
  std::printf("\rswirl_world: t = %8.2f s, step %ld  arrived %d  active %d  failed %d  deadlocked %d ",
              model_.time(), model_.stepIndex(), counts["arrived"], counts["active"], counts["failed"],
              counts["deadlocked"]);
  std::fflush(stdout);
  progress_shown_ = true;
}

void Observers::endProgress() {
  if (progress_shown_) std::printf("\n");
}

}  // namespace swirl
