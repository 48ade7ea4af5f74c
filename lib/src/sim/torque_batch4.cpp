// Batched torque generation (torque_batch.hpp): four runs of pinv, sr or lg stepped together, one
// per lane.
//
// Layout (structure of arrays): every per-run scalar of RunLoop (torque_simulation.cpp) is a
// V4d, lane j = run j: the angles g[i], the entries of F (f[r][i]) and of A = FFᵀ (a[9],
// column-major, as ws->index.kin.A holds them, with the same rounding in each triangle), the
// command, the rates and every statistic. Each line below performs, per lane, the IEEE operations
// of the scalar code it names, in the same order (the orders of Eigen's fixed-size products and
// norms are spelled out where they are used); tests/torque_batch_test.cpp compares every field of
// every run with the scalar loop, bit for bit. The whole loop is compiled twice, for baseline
// x86-64 and for AVX2 (target attribute, no FMA), and chosen at run time.
#include <chrono>
#include <stdexcept>
#include <string>

#include "../steering/laws_internal.hpp"
#include "cmglab/sim/torque_batch.hpp"
#include "torque_batch_lanes.hpp"

#pragma GCC diagnostic ignored "-Wpsabi"  // as in torque_batch_lanes.hpp

namespace cmglab {

namespace {

using namespace internal::batch;

// The laws with a batched step (HasTorqueBatchKernel), and what each reads of LawOptions.
enum class LawKind { kPinv, kSr, kLg };

struct LawLanes {
  LawKind kind;
  LawOptions options;
};

// x = A⁻¹b by SolveSymmetric3's fast path (SmallCholesky<3> from A's lower triangle, accepted if
// every pivot is positive and finite and min/max ≥ 1e-14, then its solve): the lanes where it was
// accepted and x is finite; the other lanes take the scalar law (ScalarRates).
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

// The scalar law of one lane, as RuleLaw and the base compute it (the rule, then the check of
// the rates): for the lanes that leave the common path. Returns whether the SVD fallback was used.
[[gnu::noinline]] bool ScalarRates(const LawLanes& law, const KinematicsLanes& k, const V4d u[3],
                                   int j, double rates[4]) {
  const Mat3 A = LaneA(k, j);
  Mat3N<4> F, H;
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < 4; ++i) F(r, i) = k.f[r][i][j], H(r, i) = k.h[r][i][j];
  const Vec3 uj(u[0][j], u[1][j], u[2][j]);
  const LawOptions& o = law.options;
  Vec3 w;
  VecN<4> x;
  bool solved = false;
  switch (law.kind) {
    case LawKind::kPinv:
      solved = internal::SolveSymmetric3Inline(A, uj, &w);
      if (solved) x.noalias() = F.transpose() * w;
      break;
    case LawKind::kSr: {  // SrRule<false>
      const double lambda = o.lambda0 * std::exp(-o.mu * A.determinant());
      solved = internal::SolveSymmetric3(A + lambda * Mat3::Identity(), uj, &w);
      if (solved) x.noalias() = F.transpose() * w;
      break;
    }
    case LawKind::kLg: {  // LgRule: ∇m = −2∇V5 from the lane's own index evaluation
      IndexWorkspace<4> ws;
      ws.kin.F = F, ws.kin.H = H, ws.kin.A = A;
      IndexResult<4> ir;
      EvaluateIndexOnKinematics<4>(IndexId::kV5, {}, Order::kGradient, &ws, &ir);
      const VecN<4> grad = -2.0 * ir.gradient;
      const Vec3 rhs = uj - o.lg_gain * (F * grad);
      solved = internal::SolveSymmetric3(A, rhs, &w);
      if (solved) {
        x.noalias() = F.transpose() * w;
        x.noalias() += o.lg_gain * grad;
      }
      break;
    }
  }
  bool fallback = !solved;
  if (!solved) x = PseudoInverseRates<4>(F, uj);
  if (!internal::AllFinite(x)) x = PseudoInverseRates<4>(F, uj), fallback = true;
  for (int i = 0; i < 4; ++i) rates[i] = x[i];
  return fallback;
}

// ∇V5 = (f_iᵀ adj(A) h_i)_i as ComputeDeterminantData and the V5 kernel compute it: adj A from
// A's entries, then adj·H by Eigen's 3×3 · 3×4 orders (rows 0–1 (p0 + p1) + p2, row 2
// p0 + (p1 + p2)) and the diagonal of Fᵀ(adj H) in the order (q0 + q1) + q2 (lanes4.hpp).
CMGLAB_BATCH_INLINE void DetGradient(const KinematicsLanes& k, V4d grad[4]) {
  const V4d* A = k.a;  // A(r, c) = A[r + 3c]
  alignas(32) V4d adj[9];
  adj[0] = A[4] * A[8] - A[7] * A[7];
  adj[3] = A[6] * A[7] - A[3] * A[8];
  adj[6] = A[3] * A[7] - A[6] * A[4];
  adj[4] = A[0] * A[8] - A[6] * A[6];
  adj[7] = A[3] * A[6] - A[0] * A[7];
  adj[8] = A[0] * A[4] - A[3] * A[3];
  adj[1] = adj[3], adj[2] = adj[6], adj[5] = adj[7];
  for (int i = 0; i < 4; ++i) {
    alignas(32) V4d ah[3];
    for (int r = 0; r < 3; ++r) {
      const V4d p0 = adj[r] * k.h[0][i], p1 = adj[r + 3] * k.h[1][i], p2 = adj[r + 6] * k.h[2][i];
      ah[r] = r < 2 ? (p0 + p1) + p2 : p0 + (p1 + p2);
    }
    grad[i] = (k.f[0][i] * ah[0] + k.f[1][i] * ah[1]) + k.f[2][i] * ah[2];
  }
}

// The law's rates for the four lanes; returns the lanes that used the SVD fallback.
template <LawKind kKind>
CMGLAB_BATCH_INLINE Mask Rates(const LawLanes& law, const KinematicsLanes& k, const V4d u[3],
                               V4d rates[4]) {
  const LawOptions& o = law.options;
  alignas(32) V4d w[3];
  Mask ok;
  if constexpr (kKind == LawKind::kPinv) {
    ok = Solve3(k.a, u, w);  // PinvRule
    FTransposeTimes(k.f, w, rates);
  } else if constexpr (kKind == LawKind::kSr) {
    // SrRule<false>: λ = λ0 exp(−μ det A) (Eigen's 3×3 determinant), A + λI (+ λ·0 off the
    // diagonal, as Eigen adds λE).
    const V4d* a = k.a;
    const V4d det = (a[0] * (a[4] * a[8] - a[7] * a[5]) - a[3] * (a[1] * a[8] - a[7] * a[2])) +
                    a[6] * (a[1] * a[5] - a[4] * a[2]);
    const V4d e = -o.mu * det;
    alignas(32) V4d lambda;
    for (int j = 0; j < 4; ++j) lambda[j] = o.lambda0 * std::exp(e[j]);
    const V4d off = lambda * 0.0;
    alignas(32) V4d shifted[9];
    for (int m = 0; m < 9; ++m) shifted[m] = a[m] + (m % 4 == 0 ? lambda : off);
    ok = Solve3(shifted, u, w);
    FTransposeTimes(k.f, w, rates);
  } else {
    // LgRule: ∇m = −2∇V5, A w = u − k F∇m, γ̇ = Fᵀw + k∇m.
    alignas(32) V4d grad[4], fg[3], rhs[3];
    DetGradient(k, grad);
    for (int i = 0; i < 4; ++i) grad[i] = -2.0 * grad[i];
    FTimes(k.f, grad, fg);
    for (int r = 0; r < 3; ++r) rhs[r] = u[r] - o.lg_gain * fg[r];
    ok = Solve3(k.a, rhs, w);
    FTransposeTimes(k.f, w, rates);
    for (int i = 0; i < 4; ++i) rates[i] = rates[i] + o.lg_gain * grad[i];
  }
  ok &= Finite<4>(rates);  // the base's check
  Mask fallback = {0, 0, 0, 0};
  if (All(ok)) return fallback;
  for (int j = 0; j < 4; ++j) {
    if (ok[j]) continue;
    double r[4];
    fallback[j] = ScalarRates(law, k, u, j, r) ? -1 : 0;
    for (int i = 0; i < 4; ++i) rates[i][j] = r[i];
  }
  return fallback;
}

struct Batch {
  const LawLanes* law;
  const ArrayModel<4>* model;
  const VecN<4>* gamma0;
  const TorqueProfile* const* torque;
  const TorqueRunOptions* run;
};

// RunLoop for one law, four lanes. False if a lane left what the batch reproduces.
template <LawKind kKind>
CMGLAB_BATCH_INLINE bool RunLanes(const Batch& b, TorqueRunStats* out) {
  constexpr bool kWithH = kKind == LawKind::kLg;
  const TorqueRunOptions& o = *b.run;
  const long steps = std::lround(o.duration / o.dt);
  SequenceLanes command;
  if (!command.Init(b.torque, o.dt, o.torque_recurrence)) return false;
  alignas(32) V4d g[4];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) g[i][j] = b.gamma0[j][i];
  KinematicsLanes kin;
  if (!ComputeKinematics<kWithH>(*b.model, g, &kin)) return false;
  StatsLanes stats;
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) {
    alignas(32) V4d u[3];
    command.Evaluate(k, u);
    if (!All(Finite<3>(u))) return false;  // the scalar law throws
    alignas(32) V4d rates[4], sigma3, kappa;
    const Mask fell_back = Rates<kKind>(*b.law, kin, u, rates);
    Conditioning(kin, &sigma3, &kappa);
    for (int i = 0; i < 4; ++i) g[i] += o.dt * rates[i];
    if (!ComputeKinematics<kWithH>(*b.model, g, &kin)) return false;
    // ‖F(γ_{k+1}) γ̇ − u‖: Eigen's product, then the 3-norm (e0² + e1²) + e2².
    alignas(32) V4d e[3];
    FTimes(kin.f, rates, e);
    for (int r = 0; r < 3; ++r) e[r] = e[r] - u[r];
    const V4d err = Sqrt((e[0] * e[0] + e[1] * e[1]) + e[2] * e[2]);
    stats.Add(o, err, kappa, rates, sigma3, fell_back);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stats.Finish(steps, g, seconds, out);
  return true;
}

CMGLAB_BATCH_INLINE bool Run(const Batch& b, TorqueRunStats* out) {
  switch (b.law->kind) {
    case LawKind::kPinv:
      return RunLanes<LawKind::kPinv>(b, out);
    case LawKind::kSr:
      return RunLanes<LawKind::kSr>(b, out);
    case LawKind::kLg:
      return RunLanes<LawKind::kLg>(b, out);
  }
  return false;
}

bool RunBaseline(const Batch& b, TorqueRunStats* out) { return Run(b, out); }

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
__attribute__((target("avx2"))) bool RunAvx2(const Batch& b, TorqueRunStats* out) {
  return Run(b, out);
}
#else
bool RunAvx2(const Batch& b, TorqueRunStats* out) { return Run(b, out); }
#endif

#undef CMGLAB_BATCH_INLINE

}  // namespace

namespace torque_batch_detail {
bool HasAvx2() { return sincos_detail::HasAvx2(); }

bool RunVariant(bool avx2, const LawOptions& law, const ArrayModel<4>& model, const VecN<4>* gamma0,
                const TorqueProfile* const* torque, const TorqueRunOptions& run,
                TorqueRunStats* stats) {
  std::string why;
  if (!HasTorqueBatchKernel(law, run, &why))
    throw std::invalid_argument("batched torque generation: " + why);
  if (avx2 && !HasAvx2()) throw std::invalid_argument("batched torque generation: no AVX2");
  const LawLanes lanes{law.law == "pinv" ? LawKind::kPinv
                       : law.law == "sr" ? LawKind::kSr
                                         : LawKind::kLg,
                       law};
  const Batch b{&lanes, &model, gamma0, torque, &run};
  TorqueRunStats out[kTorqueBatchLanes];
  if (!(avx2 ? RunAvx2(b, out) : RunBaseline(b, out))) return false;
  for (int j = 0; j < kTorqueBatchLanes; ++j) stats[j] = std::move(out[j]);
  return true;
}
}  // namespace torque_batch_detail

bool HasTorqueBatchKernel(const LawOptions& law, const TorqueRunOptions& run, std::string* why) {
  auto no = [&](const char* reason) {
    if (why) *why = reason;
    return false;
  };
  if (law.law != "pinv" && law.law != "sr" && law.law != "lg")
    return no("only pinv, sr and lg have a batched kernel");
  if (law.backend != "analytic") return no("a solver back-end");
  if (law.rate_limit != 0) return no("a rate limit");
  if (run.record) return no("recording");
  if (run.report_index) return no("a reported index");
  if (run.encounter_condition > 0) return no("encounter classification");
  if (!(run.dt > 0) || !std::isfinite(run.dt) || !std::isfinite(run.duration))
    return no("dt or duration not finite");
  if (why) why->clear();
  return true;
}

bool RunTorqueGenerationBatch4(const LawOptions& law, const ArrayModel<4>& model,
                               const VecN<4>* gamma0, const TorqueProfile* const* torque,
                               const TorqueRunOptions& run, TorqueRunStats* stats) {
  return torque_batch_detail::RunVariant(torque_batch_detail::HasAvx2(), law, model, gamma0, torque,
                                         run, stats);
}

}  // namespace cmglab
