// A DDS sample serialised with its generated PubSubType and read back, as on
// the wire (the mapping tests).
#pragma once

#include "ssrbias_msgsPubSubTypes.h"

#include <gtest/gtest.h>

namespace ssrbias::dds {

template <class PubSubType, class Msg>
Msg CdrRoundTrip(const Msg& in) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(const_cast<Msg*>(&in))());
  EXPECT_TRUE(type.serialize(const_cast<Msg*>(&in), &payload));
  Msg out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

}  // namespace ssrbias::dds
