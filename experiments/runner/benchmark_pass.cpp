#include "benchmark_pass.hpp"

#include <benchmark/benchmark.h>

#include <fstream>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include "case_name.hpp"
#include "cmglab/indices/index.hpp"
#include "cmglab/steering/law.hpp"

namespace cmglab {

namespace {

class Collector : public benchmark::BenchmarkReporter {
 public:
  explicit Collector(BenchmarkPass* out) : out_(out) {}
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      out_->ns[r.run_name.function_name] = r.GetAdjustedCPUTime();
    }
  }

 private:
  BenchmarkPass* out_;
};

std::string CpuName() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto p = line.find(':');
      if (p != std::string::npos) return line.substr(p + 2);
    }
  }
  return "unknown CPU";
}

struct PassInputs {
  ArrayModel<4> model{MakePyramid(4, kDefaultSkew)};
  std::vector<Eigen::Vector4d> gammas;
  std::vector<Eigen::Vector3d> torques;
  PassInputs() {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> a(-3.14159, 3.14159), u(-1, 1);
    for (int i = 0; i < 64; ++i) {
      gammas.emplace_back(a(rng), a(rng), a(rng), a(rng));
      torques.emplace_back(u(rng), u(rng), u(rng));
    }
  }
};

}  // namespace

BenchmarkPass RunBenchmarkPass(bool quick) {
  BenchmarkPass pass;
  pass.cpu = CpuName() + " (" + std::to_string(std::thread::hardware_concurrency()) + " cores)";
  static bool initialised = false;
  if (!initialised) {
    std::vector<std::string> args = {"cmglab", "--benchmark_repetitions=3",
                                     "--benchmark_report_aggregates_only=true"};
    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    int argc = static_cast<int>(argv.size());
    benchmark::Initialize(&argc, argv.data());
    initialised = true;
  }
  const double min_time = quick ? 0.005 : 0.05;
  auto inputs = std::make_shared<PassInputs>();
  for (const IndexInfo& info : AllIndices()) {
    for (HessianMode mode : {HessianMode::kExact, HessianMode::kPaper}) {
      for (Order order : {Order::kValue, Order::kGradient, Order::kHessian}) {
        const char* what = order == Order::kValue      ? "value"
                           : order == Order::kGradient ? "gradient"
                                                       : "hessian";
        const std::string name =
            std::string("index/") + info.name + "/" + ToString(mode) + "/" + what;
        benchmark::RegisterBenchmark(name.c_str(), [inputs, id = info.id, mode,
                                                    order](benchmark::State& st) {
          IndexWorkspace<4> ws;
          IndexResult<4> r;
          size_t i = 0;
          for (auto _ : st) {
            EvaluateIndex<4>(id, {mode, 0.0}, inputs->model, inputs->gammas[i++ & 63], order, &ws,
                             &r);
            benchmark::DoNotOptimize(r.value);
          }
        })->MinTime(min_time);
      }
    }
  }
  // Every registered law but one with a back-end of its own (mpc); a law that steers with an index
  // once per index (and mode, where the paper's approximation differs), and every compiled
  // back-end on V1 and V3.
  std::vector<std::string> cases;
  for (const std::string& law : SteeringLawNames()) {
    if (const SteeringLawDefinition* d = FindSteeringLaw(law); !d->uses_index_derivatives) {
      if (!d->takes_backend) cases.push_back(law);
      continue;
    }
    for (const IndexInfo& info : AllIndices()) {
      cases.push_back(law + "-" + info.name);
      cases.push_back(law + "-" + info.name + "-exact");
    }
  }
  for (const auto& b : SteeringBackendNames()) {
    if (b == "analytic") continue;
    for (const char* idx : {"V1", "V3"}) cases.push_back(std::string("lee-") + idx + "-" + b);
  }
  for (const auto& c : cases) {
    const LawOptions o = ParseCaseName(c, LawOptions{});
    const std::string name = "law/" + c;
    benchmark::RegisterBenchmark(name.c_str(), [inputs, o](benchmark::State& st) {
      auto law = MakeSteeringLaw<4>(o);
      SteerWorkspace<4> ws;
      ws.diagnostics = false;
      SteerResult<4> r;
      size_t i = 0;
      // Consecutive configurations along a smooth path, so that solver warm starts are realistic.
      Eigen::Vector4d g = inputs->gammas[0];
      for (auto _ : st) {
        law->Compute(inputs->model, g, inputs->torques[i & 63], 0.001 * i, &ws, &r);
        g += 0.001 * r.rates;
        if (!g.allFinite() || g.norm() > 1e3) g = inputs->gammas[i & 63];
        benchmark::DoNotOptimize(r.rates.data());
        ++i;
      }
    })->MinTime(min_time);
  }
  Collector collector(&pass);
  benchmark::RunSpecifiedBenchmarks(&collector);
  benchmark::ClearRegisteredBenchmarks();
  return pass;
}

}  // namespace cmglab
