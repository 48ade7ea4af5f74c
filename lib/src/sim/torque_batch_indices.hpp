// The indices of the batched lee step (torque_batch4.cpp), four runs at a time: V3, V5 and the
// σ-based V1, V2, V4, V6 in the paper's Hessian mode, each with the IEEE operations of its scalar
// evaluation (lib/src/indices/) in the same order, and ∇V5 for lg. Not part of the public API;
// include it only in torque_batch4.cpp (see torque_batch_lanes.hpp).
#pragma once

#include "cmglab/steering/law.hpp"
#include "cmglab/symmetric_eigen3.hpp"
#include "torque_batch_lanes.hpp"

namespace cmglab::internal::batch {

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

// LimiterEpsilon(J, Th): 1 unless Th > 0 and J < Th, then max(J, 0)/Th.
CMGLAB_BATCH_INLINE V4d Epsilon(const V4d& J, double th) {
  const Mask below = th > 0 ? (J < th) : Mask{0, 0, 0, 0};
  return Select(below, Max(J, Splat(0.0)) / (th > 0 ? th : 1.0), Splat(1.0));
}

// LimitGeneric: ε = LimiterEpsilon(J, Th), then ε∇V and ε²B̂ in the lanes where ε ≠ 1.
CMGLAB_BATCH_INLINE void LimitLanes(const V4d& J, double th, IndexLanes* x) {
  x->epsilon = Epsilon(J, th);
  const Mask scaled = x->epsilon != 1.0;
  if (!Any(scaled)) return;
  const V4d e2 = x->epsilon * x->epsilon;
  for (int i = 0; i < 4; ++i) {
    x->grad[i] = Select(scaled, x->grad[i] * x->epsilon, x->grad[i]);
    for (int j = 0; j < 4; ++j) x->hess[i][j] = Select(scaled, x->hess[i][j] * e2, x->hess[i][j]);
  }
}

// V3 = −½ ln det A (EvalLogDet and its four-lane kernel; eq. 21 corrected): the value from libm's
// log per lane, the derivatives over det_floored = max(det, 16ε‖A‖³), or Th where limited.
CMGLAB_BATCH_INLINE void IndexV3(const LawOptions& o, const KinematicsLanes& k, IndexLanes* x) {
  alignas(32) V4d adj[9], det, ah[3][4], af[3][4], fah[4][4];
  Adjugate(k.a, adj, &det);
  const V4d norm = k.norm;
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
  LimitLanes(det, o.limiter_threshold, x);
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

// X, the eigenvectors of lane j's A from SymmetricEigen3::Compute itself, column-major.
[[gnu::noinline]] inline void LaneEigenvectors(const KinematicsLanes& k, int j, double X[9]) {
  SymmetricEigen3 es;
  es.Compute(LaneA(k, j));
  for (int e = 0; e < 9; ++e) X[e] = es.vectors().data()[e];
}

// a × b for 3-vectors of lanes, in Eigen's cross(): (a1 b2 − a2 b1, a2 b0 − a0 b2, a0 b1 − a1 b0).
CMGLAB_BATCH_INLINE void Cross(const V4d a[3], const V4d b[3], V4d out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}
CMGLAB_BATCH_INLINE V4d Dot(const V4d a[3], const V4d b[3]) {  // (a0 b0 + a1 b1) + a2 b2
  return (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2];
}

// if (val_i < val_j) swap them and vectors i, j, lane by lane.
CMGLAB_BATCH_INLINE void OrderVectors(int i, int j, V4d val[3], V4d (&vec)[3][3]) {
  const Mask swap = val[i] < val[j];
  const V4d vi = val[i];
  val[i] = Select(swap, val[j], vi), val[j] = Select(swap, vi, val[j]);
  for (int e = 0; e < 3; ++e) {
    const V4d xi = vec[i][e];
    vec[i][e] = Select(swap, vec[j][e], xi), vec[j][e] = Select(swap, xi, vec[j][e]);
  }
}

// SymmetricEigen3::Compute's eigenvectors for the four lanes (X column-major), its closed-form path
// with the same operations: the shift and scale C = (A − qI)/p, β = ±2cos(acos|det C/2|/3) (libm
// per lane), β's eigenvector as the longest cross product of two rows of C − βI, the 2×2
// restriction diagonalised by one Jacobi rotation, three compare-exchanges. A lane that takes
// another path (A nearly isotropic or not finite, a degenerate cross product) is computed by
// Compute itself.
CMGLAB_BATCH_INLINE void Eigenvectors(const KinematicsLanes& k, V4d X[9]) {
  ShiftedLanes sh;
  Mask ok = Shift(k.a, &sh);
  const V4d c00 = sh.c00, c11 = sh.c11, c22 = sh.c22, c01 = sh.c01, c02 = sh.c02, c12 = sh.c12;
  const V4d half_det = sh.half_det;
  const V4d r = Min(Abs(half_det), Splat(1.0));
  alignas(32) V4d beta = Splat(0.0);
  for (int j = 0; j < 4; ++j)
    beta[j] = std::copysign(2 * std::cos(std::acos(r[j]) / 3), half_det[j]);
  // Restrict: rows of M = C − βI, their cross products, the longest one normalised.
  alignas(32) const V4d m0[3] = {c00 - beta, c01, c02}, m1[3] = {c01, c11 - beta, c12},
                        m2[3] = {c02, c12, c22 - beta};
  alignas(32) V4d x01[3], x02[3], x12[3], x[3], u[3], v[3], cu[3], cv[3];
  Cross(m0, m1, x01), Cross(m0, m2, x02), Cross(m1, m2, x12);
  const V4d n01 = Dot(x01, x01), n02 = Dot(x02, x02), n12 = Dot(x12, x12);
  const Mask s01 = (n01 >= n02) & (n01 >= n12), s02 = ~s01 & (n02 >= n12);
  const V4d nx = Select(s01, n01, Select(s02, n02, n12));
  ok &= (nx >= 0.5) & (nx < kInf);
  const V4d sx = Sqrt(Select(ok, nx, Splat(1.0)));
  for (int i = 0; i < 3; ++i) x[i] = Select(s01, x01[i], Select(s02, x02[i], x12[i])) / sx;
  // u from the two larger components of x, v = x × u.
  const Mask first = Abs(x[0]) > Abs(x[1]);
  const V4d nu = Sqrt(Select(first, x[0] * x[0] + x[2] * x[2], x[1] * x[1] + x[2] * x[2]));
  u[0] = Select(first, -x[2], Splat(0.0)) / nu;
  u[1] = Select(first, Splat(0.0), x[2]) / nu;
  u[2] = Select(first, x[0], -x[1]) / nu;
  Cross(x, u, v);
  alignas(32) const V4d c[3][3] = {{c00, c01, c02}, {c01, c11, c12}, {c02, c12, c22}};
  for (int i = 0; i < 3; ++i) {
    cu[i] = (c[i][0] * u[0] + c[i][1] * u[1]) + c[i][2] * u[2];
    cv[i] = (c[i][0] * v[0] + c[i][1] * v[1]) + c[i][2] * v[2];
  }
  const V4d wa = Dot(u, cu), wb = Dot(u, cv), wd = Dot(v, cv);
  // JacobiTangent: 0 at b = 0, else sign(τ)/(|τ| + √(1 + τ²)), τ = (d − a)/(2b).
  const Mask zero = wb == 0.0;
  const V4d tau = (wd - wa) / (2 * Select(zero, Splat(1.0), wb));
  const V4d sign = (V4d)(((V4l)tau & (V4l)Splat(-0.0)) | (V4l)Splat(1.0));  // copysign(1, τ)
  const V4d t = Select(zero, Splat(0.0), sign / (Abs(tau) + Sqrt(1 + tau * tau)));
  const V4d cs = 1 / Sqrt(1 + t * t), sn = t * cs;
  alignas(32) V4d val[3] = {beta, wa - t * wb, wd + t * wb}, vec[3][3];
  for (int i = 0; i < 3; ++i) {
    vec[0][i] = x[i];
    vec[1][i] = cs * u[i] - sn * v[i];
    vec[2][i] = sn * u[i] + cs * v[i];
  }
  OrderVectors(0, 1, val, vec), OrderVectors(1, 2, val, vec), OrderVectors(0, 1, val, vec);
  for (int col = 0; col < 3; ++col)
    for (int e = 0; e < 3; ++e) X[3 * col + e] = vec[col][e];
  if (All(ok)) return;
  for (int j = 0; j < 4; ++j) {
    if (ok[j]) continue;
    alignas(32) double e[9];
    LaneEigenvectors(k, j, e);
    for (int m = 0; m < 9; ++m) X[m][j] = e[m];
  }
}

// The index from σ1, σ3 (s3e floored), σ_k,i (d) and the paper's diagonal σ_k,ii (d2).
template <int kIndex>
CMGLAB_BATCH_INLINE void SigmaIndex(const V4d& s1, const V4d& s3, const V4d& s3e,
                                    const V4d (&d)[3][4], const V4d (&d2)[3][4], IndexLanes* x) {
  const V4d* d1 = d[0];
  const V4d* d3 = d[2];
  if constexpr (kIndex == 1) {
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
  } else if constexpr (kIndex == 4) {
    // V4 = −σ3 (EvalSigmaMin): −σ3,i and −σ3,ij.
    x->value = -s3;
    for (int i = 0; i < 4; ++i) {
      x->grad[i] = -d3[i];
      for (int j = 0; j < 4; ++j) x->hess[i][j] = -(i == j ? d2[2][i] : Splat(0.0));
    }
  } else if constexpr (kIndex == 6) {
    // V6 = ½(σ1 − σ3)² (EvalSigmaGap): gap·d and d dᵀ + gap (σ1,ij − σ3,ij), d = σ1,i − σ3,i.
    const V4d gap = s1 - s3;
    x->value = 0.5 * gap * gap;
    alignas(32) V4d dd[4];
    for (int i = 0; i < 4; ++i) dd[i] = d1[i] - d3[i];
    for (int i = 0; i < 4; ++i) {
      x->grad[i] = gap * dd[i];
      for (int j = 0; j < 4; ++j) {
        const V4d h0 = i == j ? d2[0][i] : Splat(0.0), h2 = i == j ? d2[2][i] : Splat(0.0);
        x->hess[i][j] = dd[i] * dd[j] + gap * (h0 - h2);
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
}

// V1 = σ1/σ3, V2 = −ln σ3, V4 = −σ3 and V6 = ½(σ1 − σ3)² with the paper's Hessian
// (ComputeSigmaData, EvalConditionNumber, EvalLogSigmaMin, EvalSigmaMin, EvalSigmaGap):
// eigenvectors per lane, λ_k = ‖Fᵀx_k‖² (descending), σ_k, σ_k,i = λ_k,i/(2σ_k) and the paper's
// σ_k,ii = −(x_kᵀf_i)²/σ_k. False in the lanes whose eigenvalues form a group (a repeated pair
// within 1e-9 λ1: the scalar law averages them).
template <int kIndex>  // 1, 2, 4 or 6: V1, V2, V4, V6
CMGLAB_BATCH_INLINE Mask IndexSigma(const LawOptions& o, const KinematicsLanes& k, IndexLanes* x) {
  alignas(32) V4d X[9], xtf[3][4], xth[3][4], lambda[3];
  Eigenvectors(k, X);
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
  const V4d lam_tol = 16 * std::numeric_limits<double>::epsilon() * k.norm;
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
  SigmaIndex<kIndex>(sigma[0], sigma[2], se[2], d, d2, x);
  LimitLanes(sigma[2], o.limiter_threshold, x);  // J = σ3
  return distinct;
}

}  // namespace cmglab::internal::batch
