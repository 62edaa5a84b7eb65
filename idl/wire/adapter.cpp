#include "wire/adapter.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace swirl::wire {
namespace {

std::string show(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

[[noreturn]] void refuse(const std::string& field, const std::string& value, const std::string& why) {
  throw InvalidSample(field + ": " + why + " (got " + value + ")");
}

/// A finite number within [-bound, bound].
double bounded(double v, const std::string& field, double bound) {
  if (!std::isfinite(v)) refuse(field, show(v), "not finite");
  if (std::abs(v) > bound) refuse(field, show(v), "beyond " + show(bound));
  return v;
}

Vec3 point(const msg::Vec3& v, const std::string& field, double bound) {
  const Vec3 p = fromMessage(v);
  for (int i = 0; i < 3; ++i) bounded(p[i], field + "." + "xyz"[i], bound);
  return p;
}

Vec3 unit(const msg::Vec3& v, const std::string& field) {
  const Vec3 n = point(v, field, 2.0);
  if (std::abs(n.norm() - 1.0) > 1e-6) refuse(field, show(n.norm()), "not a unit vector");
  return n;
}

double length(double v, const std::string& field, double bound) {
  if (!std::isfinite(v)) refuse(field, show(v), "not finite");
  if (!(v > 0.0) || v > bound) refuse(field, show(v), "must be in (0, " + show(bound) + "]");
  return v;
}

int identifier(std::int32_t id, const std::string& field) {
  if (id < 0) refuse(field, std::to_string(id), "must be >= 0");
  return id;
}

}  // namespace

Vec3 fromMessage(const msg::Vec3& v) { return Vec3(v.x(), v.y(), v.z()); }

msg::Vec3 toMessage(const Vec3& v) {
  msg::Vec3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

msg::Announcement toMessage(const AgentParams& p, std::uint64_t incarnation) {
  msg::Announcement m;
  m.agent_id(p.id);
  m.incarnation(incarnation);
  m.radius(p.radius);
  m.delta(p.weight.delta);
  m.sensing_range(p.sensing_range);
  m.start(toMessage(p.start));
  m.goal(toMessage(p.goal));
  m.finish_direction(toMessage(finishDirection(p)));
  m.cooperative(p.cooperative);
  m.surface_spacing(mapsWhatItSenses(p) ? 0.5 * p.purpose.cell : 0.0);
  return m;
}

Announced fromMessage(const msg::Announcement& m, const Limits& limits) {
  Announced a;
  AgentParams& p = a.params;
  p.id = identifier(m.agent_id(), "Announcement.agent_id");
  a.incarnation = m.incarnation();
  p.radius = length(m.radius(), "Announcement.radius", limits.max_length);
  p.weight.delta = length(m.delta(), "Announcement.delta", limits.max_length);
  p.sensing_range = length(m.sensing_range(), "Announcement.sensing_range", limits.max_length);
  p.start = point(m.start(), "Announcement.start", limits.max_coordinate);
  p.goal = point(m.goal(), "Announcement.goal", limits.max_coordinate);
  const Vec3 finish = point(m.finish_direction(), "Announcement.finish_direction", 2.0);
  if (finish.norm() > 0.0) {
    if (std::abs(finish.norm() - 1.0) > 1e-6)
      refuse("Announcement.finish_direction", show(finish.norm()), "must be zero or a unit vector");
    p.purpose.kind = PurposeKind::Constant;
    p.purpose.velocity = finish;
  }
  p.cooperative = m.cooperative();
  p.target_radius = p.radius + p.sensing_range;
  if (m.surface_spacing() != 0.0) {
    const double h = length(m.surface_spacing(), "Announcement.surface_spacing", limits.max_length);
    if (h < 1e-3) refuse("Announcement.surface_spacing", show(h), "below 0.001");
    if (p.purpose.kind == PurposeKind::Constant)
      refuse("Announcement.surface_spacing", show(h), "a constant purpose field does not map");
    p.purpose.kind = PurposeKind::Harmonic;  // it maps what it senses
    p.purpose.cell = 2.0 * h;
  }
  return a;
}

namespace {

/// What a sample carries of the neighbours: all of them, or the kMaxObservations nearest (by the true outlines'
/// gap where a pair is shaped).
std::vector<NeighbourObservation> sentNeighbours(const Sensing& s) {
  std::vector<NeighbourObservation> neighbours = s.neighbours;
  if (neighbours.size() > kMaxObservations) {
    const auto gap = [&](const NeighbourObservation& n) {
      return n.contact >= 0 ? s.contacts[static_cast<std::size_t>(n.contact)].gap : n.offset.norm() - n.radius;
    };
    std::stable_sort(neighbours.begin(), neighbours.end(), [&](const auto& a, const auto& b) { return gap(a) < gap(b); });
    neighbours.resize(kMaxObservations);
  }
  return neighbours;
}

/// What a sample carries of the boundary points: all of them, or the kMaxObservations nearest.
std::vector<BoundaryObservation> sentBoundary(const Sensing& s) {
  std::vector<BoundaryObservation> boundary = s.boundary;
  if (boundary.size() > kMaxObservations) {
    const auto gap = [](const BoundaryObservation& b) { return b.shaped ? b.gap : b.offset.norm(); };
    std::stable_sort(boundary.begin(), boundary.end(), [&](const auto& a, const auto& b) { return gap(a) < gap(b); });
    boundary.resize(kMaxObservations);
  }
  return boundary;
}

msg::SensingSample sensingMessage(int id, std::uint64_t step, double time, const Vec3& position,
                                  const std::vector<NeighbourObservation>& neighbours,
                                  const std::vector<BoundaryObservation>& boundary, const Sensing& s) {
  msg::SensingSample m;
  m.agent_id(id);
  m.step(step);
  m.time(time);
  m.position(toMessage(position));
  for (const auto& n : neighbours) {
    msg::Neighbour mn;
    mn.offset(toMessage(n.offset));
    mn.radius(n.radius);
    m.neighbours().push_back(mn);
  }
  for (const auto& b : boundary) {
    msg::BoundaryPoint mb;
    mb.offset(toMessage(b.offset));
    mb.normal(toMessage(b.normal));
    m.boundary().push_back(mb);
  }
  const std::size_t samples = std::min(s.surface.size(), kMaxSurface);
  m.surface().reserve(samples);
  for (std::size_t k = 0; k < samples; ++k) m.surface().push_back(toMessage(s.surface[k]));
  return m;
}

/// A robot sample's own agent_id must be that of the sample it wraps (`inner`, e.g. "sensing").
void sameId(std::int32_t outer, std::int32_t wrapped, const std::string& sample, const std::string& inner) {
  if (outer != wrapped)
    refuse(sample + ".agent_id", std::to_string(outer), "differs from " + inner + ".agent_id " + std::to_string(wrapped));
}

/// `field` names the sample in errors: "SensingSample", or "RobotSensingSample.sensing".
SensingIn sensingFrom(const msg::SensingSample& m, const Limits& limits, const std::string& field) {
  SensingIn s;
  s.id = identifier(m.agent_id(), field + ".agent_id");
  s.step = m.step();
  if (!std::isfinite(m.time()) || m.time() < 0.0) refuse(field + ".time", show(m.time()), "must be finite, >= 0");
  s.time = m.time();
  s.position = point(m.position(), field + ".position", limits.max_coordinate);
  if (m.neighbours().size() > kMaxObservations)
    refuse(field + ".neighbours", std::to_string(m.neighbours().size()), "too many");
  if (m.boundary().size() > kMaxObservations)
    refuse(field + ".boundary", std::to_string(m.boundary().size()), "too many");
  for (std::size_t k = 0; k < m.neighbours().size(); ++k) {
    const std::string f = field + ".neighbours[" + std::to_string(k) + "]";
    const auto& n = m.neighbours()[k];
    s.sensing.neighbours.push_back({point(n.offset(), f + ".offset", limits.max_coordinate),
                                    length(n.radius(), f + ".radius", limits.max_length)});
  }
  for (std::size_t k = 0; k < m.boundary().size(); ++k) {
    const std::string f = field + ".boundary[" + std::to_string(k) + "]";
    const auto& b = m.boundary()[k];
    s.sensing.boundary.push_back({point(b.offset(), f + ".offset", limits.max_coordinate), unit(b.normal(), f + ".normal")});
  }
  if (m.surface().size() > kMaxSurface) refuse(field + ".surface", std::to_string(m.surface().size()), "too many");
  s.sensing.surface.reserve(m.surface().size());
  for (std::size_t k = 0; k < m.surface().size(); ++k)
    s.sensing.surface.push_back(point(m.surface()[k], field + ".surface[" + std::to_string(k) + "]", limits.max_length));
  return s;
}

/// `field` names the sample in errors: "CommandSample", or "RobotCommandSample.command".
CommandIn commandFrom(const msg::CommandSample& m, const Limits& limits, const std::string& field) {
  CommandIn c;
  c.id = identifier(m.agent_id(), field + ".agent_id");
  c.incarnation = m.incarnation();
  c.step = m.step();
  c.leaving = m.leaving();
  c.command.replans = static_cast<int>(std::min<std::uint32_t>(m.replans(), 1u << 30));
  c.command.u = point(m.u(), field + ".u", limits.max_speed);
  c.command.ug = point(m.ug(), field + ".ug", limits.max_speed);
  c.command.ucr = point(m.ucr(), field + ".ucr", limits.max_speed);
  c.command.uct = point(m.uct(), field + ".uct", limits.max_speed);
  c.command.uo = point(m.uo(), field + ".uo", limits.max_speed);
  c.command.us = point(m.us(), field + ".us", limits.max_speed);
  return c;
}

}  // namespace

msg::SensingSample toMessage(int id, std::uint64_t step, double time, const Vec3& position, const Sensing& s) {
  return sensingMessage(id, step, time, position, sentNeighbours(s), sentBoundary(s), s);
}

SensingIn fromMessage(const msg::SensingSample& m, const Limits& limits) {
  return sensingFrom(m, limits, "SensingSample");
}

msg::CommandSample toMessage(int id, std::uint64_t incarnation, std::uint64_t step, const Command& c, CommandKind kind) {
  msg::CommandSample m;
  m.agent_id(id);
  m.incarnation(incarnation);
  m.step(step);
  m.leaving(kind == CommandKind::Leave);
  m.replans(static_cast<std::uint32_t>(std::max(0, c.replans)));
  m.u(toMessage(c.u));
  m.ug(toMessage(c.ug));
  m.ucr(toMessage(c.ucr));
  m.uct(toMessage(c.uct));
  m.uo(toMessage(c.uo));
  m.us(toMessage(c.us));
  return m;
}


CommandIn fromMessage(const msg::CommandSample& m, const Limits& limits) {
  CommandIn c = commandFrom(m, limits, "CommandSample");
  c.command.actuation = c.command.u;
  return c;
}

msg::RobotSensingSample toRobotMessage(int id, std::uint64_t step, double time, const Vec3& position,
                                       const MotionState& motion, const Sensing& s) {
  const std::vector<NeighbourObservation> neighbours = sentNeighbours(s);
  const std::vector<BoundaryObservation> boundary = sentBoundary(s);
  msg::RobotSensingSample m;
  m.agent_id(id);
  m.sensing(sensingMessage(id, step, time, position, neighbours, boundary, s));
  m.motion().velocity(toMessage(motion.velocity));
  m.motion().speed(motion.speed);
  m.motion().heading(motion.heading);
  m.motion().turn_rate(motion.turn_rate);
  m.stopping_distance().reserve(neighbours.size());
  for (const auto& n : neighbours) m.stopping_distance().push_back(n.stopping_distance);
  // The nearest points, where any pair is shaped; a body's own gaps to the obstacles, where it is.
  if (std::any_of(neighbours.begin(), neighbours.end(), [](const auto& n) { return n.contact >= 0; }))
    for (const auto& n : neighbours) {
      msg::ShapeContact c;
      c.shaped(n.contact >= 0);
      if (n.contact >= 0) {
        const OutlineContact& oc = s.contacts[static_cast<std::size_t>(n.contact)];
        c.gap(oc.gap);
        c.normal(toMessage(oc.normal));
        c.nearest(toMessage(oc.nearest));
        c.contact_radius(oc.contact_radius);
      }
      m.contacts().push_back(c);
    }
  if (std::any_of(boundary.begin(), boundary.end(), [](const auto& b) { return b.shaped; }))
    for (const auto& b : boundary) m.boundary_gap().push_back(b.gap);
  return m;
}

SensingIn fromMessage(const msg::RobotSensingSample& m, const Limits& limits) {
  SensingIn s = sensingFrom(m.sensing(), limits, "RobotSensingSample.sensing");
  sameId(m.agent_id(), m.sensing().agent_id(), "RobotSensingSample", "sensing");
  const auto& motion = m.motion();
  s.motion.velocity = point(motion.velocity(), "RobotSensingSample.motion.velocity", limits.max_speed);
  s.motion.speed = bounded(motion.speed(), "RobotSensingSample.motion.speed", limits.max_speed);
  s.motion.heading = bounded(motion.heading(), "RobotSensingSample.motion.heading", M_PI);
  s.motion.turn_rate = bounded(motion.turn_rate(), "RobotSensingSample.motion.turn_rate", limits.max_speed);
  if (m.stopping_distance().size() != s.sensing.neighbours.size())
    refuse("RobotSensingSample.stopping_distance", std::to_string(m.stopping_distance().size()),
           "must have one per neighbour (" + std::to_string(s.sensing.neighbours.size()) + ")");
  for (std::size_t k = 0; k < s.sensing.neighbours.size(); ++k) {
    const std::string f = "RobotSensingSample.stopping_distance[" + std::to_string(k) + "]";
    const double d = m.stopping_distance()[k];
    if (!std::isfinite(d) || d < 0.0 || d > limits.max_length)
      refuse(f, show(d), "must be in [0, " + show(limits.max_length) + "]");
    s.sensing.neighbours[k].stopping_distance = d;
  }
  if (!m.contacts().empty() && m.contacts().size() != s.sensing.neighbours.size())
    refuse("RobotSensingSample.contacts", std::to_string(m.contacts().size()),
           "must be empty or have one per neighbour (" + std::to_string(s.sensing.neighbours.size()) + ")");
  for (std::size_t k = 0; k < m.contacts().size(); ++k) {
    const msg::ShapeContact& c = m.contacts()[k];
    const std::string f = "RobotSensingSample.contacts[" + std::to_string(k) + "]";
    if (!c.shaped()) {  // two discs: the centre form, and nothing else may be said
      if (c.gap() != 0.0 || c.contact_radius() != 0.0 || fromMessage(c.normal()) != Vec3::Zero() ||
          fromMessage(c.nearest()) != Vec3::Zero())
        refuse(f, "shaped: false", "a pair of discs carries zeros");
      continue;
    }
    s.sensing.neighbours[k].contact = static_cast<int>(s.sensing.contacts.size());
    s.sensing.contacts.push_back({bounded(c.gap(), f + ".gap", limits.max_length), unit(c.normal(), f + ".normal"),
                                  point(c.nearest(), f + ".nearest", limits.max_coordinate),
                                  length(c.contact_radius(), f + ".contact_radius", limits.max_length)});
  }
  if (!m.boundary_gap().empty() && m.boundary_gap().size() != s.sensing.boundary.size())
    refuse("RobotSensingSample.boundary_gap", std::to_string(m.boundary_gap().size()),
           "must be empty or have one per boundary point (" + std::to_string(s.sensing.boundary.size()) + ")");
  for (std::size_t k = 0; k < m.boundary_gap().size(); ++k) {
    BoundaryObservation& b = s.sensing.boundary[k];
    b.shaped = true;
    b.gap = bounded(m.boundary_gap()[k], "RobotSensingSample.boundary_gap[" + std::to_string(k) + "]", limits.max_length);
  }
  return s;
}

msg::RobotCommandSample toRobotMessage(int id, std::uint64_t incarnation, std::uint64_t step, const Command& c,
                                       CommandKind kind) {
  msg::RobotCommandSample m;
  m.agent_id(id);
  m.command(toMessage(id, incarnation, step, c, kind));
  m.actuation(toMessage(c.actuation));
  return m;
}

CommandIn fromMessage(const msg::RobotCommandSample& m, const Limits& limits) {
  CommandIn c = commandFrom(m.command(), limits, "RobotCommandSample.command");
  sameId(m.agent_id(), m.command().agent_id(), "RobotCommandSample", "command");
  c.command.actuation = point(m.actuation(), "RobotCommandSample.actuation", limits.max_speed);
  return c;
}

}  // namespace swirl::wire

// ---- The ROS 2 mirror ----------------------------------------------------------------------------------------
namespace swirl::wire {
namespace {

namespace rb = builtin_interfaces::msg::dds_;
namespace rs = std_msgs::msg::dds_;
namespace rg = geometry_msgs::msg::dds_;
namespace rv = visualization_msgs::msg::dds_;

// visualization_msgs/Marker constants.
constexpr std::int32_t kCube = 1, kSphere = 2, kCylinder = 3, kLineStrip = 4, kText = 9, kTriangleList = 11;
constexpr std::int32_t kAdd = 0, kDeleteAll = 3;

rs::Header_ header(double time) {
  rs::Header_ h;
  const double t = std::max(0.0, time);
  double whole = std::floor(t);
  auto nanosec = static_cast<std::uint32_t>(std::llround((t - whole) * 1e9));
  if (nanosec >= 1000000000u) {  // rounding reached the next second
    nanosec -= 1000000000u;
    whole += 1.0;
  }
  h.stamp().sec(static_cast<std::int32_t>(whole));
  h.stamp().nanosec(nanosec);
  h.frame_id(ros2::kFrame);
  return h;
}

rg::Point_ rosPoint(const Vec3& p) {
  rg::Point_ q;
  q.x(p.x());
  q.y(p.y());
  q.z(p.z());
  return q;
}

rs::ColorRGBA_ colour(float r, float g, float b, float a) {
  rs::ColorRGBA_ c;
  c.r(r);
  c.g(g);
  c.b(b);
  c.a(a);
  return c;
}

rs::ColorRGBA_ statusColour(AgentStatus status) {
  switch (status) {
    case AgentStatus::Arrived: return colour(0.2f, 0.7f, 0.3f, 1.0f);
    case AgentStatus::Failed: return colour(0.5f, 0.5f, 0.5f, 1.0f);
    case AgentStatus::Deadlocked: return colour(0.9f, 0.3f, 0.1f, 1.0f);
    default: return colour(0.2f, 0.4f, 0.9f, 1.0f);
  }
}

rv::Marker_ marker(double time, const char* ns, std::int32_t id, std::int32_t type, const Vec3& at,
                   const Vec3& scale, const rs::ColorRGBA_& c) {
  rv::Marker_ m;
  m.header(header(time));
  m.ns(ns);
  m.id(id);
  m.type(type);
  m.action(kAdd);
  m.pose().position(rosPoint(at));
  m.pose().orientation().w(1.0);
  m.scale().x(scale.x());
  m.scale().y(scale.y());
  m.scale().z(scale.z());
  m.color(c);
  return m;
}

/// A closed polyline through `points` (LINE_STRIP), `width` wide [m].
rv::Marker_ outline(double time, const char* ns, std::int32_t id, const std::vector<Vec3>& points, double width,
                    const rs::ColorRGBA_& c) {
  rv::Marker_ m = marker(time, ns, id, kLineStrip, Vec3::Zero(), Vec3(width, 0.0, 0.0), c);
  for (const Vec3& p : points) m.points().push_back(rosPoint(p));
  if (!points.empty()) m.points().push_back(rosPoint(points.front()));
  return m;
}

std::vector<Vec3> circle(const Vec3& centre, double radius) {
  constexpr int kSegments = 48;
  std::vector<Vec3> points;
  for (int k = 0; k < kSegments; ++k) {
    const double a = 2.0 * M_PI * k / kSegments;
    points.push_back(centre + radius * Vec3(std::cos(a), std::sin(a), 0.0));
  }
  return points;
}

}  // namespace

ros2::PoseArray toPoseArray(double time, const std::vector<MirroredBody>& bodies) {
  ros2::PoseArray out;
  out.header(header(time));
  for (const MirroredBody& b : bodies) {
    rg::Pose_ pose;
    pose.position(rosPoint(b.position));
    // Yaw along the applied velocity (x-y plane); identity when still.
    const double speed = std::hypot(b.velocity.x(), b.velocity.y());
    const double yaw = b.heading ? *b.heading : speed > 1e-9 ? std::atan2(b.velocity.y(), b.velocity.x()) : 0.0;
    pose.orientation().z(std::sin(yaw / 2.0));
    pose.orientation().w(std::cos(yaw / 2.0));
    out.poses().push_back(pose);
  }
  return out;
}

ros2::MarkerArray toMarkerArray(double time, int dimension, const Vec3& workspace_min, const Vec3& workspace_max,
                                const std::vector<Obstacle>& obstacles, const std::vector<MirroredBody>& bodies) {
  ros2::MarkerArray out;
  rv::Marker_ clear;
  clear.header(header(time));
  clear.action(kDeleteAll);
  out.markers().push_back(clear);

  const rs::ColorRGBA_ grey = colour(0.35f, 0.35f, 0.35f, 1.0f);
  const bool planar = dimension == 2;
  std::vector<Vec3> box{{workspace_min.x(), workspace_min.y(), 0.0}, {workspace_max.x(), workspace_min.y(), 0.0},
                        {workspace_max.x(), workspace_max.y(), 0.0}, {workspace_min.x(), workspace_max.y(), 0.0}};
  out.markers().push_back(outline(time, "workspace", 0, box, 0.05, grey));

  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const auto id = static_cast<std::int32_t>(k);
    if (const auto* s = std::get_if<Sphere>(&obstacles[k])) {
      const double d = 2.0 * s->radius;
      out.markers().push_back(marker(time, "obstacles", id, planar ? kCylinder : kSphere, s->center,
                                     Vec3(d, d, planar ? 0.1 : d), grey));
    } else if (const auto* b = std::get_if<Box>(&obstacles[k])) {
      Vec3 size = b->max - b->min;
      Vec3 centre = 0.5 * (b->max + b->min);
      if (planar) {
        size.z() = 0.1;
        centre.z() = 0.0;
      }
      out.markers().push_back(marker(time, "obstacles", id, kCube, centre, size, grey));
    } else if (const auto* p = std::get_if<ConvexPolygon>(&obstacles[k])) {
      out.markers().push_back(outline(time, "obstacles", id, p->vertices, 0.08, grey));
    }  // half-spaces: the workspace outline shows them
  }

  for (const MirroredBody& b : bodies) {
    const double d = 2.0 * b.radius;
    const rs::ColorRGBA_ c = statusColour(b.status);
    if (b.outline.empty()) {
      out.markers().push_back(marker(time, "agents", b.id, planar ? kCylinder : kSphere, b.position,
                                     Vec3(d, d, planar ? 0.2 : d), c));
    } else {  // a capsule or a box as it is: a fan of triangles from its centre over its outline
      rv::Marker_ body = marker(time, "agents", b.id, kTriangleList, Vec3::Zero(), Vec3(1.0, 1.0, 1.0), c);
      for (std::size_t k = 0; k < b.outline.size(); ++k) {
        body.points().push_back(rosPoint(b.position));
        body.points().push_back(rosPoint(b.outline[k]));
        body.points().push_back(rosPoint(b.outline[(k + 1) % b.outline.size()]));
      }
      out.markers().push_back(body);
    }
    if (planar) {
      out.markers().push_back(outline(time, "rings", b.id, circle(b.position, b.ring_radius), 0.03, c));
    } else {
      const double r = 2.0 * b.ring_radius;
      rs::ColorRGBA_ faint = c;
      faint.a(0.15f);
      out.markers().push_back(marker(time, "rings", b.id, kSphere, b.position, Vec3(r, r, r), faint));
    }
    rv::Marker_ label = marker(time, "labels", b.id, kText, b.position + Vec3(0.0, 0.0, b.radius + 0.3),
                               Vec3(0.0, 0.0, 0.5), colour(1.0f, 1.0f, 1.0f, 1.0f));
    label.text(std::to_string(b.id) + " " + toString(b.status));
    out.markers().push_back(label);
  }
  return out;
}

}  // namespace swirl::wire
