#pragma once
// The adapter between the IDL samples (swirl.idl) and swirl's plain types. Every sample that arrives is validated
// here before anything else sees it: sizes, finiteness, ranges. Tested without any transport.

#include "swirl/controller.hpp"

#include "swirlPubSubTypes.h"
#include "swirl.h"

#include <cstdint>
#include <stdexcept>
#include <string>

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

msg::CommandSample toMessage(int id, std::uint64_t incarnation, std::uint64_t step, const Command& command,
                             bool leaving);
CommandIn fromMessage(const msg::CommandSample& sample, const Limits& limits = {});

Vec3 fromMessage(const msg::Vec3& v);
msg::Vec3 toMessage(const Vec3& v);

/// Copies at most N-1 characters into a bounded IDL string.
template <std::size_t N>
void assign(eprosima::fastrtps::fixed_string<N>& to, const std::string& from) {
  to = from.substr(0, N).c_str();
}

}  // namespace swirl::wire
