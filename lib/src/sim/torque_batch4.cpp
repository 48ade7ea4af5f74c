// Batched torque generation (torque_batch.hpp): four runs of one law (pinv, sr, lg, lee with V1,
// V2, V3 or V5) stepped together, one per lane.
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

// The laws with a batched step (HasTorqueBatchKernel).
enum class LawKind { kPinv, kSr, kSda, kLg, kLeeV1, kLeeV2, kLeeV3, kLeeV5 };

struct LawLanes {
  LawKind kind;
  LawOptions options;
  std::unique_ptr<SteeringLaw<4>> scalar;  // the same law, for the lanes off the common path
};

// x = A⁻¹b by SolveSymmetric3's fast path (SmallCholesky<3> from A's lower triangle, accepted if
// every pivot is positive and finite and min/max ≥ 1e-14, then its solve): the lanes where it was
// accepted and x is finite; the other lanes take the scalar law (ScalarLane).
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

// adj A and det A as ComputeDeterminantData forms them (A(r, c) = a[r + 3c]).
CMGLAB_BATCH_INLINE void Adjugate(const V4d* A, V4d adj[9], V4d* det) {
  adj[0] = A[4] * A[8] - A[7] * A[7];
  adj[3] = A[6] * A[7] - A[3] * A[8];
  adj[6] = A[3] * A[7] - A[6] * A[4];
  adj[4] = A[0] * A[8] - A[6] * A[6];
  adj[7] = A[3] * A[6] - A[0] * A[7];
  adj[8] = A[0] * A[4] - A[3] * A[3];
  adj[1] = adj[3], adj[2] = adj[6], adj[5] = adj[7];
  *det = (A[0] * adj[0] + A[3] * adj[1]) + A[6] * adj[2];
}

// Rows of adj·M for the columns of M (F or H): Eigen's 3×3 · 3×4 orders (rows 0–1 (p0 + p1) + p2,
// row 2 p0 + (p1 + p2); lanes4.hpp Mat3Times). out[r][i] = (adj M)(r, i).
CMGLAB_BATCH_INLINE void AdjTimes(const V4d adj[9], const V4d (&m)[3][4], V4d (&out)[3][4]) {
  for (int i = 0; i < 4; ++i)
    for (int r = 0; r < 3; ++r) {
      const V4d p0 = adj[r] * m[0][i], p1 = adj[r + 3] * m[1][i], p2 = adj[r + 6] * m[2][i];
      out[r][i] = r < 2 ? (p0 + p1) + p2 : p0 + (p1 + p2);
    }
}

// (Lᵀ R)(i, j) = (L0i R0j + L1i R1j) + L2i R2j (lanes4.hpp ProductColumn).
CMGLAB_BATCH_INLINE V4d Dot3(const V4d (&l)[3][4], const V4d (&r)[3][4], int i, int j) {
  return (l[0][i] * r[0][j] + l[1][i] * r[1][j]) + l[2][i] * r[2][j];
}

// ∇V5 = (f_iᵀ adj(A) h_i)_i as ComputeDeterminantData and the V5 kernel compute it: the diagonal
// of Fᵀ(adj H).
CMGLAB_BATCH_INLINE void DetGradient(const KinematicsLanes& k, V4d grad[4]) {
  alignas(32) V4d adj[9], det, ah[3][4];
  Adjugate(k.a, adj, &det);
  AdjTimes(adj, k.h, ah);
  for (int i = 0; i < 4; ++i) grad[i] = Dot3(k.f, ah, i, i);
}

// The index's value, gradient n, Hessian B̂ (column-major as Eigen holds it: hess[i][j] = B̂(i, j))
// and the limiter's ε, for the lanes.
struct alignas(32) IndexLanes {
  alignas(32) V4d value, epsilon, grad[4], hess[4][4];
};

// ‖A‖ as Eigen's Matrix3d::norm() sums it: (((q0 + q2) + (q4 + q6)) + ((q1 + q3) + (q5 + q7))) +
// q8.
CMGLAB_BATCH_INLINE V4d Norm3x3(const V4d a[9]) {
  alignas(32) V4d sq[9];
  for (int e = 0; e < 9; ++e) sq[e] = a[e] * a[e];
  return Sqrt((((sq[0] + sq[2]) + (sq[4] + sq[6])) + ((sq[1] + sq[3]) + (sq[5] + sq[7]))) + sq[8]);
}

// LimiterEpsilon(J, Th): 1 unless Th > 0 and J < Th, then max(J, 0)/Th.
CMGLAB_BATCH_INLINE V4d Epsilon(const V4d& J, double th) {
  const Mask below = th > 0 ? (J < th) : Mask{0, 0, 0, 0};
  return Select(below, Max(J, Splat(0.0)) / (th > 0 ? th : 1.0), Splat(1.0));
}

// V3 = −½ ln det A (EvalLogDet and its four-lane kernel; eq. 21 corrected): the value from libm's
// log per lane, the derivatives over det_floored = max(det, 16ε‖A‖³), or Th where limited.
CMGLAB_BATCH_INLINE void IndexV3(const LawOptions& o, const KinematicsLanes& k, IndexLanes* x) {
  alignas(32) V4d adj[9], det, ah[3][4], af[3][4], fah[4][4];
  Adjugate(k.a, adj, &det);
  const V4d norm = Norm3x3(k.a);
  const V4d tol = 16 * std::numeric_limits<double>::epsilon() * norm * norm * norm;
  const V4d floored = Max(det, tol);
  for (int j = 0; j < 4; ++j) x->value[j] = det[j] <= tol[j] ? kInf : -0.5 * std::log(det[j]);
  const double th = o.limiter_threshold;
  x->epsilon = Epsilon(det, th);
  const V4d denom = Select(x->epsilon < 1.0, Splat(th), floored), d = Max(det, Splat(0.0));
  AdjTimes(adj, k.h, ah);
  AdjTimes(adj, k.f, af);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) fah[i][j] = Dot3(k.f, ah, i, j);  // (Fᵀ adj H)(i, j)
  for (int i = 0; i < 4; ++i) x->grad[i] = fah[i][i] / denom;
  const V4d s = denom * denom;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const V4d faf = Dot3(k.f, af, i, j), hah = Dot3(k.h, ah, i, j);
      V4d h = fah[i][j] * fah[j][i] + faf * hah;
      if (i == j) h = h + d * (faf - hah);
      x->hess[i][j] = h / s;
    }
}

// V5 = −½ det A (EvalDet): ∇V5 = diag Fᵀ adj H, the Hessian in its polynomial form (v5_det.cpp),
// every product in Eigen's order: FᵀM (p0 + p1) + p2, A·M as adj·M, tr A = a00 + (a11 + a22).
CMGLAB_BATCH_INLINE void IndexV5(const LawOptions& o, const KinematicsLanes& k, IndexLanes* x) {
  alignas(32) V4d adj[9], det, ah[3][4], af[3][4], aF[3][4], aH[3][4];
  Adjugate(k.a, adj, &det);
  x->value = -0.5 * det;
  x->epsilon = Epsilon(det, o.limiter_threshold);
  AdjTimes(adj, k.h, ah);
  AdjTimes(adj, k.f, af);
  AdjTimes(k.a, k.f, aF);
  AdjTimes(k.a, k.h, aH);
  for (int i = 0; i < 4; ++i) x->grad[i] = Dot3(k.f, ah, i, i);
  const V4d tr = k.a[0] + (k.a[4] + k.a[8]);
  const V4d m2tr = -2.0 * tr;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const V4d ftf = Dot3(k.f, k.f, i, j), hth = Dot3(k.h, k.h, i, j);
      const V4d fth = Dot3(k.f, k.h, i, j), fth_t = Dot3(k.f, k.h, j, i);
      const V4d ftah = Dot3(k.f, aH, i, j), ftah_t = Dot3(k.f, aH, j, i);
      const V4d ftaf = Dot3(k.f, aF, i, j), htah = Dot3(k.h, aH, i, j);
      V4d h = m2tr * (fth * fth_t + ftf * hth) +
              2.0 * (((fth * ftah_t + ftf * htah) + hth * ftaf) + fth_t * ftah);
      if (i == j) h = h + 2.0 * (Dot3(k.h, ah, i, i) - Dot3(k.f, af, i, i));
      x->hess[i][j] = h * -0.5;
    }
  // LimitGeneric: ε∇V and ε²B̂ where ε ≠ 1.
  const Mask scaled = x->epsilon != 1.0;
  if (!Any(scaled)) return;
  const V4d e2 = x->epsilon * x->epsilon;
  for (int i = 0; i < 4; ++i) {
    x->grad[i] = Select(scaled, x->grad[i] * x->epsilon, x->grad[i]);
    for (int j = 0; j < 4; ++j) x->hess[i][j] = Select(scaled, x->hess[i][j] * e2, x->hess[i][j]);
  }
}

// if (λ_a < λ_b) swap them and rows a, b of XᵀF and XᵀH, lane by lane.
CMGLAB_BATCH_INLINE void OrderRows(int a, int b, V4d lambda[3], V4d (&xtf)[3][4],
                                   V4d (&xth)[3][4]) {
  const Mask swap = lambda[a] < lambda[b];
  const V4d la = lambda[a];
  lambda[a] = Select(swap, lambda[b], la);
  lambda[b] = Select(swap, la, lambda[b]);
  for (int i = 0; i < 4; ++i) {
    const V4d fa = xtf[a][i], ha = xth[a][i];
    xtf[a][i] = Select(swap, xtf[b][i], fa);
    xtf[b][i] = Select(swap, fa, xtf[b][i]);
    xth[a][i] = Select(swap, xth[b][i], ha);
    xth[b][i] = Select(swap, ha, xth[b][i]);
  }
}

// X, the eigenvectors of lane j's A from SymmetricEigen3::Compute (acos/cos: libm), column-major.
[[gnu::noinline]] void LaneEigenvectors(const KinematicsLanes& k, int j, double X[9]) {
  SymmetricEigen3 es;
  es.Compute(LaneA(k, j));
  for (int e = 0; e < 9; ++e) X[e] = es.vectors().data()[e];
}

// V1 = σ1/σ3 and V2 = −ln σ3 with the paper's Hessian (ComputeSigmaData, EvalConditionNumber,
// EvalLogSigmaMin): eigenvectors per lane, λ_k = ‖Fᵀx_k‖² (descending), σ_k, σ_k,i = λ_k,i/(2σ_k)
// and the paper's σ_k,ii = −(x_kᵀf_i)²/σ_k. False in the lanes whose eigenvalues form a group
// (a repeated pair within 1e-9 λ1: the scalar law averages them).
template <bool kConditionNumber>
CMGLAB_BATCH_INLINE Mask IndexSigma(const LawOptions& o, const KinematicsLanes& k, IndexLanes* x) {
  alignas(32) V4d X[9], xtf[3][4], xth[3][4], lambda[3];
  for (int j = 0; j < 4; ++j) {
    alignas(32) double e[9];
    LaneEigenvectors(k, j, e);
    for (int m = 0; m < 9; ++m) X[m][j] = e[m];
  }
  // Xᵀ F and Xᵀ H ((X0c M0i + X1c M1i) + X2c M2i), λ_c = (a0 + a1) + (a2 + a3), a_i = (XᵀF)ci².
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < 4; ++i) {
      xtf[c][i] = (X[3 * c] * k.f[0][i] + X[3 * c + 1] * k.f[1][i]) + X[3 * c + 2] * k.f[2][i];
      xth[c][i] = (X[3 * c] * k.h[0][i] + X[3 * c + 1] * k.h[1][i]) + X[3 * c + 2] * k.h[2][i];
    }
    lambda[c] = (xtf[c][0] * xtf[c][0] + xtf[c][1] * xtf[c][1]) +
                (xtf[c][2] * xtf[c][2] + xtf[c][3] * xtf[c][3]);
  }
  // Descending order (SortedEigenpairs' three compare-exchanges, rows swapped along).
  OrderRows(0, 1, lambda, xtf, xth), OrderRows(1, 2, lambda, xtf, xth);
  OrderRows(0, 1, lambda, xtf, xth);
  const Mask distinct = ((lambda[0] - lambda[1]) > 1e-9 * lambda[0]) &
                        ((lambda[1] - lambda[2]) > 1e-9 * lambda[0]);  // kGroupTolerance
  // GroupedSigmas for three groups of one: σ_k = √λ_k above 16ε‖A‖, else 0; floored at √(16ε‖A‖).
  const V4d lam_tol = 16 * std::numeric_limits<double>::epsilon() * Norm3x3(k.a);
  const V4d floor = Sqrt(lam_tol);
  alignas(32) V4d sigma[3], se[3], d[3][4], d2[3][4];
  for (int c = 0; c < 3; c += 2) {
    sigma[c] = Select(lambda[c] > lam_tol, Sqrt(lambda[c]), Splat(0.0));
    se[c] = Max(sigma[c], floor);
    for (int i = 0; i < 4; ++i) {
      d[c][i] = 0.0 + -2.0 * (xtf[c][i] * xth[c][i]);    // λ_c,i (the mean over one member)
      d2[c][i] = 0.0 - (xtf[c][i] * xtf[c][i]) / se[c];  // paper: σ_c,ii
      d[c][i] = d[c][i] / (2 * se[c]);                   // σ_c,i = λ_c,i/(2σ_c)
    }
  }
  const V4d s1 = sigma[0], s3 = sigma[2], s3e = se[2];
  const V4d* d1 = d[0];
  const V4d* d3 = d[2];
  if constexpr (kConditionNumber) {
    x->value = Select(s3 > 0.0, s1 / Select(s3 > 0.0, s3, Splat(1.0)), Splat(kInf));
    const V4d inv2 = 1.0 / (s3e * s3e), c1 = s1 / (s3e * s3e), c2 = s1 * inv2;
    const V4d c3 = 2 * s1 * inv2 / s3e;
    for (int i = 0; i < 4; ++i) {
      x->grad[i] = d1[i] / s3e - c1 * d3[i];
      for (int j = 0; j < 4; ++j) {
        const V4d h0 = i == j ? d2[0][i] : Splat(0.0), h2 = i == j ? d2[2][i] : Splat(0.0);
        x->hess[i][j] =
            ((h0 / s3e - inv2 * (d1[i] * d3[j] + d3[i] * d1[j])) - c2 * h2) + (c3 * d3[i]) * d3[j];
      }
    }
  } else {
    for (int j = 0; j < 4; ++j) x->value[j] = s3[j] > 0 ? -std::log(s3[j]) : kInf;
    const V4d s3e2 = s3e * s3e;
    for (int i = 0; i < 4; ++i) {
      x->grad[i] = -d3[i] / s3e;
      for (int j = 0; j < 4; ++j) {
        const V4d h2 = i == j ? d2[2][i] : Splat(0.0);
        x->hess[i][j] = (d3[i] * d3[j] - s3e * h2) / s3e2;
      }
    }
  }
  // LimitGeneric on J = σ3.
  x->epsilon = Epsilon(s3, o.limiter_threshold);
  const Mask scaled = x->epsilon != 1.0;
  if (Any(scaled)) {
    const V4d e2 = x->epsilon * x->epsilon;
    for (int i = 0; i < 4; ++i) {
      x->grad[i] = Select(scaled, x->grad[i] * x->epsilon, x->grad[i]);
      for (int j = 0; j < 4; ++j) x->hess[i][j] = Select(scaled, x->hess[i][j] * e2, x->hess[i][j]);
    }
  }
  return distinct;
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
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) {
      const V4d p0 = k.f[r][0] * y[0][c], p1 = k.f[r][1] * y[1][c], p2 = k.f[r][2] * y[2][c],
                p3 = k.f[r][3] * y[3][c];
      mm[r + 3 * c] = r < 2 ? ((p0 + p1) + p2) + p3 : (p0 + p1) + (p2 + p3);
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
      ok = IndexSigma<kKind == LawKind::kLeeV1>(o, k, &x);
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
    return no("only pinv, sr, sda, lg and lee-V1, V2, V3, V5 have a batched kernel");
  if (law.law == "lee") {
    const IndexId i = law.index;
    if (i != IndexId::kV1 && i != IndexId::kV2 && i != IndexId::kV3 && i != IndexId::kV5)
      return no("only lee-V1, V2, V3 and V5 have a batched kernel of lee");
    if ((i == IndexId::kV1 || i == IndexId::kV2) && law.hessian != HessianMode::kPaper)
      return no("lee-V1 and V2 are batched in the paper's Hessian mode only");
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
