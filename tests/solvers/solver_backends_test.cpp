// Every compiled solver back-end (Ceres, Ipopt, NLopt) on eq. (8), written once and instantiated
// per back-end name (as Ceres' dense_cholesky_test.cc):
//   - problem `model`: the rates equal eq. (7) with ρ = 1 (the analytic lee law, exact Hessian)
//     to 1e-8 relative, at 100 random non-singular configurations, for V1–V7, on the 4-CMG
//     pyramid (fixed-size and dynamic paths); on the 6-CMG pyramid (3-dimensional null space) to
//     1e-8 or the resolution of φ's values if coarser;
//   - problem `full`: ‖F γ̇ − u‖ ≤ 1e-9, the reduced gradient vanishes (to the tolerance or the
//     resolution of φ's values), and the objective is no worse than that of the eq. (7) rates;
//   - a forced failure (no iterations allowed) falls back to eq. (7) at every step, is counted,
//     and the run goes on;
//   - the back-end reached by name through MakeSteeringLaw (RegisterAll) is the same solver.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>

#include "cmglab/sim/torque_simulation.hpp"
#include "cmglab/solvers/registry.hpp"
#include "cmglab/steering/solver.hpp"
#include "solver_test_util.hpp"

namespace cmglab::test {
namespace {

constexpr int kConfigurations = 100;

// A back-end law solving problem `kind` from cold starts (the minimum-norm rates: the solver has
// to do the work) at random non-singular configurations, seeded by back-end, index, array and
// kind; `p` is the same problem at the configuration drawn last.
template <int N>
struct ColdStartRun {
  ColdStartRun(const std::string& backend_name, IndexId index, const Array& a, ProblemKind kind)
      : backend(backend_name),
        id(index),
        array(a),
        model(a),
        rng(Seed(backend_name + ToString(index) + a.name() + ToString(kind))),
        lo(LeeOptions(id)),
        so(ColdStart(kind)),
        law(MakeSolverLaw<N>(lo, so, solvers::MakeBackend<N>(backend_name, so))),
        p(lo, kind) {}

  static SolverOptions ColdStart(ProblemKind kind) {
    SolverOptions so;
    so.problem = kind;
    so.warm_start = WarmStart::kMinimumNorm;
    return so;
  }
  // Draws the next configuration and sets `p` to it.
  Configuration Draw() {
    const Configuration c = RandomNonSingular(rng, array);
    p.Set(model, VecN<N>(c.gamma), c.u);
    return c;
  }
  // The law's step at c (into r); its solver summary.
  const SolverSummary& Solve(const Configuration& c) {
    law->Compute(model, VecN<N>(c.gamma), c.u, 0.0, &ws, &r);
    return r.diagnostics.solver;
  }

  const std::string backend;
  const IndexId id;
  const Array array;
  const ArrayModel<N> model;
  std::mt19937_64 rng;
  const LawOptions lo;
  const SolverOptions so;
  const std::unique_ptr<SolverLaw<N>> law;
  SteeringProblem<N> p;
  SteerWorkspace<N> ws;
  SteerResult<N> r;
};

// ---- model: the back-end reproduces eq. (7) -------------------------------------------------

template <int N>
void ExpectModelMatchesEq7(ColdStartRun<N>&& run) {
  int checked = 0, skipped = 0;
  double worst = 0;
  while (checked < kConfigurations) {
    const Configuration c = run.Draw();
    const VecN<N> gamma = c.gamma;
    if (!ModelHasMinimiser(run.p)) {  // eq. (7) is then a saddle point, which no solver should find
      ASSERT_LT(++skipped, kConfigurations) << "B is indefinite on null(F) too often";
      continue;
    }
    const VecN<N> ref = AnalyticLeeRates<N>(run.lo, run.model, gamma, c.u);
    const SolverSummary& s = run.Solve(c);
    ASSERT_TRUE(run.r.diagnostics.solver_used);
    EXPECT_EQ(s.termination, Termination::kConverged)
        << run.backend << " ended '" << ToString(s.termination) << "' at gamma " << Vec(gamma);
    // A fallback returns the eq. (7) rates themselves: the comparison below would be vacuous.
    ASSERT_FALSE(s.fallback) << run.backend << " fell back at gamma " << Vec(gamma);
    const double e = RelativeError(run.r.rates, ref);
    worst = std::max(worst, e);
    EXPECT_NEAR(s.analytic_deviation, (run.r.rates - ref).norm(), 1e-14 * ref.norm());
    // 1e-8 on the paper's 4-CMG pyramid. With a 3-dimensional null space (pyramid6) the
    // line-search back-ends stop where φ's values no longer resolve the minimiser, ~1e-8
    // relative; there the bound is that resolution if it is larger (solver_test_util.hpp).
    const double tolerance = run.array.size() == 4
                                 ? 1e-8
                                 : std::max(1e-8, ValueResolution(run.p, ref).rates / ref.norm());
    EXPECT_LE(e, tolerance) << run.backend << " " << ToString(run.id) << " rates "
                            << Vec(run.r.rates) << " vs eq. (7) " << Vec(ref) << " at gamma "
                            << Vec(gamma) << ", u " << Vec(c.u) << " (" << s.iterations
                            << " iterations)";
    ++checked;
  }
  EXPECT_EQ(run.law->counters(run.ws).fallbacks, 0);
  testing::Test::RecordProperty("worst_relative_error", std::to_string(worst));
}

// ---- full: feasible, stationary, and no worse than eq. (7) ----------------------------------

template <int N>
void ExpectFullSolved(ColdStartRun<N>&& run) {
  double worst_gain = 0;
  for (int k = 0; k < kConfigurations; ++k) {
    const Configuration c = run.Draw();
    const VecN<N> gamma = c.gamma;
    const VecN<N> ref = AnalyticLeeRates<N>(run.lo, run.model, gamma, c.u);
    double f_ref = 0;
    ASSERT_TRUE(run.p.Evaluate(ref, &f_ref, nullptr, nullptr)) << "at gamma " << Vec(gamma);
    const SolverSummary& s = run.Solve(c);
    EXPECT_EQ(s.termination, Termination::kConverged)
        << run.backend << " ended '" << ToString(s.termination) << "' at gamma " << Vec(gamma);
    ASSERT_FALSE(s.fallback) << run.backend << " fell back at gamma " << Vec(gamma);
    const double residual = run.p.ConstraintResidual(run.r.rates);
    EXPECT_LE(residual, 1e-9) << run.backend << " at gamma " << Vec(gamma);
    EXPECT_DOUBLE_EQ(s.constraint_residual, residual);
    double f = 0;
    VecN<N> g;
    ASSERT_TRUE(run.p.Evaluate(run.r.rates, &f, &g, nullptr));
    EXPECT_DOUBLE_EQ(s.objective, f);
    // No worse than eq. (7)'s rates, up to the rounding of the two objective values.
    const Resolution res = ValueResolution(run.p, VecN<N>(run.r.rates));
    EXPECT_LE(f, f_ref + 2 * res.objective)
        << run.backend << " " << ToString(run.id) << ": objective " << f << " > eq. (7)'s " << f_ref
        << " at gamma " << Vec(gamma);
    worst_gain = std::max(worst_gain, f_ref - f);
    // First-order optimality on {F γ̇ = u}: the reduced gradient Zᵀ∇φ vanishes to the solver's
    // tolerance or, if coarser, to what φ's rounding lets any value-comparing solver resolve
    // (~1e-6 here: V is rounded to ε|V| and divided by c = 0.001).
    const double reduced = (run.p.null_basis().transpose() * g).template lpNorm<Eigen::Infinity>();
    EXPECT_LE(reduced, std::max(run.so.tolerance, res.reduced_gradient))
        << run.backend << " " << ToString(run.id) << ": reduced gradient " << reduced
        << " at gamma " << Vec(gamma);
  }
  EXPECT_EQ(run.law->counters(run.ws).fallbacks, 0);
  testing::Test::RecordProperty("largest_objective_gain_over_eq7", std::to_string(worst_gain));
}

using BackendParam = std::tuple<std::string, IndexId, std::string>;

std::string ParamName(const testing::TestParamInfo<BackendParam>& info) {
  return std::get<0>(info.param) + "_" + ToString(std::get<1>(info.param)) + "_" +
         std::get<2>(info.param);
}

// The third parameter: array and code path — the paper's pyramid on the fixed-size (N = 4) and
// the dynamic path, and the 6-CMG pyramid (dynamic, 3-dimensional null space).
class BackendIndexTest : public testing::TestWithParam<BackendParam> {
 protected:
  const std::string& backend() const { return std::get<0>(GetParam()); }
  IndexId index() const { return std::get<1>(GetParam()); }
  const std::string& path() const { return std::get<2>(GetParam()); }
  Array array() const { return MakeArray(path().substr(0, path().find('_')), kPaperSkew); }
  bool fixed() const { return path() == "pyramid4_fixed"; }
};

TEST_P(BackendIndexTest, ModelMatchesEq7) {
  if (fixed()) {
    ExpectModelMatchesEq7<4>({backend(), index(), array(), ProblemKind::kModel});
  } else {
    ExpectModelMatchesEq7<kDynamic>({backend(), index(), array(), ProblemKind::kModel});
  }
}

TEST_P(BackendIndexTest, FullMeetsConstraintAndBeatsEq7) {
  if (fixed()) {
    ExpectFullSolved<4>({backend(), index(), array(), ProblemKind::kFull});
  } else {
    ExpectFullSolved<kDynamic>({backend(), index(), array(), ProblemKind::kFull});
  }
}

INSTANTIATE_TEST_SUITE_P(Compiled, BackendIndexTest,
                         testing::Combine(testing::ValuesIn(solvers::CompiledBackends()),
                                          testing::ValuesIn(kAllIndexIds),
                                          testing::Values("pyramid4_fixed", "pyramid4_dynamic",
                                                          "pyramid6_dynamic")),
                         ParamName);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(BackendIndexTest);

// ---- per back-end: failure handling, registry ------------------------------------------------

class BackendTest : public testing::TestWithParam<std::string> {
 protected:
  const std::string& backend() const { return GetParam(); }
  // The back-end law for `lo` on problem `kind` with no iterations allowed, from the minimum-norm
  // rates (not optimal, so no back-end can claim convergence).
  std::unique_ptr<SolverLaw<4>> NoIterationsLaw(const LawOptions& lo, ProblemKind kind) const {
    SolverOptions so;
    so.problem = kind;
    so.max_iterations = 0;
    so.warm_start = WarmStart::kMinimumNorm;
    return MakeSolverLaw<4>(lo, so, solvers::MakeBackend<4>(backend(), so));
  }
};

// No iterations allowed: every solve ends kMaxIterations, the law uses eq. (7) instead, counts
// it, and the torque run goes on — along exactly the analytic law's trajectory.
TEST_P(BackendTest, ForcedFailureFallsBackEveryStepAndTheRunGoesOn) {
  const ArrayModel<4> model(MakePyramid(4, kPaperSkew));
  const LawOptions lo = LeeOptions(IndexId::kV1);
  const auto law = NoIterationsLaw(lo, ProblemKind::kFull);
  TorqueRunOptions ro;
  ro.duration = 0.5;
  ro.record = false;
  const VecN<4> gamma0 = VecN<4>::Zero();
  const TorqueRunResult run =
      RunTorqueGeneration<4>(*law, model, gamma0, TorqueProfile::Paper(), ro);
  ASSERT_EQ(run.stats.steps, 500);
  EXPECT_EQ(run.stats.solver_steps, 500);
  EXPECT_EQ(run.stats.solver_fallback_steps, 500) << backend();
  EXPECT_EQ(run.stats.fallback_steps, 500) << "fallback_steps counts solver fallbacks";
  // (The law's own counters belong to the run's workspace inside RunTorqueGeneration; the run's
  // statistics above count the same steps.)
  EXPECT_EQ(run.stats.max_solver_deviation, 0.0) << "every step used eq. (7) itself";

  LawOptions analytic = lo;
  const auto ref_law = MakeSteeringLaw<4>(analytic);
  const TorqueRunResult ref =
      RunTorqueGeneration<4>(*ref_law, model, gamma0, TorqueProfile::Paper(), ro);
  EXPECT_LE((run.stats.final_gamma - ref.stats.final_gamma).norm(), 1e-12)
      << "the fallback rates are eq. (7)'s: " << Vec(run.stats.final_gamma) << " vs "
      << Vec(ref.stats.final_gamma);
  EXPECT_LE(run.stats.max_torque_error, ref.stats.max_torque_error * (1 + 1e-9));
}

// The same at one step, for the summary fields.
TEST_P(BackendTest, ForcedFailureSummary) {
  const ArrayModel<4> model(MakePyramid(4, kPaperSkew));
  const LawOptions lo = LeeOptions(IndexId::kV3);
  const auto law = NoIterationsLaw(lo, ProblemKind::kModel);
  const VecN<4> gamma = Deg({10, 55, 45, -10});
  const Vec3 u(0.3, -0.2, 0.5);
  SteerWorkspace<4> ws;
  SteerResult<4> r;
  law->Compute(model, gamma, u, 0.0, &ws, &r);
  const SolverSummary& s = r.diagnostics.solver;
  EXPECT_TRUE(r.diagnostics.solver_used);
  EXPECT_EQ(s.termination, Termination::kMaxIterations) << ToString(s.termination);
  EXPECT_TRUE(s.fallback);
  EXPECT_FALSE(r.diagnostics.fallback) << "eq. (7) worked: no pseudo-inverse";
  const VecN<4> ref = AnalyticLeeRates<4>(lo, model, gamma, u);
  EXPECT_LE(RelativeError(r.rates, ref), 1e-14) << Vec(r.rates) << " vs " << Vec(ref);
  EXPECT_LE(s.constraint_residual, 1e-12);
  EXPECT_TRUE(std::isfinite(s.objective));
  EXPECT_GT(s.time_us, 0.0);
}

TEST_P(BackendTest, ReachedByNameThroughMakeSteeringLaw) {
  solvers::RegisterAll();
  const auto names = SteeringBackendNames();
  ASSERT_NE(std::find(names.begin(), names.end(), backend()), names.end());
  LawOptions o = LeeOptions(IndexId::kV2);
  o.hessian = HessianMode::kPaper;  // overridden: back-ends use the exact Hessian
  o.backend = backend();
  o.problem = "model";
  const auto law4 = MakeSteeringLaw<4>(o);
  const auto law_dyn = MakeSteeringLaw<kDynamic>(o);
  EXPECT_EQ(law4->options().hessian, HessianMode::kExact);
  EXPECT_EQ(law4->options().backend, backend());
  EXPECT_EQ(law4->options().problem, "model");

  const Array array = MakePyramid(4, kPaperSkew);
  const ArrayModel<4> model(array);
  const ArrayModel<kDynamic> model_dyn(array);
  const VecN<4> gamma = Deg({10, 55, 45, -10});
  const Vec3 u(0.3, -0.2, 0.5);
  SteerWorkspace<4> ws;
  SteerResult<4> r;
  law4->Compute(model, gamma, u, 0.0, &ws, &r);
  SteerWorkspace<kDynamic> wsd;
  SteerResult<kDynamic> rd;
  law_dyn->Compute(model_dyn, Eigen::VectorXd(gamma), u, 0.0, &wsd, &rd);
  EXPECT_TRUE(r.diagnostics.solver_used);
  EXPECT_EQ(r.diagnostics.solver.termination, Termination::kConverged);
  EXPECT_FALSE(r.diagnostics.solver.fallback);
  EXPECT_EQ(rd.diagnostics.solver.termination, Termination::kConverged);
  LawOptions exact = o;
  exact.hessian = HessianMode::kExact;
  const VecN<4> ref = AnalyticLeeRates<4>(exact, model, gamma, u);
  EXPECT_LE(RelativeError(r.rates, ref), 1e-8) << Vec(r.rates) << " vs " << Vec(ref);
  EXPECT_LE(RelativeError(rd.rates, ref), 1e-8) << Vec(rd.rates) << " vs " << Vec(ref);
}

INSTANTIATE_TEST_SUITE_P(Compiled, BackendTest, testing::ValuesIn(solvers::CompiledBackends()),
                         [](const testing::TestParamInfo<std::string>& i) { return i.param; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(BackendTest);

// ---- NLopt's AUGLAG option ---------------------------------------------------------------------

// AUGLAG_EQ around LD_LBFGS is an alternative to SLSQP, not the default: at these tolerances its
// inner LBFGS often stops roundoff-limited. Whatever it does, a step is either a converged solve
// that meets the constraint or a counted fallback to eq. (7), and the run goes on.
TEST(NloptAuglag, ConvergesOrFallsBack) {
  const auto compiled = solvers::CompiledBackends();
  if (std::find(compiled.begin(), compiled.end(), "nlopt") == compiled.end())
    GTEST_SKIP() << "nlopt back-end not compiled in";
  const Array array = MakePyramid(4, kPaperSkew);
  const ArrayModel<4> model(array);
  const LawOptions lo = LeeOptions(IndexId::kV3);
  SolverOptions so;
  so.problem = ProblemKind::kFull;
  so.backend_options["algorithm"] = "auglag";
  const auto law = MakeSolverLaw<4>(lo, so, solvers::MakeBackend<4>("nlopt", so));
  std::mt19937_64 rng(Seed("auglag"));
  SteerWorkspace<4> ws;
  SteerResult<4> r;
  SteeringProblem<4> p(lo, ProblemKind::kFull);
  for (int k = 0; k < kConfigurations; ++k) {
    const Configuration c = RandomNonSingular(rng, array);
    const VecN<4> gamma = c.gamma;
    law->Compute(model, gamma, c.u, 0.0, &ws, &r);
    const SolverSummary& s = r.diagnostics.solver;
    p.Set(model, gamma, c.u);
    if (s.fallback) {
      EXPECT_NE(s.termination, Termination::kConverged);
      EXPECT_LE(RelativeError(r.rates, AnalyticLeeRates<4>(lo, model, gamma, c.u)), 1e-15);
    } else {
      EXPECT_EQ(s.termination, Termination::kConverged);
      EXPECT_LE(p.ConstraintResidual(r.rates), 1e-9) << "at gamma " << Vec(gamma);
    }
  }
  const SolverCounters n = law->counters(ws);
  EXPECT_EQ(n.converged + n.fallbacks, kConfigurations);
  RecordProperty("auglag_converged", std::to_string(n.converged));
}

// Back-end options are the adapter's: NLopt takes "algorithm" (slsqp | auglag); an unknown key or
// value, or any option for a back-end that has none, is an error naming it.
TEST(BackendOptions, UnknownKeysAndValuesAreClearErrors) {
  for (const std::string& b : solvers::CompiledBackends()) {
    SolverOptions so;
    so.backend_options["no_such_option"] = "1";
    try {
      solvers::MakeBackend<4>(b, so);
      ADD_FAILURE() << b << ": expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("unknown option 'no_such_option'"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find(b + " back-end"), std::string::npos) << e.what();
    }
  }
  const auto compiled = solvers::CompiledBackends();
  if (std::find(compiled.begin(), compiled.end(), "nlopt") == compiled.end())
    GTEST_SKIP() << "nlopt back-end not compiled in";
  SolverOptions so;
  so.backend_options["algorithm"] = "cobyla";
  try {
    solvers::MakeBackend<4>("nlopt", so);
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown algorithm 'cobyla'"), std::string::npos)
        << e.what();
  }
  so.backend_options["algorithm"] = "slsqp";
  EXPECT_NE(solvers::MakeBackend<4>("nlopt", so), nullptr);
}

// ---- not per back-end --------------------------------------------------------------------------

TEST(SolverRegistry, UnknownBackendIsAClearError) {
  try {
    solvers::MakeBackend<4>("snopt", SolverOptions{});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'snopt' is not compiled in"), std::string::npos) << m;
  }
  solvers::RegisterAll();
  LawOptions o = LeeOptions(IndexId::kV3);
  o.backend = "snopt";
  try {
    MakeSteeringLaw<4>(o);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("not compiled in"), std::string::npos) << m;
    for (const auto& b : solvers::CompiledBackends())
      EXPECT_NE(m.find(b), std::string::npos) << "lists the compiled back-end " << b << ": " << m;
  }
}

}  // namespace
}  // namespace cmglab::test
