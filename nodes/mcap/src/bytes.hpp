#pragma once
// Little-endian fields of MCAP records: appended to a byte vector (writer), or read
// from a span with bounds checks that throw FormatError at the file offset (readers).
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fcs/mcap/format.hpp"

namespace fcs::mcap::detail {

using Bytes = std::vector<std::uint8_t>;

template <class T>
inline void putLe(Bytes& out, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(v) >> (8 * i)));
}
inline void putU8(Bytes& out, std::uint8_t v) { out.push_back(v); }
inline void putU16(Bytes& out, std::uint16_t v) { putLe(out, v); }
inline void putU32(Bytes& out, std::uint32_t v) { putLe(out, v); }
inline void putU64(Bytes& out, std::uint64_t v) { putLe(out, v); }
inline void putRaw(Bytes& out, const void* data, std::size_t n) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  out.insert(out.end(), p, p + n);
}
/// MCAP string: u32 byte length, then UTF-8.
inline void putString(Bytes& out, const std::string& s) {
  putU32(out, static_cast<std::uint32_t>(s.size()));
  putRaw(out, s.data(), s.size());
}
/// Overwrites the u64 at `at` (a record's content length, known once the content is written).
inline void patchU64(Bytes& out, std::size_t at, std::uint64_t v) {
  for (std::size_t i = 0; i < 8; ++i) out[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}
/// Starts a record: opcode and a content length patched by endRecord; returns where the length is.
inline std::size_t beginRecord(Bytes& out, Op op) {
  putU8(out, static_cast<std::uint8_t>(op));
  const std::size_t at = out.size();
  putU64(out, 0);
  return at;
}
inline void endRecord(Bytes& out, std::size_t length_at) { patchU64(out, length_at, out.size() - length_at - 8); }

/// Reads fields from [data, data + size), which begins at byte `base` of `file`.
class Cursor {
 public:
  Cursor(const std::string& file, const std::uint8_t* data, std::size_t size, std::uint64_t base, const char* what)
      : file_(file), data_(data), size_(size), base_(base), what_(what) {}

  std::uint64_t offset() const { return base_ + pos_; }
  std::size_t remaining() const { return size_ - pos_; }
  bool done() const { return pos_ == size_; }

  template <class T>
  T le() {
    need(sizeof(T), "a field");
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<std::uint64_t>(data_[pos_ + i]) << (8 * i);
    pos_ += sizeof(T);
    return static_cast<T>(v);
  }
  std::uint8_t u8() { return le<std::uint8_t>(); }
  std::uint16_t u16() { return le<std::uint16_t>(); }
  std::uint32_t u32() { return le<std::uint32_t>(); }
  std::uint64_t u64() { return le<std::uint64_t>(); }
  std::string string() {
    const std::uint32_t n = u32();
    need(n, "a string");
    std::string s(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return s;
  }
  /// n bytes in place.
  const std::uint8_t* raw(std::size_t n, const char* field) {
    need(n, field);
    const std::uint8_t* p = data_ + pos_;
    pos_ += n;
    return p;
  }
  [[noreturn]] void fail(const std::string& why) const { throw FormatError(file_, offset(), why); }

 private:
  void need(std::uint64_t n, const char* field) const {
    if (n > size_ - pos_)
      fail(std::string(what_) + ": " + field + " of " + std::to_string(n) + " bytes runs past its end (" +
           std::to_string(size_ - pos_) + " bytes left)");
  }
  const std::string& file_;
  const std::uint8_t* data_;
  std::size_t size_;
  std::uint64_t base_;
  const char* what_;
  std::size_t pos_ = 0;
};

}  // namespace fcs::mcap::detail
