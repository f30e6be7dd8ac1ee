#pragma once
// sin and cos of a joint angle, private to the algorithms.
//
// Why not libm: glibc's sincos costs about 24 ns per call on these machines, more
// than half of a 7-DoF forward-kinematics pass. Joint angles are moderate, so a
// Cody-Waite reduction to [-pi/4, pi/4] and Taylor polynomials (truncation below
// 1e-19) give results within a few ulp at a fraction of the cost. Huge, infinite
// or NaN angles fall back to libm.
#include <cmath>
#include <cstdint>

namespace crisp::detail {

[[gnu::always_inline]] inline void jointSinCos(double x, double& s, double& c) {
  if (!(std::abs(x) < 1e5)) {
    ::sincos(x, &s, &c);
    return;
  }
  // k = round(x / (pi/2)) with the 1.5 * 2^52 trick (no SSE4.1 round instruction
  // needed); pi/2 split in three so that k * part is exact for |k| < 2^20.
  constexpr double kTwoOverPi = 0.636619772367581343076;
  constexpr double kRoundingShift = 6755399441055744.0;
  constexpr double kPiOver2Hi = 1.57079632673412561417e+00;   // first 33 bits
  constexpr double kPiOver2Mid = 6.07710050630396597660e-11;  // next 33 bits
  constexpr double kPiOver2Lo = 2.02226624879595063154e-21;   // remainder
  const double k = (x * kTwoOverPi + kRoundingShift) - kRoundingShift;
  const double r = ((x - k * kPiOver2Hi) - k * kPiOver2Mid) - k * kPiOver2Lo;
  const double z = r * r;
  // Taylor coefficients (-1)^n / (2n+1)! and (-1)^n / (2n)!.
  const double sin_r = r + r * z *
                               (-1.66666666666666666667e-01 +
                                z * (8.33333333333333333333e-03 +
                                     z * (-1.98412698412698412698e-04 +
                                          z * (2.75573192239858906526e-06 +
                                               z * (-2.50521083854417187751e-08 +
                                                    z * (1.60590438368216145994e-10 +
                                                         z * (-7.64716373181981647590e-13 +
                                                              z * 2.81145725434552076320e-15)))))));
  const double cos_r = 1.0 - 0.5 * z +
                       z * z *
                           (4.16666666666666666667e-02 +
                            z * (-1.38888888888888888889e-03 +
                                 z * (2.48015873015873015873e-05 +
                                      z * (-2.75573192239858906526e-07 +
                                           z * (2.08767569878680989792e-09 +
                                                z * (-1.14707455977297247139e-11 +
                                                     z * (4.77947733238738529744e-14 +
                                                          z * -1.56192069685862264622e-16)))))));
  // Quadrant without branches: random angles would mispredict a switch.
  const int quadrant = static_cast<int>(static_cast<std::int64_t>(k) & 3);
  const int swap = quadrant & 1;
  constexpr double kSinSign[4] = {1.0, 1.0, -1.0, -1.0};
  constexpr double kCosSign[4] = {1.0, -1.0, -1.0, 1.0};
  const double values[2] = {sin_r, cos_r};
  s = kSinSign[quadrant] * values[swap];
  c = kCosSign[quadrant] * values[swap ^ 1];
}

}  // namespace crisp::detail
