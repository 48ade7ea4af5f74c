// The receding-horizon formulation (cmglab/steering/mpc.hpp) and the `mpc` law:
//   - every derivative (gradient, constraint Jacobian, Hessian of the Lagrangian with random
//     multipliers) against central finite differences, for every registered index;
//   - the sparsity structures (lower triangle, no duplicates) and bad settings;
//   - every compiled formulation solver (Ipopt, NLopt) on an MPC problem (converged, feasible,
//     within bounds, the same minimum);
//   - the law through MakeSteeringLaw: one solve per interval, finite rates, preview vs hold,
//     the plant's preview hook (RunTorqueGeneration), N = 4 and general paths, the fallback on a
//     failed or non-finite solve;
// The measurement of the law on const-x/y/xy is the steering benchmark suite's trap table
// (experiments/steering_benchmarks.toml, docs/benchmarks.md#traps).
#include "cmglab/steering/mpc.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <random>

#include "cmglab/finite_difference.hpp"
#include "cmglab/sim/scenario.hpp"
#include "cmglab/sim/torque_profile.hpp"
#include "cmglab/sim/torque_simulation.hpp"
#include "cmglab/solvers/registry.hpp"
#include "cmglab/steering/law.hpp"
#include "mpc_test_util.hpp"
#include "test_util.hpp"

namespace cmglab::test {
namespace {

// An MPC formulation at a random state of the pyramid with random commands, and a random point x
// (rates inside the bounds, angles on the predicted path plus noise: the constraints need not hold
// for a derivative check).
struct Case {
  MpcFormulation f;
  Eigen::VectorXd x;
};

Case RandomCase(std::mt19937_64& rng, IndexId id, int K) {
  const Array a = MakePyramid(4, kPaperSkew);
  MpcSettings s;
  s.horizon = K;
  s.interval = 0.05;
  s.w_torque = 1.3;
  s.w_index = 0.7;
  s.w_rate = 0.1;
  s.w_first = 3.0;
  s.discount = 0.9;
  s.index = id;
  Case c{MpcFormulation(s, 4), {}};
  std::uniform_real_distribution<double> rate(-1.5, 1.5), noise(-0.2, 0.2);
  for (;;) {
    const Eigen::VectorXd g = RandomGamma(rng, 4);
    const RefKinematics k = RotatedKinematics(a, g);
    if (Svd(k.F).sigma[2] < 0.3) continue;
    std::vector<Vec3> u(K);
    for (auto& v : u) v = Vec3(RandomUnit(rng, 3));
    Eigen::VectorXd r(K * 4);
    for (int i = 0; i < r.size(); ++i) r[i] = rate(rng);
    c.f.Set(k.H, k.F, u, r);
    c.f.StartingPoint(&c.x);
    for (int k2 = 1; k2 <= K; ++k2)
      for (int i = 0; i < 4; ++i) c.x[c.f.DeltaOffset(k2) + i] += noise(rng);
    double v;
    if (c.f.Objective(c.x, &v, nullptr)) return c;
  }
}

double Scaled(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

TEST(MpcFormulation, DerivativesMatchFiniteDifferences) {
  std::mt19937_64 rng(Seed("mpc-derivatives"));
  for (const IndexInfo& info : AllIndices()) {
    for (int K : {1, 3}) {
      Case c = RandomCase(rng, info.id, K);
      const MpcFormulation& f = c.f;
      SCOPED_TRACE(std::string(info.name) + " K=" + std::to_string(K));
      auto value = [&](const Eigen::VectorXd& x) {
        double v = 0;
        EXPECT_TRUE(f.Objective(x, &v, nullptr));
        return v;
      };
      auto gradient = [&](const Eigen::VectorXd& x) {
        double v;
        Eigen::VectorXd g;
        EXPECT_TRUE(f.Objective(x, &v, &g));
        return g;
      };
      auto constraints = [&](const Eigen::VectorXd& x) {
        Eigen::VectorXd g;
        EXPECT_TRUE(f.Constraints(x, &g));
        return g;
      };
      const Eigen::VectorXd g = gradient(c.x);
      EXPECT_LE(Scaled(g, CentralGradient(value, c.x, 1e-6)), 1e-6);
      EXPECT_LE(Scaled(DenseJacobian(f, c.x), CentralJacobian(constraints, c.x, 1e-6)), 1e-8);
      // The Hessian of the Lagrangian: σ∇²f (the constraints are linear, the multipliers add
      // nothing) — random σ and λ.
      std::uniform_real_distribution<double> m(-2, 2);
      Eigen::VectorXd lambda(f.num_constraints());
      for (int i = 0; i < lambda.size(); ++i) lambda[i] = m(rng);
      const double sigma = 0.5 + std::abs(m(rng));
      const Eigen::MatrixXd H = DenseHessian(f, c.x, sigma, lambda);
      EXPECT_LE(Scaled(H, sigma * CentralJacobian(gradient, c.x, 1e-5)), 1e-5);
      EXPECT_LE((H - H.transpose()).cwiseAbs().maxCoeff(), 0.0);
    }
  }
}

TEST(MpcFormulation, StructuresAreLowerTriangularWithoutDuplicates) {
  std::mt19937_64 rng(Seed("mpc-structure"));
  Case c = RandomCase(rng, IndexId::kV3, 4);
  const auto& h = c.f.HessianStructure();
  std::vector<std::pair<int, int>> seen;
  for (const auto& e : h) {
    EXPECT_GE(e.row, e.col);
    seen.emplace_back(e.row, e.col);
  }
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end());
  seen.clear();
  for (const auto& e : c.f.JacobianStructure()) seen.emplace_back(e.row, e.col);
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end());
  EXPECT_EQ(c.f.JacobianStructure().size(), size_t(4 * (3 * 4 - 1)));
  EXPECT_TRUE(c.f.LinearConstraints());
  // The start satisfies the constraints (its δ are integrated from its rates).
  Eigen::VectorXd x, g;
  c.f.StartingPoint(&x);
  ASSERT_TRUE(c.f.Constraints(x, &g));
  EXPECT_LE(g.cwiseAbs().maxCoeff(), 1e-14);
}

TEST(MpcFormulation, BadSettingsNameTheParameter) {
  auto with = [](auto change) {
    return [change] {
      MpcSettings s;
      change(s);
      MpcFormulation f(s, 4);
    };
  };
  ExpectThrowNaming(with([](MpcSettings& s) { s.horizon = 0; }), "horizon K");
  ExpectThrowNaming(with([](MpcSettings& s) { s.interval = 0; }), "interval h");
  ExpectThrowNaming(with([](MpcSettings& s) { s.interval = std::nan(""); }), "interval h");
  ExpectThrowNaming(with([](MpcSettings& s) { s.w_index = std::nan(""); }), "w_V");
  ExpectThrowNaming(with([](MpcSettings& s) { s.rate_max = -1; }), "rate_max");
  ExpectThrowNaming(with([](MpcSettings& s) { s.discount = 0; }), "discount");
  solvers::RegisterAll();
  for (const auto& [key, v] : std::vector<std::pair<std::string, double>>{
           {"mpc.K", 0}, {"mpc.K", 2.5}, {"mpc.h", 0}, {"mpc.h", std::nan("")}}) {
    LawOptions o;
    o.law = "mpc";
    o.backend = "ipopt";
    o.parameters[key] = v;
    ExpectThrowNaming([&] { MakeSteeringLaw<4>(o); }, key);
  }
  LawOptions o;
  o.law = "mpc";  // backend "analytic": not a formulation solver
  ExpectThrowNaming([&] { MakeSteeringLaw<4>(o); }, "formulation solver");
}

// Every compiled formulation solver on one MPC problem: converged, feasible, within the bounds,
// the first interval delivering the torque; a second solve of the same formulation agrees.
class MpcSolverTest : public ::testing::TestWithParam<std::string> {};

TEST_P(MpcSolverTest, SolvesTheFormulation) {
  if (!HaveSolver(GetParam())) GTEST_SKIP() << GetParam() << " not compiled in";
  const Array a = MakePyramid(4, kPaperSkew);
  const RefKinematics k = RotatedKinematics(a, Deg({10, 20, -30, 40}));
  MpcSettings s;
  s.horizon = 10;
  MpcFormulation f(s, 4);
  f.Set(k.H, k.F, std::vector<Vec3>(10, Vec3(0.3, -0.2, 0.1)), Eigen::VectorXd::Zero(40));
  auto solver = MakeFormulationSolver(GetParam(), {});
  EXPECT_EQ(solver->name(), GetParam());
  Eigen::VectorXd x, g;
  const SolverSummary r = solver->Solve(f, &x);
  ASSERT_EQ(r.termination, Termination::kConverged);
  EXPECT_GT(r.iterations, 0);
  ASSERT_TRUE(f.Constraints(x, &g));
  EXPECT_LE(g.cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LE(x.tail(40).cwiseAbs().maxCoeff(), s.rate_max * (1 + 1e-8));
  // The first interval delivers the torque (w_u dominates; the error at its end counts too).
  EXPECT_LE((k.F * x.segment(f.RateOffset(0), 4) - Vec3(0.3, -0.2, 0.1)).norm(), 3e-2);
  Eigen::VectorXd x2;
  EXPECT_EQ(solver->Solve(f, &x2).termination, Termination::kConverged);
  EXPECT_LE((x2 - x).cwiseAbs().maxCoeff(), 1e-6);
  // The solvers find the same minimum.
  if (GetParam() != "ipopt" && HaveSolver("ipopt")) {
    Eigen::VectorXd xi;
    ASSERT_EQ(MakeFormulationSolver("ipopt", {})->Solve(f, &xi).termination,
              Termination::kConverged);
    double ji = 0, jx = 0;  // the same cost (SLSQP stops on a relative change, less tightly)
    ASSERT_TRUE(f.Objective(xi, &ji, nullptr) && f.Objective(x, &jx, nullptr));
    EXPECT_LE(std::abs(ji - jx), 1e-6 * std::max(1.0, std::abs(ji)));
    EXPECT_LE((xi - x).cwiseAbs().maxCoeff(), 2e-2);
  }
}
INSTANTIATE_TEST_SUITE_P(Compiled, MpcSolverTest, ::testing::Values("ipopt", "nlopt"));

TEST(MpcLaw, SolvesOncePerIntervalWithFiniteRates) {
  if (!HaveSolver("ipopt")) GTEST_SKIP() << "Ipopt not compiled in";
  const RunStats st = RunConst(MpcOptions(5, 0.05, true), Vec3(1, 0, 0), 0.5, 0.5);
  EXPECT_EQ(st.solves, 10);
  EXPECT_EQ(st.fallbacks, 0);
  EXPECT_LE(st.max_err, 0.2);
  EXPECT_GT(st.min_sigma3, 0.1);
  const RunStats hold = RunConst(MpcOptions(5, 0.05, false), Vec3(1, 0, 0), 0.5, 0.5);
  EXPECT_EQ(hold.solves, 10);  // constant command: preview and hold agree
  EXPECT_LE((hold.final_gamma - st.final_gamma).cwiseAbs().maxCoeff(), 1e-6);
}

// The kinematics plant hands its torque profile to the law (SteerWorkspace::command_preview):
// with a time-varying command, preview and hold plan differently; the fixed-size and general
// paths agree.
TEST(MpcLaw, PlantPreviewReachesTheLaw) {
  if (!HaveSolver("ipopt")) GTEST_SKIP() << "Ipopt not compiled in";
  const Array a = MakePyramid(4, kPaperSkew);
  TorqueRunOptions ro;
  ro.duration = 0.3;
  ro.record = false;
  const Eigen::Vector4d g0 = Deg({10, -20, 30, 5});
  auto run = [&](bool preview) {
    const auto law = MakeSteeringLaw<4>(MpcOptions(5, 0.05, preview));
    return RunTorqueGeneration<4>(*law, ArrayModel<4>(a), g0, TorqueProfile::Paper(), ro);
  };
  const TorqueRunResult p = run(true), h = run(false);
  EXPECT_GT((p.stats.final_gamma - h.stats.final_gamma).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(p.stats.solver_steps, 6);
  EXPECT_EQ(p.stats.fallback_steps, 0);
  const auto ld = MakeSteeringLaw<kDynamic>(MpcOptions(5, 0.05, true));
  const TorqueRunResult d = RunTorqueGeneration<kDynamic>(
      *ld, ArrayModel<kDynamic>(a), Eigen::VectorXd(g0), TorqueProfile::Paper(), ro);
  EXPECT_LE((d.stats.final_gamma - p.stats.final_gamma).cwiseAbs().maxCoeff(), 1e-9);
}

// A stand-in solver that "converges" to NaN (or fails): the law falls back to the clipped
// pseudo-inverse rates, counts it, and never outputs a NaN.
class BadSolver final : public FormulationSolver {
 public:
  explicit BadSolver(bool nan) : nan_(nan) {}
  const char* name() const override { return nan_ ? "mpctestnan" : "mpctestfail"; }
  SolverSummary Solve(const Formulation& f, Eigen::VectorXd* x) override {
    SolverSummary s;
    s.termination = nan_ ? Termination::kConverged : Termination::kFailed;
    x->setConstant(f.num_variables(), nan_ ? std::nan("") : 0.0);
    return s;
  }

 private:
  bool nan_;
};

TEST(MpcLaw, FailedOrNonFiniteSolvesFallBack) {
  RegisterFormulationSolver("mpctestnan", [](const FormulationSolverOptions&) {
    return std::make_unique<BadSolver>(true);
  });
  RegisterFormulationSolver("mpctestfail", [](const FormulationSolverOptions&) {
    return std::make_unique<BadSolver>(false);
  });
  const ArrayModel<4> model(MakePyramid(4, kPaperSkew));
  for (const char* backend : {"mpctestnan", "mpctestfail"}) {
    LawOptions o = MpcOptions(3, 0.05, true);
    o.backend = backend;
    const auto law = MakeSteeringLaw<4>(o);
    SteerWorkspace<4> ws;
    SteerResult<4> r;
    const Eigen::Vector4d g = Deg({10, -20, 30, 5});
    const Vec3 u(3, 0, 0);  // beyond the rate bound: the fallback is scaled to it
    for (int k = 0; k < 3; ++k) {
      law->Compute(model, g, u, 0.01 * k, &ws, &r);
      SCOPED_TRACE(std::string(backend) + " step " + std::to_string(k));
      ASSERT_TRUE(r.rates.allFinite());
      EXPECT_TRUE(r.diagnostics.fallback);
      EXPECT_EQ(r.diagnostics.solver_used, k == 0);  // one solve per interval, failed or not
      EXPECT_EQ(r.diagnostics.solver.fallback, k == 0);
      EXPECT_LE(r.rates.cwiseAbs().maxCoeff(), 2.0 + 1e-12);
    }
  }
}

}  // namespace
}  // namespace cmglab::test

namespace cmglab::test {
namespace {

// The scenario summary counts a law's solves (mpc: one per interval h) with the median and
// largest time and iterations; an analytic law has none (−1), and a back-end law one per step.
TEST(MpcLaw, ScenarioSummaryCountsTheSolves) {
  if (!HaveSolver("ipopt")) GTEST_SKIP() << "Ipopt not compiled in";
  Scenario s = PaperTorqueScenario();
  s.duration = 0.3;
  s.law = MpcOptions(5, 0.05, true);
  const ScenarioResult mpc = RunScenario(s);
  EXPECT_EQ(mpc.summary.solves, 6);  // t = 0, 0.05, …, 0.25
  EXPECT_GT(mpc.summary.solve_us_median, 0);
  EXPECT_LE(mpc.summary.solve_us_median, mpc.summary.solve_us_max);
  EXPECT_GE(mpc.summary.iterations_median, 1);
  EXPECT_LE(mpc.summary.iterations_median, mpc.summary.iterations_max);
  s.law = LawOptions{};
  s.law.law = "lee";
  const ScenarioResult analytic = RunScenario(s);
  EXPECT_EQ(analytic.summary.solves, 0);
  EXPECT_EQ(analytic.summary.solve_us_median, -1);
  EXPECT_EQ(analytic.summary.iterations_max, -1);
  s.law.backend = "ipopt";
  EXPECT_EQ(RunScenario(s).summary.solves, 300);  // eq. (8) every step of Δt = 1 ms
}

}  // namespace
}  // namespace cmglab::test
