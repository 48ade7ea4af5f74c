// SinCos4: vectorised sin/cos of four angles with run-time CPU dispatch (see sincos4.hpp).
// Written with GCC/Clang vector extensions; the same kernel is compiled twice, for baseline
// x86-64 and for AVX2. No FMA (neither variant enables it), so both round identically.
#include "cmglab/sincos4.hpp"

#include <cmath>
#include <cstring>

#include "sincos_lanes.hpp"

namespace cmglab {

namespace {

using internal::sincos_lanes::SinCosLanes;
using internal::sincos_lanes::V4d;
using internal::sincos_lanes::V4l;
using internal::sincos_lanes::V4s;

#define CMGLAB_SHUF(a, b, i, j, k, l) __builtin_shufflevector(a, b, i, j, k, l)

// Σ_i p_i over the four lanes of each of p, q, u, v: lane 0 of the result is p's sum, … (a 4×4
// transpose, then the additions). seq: ((x0 + x1) + x2) + x3; pair: (x0 + x1) + (x2 + x3).
inline __attribute__((always_inline)) void LaneSums(const V4d& p, const V4d& q, const V4d& u,
                                                    const V4d& v, V4d* seq, V4d* pair) {
  const V4d t0 = CMGLAB_SHUF(p, q, 0, 4, 2, 6), t1 = CMGLAB_SHUF(p, q, 1, 5, 3, 7);
  const V4d t2 = CMGLAB_SHUF(u, v, 0, 4, 2, 6), t3 = CMGLAB_SHUF(u, v, 1, 5, 3, 7);
  const V4d x0 = CMGLAB_SHUF(t0, t2, 0, 1, 4, 5), x1 = CMGLAB_SHUF(t1, t3, 0, 1, 4, 5);
  const V4d x2 = CMGLAB_SHUF(t0, t2, 2, 3, 6, 7), x3 = CMGLAB_SHUF(t1, t3, 2, 3, 6, 7);
  const V4d x01 = x0 + x1;
  *seq = (x01 + x2) + x3;
  if (pair) *pair = x01 + (x2 + x3);
}

inline __attribute__((always_inline)) void Load4(const double* p, V4d* v) {
  std::memcpy(v, p, sizeof *v);
}

inline __attribute__((always_inline)) void Store4(const V4d& v, double* p) {
  std::memcpy(p, &v, sizeof v);
}

// Eq. (3) for four gimbals, and A = F Fᵀ (sincos4.hpp states what is computed and in which
// order). Column-major 3×4 H, F as three vectors of four: flat entry j = r + 3i is gimbal i = j/3,
// so the lanes of vector m take c and s of gimbals (0 0 0 1), (1 1 2 2), (2 3 3 3).
// Columns: h = c h0 + s f0, f = c f0 − s h0 (eq. 3) for the four flat entries of one vector.
inline __attribute__((always_inline)) void Columns(const V4d& c, const V4d& s, const double* h0,
                                                   const double* f0, double* H, double* F, V4d* f) {
  V4d h0m, f0m;
  Load4(h0, &h0m);
  Load4(f0, &f0m);
  Store4(c * h0m + s * f0m, H);
  *f = c * f0m - s * h0m;
  Store4(*f, F);
}

inline __attribute__((always_inline)) void KinematicsKernel(const V4d& s, const V4d& c,
                                                            const double* h0, const double* f0,
                                                            double* H, double* F, double* Ap) {
  V4d F0, F1, F2;
  Columns(CMGLAB_SHUF(c, c, 0, 0, 0, 1), CMGLAB_SHUF(s, s, 0, 0, 0, 1), h0, f0, H, F, &F0);
  Columns(CMGLAB_SHUF(c, c, 1, 1, 2, 2), CMGLAB_SHUF(s, s, 1, 1, 2, 2), h0 + 4, f0 + 4, H + 4,
          F + 4, &F1);
  Columns(CMGLAB_SHUF(c, c, 2, 3, 3, 3), CMGLAB_SHUF(s, s, 2, 3, 3, 3), h0 + 8, f0 + 8, H + 8,
          F + 8, &F2);
  // Rows of F (lane i = gimbal i): row r is flat entries r, r + 3, r + 6, r + 9.
  // F[0] = (F00 F10 F20 F01), F[1] = (F11 F21 F02 F12), F[2] = (F22 F03 F13 F23).
  const V4d row0 = CMGLAB_SHUF(CMGLAB_SHUF(F0, F1, 0, 3, 6, 6), F2, 0, 1, 2, 5);
  const V4d row1 = CMGLAB_SHUF(CMGLAB_SHUF(F0, F1, 1, 4, 7, 7), F2, 0, 1, 2, 6);
  const V4d row2 = CMGLAB_SHUF(CMGLAB_SHUF(F0, F1, 2, 5, 5, 5), F2, 0, 1, 4, 7);
  V4d s1, s2, p2;
  // A_00 A_01 A_02 A_11 and A_12 in ((·+·)+·)+· order, A_20 A_21 A_22 in (·+·)+(·+·) order:
  // the orders of Eigen's F * F.transpose() for a 3×4 F (kinematics.hpp).
  LaneSums(row0 * row0, row0 * row1, row0 * row2, row1 * row1, &s1, nullptr);
  const V4d p12 = row1 * row2;
  LaneSums(p12, row0 * row2, p12, row2 * row2, &s2, &p2);
  const V4d m = CMGLAB_SHUF(s2, p2, 0, 5, 6, 7);  // A_12 A_20 A_21 A_22
  const V4d a0 = CMGLAB_SHUF(s1, m, 0, 1, 5, 1), a1 = CMGLAB_SHUF(s1, m, 3, 6, 2, 4);
  Store4(a0, Ap);
  Store4(a1, Ap + 4);
  Ap[8] = m[3];
}

// Whether every lane is within the reduction's range (false for NaN, ±∞): one compare of the
// four lanes and one reduction.
inline __attribute__((always_inline)) bool InRange(const V4d& x) {
  const V4l magnitude = {~0ull >> 1, ~0ull >> 1, ~0ull >> 1, ~0ull >> 1};
  const V4s ok = (V4s)((V4d)((V4l)x & magnitude) <= kSinCos4MaxArgument);
  const V4s both = ok & CMGLAB_SHUF(ok, ok, 2, 3, 0, 1);
  return (both[0] & both[1]) != 0;
}

// Scalar libm for arguments outside the reduction's range (and NaN, ±∞).
void LibmSinCos4(const double* x, double* s, double* c) {
  for (int i = 0; i < 4; ++i) {
    s[i] = std::sin(x[i]);
    c[i] = std::cos(x[i]);
  }
}

inline __attribute__((always_inline)) void SinCos4Body(const double* xp, double* sp, double* cp) {
  V4d x, s, c;
  std::memcpy(&x, xp, sizeof x);
  if (!InRange(x)) return LibmSinCos4(xp, sp, cp);
  SinCosLanes(x, &s, &c);
  std::memcpy(sp, &s, sizeof s);
  std::memcpy(cp, &c, sizeof c);
}

// The kinematics from libm's sin/cos (out of line: rare, and its frame stays off the fast path).
[[gnu::noinline, gnu::cold]] void LibmKinematics(const double* g, const double* h0,
                                                 const double* f0, double* H, double* F,
                                                 double* A) {
  double sb[4], cb[4];
  LibmSinCos4(g, sb, cb);
  V4d s, c;
  std::memcpy(&s, sb, sizeof s);
  std::memcpy(&c, cb, sizeof c);
  KinematicsKernel(s, c, h0, f0, H, F, A);
}

inline __attribute__((always_inline)) void Kinematics(const double* g, const double* h0,
                                                      const double* f0, double* H, double* F,
                                                      double* A) {
  V4d x, s, c;
  std::memcpy(&x, g, sizeof x);
  if (!InRange(x)) return LibmKinematics(g, h0, f0, H, F, A);
  SinCosLanes(x, &s, &c);
  KinematicsKernel(s, c, h0, f0, H, F, A);
}

using SinCos4Fn = void (*)(const double*, double*, double*);
using Kinematics4Fn = void (*)(const double*, const double*, const double*, double*, double*,
                               double*);

SinCos4Fn Resolve() {
  return sincos_detail::HasAvx2() ? &sincos_detail::SinCos4Avx2 : &sincos_detail::SinCos4Baseline;
}
Kinematics4Fn ResolveKinematics() {
  return sincos_detail::HasAvx2() ? &sincos_detail::Kinematics4Avx2
                                  : &sincos_detail::Kinematics4Baseline;
}

}  // namespace

namespace sincos_detail {

void SinCos4Baseline(const double* x, double* s, double* c) { SinCos4Body(x, s, c); }

void Kinematics4Baseline(const double* gamma, const double* h0, const double* f0, double* H,
                         double* F, double* A) {
  Kinematics(gamma, h0, f0, H, F, A);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
__attribute__((target("avx2"))) void SinCos4Avx2(const double* x, double* s, double* c) {
  SinCos4Body(x, s, c);
}

__attribute__((target("avx2"))) void Kinematics4Avx2(const double* gamma, const double* h0,
                                                     const double* f0, double* H, double* F,
                                                     double* A) {
  Kinematics(gamma, h0, f0, H, F, A);
}

bool HasAvx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
}
#else
void SinCos4Avx2(const double* x, double* s, double* c) { SinCos4Baseline(x, s, c); }
void Kinematics4Avx2(const double* gamma, const double* h0, const double* f0, double* H, double* F,
                     double* A) {
  Kinematics4Baseline(gamma, h0, f0, H, F, A);
}
bool HasAvx2() { return false; }
#endif

}  // namespace sincos_detail

void SinCos4(const double* x, double* s, double* c) {
  sincos_detail::Dispatch<SinCos4Fn, &Resolve>::Call(x, s, c);
}

void Kinematics4(const double* gamma, const double* h0, const double* f0, double* H, double* F,
                 double* A) {
  sincos_detail::Dispatch<Kinematics4Fn, &ResolveKinematics>::Call(gamma, h0, f0, H, F, A);
}

void SinCosN(const double* x, int n, double* s, double* c) {
  int i = 0;
  for (; i + 4 <= n; i += 4) SinCos4(x + i, s + i, c + i);
  if (i == n) return;
  double xb[4] = {0, 0, 0, 0}, sb[4], cb[4];
  for (int j = i; j < n; ++j) xb[j - i] = x[j];
  SinCos4(xb, sb, cb);
  for (int j = i; j < n; ++j) s[j] = sb[j - i], c[j] = cb[j - i];
}

}  // namespace cmglab
