#include "cmglab/sim/rho_sweep.hpp"

#include <algorithm>
#include <stdexcept>

#include "cmglab/sim/scenario.hpp"

namespace cmglab {

SpacecraftRunResult RunRateControlCase(const RateControlCase& c, const LawOptions& law,
                                       const Eigen::VectorXd& gamma0, bool record) {
  RateLoopPlant plant{c.params, c.external_torque, c.omega0, c.run};
  plant.run.record = record;
  ScenarioResult r = RunScenario(RateLoopScenario(c.array, gamma0, std::move(plant), law));
  return std::get<SpacecraftRunResult>(std::move(r.detail));
}

std::string ToString(RhoSweepCriterion c) {
  return c == RhoSweepCriterion::kMeanCondition ? "mean_condition_number" : "max_condition_number";
}

RhoSweepCriterion RhoSweepCriterionFromString(std::string_view s) {
  if (s == "mean_condition_number") return RhoSweepCriterion::kMeanCondition;
  if (s == "max_condition_number") return RhoSweepCriterion::kMaxCondition;
  throw std::invalid_argument("unknown rho sweep criterion '" + std::string(s) +
                              "' (known: mean_condition_number, max_condition_number)");
}

RhoSweepResult SweepRho(const RateControlCase& c, const LawOptions& law,
                        const std::vector<Eigen::VectorXd>& initial, const RhoSweepOptions& o) {
  if (o.values.empty()) throw std::invalid_argument("rho sweep: no rho value");
  if (initial.empty()) throw std::invalid_argument("rho sweep: no initial state");
  RhoSweepResult res;
  for (double rho : o.values) {
    RhoSweepRow row;
    row.rho = rho;
    LawOptions lo = law;
    lo.rho = rho;
    double sum_mean = 0, max_peak = 0;
    for (const Eigen::VectorXd& g0 : initial) {
      row.per_initial.push_back(RunRateControlCase(c, lo, g0, false).stats);
      const SpacecraftRunStats& st = row.per_initial.back();
      sum_mean += st.mean_condition_number;
      max_peak = std::max(max_peak, st.max_condition_number);
      row.max_rate = std::max(row.max_rate, st.max_rate_norm);
    }
    row.objective =
        o.criterion == RhoSweepCriterion::kMeanCondition ? sum_mean / initial.size() : max_peak;
    row.feasible = row.max_rate <= o.rate_bound;
    res.rows.push_back(row);
  }
  size_t best = 0;
  for (size_t r = 0; r < res.rows.size(); ++r) {
    const RhoSweepRow& x = res.rows[r];
    if (!x.feasible) continue;
    const RhoSweepRow& b = res.rows[best];
    if (!res.any_feasible || x.objective < b.objective ||
        (x.objective == b.objective && x.rho < b.rho))
      best = r;
    res.any_feasible = true;
  }
  if (!res.any_feasible)
    for (size_t r = 0; r < res.rows.size(); ++r)
      if (res.rows[r].max_rate < res.rows[best].max_rate) best = r;
  res.rows[best].chosen = true;
  res.chosen = best;
  return res;
}

}  // namespace cmglab
