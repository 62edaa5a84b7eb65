#pragma once
// The type support every swirl endpoint registers: the generated one, except that a payload it cannot decode is
// dropped. The generated deserialize() catches only Fast CDR's NotEnoughMemoryException; any other exception
// (a bad parameter, an allocation failure) would escape into Fast DDS's receive thread and end the process.
// swirl's types are XCDR1 (docs/interface.md). Fast DDS 2.9 matches an XCDR2 writer all the same, so a payload
// whose encapsulation says XCDR2 is dropped here and counted, and the world says so.

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "swirlPubSubTypes.h"

#include <atomic>
#include <cstdint>

namespace swirl::wire {

/// Payloads dropped since the process started, of every swirl type.
struct DroppedPayloads {
  std::atomic<long> xcdr2{0};      ///< encoded as XCDR2 (or another representation than XCDR1)
  std::atomic<long> malformed{0};  ///< XCDR1 that does not decode
};
inline DroppedPayloads& droppedPayloads() {
  static DroppedPayloads counts;
  return counts;
}

template <class Generated>
class Guarded : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    // The encapsulation identifier is the payload's first two bytes, big-endian: 0x0000 CDR_BE, 0x0001 CDR_LE;
    // 0x0006 to 0x000b are XCDR2's.
    const bool xcdr1 = payload->length >= 2 && payload->data[0] == 0 && payload->data[1] <= 1;
    if (!xcdr1) {
      ++droppedPayloads().xcdr2;
      return false;
    }
    try {
      if (Generated::deserialize(payload, data)) return true;
    } catch (...) {  // a malformed sample from the wire: dropped, as a lost one would be
    }
    ++droppedPayloads().malformed;
    return false;
  }
};

/// The type of a scene's sensing topics, and of its command topic: the robot wire's in a scene with robots or shapes
/// (docs/interface.md, "Robots").
inline eprosima::fastdds::dds::TypeSupport sensingType(bool robots) {
  if (robots) return eprosima::fastdds::dds::TypeSupport(new Guarded<msg::RobotSensingSamplePubSubType>());
  return eprosima::fastdds::dds::TypeSupport(new Guarded<msg::SensingSamplePubSubType>());
}
inline eprosima::fastdds::dds::TypeSupport commandType(bool robots) {
  if (robots) return eprosima::fastdds::dds::TypeSupport(new Guarded<msg::RobotCommandSamplePubSubType>());
  return eprosima::fastdds::dds::TypeSupport(new Guarded<msg::CommandSamplePubSubType>());
}

}  // namespace swirl::wire
