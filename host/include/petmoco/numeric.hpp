// SPDX-License-Identifier: MIT
// Checked conversions from a double (a value read from a file or a wire) to an integer type:
// never an unchecked float-to-integer cast, whose result is undefined out of range.
#pragma once

#include <cmath>
#include <limits>
#include <type_traits>

namespace petmoco {

/// True, with `out` set, if `value` is finite, a whole number and within [lo, hi]; else false
/// and `out` is left alone. Allocation-free, never throws.
template <typename T>
bool toIntegral(double value, T lo, T hi, T& out) noexcept {
  static_assert(std::is_integral_v<T>, "toIntegral converts to integer types");
  if (!std::isfinite(value) || value != std::floor(value)) return false;
  // Compare in long double: every bound of a 64-bit integer is exact there (x86-64's 64-bit
  // mantissa) or is a power of two (the unsigned maximum plus one), so no rounding admits a value
  // one past the range.
  const long double v = static_cast<long double>(value);
  if (v < static_cast<long double>(lo) || v > static_cast<long double>(hi)) return false;
  out = static_cast<T>(value);
  return true;
}

/// toIntegral over the whole range of T.
template <typename T>
bool toIntegral(double value, T& out) noexcept {
  return toIntegral(value, std::numeric_limits<T>::lowest(), std::numeric_limits<T>::max(), out);
}

/// Rounds `value` to the nearest whole number, then as toIntegral.
template <typename T>
bool roundToIntegral(double value, T lo, T hi, T& out) noexcept {
  return std::isfinite(value) && toIntegral(std::nearbyint(value), lo, hi, out);
}

}  // namespace petmoco
