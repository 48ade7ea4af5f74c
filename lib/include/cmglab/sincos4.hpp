// sin and cos of four angles at once, vectorised, selected at run time for the CPU.
//
// The gimbal kinematics (eq. 3) need sin γ_i and cos γ_i of every gimbal at every evaluation;
// for the 4-CMG pyramid four scalar libm calls were ~40 ns of a ~100 ns steering step. SinCos4
// computes all eight in one pass of SIMD arithmetic:
//   1. Cody–Waite reduction r = x − kπ/2, k = round(2x/π), with π/2 split into 33 + 33 + 53
//      bits (W. J. Cody & W. Waite, Software Manual for the Elementary Functions, 1980, ch. 8):
//      k·(π/2)₁ and k·(π/2)₂ are exact for |k| < 2²⁰, and the reduced argument is carried as
//      r + r_lo (double-double);
//   2. sin r and cos r on |r| ≤ π/4 from their Taylor polynomials through r¹⁷ and r¹⁸
//      (truncation < 10⁻¹⁹, below 10⁻³ ulp), with the rounding error of 1 − r²/2 recovered;
//   3. the quadrant k mod 4 picks ±sin r / ±cos r.
// Accuracy: ≤ 2 ulp for |x| ≤ kSinCos4MaxArgument (tests/sincos4_test.cpp measures the worst
// error against quadruple precision over random arguments and arguments next to multiples of π/2;
// it is below 1 ulp). Larger or non-finite arguments go to std::sin/std::cos.
//
// Dispatch: an AVX2 variant (4 lanes in one register) where the CPU has AVX2, else the same code
// for baseline x86-64 (2 × 2 lanes), chosen once at the first call (cpuid via
// __builtin_cpu_supports); no -march flag is needed. Neither variant uses FMA and both perform
// the same IEEE operations in the same order, so the results are bit-identical on every CPU
// (tested).
//
//   double g[4] = {0.1, 0.2, 0.3, 0.4}, s[4], c[4];
//   cmglab::SinCos4(g, s, c);                 // s[i] = sin g[i], c[i] = cos g[i]
#pragma once

#include <atomic>

namespace cmglab {

// Arguments above this magnitude (about 2¹⁶·π/2) take the libm path.
inline constexpr double kSinCos4MaxArgument = 1.0e5;

// s[i] = sin x[i], c[i] = cos x[i] for i = 0..3. The arrays may not overlap.
void SinCos4(const double* x, double* s, double* c);

// The same for n angles (groups of four, the last one padded).
void SinCosN(const double* x, int n, double* s, double* c);

// The kinematics of four gimbals (eq. 3) in the same pass: from γ (4) and the axes h0, f0 (3×4,
// column-major), H and F (3×4, column-major) with h_i = c_i h0_i + s_i f0_i and
// f_i = c_i f0_i − s_i h0_i, and A = F Fᵀ (3×3, column-major), where s_i, c_i are SinCos4's.
// Every entry is the same bits as those expressions in Eigen (ComputeKinematics's general path):
// A_rs = ((p_0 + p_1) + p_2) + p_3 with p_i = F_ri F_si for rows r = 0, 1 and the upper entry of
// row 2, A_2s = (p_0 + p_1) + (p_2 + p_3) for the rest of row 2 — the orders of Eigen 3.4's lazy
// 3×4 · 4×3 product (packets down rows 0–1, a reduction for row 2), so A is symmetric only to
// rounding, exactly as before (tests/sincos4_test.cpp).
void Kinematics4(const double* gamma, const double* h0, const double* f0, double* H, double* F,
                 double* A);

namespace sincos_detail {
// The two variants behind SinCos4, for tests and benchmarks. SinCos4Avx2 may only be called when
// HasAvx2() is true.
void SinCos4Baseline(const double* x, double* s, double* c);
void SinCos4Avx2(const double* x, double* s, double* c);
void Kinematics4Baseline(const double* gamma, const double* h0, const double* f0, double* H,
                         double* F, double* A);
void Kinematics4Avx2(const double* gamma, const double* h0, const double* f0, double* H, double* F,
                     double* A);
bool HasAvx2();

// Run-time dispatch for the kernels compiled twice (here and in lib/src/indices): Dispatch<Fn,
// choose>::Call(args…) calls the variant choose() returns, chosen at the first call and kept in a
// relaxed atomic (every thread stores the same value). Both paths are tail calls, so the arguments
// are passed straight through (a function-local static's guard made GCC save and restore them on
// every call).
template <typename Fn, Fn (*choose)()>
struct Dispatch {
  static inline std::atomic<Fn> slot{nullptr};
  template <typename... Args>
  [[gnu::noinline]] static void First(Args... args) {
    const Fn fn = choose();
    slot.store(fn, std::memory_order_relaxed);
    fn(args...);
  }
  template <typename... Args>
  static void Call(Args... args) {
    const Fn fn = slot.load(std::memory_order_relaxed);
    if (__builtin_expect(fn == nullptr, 0)) return First(args...);
    fn(args...);
  }
};
}  // namespace sincos_detail

}  // namespace cmglab
