#pragma once
// Turns fuzzer bytes into values: bytes run out -> zeros. Doubles are drawn
// near the interesting places (inside a range, at and just past its bounds,
// the IEEE specials), or as raw bit patterns.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace fcs::fuzz {

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}

  bool empty() const { return n_ == 0; }
  std::uint8_t byte() {
    if (n_ == 0) return 0;
    --n_;
    return *p_++;
  }
  bool flag() { return byte() & 1; }
  template <class T>
  T raw() {
    T v{};
    const std::size_t k = n_ < sizeof(T) ? n_ : sizeof(T);
    std::memcpy(&v, p_, k);
    p_ += k;
    n_ -= k;
    return v;
  }
  /// A double for a quantity whose range bound is about `scale`.
  double real(double scale) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    switch (byte() % 4) {
      case 0: return raw<double>();  // any bit pattern: NaN payloads, Inf, denormals, huge
      case 1: return scale * static_cast<double>(raw<std::int16_t>()) / 16384.0;  // within +-2 scale
      case 2: {
        const double specials[] = {0.0,   -0.0,   scale, -scale, std::nextafter(scale, kInf),
                                   -std::nextafter(scale, kInf), kInf, -kInf,
                                   std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::max(),
                                   std::numeric_limits<double>::denorm_min(), -std::numeric_limits<double>::denorm_min()};
        return specials[byte() % (sizeof specials / sizeof specials[0])];
      }
      default: return static_cast<double>(raw<std::int8_t>());
    }
  }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
};

}  // namespace fcs::fuzz
