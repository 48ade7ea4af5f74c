// The closed-form 3×3 symmetric eigensolver (cmglab/symmetric_eigen3.hpp) against Eigen's
// iterative solver: eigenvalues to a few ε‖A‖, orthonormal eigenvectors with small residuals,
// at random, nearly repeated, exactly repeated and isotropic matrices. (The 10⁶-state study is
// benchmarks/eigen3_accuracy.) Then the eigenvalues-only SymmetricEigenvalues3 on the same
// spectra and special matrices.
#include "cmglab/symmetric_eigen3.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <random>

namespace cmglab {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
constexpr double kEps = std::numeric_limits<double>::epsilon();

Mat3 RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

// Checks one decomposition; returns nothing, records failures with `what`.
void Check(const Mat3& A, const std::string& what) {
  SymmetricEigen3 es;
  es.Compute(A);
  Eigen::SelfAdjointEigenSolver<Mat3> ref(A);
  const double scale = std::max(std::abs(ref.eigenvalues()[0]), std::abs(ref.eigenvalues()[2]));
  const double tol = 32 * kEps * std::max(scale, 1e-300);
  const Mat3& X = es.vectors();
  EXPECT_GE(es.values()[0], es.values()[1]) << what;
  EXPECT_GE(es.values()[1], es.values()[2]) << what;
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(es.values()[k], ref.eigenvalues()[2 - k], tol) << what << " k=" << k;
    EXPECT_LE((A * X.col(k) - es.values()[k] * X.col(k)).norm(), tol) << what << " k=" << k;
  }
  EXPECT_LE((X.transpose() * X - Mat3::Identity()).cwiseAbs().maxCoeff(), 16 * kEps) << what;
}

// The spectra of the random tests: uniform, nearly a triple, a small nearly repeated pair, a
// repeated pair with a tiny third, by i mod 4.
Mat3 RandomSymmetric(int i, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> e(-15, 0), u(-1, 1);
  const double d1 = std::pow(10.0, e(rng)), d2 = std::pow(10.0, e(rng));
  Vec3 lam;
  switch (i % 4) {
    case 0:
      lam = Vec3(u(rng), u(rng), u(rng));
      break;
    case 1:
      lam = Vec3(1, 1 - d1, 1 - d1 - d2);
      break;
    case 2:
      lam = Vec3(1, d1, d1 * (1 - d2));
      break;
    default:
      lam = Vec3(1, 1 - d1, d2);
      break;
  }
  const Mat3 R = RandomRotation(rng);
  const Mat3 A = R * lam.asDiagonal() * R.transpose();
  return 0.5 * (A + A.transpose());
}

TEST(SymmetricEigen3, RandomSpectraIncludingNearlyRepeatedAndNearlySingular) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 20000; ++i) Check(RandomSymmetric(i, rng), "sample " + std::to_string(i));
}

TEST(SymmetricEigen3, ExactlyRepeatedAndIsotropicAndDiagonal) {
  Check(Mat3::Identity() * 4.0 / 3, "isotropic");
  Check(Mat3::Zero(), "zero");
  Check(Vec3(2, 1, 1).asDiagonal().toDenseMatrix(), "diag(2,1,1)");
  Check(Vec3(1, 1, 0).asDiagonal().toDenseMatrix(), "diag(1,1,0)");
  Check(Vec3(3, 2, 1).asDiagonal().toDenseMatrix(), "diag(3,2,1)");
  Check(Vec3(0, 0, 1e-30).asDiagonal().toDenseMatrix(), "tiny");
  Mat3 A;
  A << 2, 1, 0, 1, 2, 0, 0, 0, 3;  // eigenvalues 3, 3, 1
  Check(A, "repeated 3,3,1");
  SymmetricEigen3 es;
  EXPECT_TRUE(es.Compute(A));
  EXPECT_NEAR(es.values()[0], 3, 4 * kEps);
  EXPECT_NEAR(es.values()[1], 3, 4 * kEps);
  EXPECT_NEAR(es.values()[2], 1, 4 * kEps);
}

TEST(SymmetricEigen3, NonFiniteFallsBackToTheIterativeSolver) {
  Mat3 A = Mat3::Identity();
  A(0, 1) = A(1, 0) = std::numeric_limits<double>::quiet_NaN();
  SymmetricEigen3 es;
  EXPECT_FALSE(es.Compute(A));
}

// Every value of SymmetricEigenvalues3 to a few ε‖A‖ against the iterative solver, nearly
// repeated pairs included (the pair comes from the 2×2 restriction, not from the cubic, which
// would split an exact pair by about √ε), on the same random spectra as above.
TEST(SymmetricEigenvalues3, EveryEigenvalueToAFewEpsIncludingNearlyRepeatedPairs) {
  std::mt19937_64 rng(11);
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const Mat3 A = RandomSymmetric(i, rng);
    Eigen::SelfAdjointEigenSolver<Mat3> ref(A);
    const double scale = std::max(ref.eigenvalues().cwiseAbs().maxCoeff(), 1e-300);
    const Vec3 v = SymmetricEigenvalues3(A);
    ASSERT_GE(v[0], v[1]) << "sample " << i;
    ASSERT_GE(v[1], v[2]) << "sample " << i;
    for (int k = 0; k < 3; ++k) {
      const double e = std::abs(v[k] - ref.eigenvalues()[2 - k]) / scale;
      worst = std::max(worst, e);
      EXPECT_LE(e, 32 * kEps) << "sample " << i << " k=" << k;
    }
  }
  std::printf("SymmetricEigenvalues3: worst error %.2e of the spectral radius\n", worst);
}

TEST(SymmetricEigenvalues3, ExactSpectraAndSpecialMatrices) {
  auto diag = [](double a, double b, double c) {
    return Vec3(a, b, c).asDiagonal().toDenseMatrix();
  };
  const Vec3 d = SymmetricEigenvalues3(diag(1, 3, 2));
  EXPECT_NEAR(d[0], 3, 4 * 3 * kEps);
  EXPECT_NEAR(d[1], 2, 4 * 3 * kEps);
  EXPECT_NEAR(d[2], 1, 4 * 3 * kEps);
  EXPECT_EQ(SymmetricEigenvalues3(Mat3::Identity() * 4.0 / 3), Vec3::Constant(4.0 / 3));
  EXPECT_EQ(SymmetricEigenvalues3(Mat3::Zero()), Vec3::Zero());
  // Repeated pairs, both signs of det C, and a non-diagonal one: exact to rounding
  // (index_special_points_test.cpp has the pyramid's at γ = 0 through ComputeConditioning).
  const Vec3 hi = SymmetricEigenvalues3(diag(2, 1, 1)), lo = SymmetricEigenvalues3(diag(1, 1, 0));
  EXPECT_NEAR(hi[0], 2, 8 * kEps);
  EXPECT_NEAR(hi[1], 1, 8 * kEps);
  EXPECT_NEAR(hi[2], 1, 8 * kEps);
  EXPECT_NEAR(lo[0], 1, 8 * kEps);
  EXPECT_NEAR(lo[1], 1, 8 * kEps);
  EXPECT_NEAR(lo[2], 0, 8 * kEps);
  Mat3 R;
  R << 2, 1, 0, 1, 2, 0, 0, 0, 3;  // eigenvalues 3, 3, 1
  const Vec3 rr = SymmetricEigenvalues3(R);
  EXPECT_NEAR(rr[0], 3, 8 * 3 * kEps);
  EXPECT_NEAR(rr[1], 3, 8 * 3 * kEps);
  EXPECT_NEAR(rr[2], 1, 8 * 3 * kEps);
  // Scale-free: the spectrum of s·A is s times A's, far from 1 in both directions.
  Mat3 A;
  A << 4, 1, 0.5, 1, 3, -0.25, 0.5, -0.25, 1;
  const Vec3 v = SymmetricEigenvalues3(A);
  for (double s : {1e-150, 1e150}) {
    const Vec3 w = SymmetricEigenvalues3(s * A);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(w[k] / s, v[k], 8 * kEps * v[0]) << "s=" << s;
  }
}

TEST(SymmetricEigenvalues3, NonFiniteEntriesGiveNaN) {
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    for (int e = 0; e < 3; ++e) {
      Mat3 A = Mat3::Identity();
      A(e, (e + 1) % 3) = A((e + 1) % 3, e) = bad;
      EXPECT_TRUE(SymmetricEigenvalues3(A).array().isNaN().all()) << "off-diagonal " << e;
      A = Mat3::Identity();
      A(e, e) = bad;
      EXPECT_TRUE(SymmetricEigenvalues3(A).array().isNaN().all()) << "diagonal " << e;
    }
  }
}

}  // namespace
}  // namespace cmglab
