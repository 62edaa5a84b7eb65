// libFuzzer target: samples as they arrive over DDS. The first byte picks the topic's type (announcement,
// sensing, command); the rest is the CDR payload. Deserialization through the generated type support, then the
// adapter's validation: a sample is either taken or refused with InvalidSample; nothing else may happen.
// With SWIRL_FUZZ_WRITE_SEEDS=DIR set, it writes valid samples of each type there and exits (the seed corpus).
#include "wire/adapter.hpp"
#include "wire/type_support.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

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
                                                 swirl::wire::toMessage(3, 42, 7, c, false));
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
      if (decode<swirl::msg::AnnouncementPubSubType>(data, size, m)) (void)swirl::wire::fromMessage(m);
    } else if (kind == 1) {
      swirl::msg::SensingSample m;
      if (decode<swirl::msg::SensingSamplePubSubType>(data, size, m)) (void)swirl::wire::fromMessage(m);
    } else {
      swirl::msg::CommandSample m;
      if (decode<swirl::msg::CommandSamplePubSubType>(data, size, m)) (void)swirl::wire::fromMessage(m);
    }
  } catch (const swirl::wire::InvalidSample&) {
    // refused, with its reason: what we want
  }
  return 0;
}
