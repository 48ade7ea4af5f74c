// Singular surfaces and the envelope (lib/src/singularity/surfaces.cpp, envelope.cpp), and the
// classification's invariances. Expected values come from closed forms or from computations
// written here independently (JacobiSVD, LU null spaces, brute-force grids).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <iostream>
#include <random>

#include "cmglab/singularity/classify.hpp"
#include "cmglab/singularity/surfaces.hpp"

namespace cmglab {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180;
const double kPaperBeta = std::acos(1.0 / std::sqrt(3.0));

Eigen::MatrixXd TorqueMatrix(const Array& a, const Eigen::VectorXd& gamma) {
  Eigen::MatrixXd f(3, a.size());
  for (int i = 0; i < a.size(); ++i)
    f.col(i) = std::cos(gamma[i]) * a.f0().col(i) - std::sin(gamma[i]) * a.h0().col(i);
  return f;
}
Eigen::MatrixXd RotorMatrix(const Array& a, const Eigen::VectorXd& gamma) {
  Eigen::MatrixXd h(3, a.size());
  for (int i = 0; i < a.size(); ++i)
    h.col(i) = std::cos(gamma[i]) * a.h0().col(i) + std::sin(gamma[i]) * a.f0().col(i);
  return h;
}
double Sigma3(const Array& a, const Eigen::VectorXd& gamma) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(TorqueMatrix(a, gamma)).singularValues()[2];
}
Vec3 RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> nd;
  return Vec3(nd(rng), nd(rng), nd(rng)).normalized();
}
Eigen::VectorXi RandomSigns(std::mt19937_64& rng, int n) {
  Eigen::VectorXi e(n);
  for (int i = 0; i < n; ++i) e[i] = (rng() & 1) ? 1 : -1;
  return e;
}

// ≥ 10⁴ random (u, ε): F at γ(u, ε) has σ3 at rounding level, and H(u, ε) equals the formula
// Σ ε_i (g_i × u) × g_i / |g_i × u| evaluated here from the axes.
TEST(SingularSurfaces, RandomStatesAreSingular) {
  std::mt19937_64 rng(20141201);
  for (const char* name : {"pyramid4", "pyramid6", "roof4"}) {
    const Array a = MakeArray(name, kPaperBeta);
    for (int k = 0; k < 5000; ++k) {
      const Vec3 u = RandomUnit(rng);
      const Eigen::VectorXi eps = RandomSigns(rng, a.size());
      const Eigen::VectorXd gamma = SingularGimbalAngles(a, u, eps);
      ASSERT_LT(Sigma3(a, gamma), 1e-14) << name << " u=" << u.transpose();
      Vec3 h = Vec3::Zero();
      for (int i = 0; i < a.size(); ++i) {
        const Vec3 c = a.g().col(i).cross(u);
        h += eps[i] * c.cross(a.g().col(i)) / c.norm();
      }
      ASSERT_LT((SingularMomentum(a, u, eps) - h).norm(), 1e-13);
      ASSERT_LT((TorqueMatrix(a, gamma).transpose() * u).norm(), 1e-14);
    }
  }
}

TEST(SingularSurfaces, DirectionAlongAGimbalAxis) {
  const Array a = MakePyramid(4, kPaperBeta);
  const Vec3 u = a.g().col(2);
  const Eigen::VectorXd gamma = SingularGimbalAngles(a, u, Eigen::Vector4i(1, -1, 1, 1));
  ASSERT_TRUE(gamma.allFinite());
  EXPECT_LT(Sigma3(a, gamma), 1e-14);
  EXPECT_THROW(SingularGimbalAngles(a, Vec3::Zero(), Eigen::Vector4i::Ones()),
               std::invalid_argument);
  EXPECT_THROW(SingularGimbalAngles(a, u, Eigen::Vector4i(1, 0, 1, 1)), std::invalid_argument);
  EXPECT_THROW(SingularGimbalAngles(a, u, Eigen::Vector3i(1, 1, 1)), std::invalid_argument);
}

// Pyramid envelope along x: by the x–z mirror symmetry the envelope normal at the x-axis is x,
// so r(x) = h(x) = Σ_i |g_i × x| = 1 + 1 + cos β + cos β (|g_i × x| = 1 for g_2, g_4 ⊥ x and
// √(1 − sin²β) = cos β for g_1, g_3). Along z: Σ |g_i × z| = 4 sin β.
TEST(Envelope, PyramidClosedForm) {
  for (double beta : {kPaperBeta, std::acos(0.6), 30 * kDegree}) {
    const Array a = MakePyramid(4, beta);
    double sum = 0;
    for (int i = 0; i < 4; ++i) sum += a.g().col(i).cross(Vec3::UnitX()).norm();
    const EnvelopePoint px = EnvelopeRadius(a, Vec3::UnitX());
    EXPECT_TRUE(px.converged);
    EXPECT_EQ(px.face_gimbal, -1);
    EXPECT_NEAR(px.radius, 2 + 2 * std::cos(beta), 1e-12);
    EXPECT_NEAR(px.radius, sum, 1e-12);
    EXPECT_NEAR(EnvelopeRadius(a, Vec3(0, 2, 0)).radius, 2 + 2 * std::cos(beta), 1e-12);
    EXPECT_NEAR(EnvelopeRadius(a, Vec3::UnitZ()).radius, 4 * std::sin(beta), 1e-12);
    EXPECT_LT((RotorMatrix(a, px.gamma).rowwise().sum() - px.radius * Vec3::UnitX()).norm(), 1e-10);
  }
  EXPECT_NEAR(EnvelopeRadius(MakePyramid(4, std::acos(0.6)), Vec3::UnitX()).radius, 3.2, 1e-12);
}

// Any direction: r(d) d is on the boundary of the convex hull, i.e. h(u) ≥ r uᵀd for every unit u,
// with equality at the returned normal.
TEST(Envelope, RadiusIsTheGaugeOfTheHull) {
  std::mt19937_64 rng(5);
  for (const char* name : {"pyramid4", "pyramid6", "roof4"}) {
    const Array a = MakeArray(name, kPaperBeta);
    const auto h = [&](const Vec3& u) {
      double s = 0;
      for (int i = 0; i < a.size(); ++i) s += a.g().col(i).cross(u).norm();
      return s;
    };
    int unconverged = 0;
    for (int k = 0; k < 30; ++k) {
      const Vec3 d = RandomUnit(rng);
      const EnvelopePoint p = EnvelopeRadius(a, d);
      // Known gap: `converged` (the returned state on the ray) is false for some directions;
      // the radius itself is checked by the gauge property below.
      unconverged += !p.converged;
      EXPECT_NEAR(h(p.normal), p.radius * p.normal.dot(d), 1e-10);
      for (int m = 0; m < 500; ++m) {
        const Vec3 u = RandomUnit(rng);
        ASSERT_GE(h(u) - p.radius * u.dot(d), -1e-10) << name;
      }
      if (p.converged && p.face_gimbal < 0) {
        EXPECT_LT((RotorMatrix(a, p.gamma).rowwise().sum() - p.radius * d).norm(), 1e-9 * p.radius);
      }
    }
    std::cout << name << ": " << unconverged << " of 30 directions without a converged state\n";
  }
  EXPECT_THROW(EnvelopeRadius(MakePyramid(4, kPaperBeta), Vec3::Zero()), std::invalid_argument);
}

// Inertia (counts of positive and negative eigenvalues) of a symmetric matrix.
std::pair<int, int> Inertia(const Eigen::MatrixXd& m, double tol) {
  const Eigen::VectorXd mu = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues();
  return {static_cast<int>((mu.array() > tol).count()),
          static_cast<int>((mu.array() < -tol).count())};
}

// The type does not depend on the null-space basis nor on the sign of u: Q in a random
// (non-orthonormal) basis of the LU kernel, with u and with −u, has the library's inertia
// (Sylvester's law of inertia).
TEST(SingularityClassify, IndependentOfBasisAndSign) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> nd;
  int checked = 0;
  for (const char* name : {"pyramid4", "pyramid6"}) {
    const Array a = MakeArray(name, kPaperBeta);
    const int n = a.size();
    for (int k = 0; k < 400; ++k) {
      const Vec3 u = RandomUnit(rng);
      const Eigen::VectorXd gamma = SingularGimbalAngles(a, u, RandomSigns(rng, n));
      const auto info = ClassifySingularity(a, gamma);
      if (info.q_eigenvalues.cwiseAbs().minCoeff() < 1e-6) continue;  // near-degenerate: skip
      Eigen::FullPivLU<Eigen::MatrixXd> lu(TorqueMatrix(a, gamma));
      lu.setThreshold(1e-10);
      const Eigen::MatrixXd kernel = lu.kernel();
      ASSERT_EQ(kernel.cols(), n - 2);
      Eigen::MatrixXd mix(n - 2, n - 2);
      for (int i = 0; i < mix.size(); ++i) mix.data()[i] = nd(rng);
      const Eigen::MatrixXd e = kernel * (mix + 3 * Eigen::MatrixXd::Identity(n - 2, n - 2));
      const Eigen::VectorXd p = RotorMatrix(a, gamma).transpose() * u;
      const auto plus = Inertia(e.transpose() * p.asDiagonal() * e, 1e-9);
      const auto minus = Inertia(-(e.transpose() * p.asDiagonal() * e), 1e-9);
      ASSERT_EQ(plus.first + plus.second, n - 2);
      const SingularityType expect = (plus.first == 0 || plus.second == 0)
                                         ? SingularityType::kElliptic
                                         : SingularityType::kHyperbolic;
      EXPECT_EQ(info.type, expect) << name;
      EXPECT_EQ(minus.first, plus.second);
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

// A near-singular state (condition number above the threshold) gets the type of its exact
// singular neighbour.
TEST(SingularityClassify, NearSingularGetsNeighbourType) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> nd;
  const ArrayModel<4> model(MakePyramid(4, kPaperBeta));
  const Array a = MakePyramid(4, kPaperBeta);
  int checked = 0, elliptic = 0, hyperbolic = 0;
  for (int k = 0; k < 500; ++k) {
    const Eigen::VectorXd g = SingularGimbalAngles(a, RandomUnit(rng), RandomSigns(rng, 4));
    const Eigen::Vector4d gamma = g;
    const auto exact = ClassifySingularity<4>(model, gamma, {});
    if (exact.q_eigenvalues.cwiseAbs().minCoeff() < 1e-3) continue;
    const Eigen::Vector4d near = gamma + 1e-6 * Eigen::Vector4d(nd(rng), nd(rng), nd(rng), nd(rng));
    const auto info = ClassifySingularity<4>(model, near, {});
    if (info.singular || info.condition_number < 1e3) continue;
    EXPECT_TRUE(info.from_neighbour);
    EXPECT_EQ(info.type, exact.type);
    EXPECT_LT(info.neighbour_distance, 1e-4);
    EXPECT_LT(Sigma3(a, info.classified_gamma), 1e-13);
    ++checked;
    elliptic += exact.type == SingularityType::kElliptic;
    hyperbolic += exact.type == SingularityType::kHyperbolic;
  }
  EXPECT_GT(checked, 200);
  EXPECT_GT(elliptic, 20);
  EXPECT_GT(hyperbolic, 20);
}

// A gimbal whose axis is parallel to the envelope normal has no unique extreme angle; its angle
// must still be defined (0), not left uninitialised (`cmglab envelope --direction 1,1,1 --array
// roof4` printed a different denormal on every run).
TEST(Envelope, GimbalAlongTheNormalGetsAngleZero) {
  const Array a = MakeArray("roof4", kPaperBeta);
  const Vec3 d(1, 1, 1);
  const EnvelopePoint p = EnvelopeRadius(a, d);
  int free_gimbals = 0;
  for (int i = 0; i < a.size(); ++i) {
    if (a.g().col(i).cross(p.normal).norm() > 1e-9) continue;
    ++free_gimbals;
    EXPECT_EQ(p.gamma[i], 0.0) << "gimbal " << i;
  }
  EXPECT_GT(free_gimbals, 0) << "the case no longer exercises a gimbal along the normal";
  const EnvelopePoint q = EnvelopeRadius(a, d);
  EXPECT_TRUE((p.gamma.array() == q.gamma.array()).all());
}

}  // namespace
}  // namespace cmglab
