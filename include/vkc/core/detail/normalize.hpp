/// @file
/// @brief Overflow- and underflow-safe normalization of direction vectors (joint axes).
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace vkc::detail {

/// @brief Normalize a direction vector without overflow or underflow.
///
/// `v.normalized()` forms the squared norm, which overflows to infinity for entries above about 1e154 (the
/// result becomes zero) and underflows to zero below about 1e-154 (the vector is left unnormalized or taken for
/// zero). This divides by the largest absolute entry first, so every finite non-zero vector, however large or
/// small its entries, gets a unit result; only an exactly zero vector or one with a NaN or infinite entry fails.
/// (Eigen's stableNormalized() divides by the product of the largest magnitude and the scaled norm, which loses
/// precision when that product is subnormal; dividing in two steps keeps full precision.)
/// @tparam Derived the Eigen expression type of v.
/// @tparam OutDerived the Eigen type of unit (a writable vector of the same size).
/// @param v the vector to normalize (any fixed or dynamic size of double).
/// @param[out] unit the unit vector in v's direction; left unchanged when the function returns false.
/// @return true on success; false if v has a non-finite entry or all entries are exactly zero.
template <typename Derived, typename OutDerived>
bool robustNormalize(const Eigen::MatrixBase<Derived>& v, Eigen::MatrixBase<OutDerived>& unit) {
  if (v.size() == 0 || !v.allFinite()) return false;
  const double m = v.cwiseAbs().maxCoeff();
  if (!(m > 0.0)) return false;
  const auto scaled = (v / m).eval();  // largest magnitude is exactly 1: norm in [1, sqrt(n)], no overflow
  unit = scaled / scaled.norm();
  return true;
}

}  // namespace vkc::detail
