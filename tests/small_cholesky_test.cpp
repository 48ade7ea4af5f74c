// SmallCholesky (the root-free LDLᵀ of the fixed-size steering path) against Eigen's LLT.
#include "cmglab/small_cholesky.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

namespace cmglab {
namespace {

// The bits of a double (a vector lane has no address to compare with memcmp under clang).
std::uint64_t BitsOf(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

template <int n>
Eigen::Matrix<double, n, n> RandomSpd(std::mt19937_64& rng, double condition) {
  std::normal_distribution<double> g;
  Eigen::Matrix<double, n, n> M;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = g(rng);
  const Eigen::HouseholderQR<Eigen::Matrix<double, n, n>> qr(M);
  const Eigen::Matrix<double, n, n> Q = qr.householderQ();
  Eigen::Matrix<double, n, 1> ev;
  for (int i = 0; i < n; ++i) ev[i] = std::pow(condition, -double(i) / (n - 1));
  return Q * ev.asDiagonal() * Q.transpose();
}

template <typename T>
class SmallCholeskyTest : public ::testing::Test {};
using Sizes = ::testing::Types<std::integral_constant<int, 3>, std::integral_constant<int, 4>>;
TYPED_TEST_SUITE(SmallCholeskyTest, Sizes);

TYPED_TEST(SmallCholeskyTest, SolvesLikeEigenLltToConditionTimesEpsilon) {
  constexpr int n = TypeParam::value;
  std::mt19937_64 rng(7);
  for (double condition : {1.0, 1e3, 1e8}) {
    for (int trial = 0; trial < 200; ++trial) {
      const auto A = RandomSpd<n>(rng, condition);
      Eigen::Matrix<double, n, 5> B = Eigen::Matrix<double, n, 5>::Random();
      SmallCholesky<n> chol;
      ASSERT_TRUE(chol.Compute(A)) << A;
      Eigen::Matrix<double, n, 5> X = B;
      chol.SolveInPlace(&X);
      const Eigen::Matrix<double, n, 5> ref = Eigen::LLT<Eigen::Matrix<double, n, n>>(A).solve(B);
      // Both are backward stable: forward errors within a small multiple of κ ε.
      EXPECT_LE((X - ref).norm(), 50 * condition * 2.2e-16 * ref.norm()) << A;
      EXPECT_LE((A * X - B).norm(), 50 * 2.2e-16 * A.norm() * X.norm());
      // Pivots d_j are the squared diagonal of the LLᵀ factor.
      const Eigen::Matrix<double, n, n> L =
          Eigen::LLT<Eigen::Matrix<double, n, n>>(A).matrixL().toDenseMatrix();
      for (int j = 0; j < n; ++j)
        EXPECT_NEAR(chol.Pivots()[j], L(j, j) * L(j, j), 1e-12 * A.norm());
    }
  }
}

TYPED_TEST(SmallCholeskyTest, RejectsIndefiniteSingularAndNonFinite) {
  constexpr int n = TypeParam::value;
  std::mt19937_64 rng(11);
  using Mat = Eigen::Matrix<double, n, n>;
  for (int trial = 0; trial < 100; ++trial) {
    const Mat A = RandomSpd<n>(rng, 10.0);
    Eigen::SelfAdjointEigenSolver<Mat> es(A);
    Eigen::Matrix<double, n, 1> ev = es.eigenvalues();
    ev[trial % n] = -0.1;  // one negative eigenvalue
    const Mat indefinite = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
    SmallCholesky<n> chol;
    EXPECT_FALSE(chol.Compute(indefinite));
    EXPECT_FALSE(chol.ok());
    EXPECT_EQ(chol.Compute(indefinite), Eigen::LLT<Mat>(indefinite).info() == Eigen::Success);
  }
  SmallCholesky<n> chol;
  EXPECT_FALSE(chol.Compute(Mat::Zero()));
  Mat nan = Mat::Identity();
  nan(n - 1, n - 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(chol.Compute(nan));
  Mat inf = Mat::Identity();
  inf(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(chol.Compute(inf));
  EXPECT_TRUE(chol.Compute(Mat::Identity()));
  EXPECT_TRUE(chol.ok());
}

// SolveRowsInPlace (rows as GCC vectors of four right-hand sides, the steering path's
// FactorAndSolve) gives the bits of SolveInPlace, column by column.
TYPED_TEST(SmallCholeskyTest, SolveOnRowsVectorsIsBitIdenticalToSolveInPlace) {
  constexpr int n = TypeParam::value;
  typedef double Row __attribute__((vector_size(32)));
  std::mt19937_64 rng(13);
  for (double condition : {1.0, 1e6, 1e12}) {
    for (int trial = 0; trial < 500; ++trial) {
      const auto A = RandomSpd<n>(rng, condition);
      const Eigen::Matrix<double, n, 4> B = Eigen::Matrix<double, n, 4>::Random();
      SmallCholesky<n> chol;
      ASSERT_TRUE(chol.Compute(A));
      Eigen::Matrix<double, n, 4> X = B;
      chol.SolveInPlace(&X);
      Row rows[n];
      for (int i = 0; i < n; ++i) rows[i] = Row{B(i, 0), B(i, 1), B(i, 2), B(i, 3)};
      chol.SolveRowsInPlace(rows);
      for (int i = 0; i < n; ++i)
        for (int c = 0; c < 4; ++c)
          ASSERT_EQ(BitsOf(rows[i][c]), BitsOf(X(i, c)))
              << "condition " << condition << " trial " << trial << " (" << i << ", " << c << ")";
    }
  }
}

}  // namespace
}  // namespace cmglab
