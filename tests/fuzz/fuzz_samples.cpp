// libFuzzer target: samples as they arrive over DDS. The first byte picks the topic's type (announcement,
// sensing, command); the rest is the CDR payload. Deserialization through the generated type support, then the
// adapter's validation: a sample is either taken, and then keeps validation's promises, or refused with
// InvalidSample; nothing else may happen.
// With SWIRL_FUZZ_WRITE_SEEDS=DIR set, it writes valid samples of each type there and exits (the seed corpus).
#include "wire/adapter.hpp"
#include "wire/type_support.hpp"

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

/// What validation promises of every sample it lets through (wire::Limits); a broken promise aborts.
void require(bool promise, const char* what) {
  if (promise) return;
  std::fprintf(stderr, "fuzz_samples: an accepted sample breaks a promise: %s\n", what);
  std::abort();
}

void requirePoint(const swirl::Vec3& v, double bound, const char* what) {
  for (int k = 0; k < 3; ++k) require(std::isfinite(v[k]) && std::abs(v[k]) <= bound, what);
}

void checkPromises(const swirl::wire::Announced& a) {
  const swirl::wire::Limits limits;
  require(a.params.id >= 0, "announcement: id >= 0");
  require(a.params.radius > 0.0 && a.params.radius <= limits.max_length, "announcement: radius in range");
  require(a.params.sensing_range > 0.0 && a.params.sensing_range <= limits.max_length, "announcement: range in range");
  requirePoint(a.params.start, limits.max_coordinate, "announcement: start finite and in range");
  requirePoint(a.params.goal, limits.max_coordinate, "announcement: goal finite and in range");
}

void checkPromises(const swirl::wire::SensingIn& in) {
  const swirl::wire::Limits limits;
  require(in.id >= 0, "sensing: id >= 0");
  requirePoint(in.position, limits.max_coordinate, "sensing: position finite and in range");
  require(in.sensing.neighbours.size() <= swirl::wire::kMaxObservations, "sensing: neighbours within the bound");
  require(in.sensing.boundary.size() <= swirl::wire::kMaxObservations, "sensing: boundary within the bound");
  require(in.sensing.surface.size() <= swirl::wire::kMaxSurface, "sensing: surface within the bound");
  for (const auto& n : in.sensing.neighbours) {
    requirePoint(n.offset, 2.0 * limits.max_coordinate, "sensing: neighbour offset finite");
    require(std::isfinite(n.radius) && n.radius > 0.0, "sensing: neighbour radius > 0");
  }
  for (const auto& b : in.sensing.boundary) {
    requirePoint(b.offset, 2.0 * limits.max_coordinate, "sensing: boundary offset finite");
    require(std::abs(b.normal.norm() - 1.0) <= 1e-6, "sensing: boundary normal is a unit vector");
  }
}

void checkPromises(const swirl::wire::CommandIn& c) {
  const swirl::wire::Limits limits;
  require(c.id >= 0, "command: id >= 0");
  requirePoint(c.command.u, limits.max_speed, "command: u finite and at most max_speed");
}

template <class Type, class Message>
bool decode(const std::uint8_t* data, std::size_t size, Message& out) {
  swirl::wire::Guarded<Type> type;
  SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  return type.deserialize(&payload, &out);
}

template <class Type, class Message>
void writeSeed(const std::string& path, char tag, Message m) {
  Type type;
  SerializedPayload_t payload(type.m_typeSize + 4096);
  if (!type.serialize(&m, &payload)) std::abort();
  std::ofstream f(path, std::ios::binary);
  f.put(tag);
  f.write(reinterpret_cast<const char*>(payload.data), payload.length);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = std::getenv("SWIRL_FUZZ_WRITE_SEEDS");
  if (!dir) return 0;
  swirl::AgentParams p;
  p.id = 3;
  p.start = swirl::Vec3(1, 2, 0);
  p.goal = swirl::Vec3(-1, -2, 0);
  writeSeed<swirl::msg::AnnouncementPubSubType>(std::string(dir) + "/announcement", 0, swirl::wire::toMessage(p, 42));
  swirl::Sensing s;
  s.neighbours.push_back({swirl::Vec3(1.5, 0, 0), 1.0});
  s.boundary.push_back({swirl::Vec3(0, -1, 0), swirl::Vec3(0, 1, 0)});
  s.surface.push_back(swirl::Vec3(0, -1, 0));
  writeSeed<swirl::msg::SensingSamplePubSubType>(std::string(dir) + "/sensing", 1,
                                                 swirl::wire::toMessage(3, 7, 0.07, p.start, s));
  swirl::Command c;
  c.u = c.ug = swirl::Vec3(0.5, 0, 0);
  writeSeed<swirl::msg::CommandSamplePubSubType>(std::string(dir) + "/command", 2,
                                                 swirl::wire::toMessage(3, 42, 7, c, swirl::wire::CommandKind::Move));
  std::exit(0);
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t kind = data[0] % 3;
  ++data;
  --size;
  try {
    if (kind == 0) {
      swirl::msg::Announcement m;
      if (decode<swirl::msg::AnnouncementPubSubType>(data, size, m)) checkPromises(swirl::wire::fromMessage(m));
    } else if (kind == 1) {
      swirl::msg::SensingSample m;
      if (decode<swirl::msg::SensingSamplePubSubType>(data, size, m)) checkPromises(swirl::wire::fromMessage(m));
    } else {
      swirl::msg::CommandSample m;
      if (decode<swirl::msg::CommandSamplePubSubType>(data, size, m)) checkPromises(swirl::wire::fromMessage(m));
    }
  } catch (const swirl::wire::InvalidSample&) {
    // refused, with its reason: what we want
  }
  return 0;
}
