// A hyperbolic singular state with a null motion that keeps σ3 ≈ 0 to second order (degenerate
// hyperbolic), contrasted with a null motion that leaves the singular set at first order.
//
// Roof6 (two groups of three parallel gimbal axes g_A, g_B) with u = g_A: every rotor of group A
// is ⊥ u whatever its angle, so P = diag(uᵀh_i) vanishes on A; group B sits at h_j = ε_j p_j(u)
// with ε_B = (+, +, −), uᵀh_j = ε_j b (b = |g_B × u|). The null space of F is e_A (the kernel of
// the three f_A in the plane u⊥) plus, for any x_B, one x_A compensating the f_B (the f_A span u⊥),
// so on null F the form xᵀPx = b (x4² + x5² − x6²): by Sylvester's law Q has inertia (2+, 1−, 1
// zero) → hyperbolic, and Q e_A = 0 → degenerate hyperbolic.
//
// clang-format off
// Null motion to second order: γ(s) = γ0 + s E λ + s² w with w = F⁺ (½ Σ_i h_i (Eλ)_i²), since
// H(γ0 + δ) = H0 + F δ − ½ Σ h_i δ_i² + O(δ³) and uᵀ Σ h_i (Eλ)_i² = λᵀ Q λ = 0. To first order
// σ3(γ0 + δ) = ‖Eᵀ P δ‖, so σ3(s) ≈ s ‖Q λ‖: O(s) for an isotropic λ with Qλ ≠ 0, O(s²) for Qλ = 0.
// clang-format on
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>

#include "cmglab/singularity/classify.hpp"
#include "cmglab/singularity/surfaces.hpp"

namespace cmglab {
namespace {

struct State {
  Eigen::MatrixXd F, H;
};
State At(const Array& a, const Eigen::VectorXd& g) {
  State s{Eigen::MatrixXd(3, a.size()), Eigen::MatrixXd(3, a.size())};
  for (int i = 0; i < a.size(); ++i) {
    s.F.col(i) = std::cos(g[i]) * a.f0().col(i) - std::sin(g[i]) * a.h0().col(i);
    s.H.col(i) = std::cos(g[i]) * a.h0().col(i) + std::sin(g[i]) * a.f0().col(i);
  }
  return s;
}
double NullMotionSigma3(const Array& a, const Eigen::VectorXd& g) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(At(a, g).F).singularValues()[2];
}

// γ(s) along the second-order null motion with tangent δ = Eλ.
Eigen::VectorXd NullMotion(const Array& a, const Eigen::VectorXd& g0, const Eigen::VectorXd& delta,
                           double s) {
  const State st = At(a, g0);
  Vec3 second = Vec3::Zero();
  for (int i = 0; i < a.size(); ++i) second += 0.5 * st.H.col(i) * delta[i] * delta[i];
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(st.F, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(1e-10);
  const Eigen::VectorXd w = svd.solve(second);
  return g0 + s * delta + s * s * w;
}

TEST(SingularityNullMotion, DegenerateHyperbolicKeepsSigma3ToSecondOrder) {
  const double beta = std::acos(1.0 / std::sqrt(3.0));
  const Array a = MakeArray("roof6", beta);
  std::vector<int> ga, gb;
  for (int i = 0; i < 6; ++i) (a.g().col(i).isApprox(a.g().col(0), 1e-12) ? ga : gb).push_back(i);
  ASSERT_EQ(ga.size(), 3u);
  const Vec3 u = a.g().col(0);
  Eigen::VectorXi eps = Eigen::VectorXi::Ones(6);
  eps[gb[2]] = -1;
  Eigen::VectorXd g0 = SingularGimbalAngles(a, u, eps);
  g0[ga[0]] = 0.3, g0[ga[1]] = 1.7, g0[ga[2]] = -2.0;
  ASSERT_LT(NullMotionSigma3(a, g0), 1e-14);

  const SingularityInfo<kDynamic> info = ClassifySingularity(a, g0);
  EXPECT_TRUE(info.singular);
  EXPECT_EQ(info.type, SingularityType::kHyperbolic);
  EXPECT_TRUE(info.degenerate_hyperbolic);

  // Orthonormal null basis E and Q = EᵀPE, computed here.
  const State st = At(a, g0);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(st.F, Eigen::ComputeFullV);
  const Eigen::MatrixXd E = svd.matrixV().rightCols(4);
  const Eigen::VectorXd p = st.H.transpose() * u;
  const Eigen::MatrixXd Q = E.transpose() * p.asDiagonal() * E;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Q);
  const Eigen::VectorXd mu = es.eigenvalues();
  ASSERT_LT(mu[0], -1e-3);
  ASSERT_GT(mu[3], 1e-3);
  int zero = -1;
  for (int i = 0; i < 4; ++i)
    if (std::abs(mu[i]) < 1e-12) zero = i;
  ASSERT_GE(zero, 0) << mu.transpose();

  // Kernel direction: σ3 = O(s²) (here ≈ 0), momentum drift O(s³).
  const Eigen::VectorXd d0 = E * es.eigenvectors().col(zero);
  // Isotropic direction with Qλ ≠ 0: λᵀQλ = 0, σ3 ≈ s ‖Qλ‖.
  const Eigen::VectorXd lam =
      std::sqrt(-mu[0]) * es.eigenvectors().col(3) + std::sqrt(mu[3]) * es.eigenvectors().col(0);
  ASSERT_NEAR(lam.dot(Q * lam), 0.0, 1e-12);
  const Eigen::VectorXd d1 = E * lam;
  const double qlam = (Q * lam).norm();
  const Vec3 h0 = st.H.rowwise().sum();
  for (double s : {1e-3, 1e-4}) {
    const Eigen::VectorXd g = NullMotion(a, g0, d0, s);
    EXPECT_LT(NullMotionSigma3(a, g), 10 * s * s) << "s = " << s;
    EXPECT_LT((At(a, g).H.rowwise().sum() - h0).norm(), 10 * s * s * s);
    const Eigen::VectorXd g1 = NullMotion(a, g0, d1, s);
    EXPECT_NEAR(NullMotionSigma3(a, g1) / s, qlam, 0.05 * qlam) << "s = " << s;
    EXPECT_LT((At(a, g1).H.rowwise().sum() - h0).norm(), 100 * s * s * s);
  }
}

}  // namespace
}  // namespace cmglab
