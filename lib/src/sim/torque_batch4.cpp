// Batched torque generation (torque_batch.hpp): four runs of one law (pinv, sr, sda, lg, lee with
// V1 to V6) stepped together, one per lane.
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
#include "torque_batch_indices.hpp"
#include "torque_batch_lanes.hpp"

namespace cmglab {

namespace {

using namespace internal::batch;

// The laws with a batched step (HasTorqueBatchKernel).
enum class LawKind { kPinv, kSr, kSda, kLg, kLeeV1, kLeeV2, kLeeV3, kLeeV4, kLeeV5, kLeeV6 };

struct LawLanes {
  LawKind kind;
  LawOptions options;
  std::unique_ptr<SteeringLaw<4>> scalar;  // the same law, for the lanes off the common path
};

// Lane j's step by the scalar law itself (SteeringLaw::ComputeOnKinematics on the lane's F, H, A),
// for a lane that leaves the common path: a rejected factorisation, a non-finite intermediate or
// the pseudo-inverse fallback.
[[gnu::noinline]] void ScalarLane(const LawLanes& law, const KinematicsLanes& k, const V4d u[3],
                                  double t, int j, StepLanes* st) {
  SteerWorkspace<4> ws;
  ws.report_index = false;
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < 4; ++i)
      ws.index.kin.F(r, i) = k.f[r][i][j], ws.index.kin.H(r, i) = k.h[r][i][j];
  ws.index.kin.A = LaneA(k, j);
  SteerResult<4> out;
  law.scalar->ComputeOnKinematics(Vec3(u[0][j], u[1][j], u[2][j]), t, &ws, &out);
  for (int i = 0; i < 4; ++i) st->rates[i][j] = out.rates[i];
  st->index_value[j] = out.index_value;
  st->fallback[j] = out.diagnostics.fallback ? -1 : 0;
  st->b_indefinite[j] = out.diagnostics.b_indefinite ? -1 : 0;
  st->limited[j] = out.diagnostics.epsilon < 1.0 ? -1 : 0;
}

// Eq. (7) as LeeRule computes it from the index: B = cB̂ + I (W = I), SmallCholesky<4> with the
// rows [Fᵀ n] solved together, M = FY, v = M⁻¹(u + ρFB⁻¹n), γ̇ = Yv − ρB⁻¹n. False in the lanes
// that need the scalar law (B or M rejected, anything not finite).
CMGLAB_BATCH_INLINE Mask Lee(const LawOptions& o, const KinematicsLanes& k, const V4d u[3],
                             const IndexLanes& x, StepLanes* st) {
  st->index_value = x.value;
  st->limited = x.epsilon < 1.0;
  const V4d* grad = x.grad;
  alignas(32) V4d b[4][4];  // b[i][j] = B(i, j)
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) b[i][j] = o.c * x.hess[i][j];
  for (int i = 0; i < 4; ++i) b[i][i] = b[i][i] + 1.0;  // (no + 0 off the diagonal: −0 stays)
  Mask ok = Finite<4>(grad);
  for (int i = 0; i < 4; ++i) ok &= Finite<4>(b[i]);
  // SmallCholesky<4>::Compute from B's lower triangle.
  alignas(32) V4d l[4][4], dd[4], inv[4];
  for (int j = 0; j < 4; ++j) {
    alignas(32) V4d w[4];
    V4d dj = b[j][j];
    for (int m = 0; m < j; ++m) {
      w[m] = l[j][m] * dd[m];
      dj -= l[j][m] * w[m];
    }
    ok &= (dj > 0.0) & (dj < kInf);
    dd[j] = dj, inv[j] = 1.0 / dj;
    for (int i = j + 1; i < 4; ++i) {
      V4d x = b[i][j];
      for (int m = 0; m < j; ++m) x -= l[i][m] * w[m];
      l[i][j] = x * inv[j];
    }
  }
  // SolveRowsInPlace on the rows (f_iᵀ, n_i): y[i][0..2] = Y(i, ·), y[i][3] = (B⁻¹n)_i.
  alignas(32) V4d y[4][4];
  for (int i = 0; i < 4; ++i)
    y[i][0] = k.f[0][i], y[i][1] = k.f[1][i], y[i][2] = k.f[2][i], y[i][3] = grad[i];
  for (int i = 1; i < 4; ++i)
    for (int m = 0; m < i; ++m)
      for (int c = 0; c < 4; ++c) y[i][c] -= l[i][m] * y[m][c];
  for (int i = 3; i >= 0; --i) {
    for (int c = 0; c < 4; ++c) y[i][c] *= inv[i];
    for (int m = i + 1; m < 4; ++m)
      for (int c = 0; c < 4; ++c) y[i][c] -= l[m][i] * y[m][c];
  }
  // M = F Y (rows 0–1 in sequence, row 2 in pairs), rhs = u + ρ F B⁻¹n.
  alignas(32) V4d mm[9], bn[4], fbn[3], rhs[3], v[3];
  for (int c = 0; c < 3; ++c) {
    alignas(32) const V4d yc[4] = {y[0][c], y[1][c], y[2][c], y[3][c]};
    FTimes(k.f, yc, mm + 3 * c);
  }
  for (int i = 0; i < 4; ++i) bn[i] = y[i][3];
  FTimes(k.f, bn, fbn);
  for (int r = 0; r < 3; ++r) rhs[r] = u[r] + o.rho * fbn[r];
  ok &= Solve3(mm, rhs, v);
  for (int i = 0; i < 4; ++i)
    st->rates[i] = ((y[i][0] * v[0] + y[i][1] * v[1]) + y[i][2] * v[2]) - o.rho * bn[i];
  return ok;
}

// λ = λ0 exp(−μ det A) of sr and sda, det A by Eigen's 3×3 determinant (libm's exp per lane).
CMGLAB_BATCH_INLINE V4d SrLambda(const LawOptions& o, const V4d* a) {
  const V4d det = (a[0] * (a[4] * a[8] - a[7] * a[5]) - a[3] * (a[1] * a[8] - a[7] * a[2])) +
                  a[6] * (a[1] * a[5] - a[4] * a[2]);
  const V4d e = -o.mu * det;
  alignas(32) V4d lambda = Splat(0.0);
  for (int j = 0; j < 4; ++j) lambda[j] = o.lambda0 * std::exp(e[j]);
  return lambda;
}

// Eigen's SelfAdjointEigenSolver of lane j's A (iterative: per lane, as the scalar law runs it):
// eigenvectors V (column-major) and eigenvalues l, ascending.
[[gnu::noinline]] void LaneSelfAdjointEigen(const KinematicsLanes& k, int j, double V[9],
                                            double l[3]) {
  const Eigen::SelfAdjointEigenSolver<Mat3> es(LaneA(k, j));
  for (int e = 0; e < 9; ++e) V[e] = es.eigenvectors().data()[e];
  for (int e = 0; e < 3; ++e) l[e] = es.eigenvalues()[e];
}

// SdaRule: w = Vᵀu, w0 /= max(l0, 0) + λ, w1 = w1/l1 (0 below 1e-12 l2), w2 = w2/l2 (0 at l2 ≤ 0),
// γ̇ = Fᵀ(Vw); Vᵀu and Fᵀz as (p0 + p1) + p2, Vw as Eigen's 3×3 · 3 (row 2 p0 + (p1 + p2)).
CMGLAB_BATCH_INLINE void Sda(const LawOptions& o, const KinematicsLanes& k, const V4d u[3],
                             V4d rates[4]) {
  const V4d lambda = SrLambda(o, k.a);
  alignas(32) V4d v[9], l[3], w[3], z[3];
  for (int j = 0; j < 4; ++j) {
    alignas(32) double ve[9], le[3];
    LaneSelfAdjointEigen(k, j, ve, le);
    for (int e = 0; e < 9; ++e) v[e][j] = ve[e];
    for (int e = 0; e < 3; ++e) l[e][j] = le[e];
  }
  for (int i = 0; i < 3; ++i) w[i] = (v[3 * i] * u[0] + v[3 * i + 1] * u[1]) + v[3 * i + 2] * u[2];
  const V4d tiny = 1e-12 * l[2];
  w[0] = w[0] / (Max(l[0], Splat(0.0)) + lambda);
  w[1] = Select(l[1] > tiny, w[1] / l[1], Splat(0.0));
  w[2] = Select(l[2] > 0.0, w[2] / l[2], Splat(0.0));
  for (int r = 0; r < 3; ++r) {
    const V4d p0 = v[r] * w[0], p1 = v[r + 3] * w[1], p2 = v[r + 6] * w[2];
    z[r] = r < 2 ? (p0 + p1) + p2 : p0 + (p1 + p2);
  }
  FTransposeTimes(k.f, z, rates);
}

// The law's step for the four lanes, lanes off the common path by ScalarLane.
template <LawKind kKind>
CMGLAB_BATCH_INLINE void Rates(const LawLanes& law, const KinematicsLanes& k, const V4d u[3],
                               double t, StepLanes* st) {
  const LawOptions& o = law.options;
  V4d* rates = st->rates;
  alignas(32) V4d w[3];
  Mask ok;
  st->index_value = Splat(0.0);
  st->fallback = st->b_indefinite = st->limited = Mask{0, 0, 0, 0};
  if constexpr (kKind == LawKind::kPinv) {
    ok = Solve3(k.a, u, w);  // PinvRule
    FTransposeTimes(k.f, w, rates);
  } else if constexpr (kKind == LawKind::kSr) {
    // SrRule<false>: λ = λ0 exp(−μ det A) (Eigen's 3×3 determinant), A + λI (+ λ·0 off the
    // diagonal, as Eigen adds λE).
    const V4d* a = k.a;
    const V4d lambda = SrLambda(o, a), off = lambda * 0.0;
    alignas(32) V4d shifted[9];
    for (int m = 0; m < 9; ++m) shifted[m] = a[m] + (m % 4 == 0 ? lambda : off);
    ok = Solve3(shifted, u, w);
    FTransposeTimes(k.f, w, rates);
  } else if constexpr (kKind == LawKind::kSda) {
    ok = Mask{-1, -1, -1, -1};
    Sda(o, k, u, rates);
  } else if constexpr (kKind == LawKind::kLg) {
    // LgRule: ∇m = −2∇V5, A w = u − k F∇m, γ̇ = Fᵀw + k∇m.
    alignas(32) V4d grad[4], fg[3], rhs[3];
    DetGradient(k, grad);
    for (int i = 0; i < 4; ++i) grad[i] = -2.0 * grad[i];
    FTimes(k.f, grad, fg);
    for (int r = 0; r < 3; ++r) rhs[r] = u[r] - o.lg_gain * fg[r];
    ok = Solve3(k.a, rhs, w);
    FTransposeTimes(k.f, w, rates);
    for (int i = 0; i < 4; ++i) rates[i] = rates[i] + o.lg_gain * grad[i];
  } else {
    IndexLanes x{};
    ok = Mask{-1, -1, -1, -1};
    if constexpr (kKind == LawKind::kLeeV3) {
      IndexV3(o, k, &x);
    } else if constexpr (kKind == LawKind::kLeeV5) {
      IndexV5(o, k, &x);
    } else {
      constexpr int index = kKind == LawKind::kLeeV1   ? 1
                            : kKind == LawKind::kLeeV2 ? 2
                            : kKind == LawKind::kLeeV4 ? 4
                                                       : 6;
      ok = IndexSigma<index>(o, k, &x);
    }
    ok &= Lee(o, k, u, x, st);
  }
  ok &= Finite<4>(rates);  // the base's check
  if (All(ok)) return;
  for (int j = 0; j < 4; ++j)
    if (!ok[j]) ScalarLane(law, k, u, t, j, st);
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
  constexpr bool kWithH =
      kKind != LawKind::kPinv && kKind != LawKind::kSr && kKind != LawKind::kSda;
  const TorqueRunOptions& o = *b.run;
  const long steps = std::lround(o.duration / o.dt);
  SequenceLanes command;
  if (!command.Init(b.torque, o.dt, o.torque_recurrence)) return false;
  alignas(32) V4d g[4];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) g[i][j] = b.gamma0[j][i];
  KinematicsLanes kin{};
  if (!ComputeKinematics<kWithH>(*b.model, g, &kin)) return false;
  StatsLanes stats;
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) {
    alignas(32) V4d u[3];
    command.Evaluate(k, u);
    if (!All(Finite<3>(u))) return false;  // the scalar law throws
    StepLanes st;
    alignas(32) V4d sigma3, kappa;
    const V4d* rates = st.rates;
    Rates<kKind>(*b.law, kin, u, k * o.dt, &st);
    Conditioning(kin, &sigma3, &kappa);
    for (int i = 0; i < 4; ++i) g[i] += o.dt * rates[i];
    if (!ComputeKinematics<kWithH>(*b.model, g, &kin)) return false;
    // ‖F(γ_{k+1}) γ̇ − u‖: Eigen's product, then the 3-norm (e0² + e1²) + e2².
    alignas(32) V4d e[3];
    FTimes(kin.f, rates, e);
    for (int r = 0; r < 3; ++r) e[r] = e[r] - u[r];
    const V4d err = Sqrt((e[0] * e[0] + e[1] * e[1]) + e[2] * e[2]);
    stats.Add(o, err, kappa, sigma3, st);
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
    case LawKind::kSda:
      return RunLanes<LawKind::kSda>(b, out);
    case LawKind::kLg:
      return RunLanes<LawKind::kLg>(b, out);
    case LawKind::kLeeV3:
      return RunLanes<LawKind::kLeeV3>(b, out);
    case LawKind::kLeeV5:
      return RunLanes<LawKind::kLeeV5>(b, out);
    case LawKind::kLeeV1:
      return RunLanes<LawKind::kLeeV1>(b, out);
    case LawKind::kLeeV2:
      return RunLanes<LawKind::kLeeV2>(b, out);
    case LawKind::kLeeV4:
      return RunLanes<LawKind::kLeeV4>(b, out);
    case LawKind::kLeeV6:
      return RunLanes<LawKind::kLeeV6>(b, out);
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

LawKind KindOf(const LawOptions& law) {
  if (law.law == "pinv") return LawKind::kPinv;
  if (law.law == "sr") return LawKind::kSr;
  if (law.law == "sda") return LawKind::kSda;
  if (law.law == "lg") return LawKind::kLg;
  switch (law.index) {
    case IndexId::kV1:
      return LawKind::kLeeV1;
    case IndexId::kV2:
      return LawKind::kLeeV2;
    case IndexId::kV3:
      return LawKind::kLeeV3;
    case IndexId::kV4:
      return LawKind::kLeeV4;
    case IndexId::kV6:
      return LawKind::kLeeV6;
    default:
      return LawKind::kLeeV5;
  }
}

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
  const LawLanes lanes{KindOf(law), law, MakeSteeringLaw<4>(law)};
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
  const std::string& n = law.law;
  if (n != "pinv" && n != "sr" && n != "sda" && n != "lg" && n != "lee")
    return no("only pinv, sr, sda, lg and lee-V1 to V6 have a batched kernel");
  if (law.law == "lee") {
    const IndexId i = law.index;
    const bool sigma =
        i == IndexId::kV1 || i == IndexId::kV2 || i == IndexId::kV4 || i == IndexId::kV6;
    if (!sigma && i != IndexId::kV3 && i != IndexId::kV5)
      return no("only lee-V1 to V6 have a batched kernel of lee");
    if (sigma && law.hessian != HessianMode::kPaper)
      return no("lee-V1, V2, V4 and V6 are batched in the paper's Hessian mode only");
    if (law.W.size() > 0) return no("a weight matrix W");
    if (law.b_eigenvalue_floor) return no("the eigenvalue floor");
  }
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
