// Eq. (8) as a formulation (cmglab/steering/eq8_formulation.hpp):
//   - every derivative (gradient, constraint Jacobian, Hessian, least-squares residual Jacobian)
//     against central finite differences, for every index, problems full and model, the torque an
//     equality or a penalty; the least-squares form equal to the objective up to a constant;
//   - unbounded with the torque an equality, its values are SteeringProblem's, bit for bit;
//   - every compiled back-end (written once, instantiated per back-end) on the rate-bounded problem
//     against an independent reference, the exact minimiser of the bounded QP found by enumerating
//     the active sets: the bound met by construction, the torque met or, when no rates within the
//     bound give it, the step relaxed to the penalty problem and counted;
//   - Ceres refuses the formulations that are not bounded least squares, naming them.
#include "cmglab/steering/eq8_formulation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "cmglab/finite_difference.hpp"
#include "cmglab/solvers/registry.hpp"
#include "mpc_test_util.hpp"
#include "solver_test_util.hpp"

namespace cmglab::test {
namespace {

double ScaledDiff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

// A problem at a random non-singular state of the pyramid (c = 0.05 so that V's curvature shows).
struct StepSetup {
  explicit StepSetup(std::mt19937_64& rng, IndexId id, ProblemKind kind)
      : model(MakePyramid(4, kPaperSkew)), options(LeeOptions(id)), problem(Options(id), kind) {
    const Configuration c = RandomNonSingular(rng, MakePyramid(4, kPaperSkew));
    problem.Set(model, VecN<4>(c.gamma), c.u);
  }
  static LawOptions Options(IndexId id) {
    LawOptions o = LeeOptions(id);
    o.c = 0.05;
    return o;
  }
  ArrayModel<4> model;
  LawOptions options;
  SteeringProblem<4> problem;
};

TEST(Eq8Formulation, DerivativesMatchFiniteDifferences) {
  std::mt19937_64 rng(Seed("eq8-derivatives"));
  std::uniform_real_distribution<double> rate(-1, 1);
  for (const IndexInfo& info : AllIndices()) {
    for (ProblemKind kind : {ProblemKind::kFull, ProblemKind::kModel}) {
      for (double w : {0.0, 3.0}) {
        SCOPED_TRACE(std::string(info.name) + " " + ToString(kind) + " w=" + std::to_string(w));
        StepSetup s(rng, info.id, kind);
        Eq8Formulation<4> f(kind, 1.5, w);
        VecN<4> x0;
        for (int i = 0; i < 4; ++i) x0[i] = rate(rng);
        f.Set(&s.problem, x0);
        const Eigen::VectorXd x = x0;
        auto value = [&](const Eigen::VectorXd& y) {
          double v = 0;
          EXPECT_TRUE(f.Objective(y, &v, nullptr));
          return v;
        };
        auto gradient = [&](const Eigen::VectorXd& y) {
          double v;
          Eigen::VectorXd g;
          EXPECT_TRUE(f.Objective(y, &v, &g));
          return g;
        };
        EXPECT_LE(ScaledDiff(gradient(x), CentralGradient(value, x, 1e-6)), 1e-6);
        const Eigen::MatrixXd H = DenseHessian(f, x, 0.7, Eigen::VectorXd::Ones(3));
        EXPECT_LE(ScaledDiff(H, 0.7 * CentralJacobian(gradient, x, 1e-5)), 1e-5);
        EXPECT_EQ(f.num_constraints(), w > 0 ? 0 : 3);
        if (w == 0) {
          auto g = [&](const Eigen::VectorXd& y) {
            Eigen::VectorXd v;
            EXPECT_TRUE(f.Constraints(y, &v));
            return v;
          };
          EXPECT_LE(ScaledDiff(DenseJacobian(f, x), CentralJacobian(g, x, 1e-6)), 1e-8);
        }
        ASSERT_EQ(f.num_residuals(), kind == ProblemKind::kModel && w > 0 ? 7 : 0);
        if (f.num_residuals() == 0) continue;
        // ½‖r‖² − f is the same constant everywhere; the residual Jacobian is exact.
        Eigen::VectorXd r, r2;
        Eigen::MatrixXd J;
        ASSERT_TRUE(f.Residuals(x, &r, &J));
        const Eigen::VectorXd y = x + Eigen::Vector4d(0.3, -0.2, 0.5, 0.1);
        ASSERT_TRUE(f.Residuals(y, &r2, nullptr));
        EXPECT_NEAR(0.5 * r.squaredNorm() - value(x), 0.5 * r2.squaredNorm() - value(y),
                    1e-11 * (1 + r.squaredNorm()));
        auto res = [&](const Eigen::VectorXd& z) {
          Eigen::VectorXd v;
          EXPECT_TRUE(f.Residuals(z, &v, nullptr));
          return v;
        };
        EXPECT_LE(ScaledDiff(J, CentralJacobian(res, x, 1e-6)), 1e-8);
      }
    }
  }
}

TEST(Eq8Formulation, UnboundedEqualityIsSteeringProblemBitForBit) {
  std::mt19937_64 rng(Seed("eq8-identity"));
  StepSetup s(rng, IndexId::kV3, ProblemKind::kFull);
  Eq8Formulation<4> f(ProblemKind::kFull, std::numeric_limits<double>::infinity(), 0);
  const VecN<4> x(0.1, -0.4, 0.3, 0.2);
  f.Set(&s.problem, x);
  double v1, v2;
  VecN<4> g1;
  MatN<4> H1;
  Eigen::VectorXd g2;
  ASSERT_TRUE(s.problem.Evaluate(x, &v1, &g1, nullptr));
  ASSERT_TRUE(f.Objective(Eigen::VectorXd(x), &v2, &g2));
  ASSERT_TRUE(s.problem.Evaluate(x, nullptr, nullptr, &H1));
  EXPECT_EQ(v1, v2);
  EXPECT_TRUE(Eigen::VectorXd(g1) == g2) << (Eigen::VectorXd(g1) - g2).transpose();
  const Eigen::MatrixXd H2 = DenseHessian(f, x, 1.0, Eigen::VectorXd::Zero(3));
  // The lower triangle, as the solvers read it (∇²φ is symmetric only to rounding).
  const Eigen::MatrixXd L1 = Eigen::MatrixXd(H1).triangularView<Eigen::Lower>();
  const Eigen::MatrixXd L2 = H2.triangularView<Eigen::Lower>();
  EXPECT_TRUE(L1 == L2) << L1 - L2;
  EXPECT_TRUE(DenseJacobian(f, x) == Eigen::MatrixXd(s.problem.F()));
  Eigen::VectorXd lo, up;
  f.VariableBounds(&lo, &up);
  EXPECT_TRUE(std::isinf(lo.maxCoeff()) && std::isinf(up.minCoeff()));
  EXPECT_EQ(f.name(), "eq8 (full, unbounded, torque equality)");
  EXPECT_FALSE(f.ConstantHessian());
}

// The exact minimiser of ½xᵀQx + qᵀx over lo ≤ x ≤ up (and A x = b if A has rows), Q positive
// definite: the active set (each variable free, at its lower or at its upper bound) whose KKT point
// is feasible, found by trying all 3ⁿ of them.
Eigen::VectorXd BoundedQp(const Eigen::MatrixXd& Q, const Eigen::VectorXd& q,
                          const Eigen::MatrixXd& A, const Eigen::VectorXd& b, double bound) {
  const int n = static_cast<int>(q.size()), m = static_cast<int>(A.rows());
  int total = 1;
  for (int i = 0; i < n; ++i) total *= 3;
  for (int code = 0; code < total; ++code) {
    Eigen::VectorXi state(n);  // 0 free, 1 lower, 2 upper
    for (int i = 0, c = code; i < n; ++i, c /= 3) state[i] = c % 3;
    // KKT: Q x + q − Aᵀλ − μ = 0 with μ_i = 0 for the free ones, x_i fixed for the others.
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
    Eigen::VectorXd rhs(n + m);
    for (int i = 0; i < n; ++i) {
      if (state[i] == 0) {
        K.row(i).head(n) = Q.row(i);
        K.row(i).tail(m) = -A.col(i).transpose();
        rhs[i] = -q[i];
      } else {
        K(i, i) = 1;
        rhs[i] = state[i] == 1 ? -bound : bound;
      }
    }
    K.bottomLeftCorner(m, n) = A;
    rhs.tail(m) = b;
    Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
    if (lu.rank() < n + m) continue;
    const Eigen::VectorXd sol = lu.solve(rhs);
    const Eigen::VectorXd x = sol.head(n);
    const Eigen::VectorXd grad = Q * x + q - A.transpose() * sol.tail(m);
    bool ok = true;
    for (int i = 0; i < n && ok; ++i) {
      if (state[i] == 0) ok = std::abs(x[i]) <= bound * (1 + 1e-12);
      if (state[i] == 1) ok = grad[i] >= -1e-12;
      if (state[i] == 2) ok = grad[i] <= 1e-12;
    }
    if (ok) return x;
  }
  ADD_FAILURE() << "no feasible KKT point";
  return Eigen::VectorXd::Constant(n, std::nan(""));
}

class BoundedEq8Test : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (!HaveSolver(GetParam())) GTEST_SKIP() << GetParam() << " not compiled in";
  }
  // Ceres solves the least-squares forms only: the torque as a penalty.
  bool equality_supported() const { return GetParam() != "ceres"; }
};

// Problem `model` rate-bounded where the unbounded minimiser is not within the bound: the rates
// equal the bounded QP's exact minimiser, the bound and (equality) the torque are met.
TEST_P(BoundedEq8Test, ModelProblemIsTheBoundedMinimiser) {
  std::mt19937_64 rng(Seed("eq8-bounded-" + GetParam()));
  int checked = 0, stalled = 0;
  for (int trial = 0; trial < 40 && checked < 6; ++trial) {
    StepSetup s(rng, IndexId::kV3, ProblemKind::kModel);
    const SteeringProblem<4>& p = s.problem;
    if (p.model_hessian_indefinite()) continue;
    VecN<4> free;
    ASSERT_TRUE(p.AnalyticRates(&free));
    const double bound = 0.8 * free.cwiseAbs().maxCoeff();
    const Eigen::VectorXd pinv = p.minimum_norm_rates();
    if (pinv.cwiseAbs().maxCoeff() > 0.9 * bound) continue;  // keep the equality feasible
    for (double w : {0.0, 50.0}) {
      if (w == 0 && !equality_supported()) continue;
      SCOPED_TRACE("trial " + std::to_string(trial) + " w=" + std::to_string(w));
      SolverOptions so;
      so.problem = ProblemKind::kModel;
      so.rate_bound = bound;
      so.torque_weight = w;
      auto backend = solvers::MakeBackend<4>(GetParam(), so);
      VecN<4> rates;
      const SolverSummary r = backend->Solve(p, pinv, &rates);
      EXPECT_FALSE(r.torque_relaxed);
      const Eigen::MatrixXd F = p.F();
      const Eigen::MatrixXd Q = w > 0 ? Eigen::MatrixXd(p.model_hessian() + w * F.transpose() * F)
                                      : Eigen::MatrixXd(p.model_hessian());
      const Eigen::VectorXd q =
          w > 0 ? Eigen::VectorXd(p.index_at_gamma().gradient - w * F.transpose() * p.u())
                : Eigen::VectorXd(p.index_at_gamma().gradient);
      const Eigen::VectorXd ref =
          w > 0 ? BoundedQp(Q, q, Eigen::MatrixXd(0, 4), Eigen::VectorXd(0), bound)
                : BoundedQp(Q, q, F, p.u(), bound);
      // Ceres' projected trust region may stall at an active bound: then it must not claim
      // convergence (its adapter checks the first-order conditions).
      if (GetParam() == "ceres" && r.termination != Termination::kConverged) {
        ++stalled;
        continue;
      }
      ASSERT_EQ(r.termination, Termination::kConverged) << ToString(r.termination);
      EXPECT_LE((Eigen::VectorXd(rates) - ref).cwiseAbs().maxCoeff(), 1e-6 * (1 + bound));
      EXPECT_LE(rates.cwiseAbs().maxCoeff(), bound * (1 + 1e-9));
      if (w == 0) {
        EXPECT_LE(p.ConstraintResidual(rates), 1e-9);
      }
    }
    ++checked;
  }
  EXPECT_GE(checked, 3);
  if (GetParam() != "ceres") {
    EXPECT_EQ(stalled, 0);
  }
}

// Ceres on the least-squares form with the bound inactive: the unconstrained minimiser.
TEST(Eq8Formulation, CeresSolvesThePenaltyProblemWithInactiveBounds) {
  if (!HaveSolver("ceres")) GTEST_SKIP() << "Ceres not compiled in";
  std::mt19937_64 rng(Seed("eq8-ceres-inactive"));
  for (int trial = 0; trial < 5; ++trial) {
    StepSetup s(rng, IndexId::kV3, ProblemKind::kModel);
    const SteeringProblem<4>& p = s.problem;
    if (p.model_hessian_indefinite()) continue;
    SolverOptions so;
    so.problem = ProblemKind::kModel;
    so.rate_bound = 1e3;
    so.torque_weight = 50;
    VecN<4> rates;
    const SolverSummary r =
        solvers::MakeBackend<4>("ceres", so)->Solve(p, p.minimum_norm_rates(), &rates);
    ASSERT_EQ(r.termination, Termination::kConverged);
    const Eigen::MatrixXd F = p.F();
    const Eigen::VectorXd ref =
        (p.model_hessian() + 50 * F.transpose() * F)
            .ldlt()
            .solve(-(p.index_at_gamma().gradient - 50 * F.transpose() * p.u()));
    EXPECT_LE((Eigen::VectorXd(rates) - ref).cwiseAbs().maxCoeff(), 1e-8);
  }
}

// A torque no rates within the bound give: the equality problem is infeasible, the step is solved
// again as the penalty problem (marked torque_relaxed), and the rates stay within the bound.
TEST_P(BoundedEq8Test, InfeasibleTorqueIsRelaxedToThePenaltyProblem) {
  if (!equality_supported()) GTEST_SKIP() << "ceres: penalty forms only";
  const ArrayModel<4> model(MakePyramid(4, kPaperSkew));
  for (ProblemKind kind : {ProblemKind::kModel, ProblemKind::kFull}) {
    SCOPED_TRACE(ToString(kind));
    SteeringProblem<4> p(LeeOptions(IndexId::kV3), kind);
    p.Set(model, Deg({10, 20, -30, 40}), Vec3(3.0, -2.0, 1.0));  // needs |rates| ≫ 0.5
    SolverOptions so;
    so.problem = kind;
    so.rate_bound = 0.5;
    auto backend = solvers::MakeBackend<4>(GetParam(), so);
    VecN<4> rates;
    const SolverSummary r = backend->Solve(p, p.minimum_norm_rates(), &rates);
    EXPECT_TRUE(r.torque_relaxed);
    EXPECT_EQ(r.termination, Termination::kConverged) << ToString(r.termination);
    EXPECT_LE(rates.cwiseAbs().maxCoeff(), 0.5 * (1 + 1e-9));
    if (kind == ProblemKind::kModel) {  // the penalty problem's exact minimiser
      const Eigen::MatrixXd F = p.F();
      const Eigen::VectorXd ref =
          BoundedQp(p.model_hessian() + so.relax_weight * F.transpose() * F,
                    p.index_at_gamma().gradient - so.relax_weight * F.transpose() * p.u(),
                    Eigen::MatrixXd(0, 4), Eigen::VectorXd(0), 0.5);
      EXPECT_LE((Eigen::VectorXd(rates) - ref).cwiseAbs().maxCoeff(), 1e-6);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Compiled, BoundedEq8Test, ::testing::Values("ipopt", "nlopt", "ceres"));

TEST(Eq8Formulation, CeresRefusesWhatIsNotBoundedLeastSquares) {
  if (!HaveSolver("ceres")) GTEST_SKIP() << "Ceres not compiled in";
  SolverOptions so;
  so.rate_bound = 2.0;  // full, torque an equality: not least squares
  ExpectThrowNaming([&] { solvers::MakeBackend<4>("ceres", so); },
                    "eq8 (full, rate-bounded 2, torque equality)");
  so.problem = ProblemKind::kModel;
  ExpectThrowNaming([&] { solvers::MakeBackend<4>("ceres", so); }, "not a bounded least-squares");
  so.torque_weight = 10;  // model with a penalty: accepted
  EXPECT_NO_THROW(solvers::MakeBackend<4>("ceres", so));
  LawOptions o;
  o.law = "mpc";
  o.backend = "ceres";
  ExpectThrowNaming([&] { MakeSteeringLaw<4>(o); }, "mpc (K = 20)");
}

// The law: lee-V3-bounded-<backend> on const-x from γ = 0 keeps every step's rates within the
// case's 2 rad/s by construction, so the rate limit never has to scale them.
TEST_P(BoundedEq8Test, BoundedLawNeverNeedsTheRateLimit) {
  if (!equality_supported()) GTEST_SKIP() << "ceres: penalty forms only";
  LawOptions o = LeeOptions(IndexId::kV3);
  o.backend = GetParam();
  o.rate_limit = 2.0;
  o.rate_bounded = true;
  const ArrayModel<4> model(MakePyramid(4, std::acos(0.6)));
  const auto law = MakeSteeringLaw<4>(o);
  SteerWorkspace<4> ws;
  SteerResult<4> r;
  VecN<4> gamma = VecN<4>::Zero();
  int limited = 0, at_bound = 0, relaxed = 0;
  for (int k = 0; k < 1400; ++k) {  // 1.4 s at 1 ms: through the elliptic state at 1.28 s
    law->Compute(model, gamma, Vec3(1, 0, 0), k * 1e-3, &ws, &r);
    ASSERT_TRUE(r.rates.allFinite());
    limited += r.diagnostics.rate_limited;
    at_bound += r.rates.cwiseAbs().maxCoeff() > 2.0 * (1 - 1e-6);
    EXPECT_LE(r.rates.cwiseAbs().maxCoeff(), 2.0 * (1 + 1e-9));
    // Each step meets the torque, or says it could not (relaxed to the penalty, or fell back):
    // a solver that stops with the equality unmet is not taken at its word.
    const SolverSummary& sum = r.diagnostics.solver;
    if (!sum.torque_relaxed && !sum.fallback) {
      EXPECT_LE((r.torque - Vec3(1, 0, 0)).norm(), 1e-8) << "step " << k;
    }
    relaxed += sum.torque_relaxed;
    gamma += 1e-3 * r.rates;
  }
  EXPECT_EQ(limited, 0);
  EXPECT_GT(at_bound, 0);  // the bound is active on this case
  EXPECT_GT(relaxed, 0);   // and near the elliptic state u needs more than 2 rad/s
}

}  // namespace
}  // namespace cmglab::test
