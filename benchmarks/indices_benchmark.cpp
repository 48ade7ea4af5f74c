// Cost of every registered singularity index (V1–V7 built in) on the paper's 4-CMG pyramid.
//
// Names: BM_Index/<index>/<mode>/<what>/<path>
//   what  value | gradient (value + gradient) | hessian (value + gradient + Hessian)
//         gradient_cd: value + central-difference gradient from 2N value calls
//         hessian_cd:  value + analytic gradient + central-difference Hessian from 2N gradient
//         calls
//   path  fixed (ArrayModel<4>) | dynamic (ArrayModel<kDynamic> with N = 4)
// Every iteration evaluates the next configuration of a ring of random gimbal angles, so the
// timings average over configurations rather than repeating one (branch predictors, caches).
//
//   indices_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "cmglab/array.hpp"
#include "cmglab/indices/index.hpp"
#include "cmglab/kinematics.hpp"

namespace {

using cmglab::HessianMode;
using cmglab::IndexId;
using cmglab::Order;

// Shared state of every benchmark: the model, a workspace, a result and a ring of configurations.
template <int N>
struct IndexFixture {
  static constexpr int kRing = 256;  // power of two
  cmglab::ArrayModel<N> model{cmglab::MakePyramid(4, cmglab::kDefaultSkew)};
  cmglab::IndexWorkspace<N> ws;
  cmglab::IndexResult<N> result;
  std::vector<cmglab::VecN<N>> ring;
  std::size_t next = 0;

  IndexFixture() {
    std::mt19937_64 rng(20140101);
    std::uniform_real_distribution<double> u(-std::numbers::pi, std::numbers::pi);
    for (int k = 0; k < kRing; ++k) {
      cmglab::VecN<N> g(4);
      for (int i = 0; i < 4; ++i) g[i] = u(rng);
      ring.push_back(g);
    }
  }
  const cmglab::VecN<N>& Next() { return ring[next++ & (kRing - 1)]; }
};

template <int N>
void BM_Analytic(benchmark::State& state, IndexId id, HessianMode mode, Order order) {
  IndexFixture<N> fx;
  const cmglab::IndexOptions opt{mode, 0.0};
  for (auto _ : state) {
    cmglab::EvaluateIndex<N>(id, opt, fx.model, fx.Next(), order, &fx.ws, &fx.result);
    benchmark::DoNotOptimize(fx.result);
    benchmark::ClobberMemory();
  }
}

// Central differences, step 1e-6, in each of the 4 angles of what EvaluateIndex gives at kOrder:
//   kValue     the value plus a central-difference gradient from 2N value calls;
//   kGradient  value and analytic gradient plus a central-difference Hessian from 2N gradient
//              calls.
template <int N, Order kOrder>
void BM_CentralDifferences(benchmark::State& state, IndexId id, HessianMode mode) {
  constexpr bool kGradientCD = kOrder == Order::kValue;
  IndexFixture<N> fx;
  const cmglab::IndexOptions opt{mode, 0.0};
  const double h = 1e-6;
  // The differences (gradient or Hessian) and the output at x + h e_i (value or gradient).
  std::conditional_t<kGradientCD, cmglab::VecN<N>, cmglab::MatN<N>> d;
  std::conditional_t<kGradientCD, double, cmglab::VecN<N>> plus{};
  if constexpr (kGradientCD) {
    d.resize(4);
  } else {
    d.resize(4, 4);
    plus.resize(4);
  }
  auto output = [&]() -> const auto& {
    if constexpr (kGradientCD) {
      return fx.result.value;
    } else {
      return fx.result.gradient;
    }
  };
  for (auto _ : state) {
    cmglab::VecN<N> x = fx.Next();
    cmglab::EvaluateIndex<N>(id, opt, fx.model, x, kOrder, &fx.ws, &fx.result);
    benchmark::DoNotOptimize(output());
    for (int i = 0; i < 4; ++i) {
      const double xi = x[i];
      x[i] = xi + h;
      cmglab::EvaluateIndex<N>(id, opt, fx.model, x, kOrder, &fx.ws, &fx.result);
      plus = output();
      x[i] = xi - h;
      cmglab::EvaluateIndex<N>(id, opt, fx.model, x, kOrder, &fx.ws, &fx.result);
      if constexpr (kGradientCD) {
        d[i] = (plus - output()) / (2 * h);
      } else {
        d.col(i) = (plus - output()) / (2 * h);
      }
      x[i] = xi;
    }
    benchmark::DoNotOptimize(d);
    benchmark::ClobberMemory();
  }
}

std::string Name(IndexId id, HessianMode mode, const std::string& what, const char* path) {
  return "BM_Index/" + cmglab::ToString(id) + "/" + cmglab::ToString(mode) + "/" + what + "/" +
         path;
}

const char* OrderName(Order o) {
  return o == Order::kValue ? "value" : o == Order::kGradient ? "gradient" : "hessian";
}

void RegisterAll() {
  const Order orders[] = {Order::kValue, Order::kGradient, Order::kHessian};
  for (const cmglab::IndexInfo& info : cmglab::AllIndices()) {  // every registered index
    const IndexId id = info.id;
    for (HessianMode mode : {HessianMode::kExact, HessianMode::kPaper}) {
      for (Order order : orders) {
        benchmark::RegisterBenchmark(Name(id, mode, OrderName(order), "fixed").c_str(),
                                     BM_Analytic<4>, id, mode, order);
      }
    }
    // Central differences (mode-independent for the gradient; the exact gradient for the Hessian).
    benchmark::RegisterBenchmark(Name(id, HessianMode::kExact, "gradient_cd", "fixed").c_str(),
                                 (BM_CentralDifferences<4, Order::kValue>), id,
                                 HessianMode::kExact);
    benchmark::RegisterBenchmark(Name(id, HessianMode::kExact, "hessian_cd", "fixed").c_str(),
                                 (BM_CentralDifferences<4, Order::kGradient>), id,
                                 HessianMode::kExact);
  }
  // The general path with N = 4, to compare with the fixed-size one.
  for (IndexId id : {IndexId::kV3, IndexId::kV1}) {
    for (Order order : orders) {
      benchmark::RegisterBenchmark(
          Name(id, HessianMode::kExact, OrderName(order), "dynamic").c_str(),
          BM_Analytic<cmglab::kDynamic>, id, HessianMode::kExact, order);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  RegisterAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
