// Eigen-decomposition of a symmetric 3×3 matrix without iteration, robust at repeated eigenvalues.
//
// The Gram matrix A = FFᵀ of every σ-based index is decomposed once per evaluation; Eigen's
// iterative SelfAdjointEigenSolver (tridiagonalisation + implicit QL) was 70 % of an index
// evaluation. This solver computes
//   1. the eigenvalue farthest from the other two, in closed form (the trigonometric solution of
//      the characteristic cubic, O. K. Smith, "Eigenvalues of a symmetric 3 × 3 matrix",
//      Comm. ACM 4(4), 168, 1961), on the shifted and scaled C = (A − qI)/p, q = tr A/3,
//      p² = tr (A − qI)²/6, whose eigenvalues are 2cos(φ + 2πk/3), φ = acos(det C / 2)/3;
//   2. its eigenvector as the longest cross product of two rows of C − βI;
//   3. the other two eigenpairs from the 2×2 restriction of C to the orthogonal complement,
//      diagonalised by one exact Jacobi rotation (Golub & Van Loan, Matrix Computations, §8.5).
// This is the "robust" construction of D. Eberly ("A Robust Eigensolver for 3 × 3 Symmetric
// Matrices", Geometric Tools, 2014), written here from the description above. The farthest
// eigenvalue is separated from the others by at least √3·p, so step 2 never meets a repeated
// root; a repeated (or nearly repeated) pair is resolved by the rotation of step 3, which is
// backward stable. The eigenvalues have absolute error O(ε‖A‖) and the eigenvectors are
// orthonormal to O(ε), like the iterative solver's. If anything is not finite, or the
// cross product is degenerate (not in exact arithmetic; in rounding it happened 14 times in 10⁶
// states of benchmarks/eigen3_accuracy, at nearly isotropic A), the iterative solver is used
// instead and `Compute` returns false.
//
//   cmglab::SymmetricEigen3 es;
//   es.Compute(A);          // es.values() descending, es.vectors().col(k) its eigenvector
//
// SymmetricEigenvalues3(A) gives the eigenvalues alone, without a libm call (the per-step
// conditioning of every simulation; see its comment).
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace cmglab {

class SymmetricEigen3 {
 public:
  using Mat3 = Eigen::Matrix3d;
  using Vec3 = Eigen::Vector3d;

  // Decomposes A (both triangles are read; A must be symmetric). Returns true on the closed-form
  // path, false if it fell back to Eigen's iterative solver (the result is valid either way).
  bool Compute(const Mat3& A) {
    Shifted c;
    switch (Shift(A, &c)) {
      case kNonFinite:
        return Fallback(A);
      case kIsotropic:
        values_.setConstant(c.q);
        vectors_.setIdentity();
        return true;
      case kGeneral:
        break;
    }
    // The root farthest from the others: the largest if det C ≥ 0, else the smallest
    // (β3(r) = −β1(−r)).
    const double r = std::min(std::abs(c.half_det), 1.0);
    const double beta = std::copysign(2 * std::cos(std::acos(r) / 3), c.half_det);
    Complement w;
    if (!Restrict(c, beta, &w)) return Fallback(A);
    const double t = JacobiTangent(w);
    const double cs = 1 / std::sqrt(1 + t * t), sn = t * cs;
    // Eigenpairs (a − t b, c u − s v) and (d + t b, s u + c v).
    double val[3] = {beta, w.a - t * w.b, w.d + t * w.b};
    Vec3 vec[3] = {w.x, cs * w.u - sn * w.v, sn * w.u + cs * w.v};
    // Descending order (three compare-exchanges).
    auto order = [&](int i, int j) {
      if (val[i] < val[j]) std::swap(val[i], val[j]), std::swap(vec[i], vec[j]);
    };
    order(0, 1), order(1, 2), order(0, 1);
    for (int k = 0; k < 3; ++k) {
      values_[k] = c.q + c.p * val[k];
      vectors_.col(k) = vec[k];
    }
    return true;
  }

  // Eigenvalues, descending, and the matching orthonormal eigenvectors (columns).
  const Vec3& values() const { return values_; }
  const Mat3& vectors() const { return vectors_; }

 private:
  friend Eigen::Vector3d SymmetricEigenvalues3(const Eigen::Matrix3d& A);

  // C = (A − qI)/p, q = tr A/3, p² = tr (A − qI)²/6 (tr C = 0, tr C² = 6, eigenvalues in
  // [−2, 2]), and det C / 2.
  struct Shifted {
    double q, p, c00, c11, c22, c01, c02, c12, half_det;
  };
  enum Kind { kGeneral, kIsotropic, kNonFinite };
  static Kind Shift(const Mat3& A, Shifted* c) {
    const double q = (A(0, 0) + A(1, 1) + A(2, 2)) / 3;
    const double b00 = A(0, 0) - q, b11 = A(1, 1) - q, b22 = A(2, 2) - q;
    const double b01 = A(0, 1), b02 = A(0, 2), b12 = A(1, 2);
    const double p2 =
        (b00 * b00 + b11 * b11 + b22 * b22 + 2 * (b01 * b01 + b02 * b02 + b12 * b12)) / 6;
    c->q = q;
    if (!(p2 >= std::numeric_limits<double>::min())) {
      // A = qI to below the smallest normal number (or not finite): every basis is an eigenbasis.
      return std::isfinite(p2) && std::isfinite(q) ? kIsotropic : kNonFinite;
    }
    const double p = std::sqrt(p2), ip = 1 / p;
    c->p = p;
    c->c00 = b00 * ip, c->c11 = b11 * ip, c->c22 = b22 * ip;
    c->c01 = b01 * ip, c->c02 = b02 * ip, c->c12 = b12 * ip;
    c->half_det = 0.5 * (c->c00 * (c->c11 * c->c22 - c->c12 * c->c12) -
                         c->c01 * (c->c01 * c->c22 - c->c12 * c->c02) +
                         c->c02 * (c->c01 * c->c12 - c->c11 * c->c02));
    return kGeneral;
  }

  // The eigenvector x of C's eigenvalue beta, an orthonormal basis u, v of x⊥ and the 2×2
  // restriction [a b; b d] of C to it; false if x is degenerate (overflow or NaN).
  struct Complement {
    Vec3 x, u, v;
    double a, b, d;
  };
  static bool Restrict(const Shifted& c, double beta, Complement* w) {
    // Rows of M = C − βI (symmetric); its null vector is the eigenvector of β.
    const Vec3 m0(c.c00 - beta, c.c01, c.c02), m1(c.c01, c.c11 - beta, c.c12),
        m2(c.c02, c.c12, c.c22 - beta);
    const Vec3 x01 = m0.cross(m1), x02 = m0.cross(m2), x12 = m1.cross(m2);
    const double n01 = x01.squaredNorm(), n02 = x02.squaredNorm(), n12 = x12.squaredNorm();
    Vec3 x;
    double nx;
    if (n01 >= n02 && n01 >= n12) {
      x = x01, nx = n01;
    } else if (n02 >= n12) {
      x = x02, nx = n02;
    } else {
      x = x12, nx = n12;
    }
    // M has eigenvalues 0, μ2, μ3 with |μ2|, |μ3| ≥ √3, so nx ≥ (μ2 μ3)²/3 ≥ 3 in exact
    // arithmetic; anything far below means overflow or NaN.
    if (!(nx >= 0.5) || !std::isfinite(nx)) return false;
    x /= std::sqrt(nx);
    // Orthonormal u, v spanning x⊥ (u from the two larger components of x).
    Vec3 u;
    if (std::abs(x[0]) > std::abs(x[1])) {
      u = Vec3(-x[2], 0, x[0]) / std::sqrt(x[0] * x[0] + x[2] * x[2]);
    } else {
      u = Vec3(0, x[2], -x[1]) / std::sqrt(x[1] * x[1] + x[2] * x[2]);
    }
    const Vec3 v = x.cross(u);
    const Vec3 cu(c.c00 * u[0] + c.c01 * u[1] + c.c02 * u[2],
                  c.c01 * u[0] + c.c11 * u[1] + c.c12 * u[2],
                  c.c02 * u[0] + c.c12 * u[1] + c.c22 * u[2]);
    const Vec3 cv(c.c00 * v[0] + c.c01 * v[1] + c.c02 * v[2],
                  c.c01 * v[0] + c.c11 * v[1] + c.c12 * v[2],
                  c.c02 * v[0] + c.c12 * v[1] + c.c22 * v[2]);
    w->x = x, w->u = u, w->v = v;
    w->a = u.dot(cu), w->b = u.dot(cv), w->d = v.dot(cv);
    return true;
  }

  // tan of the Jacobi rotation that diagonalises [a b; b d] exactly (Golub & Van Loan §8.5):
  // its eigenvalues are a − t b and d + t b.
  static double JacobiTangent(const Complement& w) {
    if (w.b == 0) return 0;
    const double tau = (w.d - w.a) / (2 * w.b);
    return std::copysign(1.0, tau) / (std::abs(tau) + std::sqrt(1 + tau * tau));
  }

  bool Fallback(const Mat3& A) {
    Eigen::SelfAdjointEigenSolver<Mat3> es(A);
    for (int k = 0; k < 3; ++k) {
      values_[k] = es.eigenvalues()[2 - k];
      vectors_.col(k) = es.eigenvectors().col(2 - k);
    }
    return false;
  }

  Vec3 values_ = Vec3::Zero();
  Mat3 vectors_ = Mat3::Identity();
};

// Eigenvalues of a symmetric 3×3 A, descending, from SymmetricEigen3::Compute's C without a
// libm call (sqrt and division only):
//   1. the root farthest from the others, β with β³ − 3β = det C (= 2r), without acos/cos:
//      u = 2 − β for r ≥ 0 (β is the largest root, in [√3, 2]) is an analytic function of
//      w = 1 − |r| on [0, 1] (g(u) = u³ − 6u² + 9u − 2w has g' = 9 at u = 0 and no double root
//      for w < 2), so a degree-4 fit starts within 2.9e-6 of it and one Halley step on g
//      finishes (error below 1e-15 over w in [0, 1], measured against acos/cos);
//   2. the other two from the deflated quadratic t² + βt + β² − 3 = 0, t = (−β ± s)/2 with
//      s² = 12 − 3β² = 3u(4 − u) (u keeps s² relatively accurate as the pair meets), while the
//      pair is separated, s ≥ kPairSeparation. An error δ in det C moves the pair by about
//      δ/(βs) and a double root by √δ, so a closer pair is found as Compute finds it, from the
//      2×2 restriction of C to the complement of β's eigenvector (Restrict), which is exact to
//      rounding at a repeated pair. Measured: every value within 16ε of the spectral radius
//      on 2·10⁵ random spectra of the test's four kinds (Eigen's computeDirect: 13ε for a
//      simple value, 3·10⁷ε at a nearly repeated pair) and within 13ε on 10⁶ random states of
//      the paper's pyramid, 0.5 % of which take the restriction path.
// Accuracy: absolute error O(ε‖A‖) for every value (tests/symmetric_eigen3_test.cpp). A degenerate
// eigenvector takes Compute's fallback, Eigen's iterative solver; non-finite entries give NaN
// values. This replaced Eigen's computeDirect in ComputeConditioning: its atan2 and sincos were
// half of that per-step diagnostic, and it splits a nearly repeated pair by about √ε (the deflated
// cubic alone gave κ = 2 + 2.4e-8 at the pyramid's γ = 0, where computeDirect was exact).
inline Eigen::Vector3d SymmetricEigenvalues3(const Eigen::Matrix3d& A) {
  using E = SymmetricEigen3;
  constexpr double kPairSeparation = 0.1;
  E::Shifted c;
  switch (E::Shift(A, &c)) {
    case E::kNonFinite:
      return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    case E::kIsotropic:
      return Eigen::Vector3d::Constant(c.q);
    case E::kGeneral:
      break;
  }
  // w = 1 − |r| is exact for |r| ≥ 1/2 (Sterbenz); u = 2 − t solves g(u) = u³ − 6u² + 9u − 2w = 0.
  // Start: u ≈ w·Q(w), Q the degree-4 least-squares fit to u(w)/w on [0, 1] (weighted by w),
  // within 2.9e-6 of u and exactly 0 at w = 0; then one Halley step, whose cubic convergence
  // leaves only rounding. One division, against five for Newton's method from u = 0.
  const double w = 1 - std::min(std::abs(c.half_det), 1.0), w2 = w * w;
  double u =
      w * ((0.22226584581363829 + 0.032372097193280575 * w) +
           w2 * ((0.010814385885545666 - 0.0012848300346805243 * w) + 0.0037788047965563076 * w2));
  const double g = u * (9 + u * (u - 6)) - 2 * w, g1 = 3 * (u - 1) * (u - 3), g2 = 6 * u - 12;
  u -= 2 * g * g1 / (2 * g1 * g1 - g * g2);
  const double t = 2 - u, s = std::sqrt(std::max(3 * u * (4 - u), 0.0));
  double val[3];
  if (s >= kPairSeparation) {
    // Roots of the |r| cubic: t > (s − t)/2 > −(t + s)/2; for r < 0 they change sign.
    const double sign = c.half_det >= 0 ? 1.0 : -1.0;
    val[0] = sign * t, val[1] = sign * 0.5 * (s - t), val[2] = -sign * 0.5 * (t + s);
  } else {
    const double beta = std::copysign(t, c.half_det);
    E::Complement cw;
    if (!E::Restrict(c, beta, &cw)) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A, Eigen::EigenvaluesOnly);
      return es.eigenvalues().reverse();
    }
    const double tan = E::JacobiTangent(cw);
    val[0] = beta, val[1] = cw.a - tan * cw.b, val[2] = cw.d + tan * cw.b;
  }
  auto order = [&](int i, int j) {
    if (val[i] < val[j]) std::swap(val[i], val[j]);
  };
  order(0, 1), order(1, 2), order(0, 1);
  return Eigen::Vector3d(c.q + c.p * val[0], c.q + c.p * val[1], c.q + c.p * val[2]);
}

}  // namespace cmglab
