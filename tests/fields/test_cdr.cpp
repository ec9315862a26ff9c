// fcs/msg/cdr.hpp against the fastddsgen PubSubTypes, for every IDL struct: encodeCdr gives
// the bytes the PubSubType's serialize puts in a fresh payload, whatever its buffer held
// before; decodeCdr reads the PubSubType's bytes back to the same sample and refuses a
// payload cut short. fcs_sim writes and reads its MCAP files with cdr.hpp alone.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "fcs/msg/cdr.hpp"
#include "fcs/msg/pubsub_types.hpp"
#include "filled.hpp"

namespace {

namespace msg = fcs::msg;
using fcs::test::filled;
using fcs::test::forEveryStruct;

/// What the PubSubType of T serializes m to (the node set's samples on the wire).
template <class Info, class T = typename Info::Type>
std::vector<std::uint8_t> pubSubBytes(T m) {
  typename Info::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(&m, &payload)) << Info::kName;
  return {payload.data, payload.data + payload.length};
}

TEST(Cdr, EncodeGivesThePubSubTypesBytesForEveryStruct) {
  std::size_t structs = 0;
  forEveryStruct([&](auto info) {
    using T = typename decltype(info)::Type;
    const T m = filled<T>();
    std::vector<std::uint8_t> ours;
    msg::encodeCdr(m, ours);
    EXPECT_EQ(ours, pubSubBytes<decltype(info)>(m)) << decltype(info)::kName;
    ++structs;
  });
  EXPECT_EQ(structs, msg::fields::kTables.size());
}

TEST(Cdr, EncodeIntoABufferThatHeldOtherBytesLeavesNoneOfThemInThePadding) {
  // Header's u16 version is followed by padding up to its u64 stamp_ns: Fast CDR skips it.
  forEveryStruct([&](auto info) {
    using T = typename decltype(info)::Type;
    const T m = filled<T>();
    std::vector<std::uint8_t> fresh, reused(4096, 0xA5);
    msg::encodeCdr(m, fresh);
    msg::encodeCdr(m, reused);
    EXPECT_EQ(reused, fresh) << decltype(info)::kName;
  });
}

TEST(Cdr, DecodeReadsThePubSubTypesBytesBackToTheSameSample) {
  forEveryStruct([&](auto info) {
    using T = typename decltype(info)::Type;
    const std::vector<std::uint8_t> wire = pubSubBytes<decltype(info)>(filled<T>());
    T back;
    ASSERT_TRUE(msg::decodeCdr(wire.data(), wire.size(), back)) << decltype(info)::kName;
    std::vector<std::uint8_t> again;
    msg::encodeCdr(back, again);
    EXPECT_EQ(again, wire) << decltype(info)::kName;  // every bit, -0.0 and the extremes too
  });
}

TEST(Cdr, DecodeRefusesAPayloadCutShort) {
  forEveryStruct([&](auto info) {
    using T = typename decltype(info)::Type;
    const std::vector<std::uint8_t> wire = pubSubBytes<decltype(info)>(filled<T>());
    T back;
    EXPECT_FALSE(msg::decodeCdr(wire.data(), wire.size() - 1, back)) << decltype(info)::kName;
    EXPECT_FALSE(msg::decodeCdr(wire.data(), 2, back)) << decltype(info)::kName << ": half an encapsulation";
  });
}

}  // namespace
