// Analytic derivatives of every registered index against central finite differences
// (docs/derivatives.md), at random configurations of every preset over several skew angles, plus
// the registry's metadata and the finite-difference utilities.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "cmglab/finite_difference.hpp"
#include "cmglab/indices/index.hpp"
#include "index_derivative_suite.hpp"
#include "test_util.hpp"

namespace cmglab::test {
namespace {

// The suite itself (IndexDerivativesTest) is in index_derivative_suite.hpp, shared with
// registry_extension_test.cpp; its cases come from the registry: every index on every preset.
INSTANTIATE_TEST_SUITE_P(AllIndicesAllPresets, IndexDerivativesTest,
                         ::testing::ValuesIn(RegisteredIndexCases(AllArrayCases())), IndexCaseName);

// The built-ins' registry rows agree with the families the reference implementations assume
// (test_util.hpp); every registered index has a unique name and alias that parse back to it.
TEST(IndexRegistry, FamiliesAndFlags) {
  ASSERT_GE(AllIndices().size(), kAllIndexIds.size());
  for (IndexId id : kAllIndexIds) {
    const IndexInfo& info = GetIndexInfo(id);
    EXPECT_EQ(info.id, id);
    EXPECT_EQ(info.name, ToString(id));
    EXPECT_EQ(info.family == IndexFamily::kSingularValue, IsSigmaBased(id)) << info.name;
    EXPECT_EQ(info.modes_differ, IsSigmaBased(id)) << info.name;
    EXPECT_EQ(info.infinite, IsInfinite(id)) << info.name;
  }
  const std::vector<std::string> names = IndexNames();
  ASSERT_EQ(names.size(), AllIndices().size());
  for (const IndexInfo& info : AllIndices()) {
    EXPECT_EQ(names[static_cast<size_t>(info.id)], info.name);
    EXPECT_EQ(IndexIdFromString(info.name), info.id);
    if (*info.alias) {
      EXPECT_EQ(IndexIdFromString(info.alias), info.id);
    }
  }
  EXPECT_EQ(IndexIdFromString("v3"), IndexId::kV3);
  EXPECT_EQ(IndexIdFromString("LOGDET"), IndexId::kV3);
  EXPECT_EQ(HessianModeFromString("Paper"), HessianMode::kPaper);
  EXPECT_EQ(HessianModeFromString("exact"), HessianMode::kExact);
  EXPECT_THROW(IndexIdFromString("V8"), std::invalid_argument);
  EXPECT_THROW(IndexIdFromString(""), std::invalid_argument);
  EXPECT_THROW(HessianModeFromString("approx"), std::invalid_argument);
}

// ---- The finite-difference utilities themselves -------------------------------------------

TEST(FiniteDifference, CentralGradientAndJacobianOfAKnownFunction) {
  // f = x0³ + x0 x1 + sin x2; ∇f = (3x0² + x1, x0, cos x2).
  auto f = [](const Eigen::VectorXd& x) {
    return x[0] * x[0] * x[0] + x[0] * x[1] + std::sin(x[2]);
  };
  auto grad = [](const Eigen::VectorXd& x) {
    Eigen::VectorXd g(3);
    g << 3 * x[0] * x[0] + x[1], x[0], std::cos(x[2]);
    return g;
  };
  const Eigen::Vector3d x(0.7, -1.3, 0.4);
  const Eigen::VectorXd ng = CentralGradient(f, x, 1e-5);
  EXPECT_LE((ng - grad(x)).cwiseAbs().maxCoeff(), 1e-9);
  Eigen::Matrix3d hess;
  hess << 6 * x[0], 1, 0, 1, 0, 0, 0, 0, -std::sin(x[2]);
  const Eigen::MatrixXd nh = CentralJacobian(grad, x, 1e-5);
  ASSERT_EQ(nh.rows(), 3);
  ASSERT_EQ(nh.cols(), 3);
  EXPECT_LE((nh - hess).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(FiniteDifference, CheckerDetectsAWrongHessianAndScalesItsStep) {
  // The paper-mode Hessian of V1 is not the true Hessian: the checker must say so, or the exact-
  // mode checks above could not fail.
  const Array array = MakePyramid(4, kPaperSkew);
  const Eigen::VectorXd g = Deg({10, 55, 45, -10});  // the paper's I2
  const DerivativeCheckReport rep =
      CheckIndexDerivatives(IndexId::kV1, {HessianMode::kPaper, 0.0}, array, g);
  EXPECT_FALSE(rep.ok) << rep.message;
  EXPECT_GT(rep.hessian_error, 1e-3) << rep.message;
  EXPECT_LE(rep.gradient_error, 1e-6) << rep.message;
  EXPECT_NE(rep.message.find("FAILED"), std::string::npos) << rep.message;
  // The step shrinks with σ3 when scale_step_with_sigma is set (finite_difference.hpp), and is
  // FiniteDifferenceOptions::step otherwise.
  const Eigen::VectorXd near = Deg({0, -85, 0, 95});  // I1, σ3 ≈ 0.036
  const DerivativeCheckReport rep_near = CheckIndexDerivatives(IndexId::kV1, {}, array, near);
  EXPECT_LE(rep.base_step, 1e-5);
  EXPECT_LT(rep_near.base_step, rep.base_step) << "step not scaled with sigma3";
  FiniteDifferenceOptions fixed;
  fixed.scale_step_with_sigma = false;
  fixed.step = 3e-6;
  const DerivativeCheckReport rep_fixed =
      CheckIndexDerivatives(IndexId::kV1, {}, array, near, fixed);
  EXPECT_EQ(rep_fixed.step, 3e-6);
  EXPECT_EQ(rep_fixed.hessian_step, 3e-6);
  // The numeric gradient is what an independent central difference of the value gives.
  Eigen::VectorXd own(4);
  for (int i = 0; i < 4; ++i) {
    Eigen::VectorXd gp = g, gm = g;
    gp[i] += rep.step;
    gm[i] -= rep.step;
    own[i] = (IndexFromSvd(IndexId::kV1, Svd(RotatedKinematics(array, gp).F).sigma, {}) -
              IndexFromSvd(IndexId::kV1, Svd(RotatedKinematics(array, gm).F).sigma, {})) /
             (2 * rep.step);
  }
  EXPECT_LE(RelError(rep.numeric_gradient, own), 1e-6);
  EXPECT_LE(RelError(rep.gradient, own), 1e-6);
}

}  // namespace
}  // namespace cmglab::test
