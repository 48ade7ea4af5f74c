// Per-step time of every steering law on the 4-CMG pyramid (fixed-size path), side by side,
// the whole default torque-generation experiment (compute only: no CSV, no plots), and one
// Monte Carlo run per law of experiments/monte_carlo.toml (BM_MonteCarloRun: steps per second).
//   build/benchmarks/steering_benchmark
//       --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>

#include "cmglab/sim/monte_carlo_draws.hpp"
#include "cmglab/sim/torque_batch.hpp"
#include "cmglab/sim/torque_simulation.hpp"
#include "cmglab/steering/law.hpp"

namespace {

using namespace cmglab;

struct Fixture {
  ArrayModel<4> model{MakePyramid(4, kDefaultSkew)};
  std::vector<Eigen::Vector4d> gammas;
  std::vector<Eigen::Vector3d> torques;
  Fixture() {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> a(-3.14159, 3.14159), u(-1, 1);
    for (int i = 0; i < 256; ++i) {
      gammas.emplace_back(a(rng), a(rng), a(rng), a(rng));
      torques.emplace_back(u(rng), u(rng), u(rng));
    }
  }
};
const Fixture& Shared() {
  static const Fixture f;
  return f;
}

// Rates only (the law itself), as the per-step targets are stated.
void BM_LawStep(benchmark::State& state, LawOptions o) {
  const Fixture& f = Shared();
  auto law = MakeSteeringLaw<4>(o);
  SteerWorkspace<4> ws;
  ws.diagnostics = state.range(0) != 0;
  SteerResult<4> r;
  size_t i = 0;
  for (auto _ : state) {
    law->Compute(f.model, f.gammas[i & 255], f.torques[i & 255], 0.001 * i, &ws, &r);
    benchmark::DoNotOptimize(r.rates.data());
    ++i;
  }
}

LawOptions Law(const std::string& name, IndexId id = IndexId::kV3,
               HessianMode m = HessianMode::kPaper, double th = 0) {
  LawOptions o;
  o.law = name;
  o.index = id;
  o.hessian = m;
  o.limiter_threshold = th;
  return o;
}

// Each law with diagnostics off (0: rates only, the fast path) and on (1: everything the
// experiments record).
#define LAW_STEP_BENCHMARK(name, law) \
  BENCHMARK_CAPTURE(BM_LawStep, name, law)->ArgName("diagnostics")->Arg(0)->Arg(1)
LAW_STEP_BENCHMARK(pinv, Law("pinv"));
LAW_STEP_BENCHMARK(sr, Law("sr"));
LAW_STEP_BENCHMARK(gsr, Law("gsr"));
LAW_STEP_BENCHMARK(sda, Law("sda"));
LAW_STEP_BENCHMARK(lg, Law("lg"));
LAW_STEP_BENCHMARK(lee_V1_paper, Law("lee", IndexId::kV1));
LAW_STEP_BENCHMARK(lee_V1_exact, Law("lee", IndexId::kV1, HessianMode::kExact));
LAW_STEP_BENCHMARK(lee_V2_paper, Law("lee", IndexId::kV2));
LAW_STEP_BENCHMARK(lee_V2_exact, Law("lee", IndexId::kV2, HessianMode::kExact));
LAW_STEP_BENCHMARK(lee_V3, Law("lee", IndexId::kV3));
LAW_STEP_BENCHMARK(lee_V3_th0_1, Law("lee", IndexId::kV3, HessianMode::kPaper, 0.1));
LAW_STEP_BENCHMARK(lee_V4_exact, Law("lee", IndexId::kV4, HessianMode::kExact));
LAW_STEP_BENCHMARK(lee_V5, Law("lee", IndexId::kV5));
LAW_STEP_BENCHMARK(lee_V6_exact, Law("lee", IndexId::kV6, HessianMode::kExact));
LAW_STEP_BENCHMARK(lee_V7, Law("lee", IndexId::kV7));

// The default §4.2 experiment's analytic cases, 40 s at Δt = 0.001 each, compute only.
void BM_TorqueGenerationExperiment(benchmark::State& state) {
  const std::vector<LawOptions> cases = {Law("pinv"),
                                         Law("lee", IndexId::kV1),
                                         Law("lee", IndexId::kV2),
                                         Law("lee", IndexId::kV3),
                                         Law("lee", IndexId::kV2, HessianMode::kPaper, 0.1),
                                         Law("lee", IndexId::kV3, HessianMode::kPaper, 0.1),
                                         Law("lee", IndexId::kV4),
                                         Law("lee", IndexId::kV5),
                                         Law("lee", IndexId::kV6),
                                         Law("lee", IndexId::kV7),
                                         Law("lee", IndexId::kV1, HessianMode::kExact),
                                         Law("lee", IndexId::kV2, HessianMode::kExact),
                                         Law("lee", IndexId::kV4, HessianMode::kExact),
                                         Law("lee", IndexId::kV6, HessianMode::kExact),
                                         [] {
                                           LawOptions o = Law("lee", IndexId::kV3);
                                           o.b_eigenvalue_floor = true;
                                           return o;
                                         }(),
                                         Law("sr"),
                                         Law("gsr"),
                                         Law("sda"),
                                         Law("lg")};
  const ArrayModel<4> model(MakePyramid(4, kDefaultSkew));
  TorqueRunOptions ro;
  ro.record = false;
  for (auto _ : state) {
    for (const auto& o : cases) {
      auto law = MakeSteeringLaw<4>(o);
      auto r =
          RunTorqueGeneration<4>(*law, model, Eigen::Vector4d::Zero(), TorqueProfile::Paper(), ro);
      benchmark::DoNotOptimize(r.stats.max_torque_error);
    }
  }
}
BENCHMARK(BM_TorqueGenerationExperiment)->Unit(benchmark::kMillisecond)->Iterations(1);

// One Monte Carlo run per iteration, drawn as experiments/monte_carlo.toml draws them (two
// sinusoids per axis, a start of condition number at most 10, the feasibility filter; run 0 of
// seed 20141201), 2 s at dt = 0.001 without recording; items = simulated steps, so items_per_second
// is one core's Monte Carlo throughput for this law. Arg: 1 = [torque] recurrence (the committed
// file), 0 = a libm sin per term and step.
// Run `run` of seed 20141201 as experiments/monte_carlo.toml draws it, 2 s long.
MonteCarloDraw BenchmarkDraw(const Array& array, long run) {
  const ArrayModel<kDynamic> draw_model(array);
  MonteCarloDrawOptions d;
  d.max_start_condition = 10;
  d.amplitude = {0.2, 0.6};
  d.frequency = {1.0, 3.0};
  d.duration = 2.0;
  const mc::EnvelopeTable table(array);
  return DrawMonteCarloRun(d, 20141201, draw_model, &table, run);
}

void BM_MonteCarloRun(benchmark::State& state, LawOptions o) {
  const Array array = MakePyramid(4, kDefaultSkew);
  const MonteCarloDraw draw = BenchmarkDraw(array, 0);
  const ArrayModel<4> model(array);
  const Eigen::Vector4d gamma0 = draw.start.gamma0;
  TorqueRunOptions ro;
  ro.duration = 2.0;
  ro.record = false;
  ro.torque_recurrence = state.range(0) != 0;
  const auto law = MakeSteeringLaw<4>(o);
  for (auto _ : state) {
    auto r = RunTorqueGeneration<4>(*law, model, gamma0, draw.torque, ro);
    benchmark::DoNotOptimize(r.stats.max_torque_error);
  }
  state.SetItemsProcessed(state.iterations() * 2000);
}
#define MONTE_CARLO_BENCHMARK(name, law) \
  BENCHMARK_CAPTURE(BM_MonteCarloRun, name, law)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)
MONTE_CARLO_BENCHMARK(pinv, Law("pinv"));
MONTE_CARLO_BENCHMARK(lee_V1, Law("lee", IndexId::kV1));
MONTE_CARLO_BENCHMARK(lee_V2, Law("lee", IndexId::kV2));
MONTE_CARLO_BENCHMARK(lee_V3, Law("lee", IndexId::kV3));
MONTE_CARLO_BENCHMARK(lee_V2_th0_1, Law("lee", IndexId::kV2, HessianMode::kPaper, 0.1));
MONTE_CARLO_BENCHMARK(lee_V3_th0_1, Law("lee", IndexId::kV3, HessianMode::kPaper, 0.1));
MONTE_CARLO_BENCHMARK(lee_V5, Law("lee", IndexId::kV5));
MONTE_CARLO_BENCHMARK(sr, Law("sr"));
MONTE_CARLO_BENCHMARK(sda, Law("sda"));
MONTE_CARLO_BENCHMARK(lg, Law("lg"));

// Four Monte Carlo runs (runs 0–3 of seed 20141201, drawn as above, 2 s each) with the Monte
// Carlo's own options (recurrence on, no reported index): Arg 0 one after another through the
// scalar loop, Arg 1 batched, one run per lane (RunTorqueGenerationBatch4; the same bits).
// items = simulated steps.
void BM_MonteCarloBatch(benchmark::State& state, LawOptions o) {
  const Array array = MakePyramid(4, kDefaultSkew);
  std::vector<MonteCarloDraw> draws;
  VecN<4> gamma0[4];
  const TorqueProfile* torque[4];
  for (int j = 0; j < 4; ++j) draws.push_back(BenchmarkDraw(array, j));
  for (int j = 0; j < 4; ++j) gamma0[j] = draws[j].start.gamma0, torque[j] = &draws[j].torque;
  const ArrayModel<4> model(array);
  TorqueRunOptions ro;
  ro.duration = 2.0;
  ro.record = false;
  ro.report_index = false;
  ro.torque_recurrence = true;
  const auto law = MakeSteeringLaw<4>(o);
  TorqueRunStats stats[4];
  for (auto _ : state) {
    if (state.range(0) == 0) {
      for (int j = 0; j < 4; ++j)
        stats[j] = RunTorqueGeneration<4>(*law, model, gamma0[j], *torque[j], ro).stats;
    } else if (!RunTorqueGenerationBatch4(o, model, gamma0, torque, ro, stats)) {
      state.SkipWithError("the batch refused these runs");
      break;
    }
    benchmark::DoNotOptimize(stats[3].max_torque_error);
  }
  state.SetItemsProcessed(state.iterations() * 4 * 2000);
}
#define MONTE_CARLO_BATCH_BENCHMARK(name, law) \
  BENCHMARK_CAPTURE(BM_MonteCarloBatch, name, law)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)
MONTE_CARLO_BATCH_BENCHMARK(pinv, Law("pinv"));
MONTE_CARLO_BATCH_BENCHMARK(sr, Law("sr"));
MONTE_CARLO_BATCH_BENCHMARK(sda, Law("sda"));
MONTE_CARLO_BATCH_BENCHMARK(lg, Law("lg"));
MONTE_CARLO_BATCH_BENCHMARK(lee_V1, Law("lee", IndexId::kV1));
MONTE_CARLO_BATCH_BENCHMARK(lee_V2, Law("lee", IndexId::kV2));
MONTE_CARLO_BATCH_BENCHMARK(lee_V2_th0_1, Law("lee", IndexId::kV2, HessianMode::kPaper, 0.1));
MONTE_CARLO_BATCH_BENCHMARK(lee_V3, Law("lee", IndexId::kV3));
MONTE_CARLO_BATCH_BENCHMARK(lee_V3_th0_1, Law("lee", IndexId::kV3, HessianMode::kPaper, 0.1));
MONTE_CARLO_BATCH_BENCHMARK(lee_V5, Law("lee", IndexId::kV5));
MONTE_CARLO_BATCH_BENCHMARK(lee_V4, Law("lee", IndexId::kV4));
MONTE_CARLO_BATCH_BENCHMARK(lee_V6, Law("lee", IndexId::kV6));

}  // namespace

BENCHMARK_MAIN();
