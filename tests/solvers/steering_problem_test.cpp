// The solver-independent description of eq. (8) (cmglab/steering/problem.hpp), core only:
//   - objective gradient and Hessian against central differences (cmglab::CentralGradient /
//     CentralJacobian), `full` and `model`, V1–V7, fixed-size and dynamic paths, and the reduced
//     (null-space) derivatives likewise;
//   - the look-ahead kinematics (rotating each CMG by cγ̇_i) against ComputeKinematics at γ + cγ̇;
//   - `model` is the second-order Taylor model of `full` at γ̇ = 0 (same value, gradient, Hessian);
//   - the null-space parametrisation: FZ = 0, ZᵀZ = I, F γ̇ₚ = u, γ̇ₚ ⟂ null(F);
//   - AnalyticRates is eq. (7): the analytic lee law with ρ = 1, with and without the limiter;
//   - input errors and singular configurations.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <tuple>
#include <utility>

#include "cmglab/finite_difference.hpp"
#include "cmglab/steering/problem.hpp"
#include "solver_test_util.hpp"

namespace cmglab::test {
namespace {

constexpr int kPoints = 20;

// Central differences of φ in γ̇. φ depends on γ̇ through cγ̇, so its third derivative is
// c²∇³V (tiny) and truncation is negligible at h = 1e-4; rounding is ~ε|V|/(c h) ≈ 1e-10·|V| for
// the gradient and ~ε|∇V|/h for the Hessian. 1e-7 relative (test_util RelError) leaves three
// orders of margin on both at σ3 ≥ 0.2.
constexpr double kStep = 1e-4;
constexpr double kTolerance = 1e-7;

using Param = std::tuple<IndexId, ProblemKind, std::string>;

class ProblemDerivativeTest : public testing::TestWithParam<Param> {
 protected:
  IndexId index() const { return std::get<0>(GetParam()); }
  ProblemKind kind() const { return std::get<1>(GetParam()); }
  Array array() const { return MakeArray(std::get<2>(GetParam()), kPaperSkew); }
  std::uint64_t seed() const {
    return Seed(ToString(index()) + ToString(kind()) + std::get<2>(GetParam()));
  }
};

// Central differences at x of the value and of the gradient of evaluate(x, &f, &g) — the
// problem's Evaluate or EvaluateReduced without the Hessian; X and G its argument and gradient
// types: {gradient, Hessian}. Every evaluation must succeed.
template <class X, class G, class Evaluate>
std::pair<Eigen::VectorXd, Eigen::MatrixXd> CentralDerivatives(const Evaluate& evaluate,
                                                               const Eigen::VectorXd& x) {
  auto value = [&](const Eigen::VectorXd& y) {
    double f = 0;
    EXPECT_TRUE(evaluate(X(y), &f, nullptr));
    return f;
  };
  auto gradient = [&](const Eigen::VectorXd& y) {
    double f = 0;
    G g;
    EXPECT_TRUE(evaluate(X(y), &f, &g));
    return Eigen::VectorXd(g);
  };
  return {CentralGradient(value, x, kStep), CentralJacobian(gradient, x, kStep)};
}

template <int N>
void CheckDerivatives(IndexId id, ProblemKind kind, const Array& array, std::uint64_t seed) {
  const ArrayModel<N> model(array);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  SteeringProblem<N> p(LeeOptions(id), kind);
  for (int k = 0; k < kPoints; ++k) {
    const Configuration c = RandomNonSingular(rng, array);
    p.Set(model, VecN<N>(c.gamma), c.u);
    // Rates of the size a steering step takes (|γ̇| ~ 1), not only near the optimum.
    Eigen::VectorXd rates(array.size());
    for (int i = 0; i < rates.size(); ++i) rates[i] = normal(rng);
    auto full = [&](const VecN<N>& r, double* f, VecN<N>* g) {
      return p.Evaluate(r, f, g, nullptr);
    };
    double f = 0, f_value_only = 0;
    VecN<N> g;
    MatN<N> H;
    ASSERT_TRUE(p.Evaluate(VecN<N>(rates), &f, &g, &H)) << "at gamma " << Vec(c.gamma);
    EXPECT_TRUE(full(VecN<N>(rates), &f_value_only, nullptr));
    EXPECT_DOUBLE_EQ(f, f_value_only);
    const auto [g_fd, H_fd] = CentralDerivatives<VecN<N>, VecN<N>>(full, rates);
    EXPECT_LE(RelError(g, g_fd), kTolerance)
        << ToString(id) << " " << ToString(kind) << " gradient " << Vec(g) << " vs " << Vec(g_fd)
        << " at gamma " << Vec(c.gamma);
    EXPECT_LE(RelError(H, H_fd), kTolerance)
        << ToString(id) << " " << ToString(kind) << " Hessian\n"
        << H << "\nvs\n"
        << H_fd;
    EXPECT_LE(RelError(H, H.transpose()), 1e-14) << "Hessian symmetric";

    // The reduced problem f(z) = φ(γ̇ₚ + Zz).
    const Eigen::VectorXd z = Eigen::VectorXd(p.ReducedFromRates(VecN<N>(rates)));
    auto reduced = [&](const VecZ<N>& zz, double* v, VecZ<N>* gz) {
      return p.EvaluateReduced(zz, v, gz, nullptr);
    };
    double fz = 0;
    VecZ<N> gz;
    MatZ<N> Hz;
    ASSERT_TRUE(p.EvaluateReduced(VecZ<N>(z), &fz, &gz, &Hz));
    const auto [gz_fd, Hz_fd] = CentralDerivatives<VecZ<N>, VecZ<N>>(reduced, z);
    EXPECT_LE(RelError(gz, gz_fd), kTolerance) << "reduced gradient";
    EXPECT_LE(RelError(Hz, Hz_fd), kTolerance) << "reduced Hessian";
  }
}

TEST_P(ProblemDerivativeTest, GradientAndHessianMatchCentralDifferences) {
  const Array a = array();
  if (a.size() == 4) {
    CheckDerivatives<4>(index(), kind(), a, seed());
  } else {
    CheckDerivatives<kDynamic>(index(), kind(), a, seed());
  }
}

INSTANTIATE_TEST_SUITE_P(AllIndices, ProblemDerivativeTest,
                         testing::Combine(testing::ValuesIn(kAllIndexIds),
                                          testing::Values(ProblemKind::kFull, ProblemKind::kModel),
                                          testing::Values("pyramid4", "pyramid6")),
                         [](const testing::TestParamInfo<Param>& i) {
                           return ToString(std::get<0>(i.param)) + "_" +
                                  ToString(std::get<1>(i.param)) + "_" + std::get<2>(i.param);
                         });

class ProblemIndexTest : public testing::TestWithParam<IndexId> {};

// φ_full(γ̇) = (1/c)[V(γ + cγ̇) − V(γ)] + ½|γ̇|², with V(γ + cγ̇) evaluated from scratch.
TEST_P(ProblemIndexTest, FullObjectiveIsTheIndexAtTheLookAheadAngles) {
  const Array array = MakePyramid(4, kPaperSkew);
  const ArrayModel<4> model(array);
  std::mt19937_64 rng(Seed("lookahead" + ToString(GetParam())));
  const LawOptions lo = LeeOptions(GetParam());
  SteeringProblem<4> p(lo, ProblemKind::kFull);
  for (int k = 0; k < kPoints; ++k) {
    const Configuration c = RandomNonSingular(rng, array);
    const VecN<4> gamma = c.gamma;
    const VecN<4> rates = 3.0 * VecN<4>(RandomUnit(rng, 4));
    p.Set(model, gamma, c.u);
    double f = 0;
    VecN<4> g;
    ASSERT_TRUE(p.Evaluate(rates, &f, &g, nullptr));
    IndexWorkspace<4> ws;
    IndexResult<4> at, ahead;
    EvaluateIndex<4>(GetParam(), {}, model, gamma, Order::kValue, &ws, &at);
    EvaluateIndex<4>(GetParam(), {}, model, VecN<4>(gamma + lo.c * rates), Order::kGradient, &ws,
                     &ahead);
    const double expected = (ahead.value - at.value) / lo.c + 0.5 * rates.squaredNorm();
    // V is rounded to ~ε|V| at both points; divided by c that is ~1e-13|V|.
    EXPECT_NEAR(f, expected, 1e-11 * std::max(1.0, std::abs(at.value)))
        << "at gamma " << Vec(gamma);
    EXPECT_LE(RelError(g, VecN<4>(ahead.gradient + rates)), 1e-11);
  }
}

// At γ̇ = 0 the model is the Taylor expansion of `full`: equal value (0), gradient n, Hessian B.
TEST_P(ProblemIndexTest, ModelIsTheTaylorModelOfFullAtZero) {
  const Array array = MakePyramid(6, kPaperSkew);
  const ArrayModel<kDynamic> model(array);
  std::mt19937_64 rng(Seed("taylor" + ToString(GetParam())));
  const LawOptions lo = LeeOptions(GetParam());
  SteeringProblem<kDynamic> full(lo, ProblemKind::kFull), quad(lo, ProblemKind::kModel);
  for (int k = 0; k < kPoints; ++k) {
    const Configuration c = RandomNonSingular(rng, array);
    full.Set(model, c.gamma, c.u);
    quad.Set(model, c.gamma, c.u);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(array.size());
    double f1 = 1, f2 = 1;
    Eigen::VectorXd g1, g2;
    Eigen::MatrixXd H1, H2;
    ASSERT_TRUE(full.Evaluate(zero, &f1, &g1, &H1));
    ASSERT_TRUE(quad.Evaluate(zero, &f2, &g2, &H2));
    EXPECT_EQ(f1, 0.0);
    EXPECT_EQ(f2, 0.0);
    EXPECT_LE(RelError(g1, g2), 1e-14) << Vec(g1) << " vs " << Vec(g2);
    EXPECT_LE(RelError(H1, H2), 1e-14);
    EXPECT_LE(RelError(g2, full.index_at_gamma().gradient), 1e-15);
  }
}

// AnalyticRates is eq. (7) with ρ = 1: the analytic lee law (limiter on and off).
TEST_P(ProblemIndexTest, AnalyticRatesAreTheLeeLaw) {
  const Array array = MakePyramid(4, kPaperSkew);
  const ArrayModel<4> model(array);
  std::mt19937_64 rng(Seed("analytic" + ToString(GetParam())));
  for (double th : {0.0, 0.1}) {
    LawOptions lo = LeeOptions(GetParam());
    lo.limiter_threshold = th;
    SteeringProblem<4> p(lo, ProblemKind::kModel);
    for (int k = 0; k < kPoints; ++k) {
      const Configuration c = RandomNonSingular(rng, array);
      const VecN<4> gamma = c.gamma;
      p.Set(model, gamma, c.u);
      VecN<4> rates;
      ASSERT_TRUE(p.AnalyticRates(&rates));
      const VecN<4> ref = AnalyticLeeRates<4>(lo, model, gamma, c.u);
      EXPECT_LE(RelativeError(rates, ref), 1e-13) << Vec(rates) << " vs " << Vec(ref);
      const Eigen::VectorXd eig =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(p.model_hessian()))
              .eigenvalues();
      EXPECT_EQ(p.model_hessian_indefinite(), eig.minCoeff() <= 0) << eig.transpose();
      EXPECT_LE(p.ConstraintResidual(rates), 1e-13);
      // Stationary on {F γ̇ = u}: the reduced gradient of the model vanishes there.
      double f = 0;
      VecN<4> g;
      ASSERT_TRUE(p.Evaluate(rates, &f, &g, nullptr));
      EXPECT_LE(std::abs(p.null_basis().col(0).dot(g)), 1e-12 * (1 + g.norm()));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllIndices, ProblemIndexTest, testing::ValuesIn(kAllIndexIds),
                         [](const testing::TestParamInfo<IndexId>& i) {
                           return ToString(i.param);
                         });

TEST(SteeringProblem, NullSpaceParametrisation) {
  for (const char* name : {"pyramid4", "pyramid6", "roof4"}) {
    const Array array = MakeArray(name, kPaperSkew);
    const ArrayModel<kDynamic> model(array);
    std::mt19937_64 rng(Seed(std::string("null") + name));
    SteeringProblem<kDynamic> p(LeeOptions(IndexId::kV3), ProblemKind::kFull);
    for (int k = 0; k < kPoints; ++k) {
      const Configuration c = RandomNonSingular(rng, array);
      p.Set(model, c.gamma, c.u);
      const int n = array.size();
      const Eigen::MatrixXd& Z = p.null_basis();
      ASSERT_EQ(p.null_dim(), n - 3);
      ASSERT_EQ(Z.rows(), n);
      EXPECT_FALSE(p.rank_deficient());
      EXPECT_LE((p.F() * Z).norm(), 1e-14) << name << ": F Z = 0";
      EXPECT_LE((Z.transpose() * Z - Eigen::MatrixXd::Identity(n - 3, n - 3)).norm(), 1e-14);
      EXPECT_LE(p.ConstraintResidual(p.minimum_norm_rates()), 1e-14 * c.u.norm());
      EXPECT_LE((Z.transpose() * p.minimum_norm_rates()).norm(), 1e-14) << "minimum norm";
      const Eigen::VectorXd z = RandomUnit(rng, n - 3);
      const Eigen::VectorXd r = p.RatesFromReduced(z);
      EXPECT_LE(p.ConstraintResidual(r), 1e-14);
      EXPECT_LE((p.ReducedFromRates(r) - z).norm(), 1e-14);
      const Eigen::VectorXd any = RandomUnit(rng, n);
      const Eigen::VectorXd proj = p.ProjectOntoConstraint(any);
      EXPECT_LE(p.ConstraintResidual(proj), 1e-14);
      EXPECT_LE((p.ProjectOntoConstraint(proj) - proj).norm(), 1e-14) << "idempotent";
    }
  }
}

TEST(SteeringProblem, SingularConfigurationIsRankDeficient) {
  const ArrayModel<4> model(MakePyramid(4, kPaperSkew));
  SteeringProblem<4> p(LeeOptions(IndexId::kV5), ProblemKind::kFull);
  p.Set(model, VecN<4>(Deg({90, 0, -90, 0})), Vec3(1, 0, 0));
  EXPECT_TRUE(p.rank_deficient());
  p.Set(model, VecN<4>(Deg({10, 55, 45, -10})), Vec3(1, 0, 0));
  EXPECT_FALSE(p.rank_deficient());
  // V1 is +∞ at the singular state: no objective there.
  SteeringProblem<4> q(LeeOptions(IndexId::kV1), ProblemKind::kFull);
  q.Set(model, VecN<4>(Deg({90, 0, -90, 0})), Vec3(1, 0, 0));
  double f = 0;
  EXPECT_FALSE(q.Evaluate(VecN<4>::Zero(), &f, nullptr, nullptr));
}

TEST(SteeringProblem, RejectsBadInput) {
  const ArrayModel<4> model(MakePyramid(4, kPaperSkew));
  LawOptions lo = LeeOptions(IndexId::kV2);
  lo.limiter_threshold = 0.1;
  EXPECT_THROW(SteeringProblem<4>(lo, ProblemKind::kFull), std::invalid_argument)
      << "the limiter applies to `model` only";
  EXPECT_NO_THROW(SteeringProblem<4>(lo, ProblemKind::kModel));
  lo = LeeOptions(IndexId::kV2);
  lo.c = -1;
  EXPECT_THROW(SteeringProblem<4>(lo, ProblemKind::kFull), std::invalid_argument);
  lo = LeeOptions(IndexId::kV2);
  lo.W = Eigen::MatrixXd::Identity(3, 3);
  SteeringProblem<4> p(lo, ProblemKind::kFull);
  try {
    p.Set(model, VecN<4>::Zero(), Vec3(1, 0, 0));
    FAIL() << "expected std::invalid_argument for a 3x3 W";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected 4x4"), std::string::npos) << e.what();
  }
  SteeringProblem<4> q(LeeOptions(IndexId::kV2), ProblemKind::kFull);
  EXPECT_THROW(q.Set(model, VecN<4>::Constant(NAN), Vec3(1, 0, 0)), std::invalid_argument);
  EXPECT_THROW(q.Set(model, VecN<4>::Zero(), Vec3(NAN, 0, 0)), std::invalid_argument);
  q.Set(model, VecN<4>(Deg({10, 55, 45, -10})), Vec3(1, 0, 0));
  double f = 0;
  EXPECT_FALSE(q.Evaluate(VecN<4>::Constant(NAN), &f, nullptr, nullptr));
  EXPECT_EQ(ProblemKindFromString("model"), ProblemKind::kModel);
  EXPECT_EQ(ProblemKindFromString(ToString(ProblemKind::kFull)), ProblemKind::kFull);
  EXPECT_THROW(ProblemKindFromString("quadratic"), std::invalid_argument);
}

// A non-identity W enters φ, its derivatives and eq. (7) alike.
TEST(SteeringProblem, WeightMatrix) {
  const Array array = MakePyramid(4, kPaperSkew);
  const ArrayModel<4> model(array);
  LawOptions lo = LeeOptions(IndexId::kV3);
  lo.W = Eigen::Vector4d(1, 2, 3, 4).asDiagonal();
  std::mt19937_64 rng(Seed("weights"));
  SteeringProblem<4> p(lo, ProblemKind::kModel);
  for (int k = 0; k < kPoints; ++k) {
    const Configuration c = RandomNonSingular(rng, array);
    p.Set(model, VecN<4>(c.gamma), c.u);
    EXPECT_LE(RelError(p.W(), lo.W), 0.0);
    VecN<4> rates;
    ASSERT_TRUE(p.AnalyticRates(&rates));
    EXPECT_LE(RelativeError(rates, AnalyticLeeRates<4>(lo, model, VecN<4>(c.gamma), c.u)), 1e-13);
  }
}

}  // namespace
}  // namespace cmglab::test
