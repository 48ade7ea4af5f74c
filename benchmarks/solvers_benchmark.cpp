// Cost of one steering step that solves eq. (8) with a back-end, side by side with the analytic
// law (eq. 7) in the same run, on the paper's 4-CMG pyramid.
//
// Names: BM_Step/<backend>/<problem>/<index>
//   backend  analytic (lee, eq. 7, exact Hessian) | ceres | ipopt | nlopt (the compiled ones)
//   problem  model (eq. 8's quadratic model, = eq. 7) | full (eq. 8 as written); analytic: "-"
//   index    V1 | V3
// Every iteration is one SteeringLaw::Compute at the next configuration of a 2 s stretch of the
// paper's torque-generation trajectory (§4.2, Δt = 0.001, run with the analytic lee-V3 law), so a
// back-end warm-starts from the rates of the step before, as in a simulation (the one jump from
// the end of the stretch back to its start is 1 step in 2000). The time includes the problem set-up
// (index, derivatives, null-space basis); counters: solve_us = the back-end's Solve alone
// (SolverSummary::time_us), iterations per solve, fallbacks per step.
//
//
// BM_BoundedStep/<backend>/<problem>/V3: the same steps with the rate bound 0.2 rad/s as box
// constraints (eq8_formulation.hpp); Ceres on its least-squares form (model, torque weight 1e4).
//
// BM_MpcSolve/<solver>/K<K>: one warm-started solve of the receding-horizon law (`mpc`, h = 0.05 s,
// V3, the paper's u^c previewed; docs/solvers.md#the-mpc-law) per iteration: the law runs its own
// closed loop, one interval h per iteration (γ += h γ̇, t += h), so every Compute solves once,
// from the shifted plan of the solve before. Counters: solve_us (the solver alone), iterations.
//
//   solvers_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "cmglab/sim/torque_profile.hpp"
#include "cmglab/sim/torque_simulation.hpp"
#include "cmglab/solvers/registry.hpp"
#include "cmglab/steering/formulation.hpp"
#include "cmglab/steering/solver.hpp"

namespace {

using cmglab::IndexId;
using cmglab::ProblemKind;

struct Configuration {
  cmglab::VecN<4> gamma;
  cmglab::Vec3 u;
  double t;
};

// The shared trajectory: 2000 consecutive steps from γ(0) = 0.
const std::vector<Configuration>& Trajectory() {
  static const std::vector<Configuration> traj = [] {
    cmglab::LawOptions o;
    o.law = "lee";
    o.index = IndexId::kV3;
    o.hessian = cmglab::HessianMode::kExact;
    const cmglab::ArrayModel<4> model(cmglab::MakePyramid(4, cmglab::kDefaultSkew));
    const auto law = cmglab::MakeSteeringLaw<4>(o);
    cmglab::TorqueRunOptions ro;
    ro.duration = 2.0;
    ro.sample_stride = 1;
    const cmglab::TorqueRunResult r = cmglab::RunTorqueGeneration<4>(
        *law, model, cmglab::VecN<4>::Zero(), cmglab::TorqueProfile::Paper(), ro);
    std::vector<Configuration> v;
    for (const auto& s : r.samples) v.push_back({s.gamma, s.uc, s.t});
    return v;
  }();
  return traj;
}

cmglab::LawOptions LeeExact(IndexId id) {
  cmglab::LawOptions o;
  o.law = "lee";
  o.index = id;
  o.hessian = cmglab::HessianMode::kExact;
  return o;
}

void RunSteps(benchmark::State& state, const cmglab::SteeringLaw<4>& law) {
  const cmglab::ArrayModel<4> model(cmglab::MakePyramid(4, cmglab::kDefaultSkew));
  const auto& traj = Trajectory();
  cmglab::SteerWorkspace<4> ws;
  cmglab::SteerResult<4> r;
  std::size_t k = 0;
  double solve_us = 0, iterations = 0, fallbacks = 0;
  for (auto _ : state) {
    const Configuration& c = traj[k];
    k = (k + 1 == traj.size()) ? 0 : k + 1;
    law.Compute(model, c.gamma, c.u, c.t, &ws, &r);
    benchmark::DoNotOptimize(r.rates.data());
    benchmark::ClobberMemory();
    solve_us += r.diagnostics.solver.time_us;
    iterations += r.diagnostics.solver.iterations;
    fallbacks += r.diagnostics.solver.fallback || r.diagnostics.fallback;
  }
  state.counters["solve_us"] = benchmark::Counter(solve_us, benchmark::Counter::kAvgIterations);
  state.counters["iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
  state.counters["fallbacks"] = benchmark::Counter(fallbacks, benchmark::Counter::kAvgIterations);
}

void BM_Analytic(benchmark::State& state, IndexId id) {
  const auto law = cmglab::MakeSteeringLaw<4>(LeeExact(id));
  RunSteps(state, *law);
}

void BM_Backend(benchmark::State& state, std::string backend, ProblemKind problem, IndexId id) {
  cmglab::SolverOptions so;  // defaults: warm start from the previous step
  so.problem = problem;
  const auto law =
      cmglab::MakeSolverLaw<4>(LeeExact(id), so, cmglab::solvers::MakeBackend<4>(backend, so));
  RunSteps(state, *law);
}

// The rate-bounded eq. (8) (docs/solvers.md#the-eq-8-formulation) on the same stretch, the bound
// 0.2 rad/s (active on part of it; relaxed steps counted), torque weight w (0: an equality).
void BM_BoundedStep(benchmark::State& state, std::string backend, ProblemKind problem, double w) {
  cmglab::SolverOptions so;
  so.problem = problem;
  so.rate_bound = 0.2;
  so.torque_weight = w;
  const auto law = cmglab::MakeSolverLaw<4>(LeeExact(IndexId::kV3), so,
                                            cmglab::solvers::MakeBackend<4>(backend, so));
  RunSteps(state, *law);
}

void BM_MpcSolve(benchmark::State& state, std::string solver, int K) {
  cmglab::LawOptions o;
  o.law = "mpc";
  o.backend = solver;
  o.parameters = {{"mpc.K", double(K)}, {"mpc.h", 0.05}, {"mpc.preview", 1.0}};
  const auto law = cmglab::MakeSteeringLaw<4>(o);
  const cmglab::ArrayModel<4> model(cmglab::MakePyramid(4, cmglab::kDefaultSkew));
  const cmglab::TorqueProfile profile = cmglab::TorqueProfile::Paper();
  cmglab::SteerWorkspace<4> ws;
  ws.command_preview = [&profile](double t) { return profile(t); };
  cmglab::SteerResult<4> r;
  cmglab::VecN<4> gamma = cmglab::VecN<4>::Zero();
  double t = 0, solve_us = 0, iterations = 0, solves = 0;
  for (auto _ : state) {
    law->Compute(model, gamma, profile(t), t, &ws, &r);
    benchmark::DoNotOptimize(r.rates.data());
    gamma += 0.05 * r.rates;
    t += 0.05;
    solves += r.diagnostics.solver_used;
    solve_us += r.diagnostics.solver.time_us;
    iterations += r.diagnostics.solver.iterations;
  }
  state.counters["solve_us"] = benchmark::Counter(solve_us, benchmark::Counter::kAvgIterations);
  state.counters["iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
  state.counters["solves"] = benchmark::Counter(solves, benchmark::Counter::kAvgIterations);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  for (IndexId id : {IndexId::kV1, IndexId::kV3}) {
    const std::string idx = cmglab::ToString(id);
    benchmark::RegisterBenchmark(("BM_Step/analytic/-/" + idx).c_str(), BM_Analytic, id)
        ->Unit(benchmark::kMicrosecond);
    for (const std::string& b : cmglab::solvers::CompiledBackends()) {
      for (ProblemKind p : {ProblemKind::kModel, ProblemKind::kFull}) {
        benchmark::RegisterBenchmark(
            ("BM_Step/" + b + "/" + cmglab::ToString(p) + "/" + idx).c_str(), BM_Backend, b, p, id)
            ->Unit(benchmark::kMicrosecond);
      }
    }
  }
  for (const std::string& b : cmglab::solvers::CompiledBackends()) {
    const bool ceres = b == "ceres";  // least squares only: model, torque a penalty
    benchmark::RegisterBenchmark(
        ("BM_BoundedStep/" + b + (ceres ? "/model-tw1e4/V3" : "/full/V3")).c_str(), BM_BoundedStep,
        b, ceres ? ProblemKind::kModel : ProblemKind::kFull, ceres ? 1e4 : 0.0)
        ->Unit(benchmark::kMicrosecond);
  }
  cmglab::solvers::RegisterAll();
  for (const std::string& f : cmglab::FormulationSolverNames()) {
    if (f == "ceres") continue;  // mpc is not a least-squares problem: Ceres refuses it
    for (int K : {5, 10, 20, 40})
      benchmark::RegisterBenchmark(("BM_MpcSolve/" + f + "/K" + std::to_string(K)).c_str(),
                                   BM_MpcSolve, f, K)
          ->Unit(benchmark::kMillisecond);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
