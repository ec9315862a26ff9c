#pragma once
// Every struct of the generated field table, and a sample of each with a distinct value in
// every field: for the tests of what the fastddsgen types go through (test_fields.cpp,
// test_cdr.cpp).
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "fcs/msg/fields.hpp"

namespace fcs::test {

namespace msg = fcs::msg;
using fcs::msg::fields::Field;

/// Calls f(TypeInfo<T>{}) for every struct of the generated table.
template <class F>
void forEveryStruct(F&& f) {
  for (const msg::fields::Table& t : msg::fields::kTables) ASSERT_TRUE(msg::visitType(t.name, f)) << t.name;
}

/// A distinct value in every field: doubles that need all 17 digits, the extremes of a
/// double, integers, booleans both ways, every enumerator, strings with a comma and a quote.
template <class Msg>
Msg filled() {
  Msg m;
  std::size_t i = 0;
  const double specials[] = {-0.0, DBL_MAX, -DBL_MIN, 5e-324, 0.1, 1.0 / 3.0, -2.5e-300};
  msg::visitFields(m, [&](const Field& f, auto& v) {
    using T = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<T, bool>) {
      v = i % 2 == 1;
    } else if constexpr (std::is_enum_v<T>) {
      v = static_cast<T>(i % msg::enumeratorCount<T>());
    } else if constexpr (std::is_floating_point_v<T>) {
      v = i < std::size(specials) ? specials[i] : std::nextafter(static_cast<double>(i) / 7.0, 1e9);
    } else if constexpr (std::is_integral_v<T>) {
      v = static_cast<T>(i % 2 ? std::numeric_limits<T>::max() - static_cast<T>(i) : static_cast<T>(i));
    } else if constexpr (std::is_same_v<T, std::string>) {
      v = std::string("n,\"") + f.name;
    } else {
      v = (std::string("n,\"") + f.name).substr(0, T::max_size);
    }
    ++i;
  });
  return m;
}

}  // namespace fcs::test
