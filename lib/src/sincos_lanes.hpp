// SinCosLanes: the sin/cos kernel behind SinCos4 (sincos4.hpp), lane by lane on a GCC vector
// of four doubles, for the kernels that keep their vectors in registers (SinCos4, Kinematics4 and
// the batched steering step, lib/src/sim/torque_batch4.cpp). Not part of the public API. Include it
// only in a file compiled as sincos4.cpp is: without FMA, so every variant rounds identically.
#pragma once

namespace cmglab::internal::sincos_lanes {

typedef double V4d __attribute__((vector_size(32)));
typedef unsigned long long V4l __attribute__((vector_size(32)));
typedef long long V4s __attribute__((vector_size(32)));  // lane masks of comparisons

// 1/n! rounded to double (n! is exact in double up to 18!).
constexpr double InvFactorial(int n) {
  double f = 1;
  for (int i = 2; i <= n; ++i) f *= i;
  return 1.0 / f;
}

// clang-format off
// π/2 = kPio2Hi + kPio2Mid + kPio2Lo: the first two have 33 significant bits (k·part exact for
// |k| < 2²⁰), the last is the rest rounded to double (total error ~1e-37).
constexpr double kPio2Hi  = 1.5707963267341256;        // 0x3FF921FB54400000
constexpr double kPio2Mid = 6.077100506303966e-11;     // 0x3DD0B4611A600000
constexpr double kPio2Lo  = 2.0222662487959506e-21;
constexpr double kTwoOverPi = 0.6366197723675814;
constexpr double kShifter = 6755399441055744.0;        // 1.5·2⁵²: (y + S) − S = round(y)
// clang-format on

// s = sin x, c = cos x lane by lane (always inlined: vectors never cross a call, so no ABI
// question arises for the baseline variant).
inline __attribute__((always_inline)) void SinCosLanes(const V4d& x, V4d* sp, V4d* cp) {
  // k = round(2x/π); the low bits of y's mantissa hold k modulo 2⁵¹ (so k mod 4 for k < 0 too).
  const V4d y = x * kTwoOverPi + kShifter;
  const V4d k = y - kShifter;
  const V4l q = (V4l)y;
  // r + r_lo = x − k π/2. r1 and w are exact; (r2, e) is the exact sum r1 − w (Knuth's TwoSum).
  const V4d r1 = x - k * kPio2Hi;
  const V4d w = k * kPio2Mid;
  const V4d r2 = r1 - w;
  const V4d bb = r2 - r1;
  const V4d e = (r1 - (r2 - bb)) - (w + bb);
  const V4d lo = e - k * kPio2Lo;
  const V4d r = r2 + lo;
  const V4d r_lo = lo - (r - r2);
  // sin(r + r_lo) ≈ r + r³ S(r²) + r_lo, cos(r + r_lo) ≈ 1 − r²/2 + r⁴ C(r²) − r r_lo
  // (Taylor series; the dropped terms are below 2e-19 on |r| ≤ π/4).
  const V4d z = r * r;
  V4d ps = z * -InvFactorial(17) + InvFactorial(15);
  ps = ps * z - InvFactorial(13);
  ps = ps * z + InvFactorial(11);
  ps = ps * z - InvFactorial(9);
  ps = ps * z + InvFactorial(7);
  ps = ps * z - InvFactorial(5);
  ps = ps * z + InvFactorial(3);  // ps = −S(z) up to sign: sin r = r − r³ ps
  const V4d sin_r = r - ((r * z) * ps - r_lo);
  V4d pc = z * InvFactorial(18) - InvFactorial(16);
  pc = pc * z + InvFactorial(14);
  pc = pc * z - InvFactorial(12);
  pc = pc * z + InvFactorial(10);
  pc = pc * z - InvFactorial(8);
  pc = pc * z + InvFactorial(6);
  pc = pc * z - InvFactorial(4);  // cos r = 1 − z/2 − z² pc
  const V4d hz = 0.5 * z;
  const V4d one_minus = 1.0 - hz;
  // (1 − one_minus) − hz is the rounding error of 1 − hz (exact: Sterbenz)
  const V4d cos_r = one_minus + (((1.0 - one_minus) - hz) - ((z * z) * pc + r * r_lo));
  // Quadrant: sin x = (sin r, cos r, −sin r, −cos r)[k mod 4], cos x = (cos r, −sin r, −cos r,
  // sin r)[k mod 4].
  const V4l one = {1, 1, 1, 1};
  const V4l swap = -(q & one);
  const V4l sin_sign = (q & 2) << 62;
  const V4l cos_sign = ((q + one) & 2) << 62;
  const V4l sin_bits = (V4l)sin_r, cos_bits = (V4l)cos_r;
  *sp = (V4d)(((cos_bits & swap) | (sin_bits & ~swap)) ^ sin_sign);
  *cp = (V4d)(((sin_bits & swap) | (cos_bits & ~swap)) ^ cos_sign);
}

}  // namespace cmglab::internal::sincos_lanes
