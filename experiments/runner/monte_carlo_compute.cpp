// The runs of the "monte_carlo" experiment (monte_carlo_internal.hpp): every (run, case) pair on
// a pool of threads, each result into its own slot of the table, so the table does not depend on
// the thread count.
#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "cmglab/indices/index.hpp"
#include "cmglab/sim/scenario.hpp"
#include "monte_carlo_internal.hpp"
#include "output.hpp"

namespace cmglab::mc::internal {

namespace {

RunRecord RunOne(const Settings& s, const LawOptions& o, const RunStart& start,
                 const TorqueProfile& torque) {
  const ScenarioResult res = RunScenario(TorqueScenario(s.array, start.gamma0, torque, o, s.sim));
  const TorqueRunStats& st = std::get<TorqueRunResult>(res.detail).stats;
  RunRecord r;
  r.max_torque_error = st.max_torque_error;
  r.rms_torque_error = st.rms_torque_error;
  r.min_sigma3 = st.min_sigma3;
  r.max_rate_norm = st.max_rate_norm;
  r.max_condition_number = st.max_condition_number;
  r.condition_exceeded = st.max_condition_number > s.condition_threshold || st.nonfinite_steps > 0;
  r.fallback_steps = st.fallback_steps;
  r.b_indefinite_steps = st.b_indefinite_steps;
  r.infinite_steps = st.nonfinite_steps;
  return r;
}

}  // namespace

Table Compute(const Settings& s, const std::vector<long>& mine, int threads,
              const ExperimentContext& ctx) {
  Table t = EmptyTable(s);
  const ArrayModel<kDynamic> model(s.array);
  std::vector<TorqueProfile> torque(s.runs);
  std::optional<mc::EnvelopeTable> table;
  if (s.feasible_fraction > 0) table.emplace(s.array);
  const MonteCarloDrawOptions draws = DrawOptions(s);
  for (long r : mine) {
    MonteCarloDraw d = DrawMonteCarloRun(draws, s.seed, model, table ? &*table : nullptr, r);
    t.starts[r] = std::move(d.start);
    torque[r] = std::move(d.torque);
  }
  const size_t cases = s.cases.size(), items = mine.size() * cases;
  std::atomic<size_t> next{0}, done{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  size_t error_item = items;
  std::exception_ptr error;
  auto work = [&]() {
    while (!stop) {
      const size_t i = next.fetch_add(1);
      if (i >= items) return;
      const long r = mine[i / cases];
      const size_t c = i % cases;
      try {
        t.At(c, r) = RunOne(s, s.cases[c].second, t.starts[r], torque[r]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (i < error_item) error_item = i, error = std::current_exception();
        stop = true;
        return;
      }
      const size_t d = ++done;
      if (d * 10 / items != (d - 1) * 10 / items) {
        std::lock_guard<std::mutex> lock(mutex);
        Log(ctx, "monte_carlo: " + std::to_string(d) + "/" + std::to_string(items) +
                     " (run, case) pairs done");
      }
    }
  };
  threads = static_cast<int>(std::clamp<size_t>(threads, 1, std::max<size_t>(items, 1)));
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  return t;
}

}  // namespace cmglab::mc::internal
