// Spacecraft rate control (paper §4.3): one 200 s run (RK4, Δt = 0.1 s, 2000 steps, the law
// evaluated at each of the 4 stages: 8002 evaluations) per analytic law from I1, with the
// experiment's defaults (paper inertia, τ_i and γ̈ "previous", ρ as chosen by its sweep), compute
// only (no series recorded). Beside it, one closed-loop evaluation (eq. 25 → law → eq. 4) and the
// law alone, to show where the time goes.
//   build/benchmarks/spacecraft_benchmark --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <numbers>

#include "cmglab/sim/spacecraft_simulation.hpp"

namespace {

using namespace cmglab;

constexpr double kDeg = std::numbers::pi / 180;

struct Fixture {
  SpacecraftModel<4> model{MakePyramid(4, kDefaultSkew), SpacecraftParameters{}};
  Eigen::Vector4d I1{0, -85 * kDeg, 0, 95 * kDeg};
  Eigen::Vector3d omega0{0.01, 0.05, -0.01};
};
const Fixture& Shared() {
  static const Fixture f;
  return f;
}

// ρ: the values experiments/spacecraft_control.toml's sweep chooses (V1 0.01, V2 and V3 0.1).
LawOptions Law(const std::string& name, IndexId id = IndexId::kV3, double rho = 1.0) {
  LawOptions o;
  o.law = name;
  o.index = id;
  o.rho = rho;
  return o;
}

void BM_Run200s(benchmark::State& state, LawOptions o) {
  const Fixture& f = Shared();
  const auto law = MakeSteeringLaw<4>(o);
  SpacecraftRunOptions ro;
  ro.record = false;
  for (auto _ : state) {
    const SpacecraftRunResult r = RunRateControl<4>(*law, f.model, f.I1, f.omega0, ro);
    benchmark::DoNotOptimize(r.stats.max_condition_number);
  }
}

void BM_ClosedLoopEvaluation(benchmark::State& state, LawOptions o) {
  const Fixture& f = Shared();
  const auto law = MakeSteeringLaw<4>(o);
  RateControlOptions ctrl;
  ClosedLoopWorkspace<4> ws;
  ws.steer.diagnostics = false;
  ClosedLoopEvaluation<4> e;
  const Eigen::Vector4d rates(0.1, -0.2, 0.3, 0.05), acc = Eigen::Vector4d::Zero();
  double t = 0;
  for (auto _ : state) {
    EvaluateClosedLoop<4>(*law, f.model, ctrl, t, f.omega0, f.I1, rates, acc, &ws, &e);
    benchmark::DoNotOptimize(e.omega_dot.data());
    t += 1e-3;
  }
}

void BM_LawOnly(benchmark::State& state, LawOptions o) {
  const Fixture& f = Shared();
  const auto law = MakeSteeringLaw<4>(o);
  SteerWorkspace<4> ws;
  ws.diagnostics = false;
  SteerResult<4> r;
  const Eigen::Vector3d u(0.01, -0.02, 0.015);
  double t = 0;
  for (auto _ : state) {
    law->Compute(f.model.array, f.I1, u, t, &ws, &r);
    benchmark::DoNotOptimize(r.rates.data());
    t += 1e-3;
  }
}

#define CMGLAB_SPACECRAFT_BENCH(name, law)                                             \
  BENCHMARK_CAPTURE(BM_Run200s, name, law)->Unit(benchmark::kMillisecond);             \
  BENCHMARK_CAPTURE(BM_ClosedLoopEvaluation, name, law)->Unit(benchmark::kNanosecond); \
  BENCHMARK_CAPTURE(BM_LawOnly, name, law)->Unit(benchmark::kNanosecond);

CMGLAB_SPACECRAFT_BENCH(pinv, Law("pinv"))
CMGLAB_SPACECRAFT_BENCH(lee_V1, Law("lee", IndexId::kV1, 0.01))
CMGLAB_SPACECRAFT_BENCH(lee_V2, Law("lee", IndexId::kV2, 0.1))
CMGLAB_SPACECRAFT_BENCH(lee_V3, Law("lee", IndexId::kV3, 0.1))
CMGLAB_SPACECRAFT_BENCH(sr, Law("sr"))
CMGLAB_SPACECRAFT_BENCH(gsr, Law("gsr"))
CMGLAB_SPACECRAFT_BENCH(sda, Law("sda"))
CMGLAB_SPACECRAFT_BENCH(lg, Law("lg"))

}  // namespace

BENCHMARK_MAIN();
