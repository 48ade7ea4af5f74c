// The gradient limiter of paper eq. (22): ε = 1 if J ≥ Th, ε = J/Th if J < Th, applied as
// ε·∇V and ε²·∇²V; J = σ3 for σ-based indices, J = det A otherwise (limiter.hpp, index.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "cmglab/indices/index.hpp"
#include "cmglab/indices/limiter.hpp"
#include "test_util.hpp"

namespace cmglab::test {
namespace {

TEST(LimiterEpsilon, RuleOfEq22) {
  struct Row {
    double J, th, expected;
  };
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Row> rows = {
      {0.5, 0.1, 1.0},     // above Th
      {0.1, 0.1, 1.0},     // at Th: J ≥ Th
      {inf, 0.1, 1.0},     //
      {0.05, 0.1, 0.5},    // below Th: J/Th
      {0.025, 0.1, 0.25},  //
      {0.0, 0.1, 0.0},     //
      {-1e-17, 0.1, 0.0},  // rounding below 0 counts as 0
      {1e-3, 2.0, 5e-4},   //
      {0.05, 0.0, 1.0},    // Th = 0: no limiter
      {0.05, -1.0, 1.0},   // Th < 0: no limiter
      {0.05, nan, 1.0},    // Th NaN: not > 0, no limiter
  };
  for (const Row& r : rows) {
    EXPECT_DOUBLE_EQ(LimiterEpsilon(r.J, r.th), r.expected) << "J = " << r.J << ", Th = " << r.th;
  }
}

TEST(LimiterEpsilon, ApplyLimiterScalesGradientByEpsAndHessianByEpsSquared) {
  VecN<4> g(1, -2, 3, -4);
  MatN<4> H;
  H << 1, 2, 3, 4, 2, 5, 6, 7, 3, 6, 8, 9, 4, 7, 9, 10;
  const VecN<4> g0 = g;
  const MatN<4> H0 = H;
  ApplyLimiter<4>(0.3, &g, &H);
  EXPECT_LE((g - 0.3 * g0).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LE((H - 0.09 * H0).cwiseAbs().maxCoeff(), 1e-14);
  g = g0;
  ApplyLimiter<4>(0.5, &g, nullptr);
  EXPECT_LE((g - 0.5 * g0).cwiseAbs().maxCoeff(), 0.0);
  H = H0;
  ApplyLimiter<4>(0.5, nullptr, &H);
  EXPECT_LE((H - 0.25 * H0).cwiseAbs().maxCoeff(), 0.0);
  g = g0;
  H = H0;
  ApplyLimiter<4>(1.0, &g, &H);
  EXPECT_EQ(g, g0);
  EXPECT_EQ(H, H0);
  Eigen::VectorXd gd = Eigen::VectorXd(g0);
  ApplyLimiter<kDynamic>(0.25, &gd, nullptr);
  EXPECT_LE((gd - 0.25 * Eigen::VectorXd(g0)).cwiseAbs().maxCoeff(), 0.0);
}

// Configurations of the 4-pyramid spanning J below and above the thresholds: random ones, the
// paper's I1 and I2, and the singular states perturbed by 1e-3 and 1e-2 rad.
std::vector<Eigen::VectorXd> Configurations() {
  std::vector<Eigen::VectorXd> v;
  std::mt19937_64 rng(Seed("limiter"));
  for (int s = 0; s < 40; ++s) v.push_back(RandomGamma(rng, 4));
  v.push_back(Deg({0, -85, 0, 95}));
  v.push_back(Deg({10, 55, 45, -10}));
  for (double d : {1e-3, 1e-2}) {
    for (int k = 0; k < 3; ++k) {
      v.push_back(Deg({90, 0, -90, 0}) + d * RandomUnit(rng, 4));
      v.push_back(Deg({-90, 0, 90, 0}) + d * RandomUnit(rng, 4));
    }
  }
  return v;
}

using LimiterParam = std::tuple<IndexId, HessianMode>;

class LimitedIndexTest : public ::testing::TestWithParam<LimiterParam> {};

TEST_P(LimitedIndexTest, LimitedDerivativesAreScaledUnlimitedOnes) {
  const auto [id, mode] = GetParam();
  const Array array = MakePyramid(4, kPaperSkew);
  int below = 0, above = 0;
  for (const Eigen::VectorXd& g : Configurations()) {
    const IndexResult<kDynamic> r0 = Evaluate(id, {mode, 0.0}, array, g);
    EXPECT_EQ(r0.epsilon, 1.0) << "no limiter must mean epsilon = 1";
    // J from an independent SVD: σ3, or det A = (σ1σ2σ3)².
    const Eigen::Vector3d s = Svd(PrintedPyramid4(kPaperSkew, g).F).sigma;
    const double J = IsSigmaBased(id) ? s[2] : std::pow(s.prod(), 2);
    ASSERT_GT(J, 0) << "the test needs non-singular configurations";
    for (double th : {0.1, 0.5, 3.0}) {
      const IndexResult<kDynamic> r = Evaluate(id, {mode, th}, array, g);
      const double eps = J >= th ? 1.0 : J / th;  // eq. (22), written out
      (J < th ? below : above)++;
      const std::string w = ToString(id) + "/" + ToString(mode) + " Th = " + std::to_string(th) +
                            ", J = " + std::to_string(J) + " at " + Vec(g);
      EXPECT_NEAR(r.limiter_quantity, J, 1e-10 * std::max(1.0, J)) << w;
      EXPECT_NEAR(r.epsilon, eps, 1e-9) << w;
      EXPECT_EQ(r.value, r0.value) << "the limiter must not change the value; " << w;
      EXPECT_LE(RelError(r.gradient, r.epsilon * r0.gradient), 1e-12) << w;
      EXPECT_LE(RelError(r.hessian, r.epsilon * r.epsilon * r0.hessian), 1e-12) << w;
      // The gradient-only order is limited the same way.
      const IndexResult<kDynamic> rg = Evaluate(id, {mode, th}, array, g, Order::kGradient);
      EXPECT_LE(RelError(rg.gradient, r.gradient), 1e-14) << w;
    }
  }
  // Both branches of eq. (22) were exercised.
  EXPECT_GT(below, 5);
  EXPECT_GT(above, 5);
}

INSTANTIATE_TEST_SUITE_P(AllIndices, LimitedIndexTest,
                         ::testing::Combine(::testing::ValuesIn(kAllIndexIds),
                                            ::testing::Values(HessianMode::kExact,
                                                              HessianMode::kPaper)),
                         [](const auto& info) {
                           return IndexName(std::get<0>(info.param)) + "_" +
                                  ModeName(std::get<1>(info.param));
                         });

}  // namespace
}  // namespace cmglab::test
