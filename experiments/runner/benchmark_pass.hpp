// A short Google Benchmark pass run inside `cmglab reproduce`, feeding EVALUATION.md: index
// evaluation (value / gradient / Hessian) per index and mode, and one step of every steering law
// and solver back-end, on the 4-CMG pyramid. Times are CPU-time medians of a few repetitions on
// the machine that runs it (noisy: treat as indicative).
#pragma once

#include <map>
#include <string>

namespace cmglab {

struct BenchmarkPass {
  std::string cpu;  // model name from /proc/cpuinfo, and the core count
  // Median CPU ns per iteration, by name: "index/V3/exact/hessian", "law/lee-V3", ...
  std::map<std::string, double> ns;
  double Get(const std::string& name) const {
    auto it = ns.find(name);
    return it == ns.end() ? -1.0 : it->second;
  }
};

// quick: shorter minimum time per benchmark (smoke tests).
BenchmarkPass RunBenchmarkPass(bool quick);

}  // namespace cmglab
