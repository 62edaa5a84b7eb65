#pragma once
// The type support every swirl endpoint registers: the generated one, except that a payload it cannot decode is
// dropped. The generated deserialize() catches only Fast CDR's NotEnoughMemoryException; any other exception
// (a bad parameter, an allocation failure) would escape into Fast DDS's receive thread and end the process.

#include <fastdds/dds/topic/TopicDataType.hpp>

namespace swirl::wire {

template <class Generated>
class Guarded : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (...) {  // a malformed sample from the wire: dropped, as a lost one would be
      return false;
    }
  }
};

}  // namespace swirl::wire
