// The lanes of the batched torque loop (torque_batch4.cpp): the vector helpers, the command,
// the kinematics, the conditioning and the statistics of RunLoop (torque_simulation.cpp), four
// runs at a time. Not part of the public API; include it only in a file compiled as
// torque_batch4.cpp is (without FMA, the loop inlined into a baseline and an AVX2 variant).
#pragma once

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "../sincos_lanes.hpp"
#include "cmglab/kinematics.hpp"
#include "cmglab/sim/torque_profile.hpp"
#include "cmglab/sim/torque_simulation.hpp"
#include "cmglab/symmetric_eigen3.hpp"

// The helpers below take and return vectors by value; every one is always inlined into one of the
// two variants, so no vector crosses a call and GCC's note on the ABI of AVX-sized vectors does
// not apply. (The pragma holds for the rest of the including file: torque_batch4.cpp and
// torque_batch_indices.hpp rely on it.)
#pragma GCC diagnostic ignored "-Wpsabi"
// Every V4d kept in memory is declared alignas(32): in this file's baseline compilation GCC gives
// the 32-byte vector type 16-byte alignment, while the AVX2 variant accesses it with aligned
// 32-byte moves (a vector<Term> without it crashed there).

namespace cmglab::internal::batch {

using internal::sincos_lanes::SinCosLanes;
using internal::sincos_lanes::V4d;
using internal::sincos_lanes::V4l;
using Mask = decltype(V4d{} < V4d{});  // lane masks of comparisons (all bits set = true)

#define CMGLAB_BATCH_INLINE inline __attribute__((always_inline))

constexpr double kInf = std::numeric_limits<double>::infinity();

CMGLAB_BATCH_INLINE V4d Splat(double x) { return V4d{x, x, x, x}; }
CMGLAB_BATCH_INLINE V4d Select(const Mask& m, const V4d& a, const V4d& b) {
  return (V4d)(((V4l)a & (V4l)m) | ((V4l)b & ~(V4l)m));
}
CMGLAB_BATCH_INLINE bool All(const Mask& m) { return (m[0] & m[1] & m[2] & m[3]) != 0; }
CMGLAB_BATCH_INLINE bool Any(const Mask& m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }
CMGLAB_BATCH_INLINE V4d Abs(const V4d& x) {
  const V4l magnitude = {~0ull >> 1, ~0ull >> 1, ~0ull >> 1, ~0ull >> 1};
  return (V4d)((V4l)x & magnitude);
}
// std::max(a, b) and std::min(a, b) lane by lane: (a < b) ? b : a and (b < a) ? b : a.
CMGLAB_BATCH_INLINE V4d Max(const V4d& a, const V4d& b) { return Select(a < b, b, a); }
CMGLAB_BATCH_INLINE V4d Min(const V4d& a, const V4d& b) { return Select(b < a, b, a); }
CMGLAB_BATCH_INLINE V4d Sqrt(const V4d& x) {
  return V4d{std::sqrt(x[0]), std::sqrt(x[1]), std::sqrt(x[2]), std::sqrt(x[3])};
}
// Lane j is finite in every one of x[0…n−1] (AllFinite's Σ x·0 == 0, per lane).
template <int n>
CMGLAB_BATCH_INLINE Mask Finite(const V4d* x) {
  V4d s = x[0] * 0.0;
  for (int i = 1; i < n; ++i) s = s + x[i] * 0.0;
  return s == 0.0;
}

// TorqueProfile::Sequence for four profiles of one shape: the same anchors (libm, per lane), the
// same recurrence and the same summation (SumChannel) per lane.
class alignas(32) SequenceLanes {
 public:
  // False if the profiles differ in shape or have a table (the batch is then not run).
  // recurrence: TorqueRunOptions::torque_recurrence (else every step is an anchor: libm's sin of
  // the argument TorqueProfile::Evaluate forms, the same bits as Evaluate).
  bool Init(const TorqueProfile* const* p, double dt, bool recurrence) {
    dt_ = dt;
    recurrence_ = recurrence;
    for (int c = 0; c < 3; ++c) {
      const size_t n = p[0]->sinusoids(c).size();
      const bool has_constant = p[0]->has_constant(c);
      begin_[c] = terms_.size();
      for (int j = 0; j < 4; ++j)
        if (p[j]->channels() != 3 || p[j]->has_table() || p[j]->sinusoids(c).size() != n ||
            p[j]->has_constant(c) != has_constant)
          return false;
      has_constant_[c] = has_constant;
      for (int j = 0; j < 4; ++j) constant_[c][j] = p[j]->constant(c);
      for (size_t m = 0; m < n; ++m) {
        Term t{};
        for (int j = 0; j < 4; ++j) {
          const TorqueProfile::Sinusoid& s = p[j]->sinusoids(c)[m];
          const double step = s.frequency * dt;
          t.amplitude[j] = s.amplitude, t.frequency[j] = s.frequency, t.phase[j] = s.phase;
          t.sin_step[j] = std::sin(step), t.cos_step[j] = std::cos(step);
        }
        terms_.push_back(t);
      }
      end_[c] = terms_.size();
    }
    return true;
  }

  CMGLAB_BATCH_INLINE void Evaluate(long k, V4d u[3]) {
    if (!recurrence_ || k != last_ + 1 || k % TorqueProfile::Sequence::kAnchorEvery == 0) {
      const double t = k * dt_;
      for (Term& term : terms_)
        for (int j = 0; j < 4; ++j) {
          const double x = term.frequency[j] * t + term.phase[j];
          term.sin[j] = std::sin(x);
          term.cos[j] = std::cos(x);
        }
    } else {
      for (Term& term : terms_) {
        const V4d s = term.sin * term.cos_step + term.cos * term.sin_step;
        term.cos = term.cos * term.cos_step - term.sin * term.sin_step;
        term.sin = s;
      }
    }
    last_ = k;
    for (int c = 0; c < 3; ++c) {
      bool started = has_constant_[c];
      V4d v = started ? constant_[c] : Splat(0.0);
      for (size_t m = begin_[c]; m < end_[c]; ++m) {
        const V4d x = terms_[m].amplitude * terms_[m].sin;
        v = started ? v + x : x;
        started = true;
      }
      u[c] = v;
    }
  }

 private:
  struct alignas(32) Term {
    V4d amplitude, frequency, phase, sin, cos, sin_step, cos_step;
  };
  std::vector<Term> terms_;
  size_t begin_[3], end_[3];
  bool has_constant_[3];
  alignas(32) V4d constant_[3];
  double dt_ = 0;
  long last_ = -2;
  bool recurrence_ = true;
};

// F and A = FFᵀ of four runs (Kinematics4: eq. 3 with SinCosLanes, A in Eigen's orders).
// h only for a law that reads it (ComputeKinematics<true>); norm = ‖A‖, which the conditioning and
// the determinant data both need, formed once.
struct alignas(32) KinematicsLanes {
  alignas(32) V4d f[3][4];  // f[r][i] = F(r, i)
  alignas(32) V4d h[3][4];  // h[r][i] = H(r, i)
  alignas(32) V4d a[9];     // A, column-major
  alignas(32) V4d norm;     // ‖A‖ (Eigen's Matrix3d::norm)
};

// Σ_i x_i y_i over the four gimbals: ((p0 + p1) + p2) + p3, and (p0 + p1) + (p2 + p3).
CMGLAB_BATCH_INLINE V4d SumInSequence(const V4d* x, const V4d* y) {
  return ((x[0] * y[0] + x[1] * y[1]) + x[2] * y[2]) + x[3] * y[3];
}
CMGLAB_BATCH_INLINE V4d SumInPairs(const V4d* x, const V4d* y) {
  return (x[0] * y[0] + x[1] * y[1]) + (x[2] * y[2] + x[3] * y[3]);
}

// False if some lane has an angle outside SinCos4's range (the scalar loop then takes libm's
// sin/cos, or throws for a non-finite angle: the batch is not run).
template <bool kWithH>
CMGLAB_BATCH_INLINE bool ComputeKinematics(const ArrayModel<4>& m, const V4d g[4],
                                           KinematicsLanes* k) {
  Mask ok = Abs(g[0]) <= kSinCos4MaxArgument;
  for (int i = 1; i < 4; ++i) ok &= Abs(g[i]) <= kSinCos4MaxArgument;
  if (!All(ok)) return false;
  for (int i = 0; i < 4; ++i) {
    alignas(32) V4d s, c;
    SinCosLanes(g[i], &s, &c);
    for (int r = 0; r < 3; ++r) k->f[r][i] = c * m.f0(r, i) - s * m.h0(r, i);
    if constexpr (kWithH)
      for (int r = 0; r < 3; ++r) k->h[r][i] = c * m.h0(r, i) + s * m.f0(r, i);
  }
  // A_rs = ((p0 + p1) + p2) + p3, p_i = F_ri F_si, for A00 A01 A02 A11 A12 (and their mirrors in
  // rows 0–1); (p0 + p1) + (p2 + p3) for A20 A21 A22 (kinematics.hpp, sincos4.hpp).
  const V4d(&f)[3][4] = k->f;
  k->a[0] = SumInSequence(f[0], f[0]), k->a[1] = SumInSequence(f[0], f[1]);
  k->a[2] = SumInPairs(f[0], f[2]), k->a[3] = k->a[1], k->a[4] = SumInSequence(f[1], f[1]);
  k->a[5] = SumInPairs(f[1], f[2]), k->a[6] = SumInSequence(f[0], f[2]);
  k->a[7] = SumInSequence(f[1], f[2]), k->a[8] = SumInPairs(f[2], f[2]);
  // Eigen's Matrix3d::norm(): (((q0 + q2) + (q4 + q6)) + ((q1 + q3) + (q5 + q7))) + q8.
  alignas(32) V4d sq[9];
  for (int e = 0; e < 9; ++e) sq[e] = k->a[e] * k->a[e];
  k->norm =
      Sqrt((((sq[0] + sq[2]) + (sq[4] + sq[6])) + ((sq[1] + sq[3]) + (sq[5] + sq[7]))) + sq[8]);
  return true;
}

inline Mat3 LaneA(const KinematicsLanes& k, int j) {
  Mat3 A;
  for (int e = 0; e < 9; ++e) A.data()[e] = k.a[e][j];
  return A;
}

// if (a < b) swap(a, b), lane by lane.
CMGLAB_BATCH_INLINE void Order(V4d* a, V4d* b) {
  const Mask swap = *a < *b;
  const V4d x = *a;
  *a = Select(swap, *b, x);
  *b = Select(swap, x, *b);
}

[[gnu::noinline]] inline Vec3 ScalarEigenvalues(const KinematicsLanes& k, int j) {
  return SymmetricEigenvalues3(LaneA(k, j));
}

// SymmetricEigen3::Shift per lane: C = (A − qI)/p with q = tr A/3, p² = tr (A − qI)²/6, and
// det C / 2. False in the lanes where p² is below the smallest normal number (or not finite).
struct alignas(32) ShiftedLanes {
  V4d q, p, c00, c11, c22, c01, c02, c12, half_det;
};
CMGLAB_BATCH_INLINE Mask Shift(const V4d a[9], ShiftedLanes* c) {
  const V4d q = ((a[0] + a[4]) + a[8]) / 3;
  const V4d b00 = a[0] - q, b11 = a[4] - q, b22 = a[8] - q, b01 = a[3], b02 = a[6], b12 = a[7];
  const V4d p2 =
      (((b00 * b00 + b11 * b11) + b22 * b22) + 2 * ((b01 * b01 + b02 * b02) + b12 * b12)) / 6;
  const Mask ok = p2 >= std::numeric_limits<double>::min();
  const V4d p = Sqrt(Select(ok, p2, Splat(1.0))), ip = 1 / p;
  c->q = q, c->p = p;
  c->c00 = b00 * ip, c->c11 = b11 * ip, c->c22 = b22 * ip;
  c->c01 = b01 * ip, c->c02 = b02 * ip, c->c12 = b12 * ip;
  c->half_det = 0.5 * ((c->c00 * (c->c11 * c->c22 - c->c12 * c->c12) -
                        c->c01 * (c->c01 * c->c22 - c->c12 * c->c02)) +
                       c->c02 * (c->c01 * c->c12 - c->c11 * c->c02));
  return ok;
}

// SymmetricEigenvalues3(A) per lane, its deflated-quadratic path; a lane that needs another path
// (A nearly isotropic or not finite, a nearly repeated pair) is computed by the scalar function.
CMGLAB_BATCH_INLINE void Eigenvalues(const KinematicsLanes& k, V4d lambda[3]) {
  ShiftedLanes sh;
  Mask ok = Shift(k.a, &sh);
  const V4d q = sh.q, p = sh.p, half_det = sh.half_det;
  const V4d w = 1 - Min(Abs(half_det), Splat(1.0)), w2 = w * w;
  V4d u =
      w * ((0.22226584581363829 + 0.032372097193280575 * w) +
           w2 * ((0.010814385885545666 - 0.0012848300346805243 * w) + 0.0037788047965563076 * w2));
  const V4d g = u * (9 + u * (u - 6)) - 2 * w, g1 = 3 * (u - 1) * (u - 3), g2 = 6 * u - 12;
  u -= 2 * g * g1 / (2 * g1 * g1 - g * g2);
  const V4d t = 2 - u, s = Sqrt(Max(3 * u * (4 - u), Splat(0.0)));
  ok &= s >= 0.1;  // SymmetricEigenvalues3's kPairSeparation
  const V4d sign = Select(half_det >= 0, Splat(1.0), Splat(-1.0));
  alignas(32) V4d val[3] = {sign * t, sign * 0.5 * (s - t), -sign * 0.5 * (t + s)};
  Order(&val[0], &val[1]), Order(&val[1], &val[2]), Order(&val[0], &val[1]);
  for (int e = 0; e < 3; ++e) lambda[e] = q + p * val[e];
  if (All(ok)) return;
  for (int j = 0; j < 4; ++j) {
    if (ok[j]) continue;
    const Vec3 l = ScalarEigenvalues(k, j);
    for (int e = 0; e < 3; ++e) lambda[e][j] = l[e];
  }
}

// ComputeConditioning: σ3 and κ = σ1/σ3 (+∞ at σ3 = 0) from the eigenvalues and ‖A‖.
CMGLAB_BATCH_INLINE void Conditioning(const KinematicsLanes& k, V4d* sigma3, V4d* kappa) {
  alignas(32) V4d lambda[3];
  Eigenvalues(k, lambda);
  const V4d tol = 16 * std::numeric_limits<double>::epsilon() * k.norm;
  const V4d s0 = Select(lambda[0] > tol, Sqrt(lambda[0]), Splat(0.0));
  *sigma3 = Select(lambda[2] > tol, Sqrt(lambda[2]), Splat(0.0));
  *kappa = Select(*sigma3 > 0, s0 / Select(*sigma3 > 0, *sigma3, Splat(1.0)), Splat(kInf));
}

// RunLoop's statistics, lane by lane (TorqueRunStats; counters as lane masks subtracted).
// One step of the law for four lanes: its rates and the diagnostics the statistics count.
struct alignas(32) StepLanes {
  alignas(32) V4d rates[4];
  alignas(32) V4d index_value;           // SteerResult::index_value (0 for a law without an index)
  Mask fallback, b_indefinite, limited;  // SteerDiagnostics: fallback, b_indefinite, epsilon < 1
};

// RunLoop's statistics, lane by lane (TorqueRunStats; counters as lane masks subtracted).
struct alignas(32) StatsLanes {
  V4d sum_sq = Splat(0), sum_cond = Splat(0), max_err = Splat(0), max_cond = Splat(0);
  V4d max_rate = Splat(0), min_sigma3 = Splat(kInf), max_index = Splat(-kInf);
  Mask finite = {0, 0, 0, 0}, nonfinite = {0, 0, 0, 0}, fallback = {0, 0, 0, 0};
  Mask singular = {0, 0, 0, 0}, excess = {0, 0, 0, 0}, episodes = {0, 0, 0, 0};
  Mask ill = {0, 0, 0, 0}, favourable = {0, 0, 0, 0}, in_episode = {0, 0, 0, 0};
  Mask b_indefinite = {0, 0, 0, 0}, limited = {0, 0, 0, 0};

  CMGLAB_BATCH_INLINE void Add(const TorqueRunOptions& o, const V4d& err, const V4d& cond,
                               const V4d& sigma3, const StepLanes& st) {
    const V4d* rates = st.rates;
    sum_sq += err * err;
    max_err = Max(max_err, err);
    const Mask is_finite = cond < kInf;  // κ ≥ 0: std::isfinite
    max_cond = Select(is_finite, Max(max_cond, cond), max_cond);
    sum_cond = Select(is_finite, sum_cond + cond, sum_cond);
    finite -= is_finite;
    nonfinite -= ~is_finite;
    const Mask index_finite = Abs(st.index_value) < kInf;
    max_index = Select(index_finite, Max(max_index, st.index_value), max_index);
    // Eigen's norm of a Vector4d: (r0² + r2²) + (r1² + r3²).
    const V4d rn = Sqrt((rates[0] * rates[0] + rates[2] * rates[2]) +
                        (rates[1] * rates[1] + rates[3] * rates[3]));
    max_rate = Max(max_rate, rn);
    min_sigma3 = Min(min_sigma3, sigma3);
    fallback -= st.fallback;
    b_indefinite -= st.b_indefinite;
    limited -= st.limited;
    singular -= sigma3 == 0.0;
    const Mask x = err > o.error_threshold;
    excess -= x;
    episodes -= x & ~in_episode;
    ill -= x & (cond > o.ill_conditioned);
    in_episode = x;
    favourable -= cond < o.favourable_condition;
  }

  inline void Finish(long steps, const V4d g[4], double seconds, TorqueRunStats* out) const {
    for (int j = 0; j < 4; ++j) {
      TorqueRunStats& s = out[j];
      s = TorqueRunStats{};
      s.steps = steps;
      s.max_torque_error = max_err[j];
      s.rms_torque_error = steps ? std::sqrt(sum_sq[j] / steps) : 0;
      s.max_condition_number = max_cond[j];
      s.mean_condition_number = finite[j] ? sum_cond[j] / finite[j] : 0;
      s.max_rate_norm = max_rate[j];
      s.min_sigma3 = min_sigma3[j];
      s.max_index_value = std::isfinite(max_index[j]) ? max_index[j] : 0;
      s.fallback_steps = fallback[j];
      s.b_indefinite_steps = b_indefinite[j];
      s.limited_steps = limited[j];
      s.singular_steps = singular[j];
      s.nonfinite_steps = nonfinite[j];
      s.excess_error_steps = excess[j];
      s.excess_error_episodes = episodes[j];
      s.excess_error_ill_conditioned_steps = ill[j];
      s.fraction_favourable = steps ? double(favourable[j]) / steps : 0;
      s.final_gamma = Eigen::VectorXd(4);
      for (int i = 0; i < 4; ++i) s.final_gamma[i] = g[i][j];
      s.seconds = seconds;
    }
  }
};

// x = A⁻¹b by SolveSymmetric3's fast path (SmallCholesky<3> from A's lower triangle, accepted if
// every pivot is positive and finite and min/max ≥ 1e-14, then its solve): the lanes where it was
// accepted and x is finite; the other lanes take the scalar law.
CMGLAB_BATCH_INLINE Mask Solve3(const V4d a[9], const V4d b[3], V4d x[3]) {
  const V4d d0 = a[0], inv0 = 1.0 / d0, l10 = a[1] * inv0, l20 = a[2] * inv0;
  const V4d w0 = l10 * d0, d1 = a[4] - l10 * w0, inv1 = 1.0 / d1;
  const V4d l21 = (a[5] - l20 * w0) * inv1;
  const V4d v0 = l20 * d0, v1 = l21 * d1, d2 = (a[8] - l20 * v0) - l21 * v1, inv2 = 1.0 / d2;
  Mask ok = (d0 > 0.0) & (d0 < kInf) & (d1 > 0.0) & (d1 < kInf) & (d2 > 0.0) & (d2 < kInf);
  ok &= Min(Min(d0, d1), d2) >= 1e-14 * Max(Max(d0, d1), d2);
  x[0] = b[0], x[1] = b[1], x[2] = b[2];
  x[1] -= l10 * x[0];
  x[2] -= l20 * x[0];
  x[2] -= l21 * x[1];
  x[2] *= inv2;
  x[1] *= inv1;
  x[1] -= l21 * x[2];
  x[0] *= inv0;
  x[0] -= l10 * x[1];
  x[0] -= l20 * x[2];
  return ok & Finite<3>(x);
}

// Eigen's 3×4 · 4 product F x: rows 0–1 ((p0 + p1) + p2) + p3, row 2 (p0 + p1) + (p2 + p3).
CMGLAB_BATCH_INLINE void FTimes(const V4d (&f)[3][4], const V4d x[4], V4d out[3]) {
  for (int r = 0; r < 3; ++r) {
    const V4d p0 = f[r][0] * x[0], p1 = f[r][1] * x[1], p2 = f[r][2] * x[2], p3 = f[r][3] * x[3];
    out[r] = r < 2 ? ((p0 + p1) + p2) + p3 : (p0 + p1) + (p2 + p3);
  }
}

// Eigen's Fᵀw (4×3 · 3): (F0i w0 + F1i w1) + F2i w2.
CMGLAB_BATCH_INLINE void FTransposeTimes(const V4d (&f)[3][4], const V4d w[3], V4d out[4]) {
  for (int i = 0; i < 4; ++i) out[i] = (f[0][i] * w[0] + f[1][i] * w[1]) + f[2][i] * w[2];
}

}  // namespace cmglab::internal::batch
