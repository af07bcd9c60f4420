// Internal: a fast, accurate simultaneous sine and cosine for joint angles (the hot spot of forward kinematics).
#pragma once

#include <cmath>

namespace vkc::detail {

/// sin(x) and cos(x) for double x: Cody-Waite reduction by pi/2 (three 33-bit parts of pi/2, exact for
/// |x| < 2^20) and the fdlibm minimax polynomials on [-pi/4, pi/4] (error below 1 ulp there); within about
/// 1 ulp of std::sin/std::cos. Falls back to the standard library for |x| >= 1e5 and non-finite x.
inline void fastSinCos(double x, double& s, double& c) {
  if (!(std::abs(x) < 1e5)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  constexpr double kInvPio2 = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;
  constexpr double kPio2_2 = 6.07710050630396597660e-11;
  constexpr double kPio2_3 = 2.02226624871116645580e-21;
  const double fn = std::nearbyint(x * kInvPio2);
  const double r = ((x - fn * kPio2_1) - fn * kPio2_2) - fn * kPio2_3;
  const double z = r * r;
  // fdlibm __kernel_sin / __kernel_cos coefficients.
  const double sp = r + r * z *
                            (-1.66666666666666324348e-01 +
                             z * (8.33333333332248946124e-03 +
                                  z * (-1.98412698298579493134e-04 +
                                       z * (2.75573137070700676789e-06 +
                                            z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
  const double cz = z * z *
                    (4.16666666666666019037e-02 +
                     z * (-1.38888888888741095749e-03 +
                          z * (2.48015872894767294178e-05 +
                               z * (-2.75573143513906633035e-07 +
                                    z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  const double cp = w + (((1.0 - w) - hz) + cz);  // fdlibm's compensated 1 - z/2 + z^2 C(z)
  switch (static_cast<long>(fn) & 3) {
    case 0: s = sp; c = cp; break;
    case 1: s = cp; c = -sp; break;
    case 2: s = -sp; c = -cp; break;
    default: s = -cp; c = sp; break;
  }
}

}  // namespace vkc::detail
