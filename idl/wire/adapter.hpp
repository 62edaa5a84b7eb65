#pragma once
// The adapter between the IDL samples (swirl.idl) and swirl's plain types. Every sample that arrives is validated
// here before anything else sees it: sizes, finiteness, ranges. Tested without any transport.

#include "swirl/controller.hpp"
#include "swirl/dynamics.hpp"
#include "swirl/geometry.hpp"
#include "swirl/world_model.hpp"

#include "swirlPubSubTypes.h"
#include "swirl.h"
#include "ros2_mirrorPubSubTypes.h"
#include "ros2_mirror.h"

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace swirl::wire {

/// A sample that must not be used. what() names the message, the field and the value.
class InvalidSample : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What counts as absurd. Positions beyond max_coordinate, speeds beyond max_speed and sizes beyond max_length
/// are refused as corrupt or hostile.
struct Limits {
  double max_coordinate = 1e6;  ///< [m]
  double max_speed = 1e3;       ///< [m/s]
  double max_length = 1e3;      ///< radius, delta, sensing range [m]
};

/// What an announcement tells the world about an agent.
struct Announced {
  AgentParams params;  ///< id, radius, delta, sensing_range, start, goal, cooperative and the finish kind
  std::uint64_t incarnation = 0;
};

struct SensingIn {
  int id = 0;
  std::uint64_t step = 0;
  double time = 0.0;
  Vec3 position = Vec3::Zero();
  MotionState motion;  ///< the robot's own motion (RobotSensingSample); at rest for a single integrator
  Sensing sensing;
};

struct CommandIn {
  int id = 0;
  std::uint64_t incarnation = 0;
  std::uint64_t step = 0;
  bool leaving = false;
  Command command;
};

inline constexpr std::size_t kMaxObservations = 256;  ///< the IDL bound on neighbours and boundary points
inline constexpr std::size_t kMaxSurface = 8192;      ///< the IDL bound on boundary samples

msg::Announcement toMessage(const AgentParams& params, std::uint64_t incarnation);
Announced fromMessage(const msg::Announcement& sample, const Limits& limits = {});

/// At most kMaxObservations of each kind are sent; the nearest are kept.
msg::SensingSample toMessage(int id, std::uint64_t step, double time, const Vec3& position, const Sensing& sensing);
SensingIn fromMessage(const msg::SensingSample& sample, const Limits& limits = {});

/// What a CommandSample says: a velocity to apply, or that the agent leaves the run (its `leaving` flag).
enum class CommandKind { Move, Leave };

msg::CommandSample toMessage(int id, std::uint64_t incarnation, std::uint64_t step, const Command& command,
                             CommandKind kind);
/// A single integrator's actuation is its velocity u.
CommandIn fromMessage(const msg::CommandSample& sample, const Limits& limits = {});

// ---- The robot wire (scenes with robots): the same samples, with the motion state and the model's command. ----

/// `stopping_distance` of each neighbour goes with it; at most kMaxObservations are sent, the nearest.
msg::RobotSensingSample toRobotMessage(int id, std::uint64_t step, double time, const Vec3& position,
                                       const MotionState& motion, const Sensing& sensing);
SensingIn fromMessage(const msg::RobotSensingSample& sample, const Limits& limits = {});
msg::RobotCommandSample toRobotMessage(int id, std::uint64_t incarnation, std::uint64_t step, const Command& command,
                                       CommandKind kind);
/// The actuation is checked for sanity here; against the body's own limits by the world (actuationFault()).
CommandIn fromMessage(const msg::RobotCommandSample& sample, const Limits& limits = {});

// ---- The ROS 2 mirror (world --ros2, docs/ros2.md): outgoing only, never read back. ----

/// One body as the mirror shows it.
struct MirroredBody {
  int id = 0;
  Vec3 position = Vec3::Zero();  ///< world frame [m]
  Vec3 velocity = Vec3::Zero();  ///< the applied control [m/s], a robot's own velocity; the pose's yaw is along it
  std::optional<double> heading;  ///< a unicycle's theta [rad], from +x toward +y: the pose's yaw instead
  double radius = 1.0;           ///< rho_i [m]
  double ring_radius = 2.0;      ///< rho'_i, the outer edge of the sensing ring [m]
  std::vector<Vec3> outline;     ///< a capsule's or box's true outline, counter-clockwise, world frame [m]; empty for a disc
  AgentStatus status = AgentStatus::Active;
};

namespace ros2 {
using PoseArray = geometry_msgs::msg::dds_::PoseArray_;
using MarkerArray = visualization_msgs::msg::dds_::MarkerArray_;
using PoseArrayType = geometry_msgs::msg::dds_::PoseArray_PubSubType;
using MarkerArrayType = visualization_msgs::msg::dds_::MarkerArray_PubSubType;
inline const char* const kPosesTopic = "rt/swirl/poses";      ///< ROS 2 name /swirl/poses
inline const char* const kMarkersTopic = "rt/swirl/markers";  ///< ROS 2 name /swirl/markers
inline const char* const kFrame = "world";
}  // namespace ros2

/// geometry_msgs/PoseArray: one pose per body, in the order given; the stamp is the simulation time.
ros2::PoseArray toPoseArray(double time, const std::vector<MirroredBody>& bodies);

/// visualization_msgs/MarkerArray: DELETEALL, then the obstacles (ns "obstacles", id = index in the scenario),
/// the bodies (ns "agents", id = agent id, coloured by status), their sensing rings (ns "rings") and id labels
/// (ns "labels"). Walls (half-spaces) are drawn as the workspace outline (ns "workspace").
ros2::MarkerArray toMarkerArray(double time, int dimension, const Vec3& workspace_min, const Vec3& workspace_max,
                                const std::vector<Obstacle>& obstacles, const std::vector<MirroredBody>& bodies);

Vec3 fromMessage(const msg::Vec3& v);
msg::Vec3 toMessage(const Vec3& v);

/// Copies at most N-1 characters into a bounded IDL string.
template <std::size_t N>
void assign(eprosima::fastrtps::fixed_string<N>& to, const std::string& from) {
  to = from.substr(0, N).c_str();
}

}  // namespace swirl::wire
