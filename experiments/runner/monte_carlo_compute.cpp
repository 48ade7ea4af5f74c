// The runs of the "monte_carlo" experiment (monte_carlo_internal.hpp): every (run, case) pair on
// a pool of threads, each result into its own slot of the table, so the table does not depend on
// the thread count; with [monte_carlo] batch = 4 the cases that have a batched kernel run four runs
// per item (cmglab/sim/torque_batch.hpp: the same bits as one by one).
#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "cmglab/indices/index.hpp"
#include "cmglab/sim/scenario.hpp"
#include "cmglab/sim/torque_batch.hpp"
#include "monte_carlo_internal.hpp"
#include "output.hpp"

namespace cmglab::mc::internal {

namespace {

RunRecord Record(const Settings& s, const TorqueRunStats& st) {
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

RunRecord RunOne(const Settings& s, const LawOptions& o, const RunStart& start,
                 const TorqueProfile& torque) {
  const ScenarioResult res = RunScenario(TorqueScenario(s.array, start.gamma0, torque, o, s.sim));
  return Record(s, std::get<TorqueRunResult>(res.detail).stats);
}

// Whether case c runs four runs at a time (Settings::batch, cmglab/sim/torque_batch.hpp).
bool Batched(const Settings& s, size_t c) {
  return s.batch == kTorqueBatchLanes && s.array.size() == 4 &&
         HasTorqueBatchKernel(s.cases[c].second, s.sim);
}

// Runs runs[0…3] of case c in one batched loop, each checked as RunScenario checks it; the scalar
// loop if the batch refuses them (the same records either way).
void RunFour(const Settings& s, size_t c, const long* runs,
             const std::vector<TorqueProfile>& torque, Table* t) {
  const LawOptions& o = s.cases[c].second;
  VecN<4> gamma0[kTorqueBatchLanes];
  const TorqueProfile* u[kTorqueBatchLanes];
  for (int j = 0; j < kTorqueBatchLanes; ++j) {
    const RunStart& start = t->starts[runs[j]];
    const std::string e =
        ValidateScenario(TorqueScenario(s.array, start.gamma0, torque[runs[j]], o, s.sim));
    if (!e.empty()) throw std::invalid_argument(e);
    gamma0[j] = start.gamma0;
    u[j] = &torque[runs[j]];
  }
  TorqueRunStats stats[kTorqueBatchLanes];
  const ArrayModel<4> model(s.array);
  if (RunTorqueGenerationBatch4(o, model, gamma0, u, s.sim, stats)) {
    for (int j = 0; j < kTorqueBatchLanes; ++j) t->At(c, runs[j]) = Record(s, stats[j]);
    return;
  }
  for (int j = 0; j < kTorqueBatchLanes; ++j)
    t->At(c, runs[j]) = RunOne(s, o, t->starts[runs[j]], torque[runs[j]]);
}

// One unit of work: `count` consecutive runs of `mine` from `first`, of case c (count is 4 for a
// batched case's full group, else 1).
struct Item {
  size_t c, first;
  int count;
};

std::vector<Item> Items(const Settings& s, size_t runs) {
  std::vector<Item> items;
  const size_t lanes = kTorqueBatchLanes;
  for (size_t g = 0; g < runs; g += lanes) {
    const size_t n = std::min(lanes, runs - g);
    for (size_t c = 0; c < s.cases.size(); ++c) {
      if (n == lanes && Batched(s, c)) {
        items.push_back({c, g, kTorqueBatchLanes});
      } else {
        for (size_t k = 0; k < n; ++k) items.push_back({c, g + k, 1});
      }
    }
  }
  return items;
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
  const std::vector<Item> items = Items(s, mine.size());
  const size_t pairs = mine.size() * s.cases.size();
  std::atomic<size_t> next{0}, done{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  size_t error_item = items.size();
  std::exception_ptr error;
  auto work = [&]() {
    while (!stop) {
      const size_t i = next.fetch_add(1);
      if (i >= items.size()) return;
      const Item& item = items[i];
      try {
        if (item.count == kTorqueBatchLanes) {
          RunFour(s, item.c, &mine[item.first], torque, &t);
        } else {
          const long r = mine[item.first];
          t.At(item.c, r) = RunOne(s, s.cases[item.c].second, t.starts[r], torque[r]);
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (i < error_item) error_item = i, error = std::current_exception();
        stop = true;
        return;
      }
      const size_t d = done += item.count;
      if (d * 10 / pairs != (d - item.count) * 10 / pairs) {
        std::lock_guard<std::mutex> lock(mutex);
        Log(ctx, "monte_carlo: " + std::to_string(d) + "/" + std::to_string(pairs) +
                     " (run, case) pairs done");
      }
    }
  };
  threads = static_cast<int>(std::clamp<size_t>(threads, 1, std::max<size_t>(items.size(), 1)));
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
  return t;
}

}  // namespace cmglab::mc::internal
