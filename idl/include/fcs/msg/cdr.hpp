#pragma once
// A topic sample's CDR payload as Fast DDS sends it and MCAP (message encoding "cdr") stores
// it: the 4-byte encapsulation header, then the fastddsgen type's serialize(Cdr&). These are
// the calls the generated NAMEPubSubType::serialize/deserialize make, through Fast CDR alone,
// so a program that only writes or reads recordings (fcs_sim) needs no Fast DDS library.
// tests/fields/test_cdr.cpp holds the bytes equal to the PubSubType's for every struct.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

namespace fcs::msg {

/// The payload of m into out (its size the payload's). Fast CDR skips alignment padding
/// without writing it: out is zeroed first, as a fresh SerializedPayload_t (calloc) is.
/// Reuses out's storage: no allocation once it has held the largest sample.
template <class Msg>
void encodeCdr(const Msg& m, std::vector<std::uint8_t>& out) {
  // The PubSubType's m_typeSize: the largest sample, aligned to 4, plus the encapsulation.
  std::size_t size = Msg::getMaxCdrSerializedSize();
  size += eprosima::fastcdr::Cdr::alignment(size, 4) + 4;
  out.assign(size, 0);
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(out.data()), out.size());
  eprosima::fastcdr::Cdr ser(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  ser.serialize_encapsulation();
  m.serialize(ser);  // cannot run out of room: the buffer holds the largest sample
  out.resize(ser.getSerializedDataLength());
}

/// m from a payload (either endianness, as its encapsulation says); false when the bytes
/// end before the sample does or the encapsulation is not CDR.
template <class Msg>
bool decodeCdr(const std::uint8_t* data, std::size_t size, Msg& m) {
  // FastBuffer takes a mutable pointer; deserializing only reads through it.
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(const_cast<std::uint8_t*>(data)), size);
  eprosima::fastcdr::Cdr deser(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    deser.read_encapsulation();
    m.deserialize(deser);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
  return true;
}

}  // namespace fcs::msg
