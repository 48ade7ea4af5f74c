// Identities between the indices and with an independent SVD (docs/derivatives.md#v5,
// docs/paper.md#cluster-model), the result fields, the evaluation orders, workspace reuse, and
// symmetries of the model; the N = 4 four-lane kernels against the Eigen expressions of the general
// path, to the bit.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "cmglab/indices/index.hpp"
#include "cmglab/kinematics.hpp"
#include "cmglab/sincos4.hpp"
#include "lib/src/indices/index_internal.hpp"  // the N = 4 kernels' two variants
#include "test_util.hpp"

namespace cmglab::test {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// The library gets σ_k² as eigenvalues of A = F Fᵀ; their absolute error is ≈ c·ε·λ1, so σ3 and
// everything built on it carry a relative error ≈ c·ε·κ²/2 (κ = σ1/σ3). The comparisons with an
// independent JacobiSVD of F use that bound with c = 16 (the library's own rounding allowance).
double SvdTolerance(const Eigen::Vector3d& s) {
  const double k = s[0] / s[2];
  return 16 * kEps * (1 + k * k);
}

class IndexIdentitiesTest : public ::testing::TestWithParam<ArrayCase> {
 protected:
  Array array_ = GetParam().Make();
  std::mt19937_64 rng_{Seed("identities/" + CaseName(GetParam()))};
};

TEST_P(IndexIdentitiesTest, ValuesAndResultFieldsMatchIndependentSvd) {
  for (int s = 0; s < 100; ++s) {
    const Eigen::VectorXd g = RandomGamma(rng_, array_.size());
    const RefKinematics k = RotatedKinematics(array_, g);
    const RefSvd svd = Svd(k.F);
    const double tol = SvdTolerance(svd.sigma);
    for (IndexId id : kAllIndexIds) {
      const double expected = IndexFromSvd(id, svd.sigma, k.A);
      const IndexResult<kDynamic> r = Evaluate(id, {}, array_, g);
      const std::string w = ToString(id) + " at " + Vec(g) + ", sigma = " + Vec(svd.sigma);
      EXPECT_NEAR(r.value, expected, tol * std::max(1.0, std::abs(expected))) << w;
      // det A by cofactors: absolute rounding ≈ 16ε‖A‖³ (the library's own det_tol).
      EXPECT_NEAR(r.det, std::pow(svd.sigma.prod(), 2), 16 * kEps * std::pow(k.A.norm(), 3)) << w;
      EXPECT_FALSE(r.singular) << w;
    }
  }
}

TEST_P(IndexIdentitiesTest, V5IsMinusHalfExpMinus2V3WithItsDerivatives) {
  // V5 = −½|A| = −½e^{−2V3}: ∇V5 = e^{−2V3}∇V3, ∇²V5 = e^{−2V3}(∇²V3 − 2∇V3∇V3ᵀ). The library
  // computes V5 in polynomial form and V3 in adjugate form, so this relates two code paths.
  for (int s = 0; s < 100; ++s) {
    const Eigen::VectorXd g = RandomGamma(rng_, array_.size());
    const IndexResult<kDynamic> v3 = Evaluate(IndexId::kV3, {}, array_, g);
    const IndexResult<kDynamic> v5 = Evaluate(IndexId::kV5, {}, array_, g);
    const double e = std::exp(-2 * v3.value);
    const Eigen::MatrixXd h5 = e * (v3.hessian - 2 * v3.gradient * v3.gradient.transpose());
    EXPECT_NEAR(v5.value, -0.5 * e, 1e-13) << Vec(g);
    EXPECT_LE(RelError(v5.gradient, e * v3.gradient), 1e-12) << Vec(g);
    EXPECT_LE(RelError(v5.hessian, h5), 1e-12) << Vec(g) << "\n" << v5.hessian << "\nvs\n" << h5;
  }
}

TEST_P(IndexIdentitiesTest, V3IsMinusLogOfSingularValueProductAndV7IsHalfTraceOfASquared) {
  for (int s = 0; s < 100; ++s) {
    const Eigen::VectorXd g = RandomGamma(rng_, array_.size());
    const RefKinematics k = RotatedKinematics(array_, g);
    const RefSvd svd = Svd(k.F);
    // Consistency inside the library: V3 against the σ reported with a σ-based index.
    const IndexResult<kDynamic> v1 = Evaluate(IndexId::kV1, {}, array_, g);
    const IndexResult<kDynamic> v3 = Evaluate(IndexId::kV3, {}, array_, g);
    EXPECT_NEAR(v3.value, -std::log(v1.singular_values.prod()), SvdTolerance(svd.sigma)) << Vec(g);
    EXPECT_NEAR(v3.value, -std::log(svd.sigma.prod()), SvdTolerance(svd.sigma)) << Vec(g);
    // V7 = ½ Σ_ij (f_iᵀf_j)² (eq. 10) = ½ tr A² = ½ Σ σ_k⁴.
    const IndexResult<kDynamic> v7 = Evaluate(IndexId::kV7, {}, array_, g);
    double sum = 0;
    for (int i = 0; i < k.F.cols(); ++i)
      for (int j = 0; j < k.F.cols(); ++j) sum += std::pow(k.F.col(i).dot(k.F.col(j)), 2);
    EXPECT_NEAR(v7.value, 0.5 * sum, 1e-13 * sum) << Vec(g);
    EXPECT_NEAR(v7.value, 0.5 * (k.A * k.A).trace(), 1e-13 * sum) << Vec(g);
    EXPECT_NEAR(v7.value, 0.5 * svd.sigma.array().pow(4).sum(), 1e-13 * sum) << Vec(g);
  }
}

TEST_P(IndexIdentitiesTest, OrdersAgreeAndWorkspaceReuseIsHarmless) {
  const ArrayModel<kDynamic> model(array_);
  IndexWorkspace<kDynamic> shared_ws;
  IndexResult<kDynamic> shared_r;
  for (int s = 0; s < 30; ++s) {
    const Eigen::VectorXd g = RandomGamma(rng_, array_.size());
    for (IndexId id : kAllIndexIds) {
      for (HessianMode mode : {HessianMode::kExact, HessianMode::kPaper}) {
        for (double th : {0.0, 0.3}) {
          const IndexOptions opt{mode, th};
          const IndexResult<kDynamic> rv = Evaluate(id, opt, array_, g, Order::kValue);
          const IndexResult<kDynamic> rg = Evaluate(id, opt, array_, g, Order::kGradient);
          const IndexResult<kDynamic> rh = Evaluate(id, opt, array_, g, Order::kHessian);
          const std::string w =
              ToString(id) + "/" + ToString(mode) + " Th " + std::to_string(th) + " at " + Vec(g);
          EXPECT_EQ(rv.value, rh.value) << w;
          EXPECT_EQ(rg.value, rh.value) << w;
          EXPECT_LE(RelError(rg.gradient, rh.gradient), 1e-14) << w;
          EXPECT_EQ(rv.epsilon, rh.epsilon) << w;
          // The same evaluation through a workspace and result used before for other indices
          // and configurations.
          EvaluateIndex<kDynamic>(id, opt, model, g, Order::kHessian, &shared_ws, &shared_r);
          EXPECT_EQ(shared_r.value, rh.value) << w;
          EXPECT_LE(RelError(shared_r.gradient, rh.gradient), 0.0) << w;
          EXPECT_LE(RelError(shared_r.hessian, rh.hessian), 0.0) << w;
          EXPECT_EQ(shared_r.det, rh.det) << w;
          EXPECT_EQ(shared_r.epsilon, rh.epsilon) << w;
          EXPECT_EQ(shared_r.limiter_quantity, rh.limiter_quantity) << w;
          EXPECT_EQ(shared_r.singular, rh.singular) << w;
        }
      }
    }
  }
}

TEST_P(IndexIdentitiesTest, InvariantUnderBodyRotationsAndHalfTurns) {
  // V depends on γ only through the spectrum of A: turning the body frame (A → R A Rᵀ) or a
  // gimbal by π (h_k, f_k → −h_k, −f_k) changes no value, gradient or Hessian.
  const ArrayModel<kDynamic> model(array_);
  IndexWorkspace<kDynamic> ws;
  IndexResult<kDynamic> r;
  for (int s = 0; s < 30; ++s) {
    const Eigen::VectorXd g = RandomGamma(rng_, array_.size());
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(1.0 + s, Eigen::Vector3d(RandomUnit(rng_, 3))).toRotationMatrix();
    Eigen::VectorXd gs = g;
    gs[s % g.size()] += kPi;
    for (IndexId id : kAllIndexIds) {
      for (HessianMode mode : {HessianMode::kExact, HessianMode::kPaper}) {
        const IndexResult<kDynamic> base = Evaluate(id, {mode, 0.0}, array_, g);
        const std::string w = ToString(id) + "/" + ToString(mode) + " at " + Vec(g);
        // 1e-12·κ²: the rotated A rounds differently and the library resolves λ3 to ε·λ1.
        const RefSvd svd = Svd(RotatedKinematics(array_, g).F);
        const double tol = std::max(1e-12, SvdTolerance(svd.sigma));
        ComputeKinematics(model, g, &ws.kin);
        ws.kin.H = R * ws.kin.H;
        ws.kin.F = R * ws.kin.F;
        ws.kin.A = ws.kin.F * ws.kin.F.transpose();
        EvaluateIndexOnKinematics<kDynamic>(id, {mode, 0.0}, Order::kHessian, &ws, &r);
        EXPECT_NEAR(r.value, base.value, tol * std::max(1.0, std::abs(base.value))) << w;
        EXPECT_LE(RelError(r.gradient, base.gradient), tol) << "rotated body, " << w;
        EXPECT_LE(RelError(r.hessian, base.hessian), tol) << "rotated body, " << w;
        const IndexResult<kDynamic> half = Evaluate(id, {mode, 0.0}, array_, gs);
        EXPECT_NEAR(half.value, base.value, tol * std::max(1.0, std::abs(base.value))) << w;
        EXPECT_LE(RelError(half.gradient, base.gradient), tol) << "half turn, " << w;
        EXPECT_LE(RelError(half.hessian, base.hessian), tol) << "half turn, " << w;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Presets, IndexIdentitiesTest, ::testing::ValuesIn(AllArrayCases()),
                         [](const auto& info) { return CaseName(info.param); });

class ResultFieldsTest : public ::testing::TestWithParam<IndexId> {};

TEST_P(ResultFieldsTest, SingularValuesAndConditionNumberFilledForSigmaIndices) {
  // index.hpp: IndexResult::singular_values are filled by the σ-based indices (the others do not
  // pay for an eigen-solve; ComputeConditioning fills them);
  // condition_number = σ1/σ3.
  const Array array = MakePyramid(4, kPaperSkew);
  std::mt19937_64 rng(Seed("fields/" + ToString(GetParam())));
  for (int s = 0; s < 20; ++s) {
    const Eigen::VectorXd g = RandomGamma(rng, 4);
    const RefSvd svd = Svd(RotatedKinematics(array, g).F);
    const double tol = SvdTolerance(svd.sigma), kappa = svd.sigma[0] / svd.sigma[2];
    const IndexResult<kDynamic> r = Evaluate(GetParam(), {}, array, g);
    ASSERT_LE(RelError(r.singular_values, svd.sigma), tol)
        << ToString(GetParam()) << " at " << Vec(g) << ": singular_values "
        << Vec(r.singular_values) << ", expected " << Vec(svd.sigma);
    ASSERT_NEAR(r.condition_number, kappa, tol * kappa) << ToString(GetParam()) << " at " << Vec(g);
  }
}

// ComputeConditioning fills σ, det and κ after any index evaluation (on ws->kin).
class ConditioningTest : public ::testing::TestWithParam<IndexId> {};

TEST_P(ConditioningTest, ComputeConditioningAfterAnyIndexMatchesIndependentSvd) {
  const Array array = MakePyramid(4, kPaperSkew);
  const ArrayModel<4> model(array);
  IndexWorkspace<4> ws;
  IndexResult<4> r;
  std::mt19937_64 rng(Seed("conditioning/" + ToString(GetParam())));
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd g = RandomGamma(rng, 4);
    const RefKinematics k = RotatedKinematics(array, g);
    const RefSvd svd = Svd(k.F);
    const double tol = SvdTolerance(svd.sigma), kappa = svd.sigma[0] / svd.sigma[2];
    EvaluateIndex<4>(GetParam(), {}, model, VecN<4>(g), Order::kHessian, &ws, &r);
    ComputeConditioning(&ws, &r);
    ASSERT_LE(RelError(r.singular_values, svd.sigma), tol)
        << ToString(GetParam()) << " at " << Vec(g) << ": " << Vec(r.singular_values);
    ASSERT_NEAR(r.condition_number, kappa, tol * kappa) << Vec(g);
    ASSERT_NEAR(r.det, std::pow(svd.sigma.prod(), 2), 16 * kEps * std::pow(k.A.norm(), 3))
        << Vec(g);
  }
}

INSTANTIATE_TEST_SUITE_P(AllIndices, ConditioningTest, ::testing::ValuesIn(kAllIndexIds),
                         [](const auto& info) { return IndexName(info.param); });

INSTANTIATE_TEST_SUITE_P(SigmaIndices, ResultFieldsTest, ::testing::ValuesIn(kSigmaIndexIds),
                         [](const auto& info) { return IndexName(info.param); });

// ---- The four-lane kernels of N = 4 against the Eigen expressions they replaced, to the bit ----

using FourByFour = Eigen::Matrix4d;
using ThreeByFour = Eigen::Matrix<double, 3, 4>;

bool SameBits(const double* a, const double* b, int n) { return std::memcmp(a, b, n * 8) == 0; }

// Random F, H (not a model's: every entry independent) and Â = adj(F Fᵀ) as the library forms it.
IndexWorkspace<4> RandomFourLaneInputs(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  IndexWorkspace<4> ws;
  for (int i = 0; i < 12; ++i) ws.kin.F(i) = u(rng), ws.kin.H(i) = u(rng);
  ws.kin.A.noalias() = ws.kin.F * ws.kin.F.transpose();
  internal::ComputeDeterminantData(&ws);
  return ws;
}

TEST(FourLaneKernels, AdjugateProductsAndV3DerivativesMatchEigenBitForBit) {
  using namespace internal::simd_detail;
  std::mt19937_64 rng(Seed("four-lane-kernels"));
  const bool avx2 = sincos_detail::HasAvx2();
  for (int s = 0; s < 20000; ++s) {
    const IndexWorkspace<4> ws = RandomFourLaneInputs(rng);
    const ThreeByFour &F = ws.kin.F, &H = ws.kin.H;
    const ThreeByFour adjH = ws.adj * H, adjF = ws.adj * F;
    FourByFour fah, faf, hah;
    fah.noalias() = F.transpose() * adjH;
    faf.noalias() = F.transpose() * adjF;
    hah.noalias() = H.transpose() * adjH;
    const double d = std::max(ws.det, 0.0), denom = s % 2 ? 0.25 : ws.det_floored;
    const Eigen::Vector4d gradient = fah.diagonal() / denom;  // v3_log_det.cpp, general path
    FourByFour hessian = fah.cwiseProduct(fah.transpose()) + faf.cwiseProduct(hah);
    hessian.diagonal() += d * (faf.diagonal() - hah.diagonal());
    hessian /= denom * denom;
    for (int variant = 0; variant < (avx2 ? 2 : 1); ++variant) {
      FourByFour p1, p2, p3, h;
      Eigen::Vector4d g;
      (variant ? AdjugateProducts4Avx2 : AdjugateProducts4Baseline)(
          ws.adj.data(), F.data(), H.data(), true, p1.data(), p2.data(), p3.data());
      (variant ? LogDetDerivatives4Avx2 : LogDetDerivatives4Baseline)(
          ws.adj.data(), F.data(), H.data(), d, denom, true, g.data(), h.data());
      const std::string w =
          std::string(variant ? "avx2" : "baseline") + " draw " + std::to_string(s);
      ASSERT_TRUE(SameBits(p1.data(), fah.data(), 16)) << w << "\n" << p1 - fah;
      ASSERT_TRUE(SameBits(p2.data(), faf.data(), 16)) << w << "\n" << p2 - faf;
      ASSERT_TRUE(SameBits(p3.data(), hah.data(), 16)) << w << "\n" << p3 - hah;
      ASSERT_TRUE(SameBits(g.data(), gradient.data(), 4)) << w;
      ASSERT_TRUE(SameBits(h.data(), hessian.data(), 16)) << w << "\n" << h - hessian;
    }
  }
}

TEST(FourLaneKernels, TransposeTimesAndRowNormsMatchEigenBitForBit) {
  using namespace internal::simd_detail;
  std::mt19937_64 rng(Seed("four-lane-transpose-times"));
  std::uniform_real_distribution<double> u(-1, 1);
  const bool avx2 = sincos_detail::HasAvx2();
  for (int s = 0; s < 20000; ++s) {
    Eigen::Matrix3d X;
    ThreeByFour M;
    for (int i = 0; i < 9; ++i) X(i) = u(rng);
    for (int i = 0; i < 12; ++i) M(i) = u(rng);
    ThreeByFour xtm;
    xtm.noalias() = X.transpose() * M;  // intermediates.cpp, general path
    Eigen::Vector3d norms;
    for (int k = 0; k < 3; ++k) norms[k] = xtm.row(k).squaredNorm();
    for (int variant = 0; variant < (avx2 ? 2 : 1); ++variant) {
      ThreeByFour got;
      Eigen::Vector3d got_norms;
      (variant ? TransposeTimes4Avx2 : TransposeTimes4Baseline)(X.data(), M.data(), got.data(),
                                                                got_norms.data());
      ASSERT_TRUE(SameBits(got.data(), xtm.data(), 12)) << variant << " draw " << s;
      ASSERT_TRUE(SameBits(got_norms.data(), norms.data(), 3)) << variant << " draw " << s;
    }
  }
}

// The same through EvaluateIndex: V3 for N = 4 (kernel) equals the general formula on the
// workspace's Â, det, with and without the limiter.
TEST(FourLaneKernels, V3OfFourGimbalsEqualsItsGeneralFormulaBitForBit) {
  const ArrayModel<4> model(MakePyramid(4, kDefaultSkew));
  std::mt19937_64 rng(Seed("four-lane-v3"));
  IndexWorkspace<4> ws;
  IndexResult<4> r;
  for (int s = 0; s < 2000; ++s) {
    const VecN<4> g = RandomGamma(rng, 4);
    const double th = s % 3 == 0 ? 0.5 : 0.0;
    EvaluateIndex<4>(IndexId::kV3, {HessianMode::kExact, th}, model, g, Order::kHessian, &ws, &r);
    const ThreeByFour adjH = ws.adj * ws.kin.H, adjF = ws.adj * ws.kin.F;
    FourByFour fah, faf, hah;
    fah.noalias() = ws.kin.F.transpose() * adjH;
    faf.noalias() = ws.kin.F.transpose() * adjF;
    hah.noalias() = ws.kin.H.transpose() * adjH;
    const double denom = r.epsilon < 1.0 ? th : ws.det_floored;
    const Eigen::Vector4d gradient = fah.diagonal() / denom;
    FourByFour hessian = fah.cwiseProduct(fah.transpose()) + faf.cwiseProduct(hah);
    hessian.diagonal() += std::max(ws.det, 0.0) * (faf.diagonal() - hah.diagonal());
    hessian /= denom * denom;
    ASSERT_TRUE(SameBits(r.gradient.data(), gradient.data(), 4)) << Vec(g);
    ASSERT_TRUE(SameBits(r.hessian.data(), hessian.data(), 16)) << Vec(g);
  }
}

}  // namespace
}  // namespace cmglab::test
