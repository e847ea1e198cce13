// Whether two values, or two vectors of them, hold the same bits: `==` takes -0 for 0 and a NaN
// for unequal to itself, so a check that a result may be reused (the same inputs, bit for bit)
// compares the object representations instead.
#pragma once

#include <cstring>
#include <type_traits>
#include <vector>

namespace ember {

template <class T>
requires std::is_trivially_copyable_v<T>
[[nodiscard]] bool same_bits(const T& a, const T& b) {
  // The representation is the point (doubles and Vecs have no padding).
  return std::memcmp(&a, &b, sizeof(T)) == 0;  // NOLINT(bugprone-suspicious-memory-comparison)
}

template <class T>
requires std::is_trivially_copyable_v<T>
[[nodiscard]] bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

}  // namespace ember
