#include "cmglab/sim/torque_simulation.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "cmglab/singularity/classify.hpp"

namespace cmglab {

namespace {
// One excursion of the condition number above the encounter threshold: its worst state is
// classified once when it ends (docs/singularity.md#encounters).
template <int N>
struct EncounterTracker {
  bool inside = false;
  double peak = 0;
  VecN<N> peak_gamma;
  void Step(const ArrayModel<N>& model, const VecN<N>& gamma, double cond, double threshold,
            TorqueRunStats* s) {
    if (!(threshold > 0)) return;
    if (cond > threshold) {
      if (!inside || cond > peak) peak = cond, peak_gamma = gamma;
      inside = true;
    } else if (inside) {
      Close(model, s);
    }
  }
  void Close(const ArrayModel<N>& model, TorqueRunStats* s) {
    if (!inside) return;
    inside = false;
    SingularityOptions opt;
    opt.near_singular_condition = 1.0;  // the law's κ already exceeded the threshold
    const SingularityInfo<N> info = ClassifySingularity<N>(model, peak_gamma, opt);
    ++s->encounters;
    s->elliptic_encounters += info.type == SingularityType::kElliptic;
    s->hyperbolic_encounters += info.type == SingularityType::kHyperbolic;
    s->degenerate_encounters += info.type == SingularityType::kDegenerate;
  }
};

// The law's diagnostics of one step into the step counts.
inline void CountDiagnostics(const SteerDiagnostics& d, TorqueRunStats* s) {
  s->b_indefinite_steps += d.b_indefinite;
  s->b_modified_steps += d.b_modified;
  s->fallback_steps += d.fallback || d.solver.fallback;
  s->solver_steps += d.solver_used;
  s->solver_fallback_steps += d.solver.fallback;
  s->solves.Add(d.solver_used, d.solver);
  s->solver_time_us += d.solver.time_us;
  if (d.solver_used && std::isfinite(d.solver.analytic_deviation))
    s->max_solver_deviation = std::max(s->max_solver_deviation, d.solver.analytic_deviation);
  s->limited_steps += d.epsilon < 1.0;
  s->rate_limited_steps += d.rate_limited;
  s->singular_steps += d.singular;
}

// Step k into the per-step series, and into the sample row it belongs to (a new row every
// `stride` steps, k = 0 always one; the other steps raise the row's peaks).
template <int N>
inline void Record(long k, double t, const VecN<N>& gamma, const SteerResult<N>& r, const Vec3& uc,
                   double err, double cond, int stride, TorqueRunResult* res) {
  res->torque_error.push_back(err);
  res->condition_number.push_back(cond);
  res->index_value.push_back(r.index_value);
  if (k % stride == 0) {
    res->samples.push_back({t, gamma, r.rates, uc, err, cond, r.index_value, err, cond});
  } else {
    TorqueSample& row = res->samples.back();
    row.peak_torque_error = std::max(row.peak_torque_error, err);
    if (!(cond <= row.peak_condition_number)) row.peak_condition_number = cond;  // +inf kept
  }
}
// The loop of both overloads: command(k, t) gives u^c(t_k), `preview` is what a predicting law
// may ask for (SteerWorkspace::command_preview).
template <int N, class Command>
TorqueRunResult RunLoop(const SteeringLaw<N>& law, const ArrayModel<N>& model,
                        const VecN<N>& gamma0, const std::function<Vec3(double)>& preview,
                        Command&& command, const TorqueRunOptions& o) {
  TorqueRunResult res;
  TorqueRunStats& s = res.stats;
  const long steps = std::lround(o.duration / o.dt);
  SteerWorkspace<N> ws;
  ws.report_index = o.report_index;
  ws.command_preview = preview;  // a law that predicts the command may ask for u(t') (mpc)
  SteerResult<N> r;
  VecN<N> gamma = gamma0;
  double sum_sq = 0, sum_cond = 0;
  long finite_cond = 0;
  s.min_sigma3 = std::numeric_limits<double>::infinity();
  s.max_index_value = -std::numeric_limits<double>::infinity();
  if (o.record) {
    res.torque_error.reserve(steps);
    res.condition_number.reserve(steps);
    res.index_value.reserve(steps);
  }
  EncounterTracker<N> encounters;
  bool in_episode = false;
  long favourable = 0;
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) {
    const double t = k * o.dt;
    const Vec3 uc = command(k, t);
    // The kinematics at γ_k are those computed at γ_{k+1} in the step before (for its torque
    // error): the same function of the same angles, so the same bits, computed once.
    if (k == 0)
      law.Compute(model, gamma, uc, t, &ws, &r);
    else
      law.ComputeOnKinematics(uc, t, &ws, &r);
    const VecN<N> gamma_next = gamma + o.dt * r.rates;
    ComputeKinematics(model, gamma_next, &ws.index.kin);  // at γ_{k+1}: the next step's too
    const double err = (ws.index.kin.F * r.rates - uc).norm();
    const double cond = r.condition_number;
    sum_sq += err * err;
    s.max_torque_error = std::max(s.max_torque_error, err);
    if (std::isfinite(cond)) {
      s.max_condition_number = std::max(s.max_condition_number, cond);
      sum_cond += cond;
      ++finite_cond;
    } else {
      ++s.nonfinite_steps;
    }
    if (std::isfinite(r.index_value))
      s.max_index_value = std::max(s.max_index_value, r.index_value);
    s.max_rate_norm = std::max(s.max_rate_norm, r.rates.norm());
    s.min_sigma3 = std::min(s.min_sigma3, ws.index_result.singular_values[2]);
    CountDiagnostics(r.diagnostics, &s);
    const bool excess = err > o.error_threshold;
    s.excess_error_steps += excess;
    s.excess_error_episodes += excess && !in_episode;
    s.excess_error_ill_conditioned_steps += excess && cond > o.ill_conditioned;
    in_episode = excess;
    favourable += cond < o.favourable_condition;
    if (o.record) Record(k, t, gamma, r, uc, err, cond, o.sample_stride, &res);
    encounters.Step(model, gamma, cond, o.encounter_condition, &s);
    gamma = gamma_next;
  }
  encounters.Close(model, &s);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s.steps = steps;
  s.rms_torque_error = steps ? std::sqrt(sum_sq / steps) : 0;
  s.mean_condition_number = finite_cond ? sum_cond / finite_cond : 0;
  s.fraction_favourable = steps ? double(favourable) / steps : 0;
  if (!std::isfinite(s.max_index_value)) s.max_index_value = 0;
  s.final_gamma = gamma;
  return res;
}

}  // namespace

template <int N>
TorqueRunResult RunTorqueGeneration(const SteeringLaw<N>& law, const ArrayModel<N>& model,
                                    const VecN<N>& gamma0,
                                    const std::function<Vec3(double)>& torque,
                                    const TorqueRunOptions& o) {
  return RunLoop<N>(
      law, model, gamma0, torque, [&](long, double t) { return torque(t); }, o);
}

template <int N>
TorqueRunResult RunTorqueGeneration(const SteeringLaw<N>& law, const ArrayModel<N>& model,
                                    const VecN<N>& gamma0, const TorqueProfile& torque,
                                    const TorqueRunOptions& o) {
  if (torque.channels() != 3)
    throw std::invalid_argument("torque generation: the command has " +
                                std::to_string(torque.channels()) + " channels, expected 3");
  const std::function<Vec3(double)> preview = [&torque](double t) { return torque(t); };
  if (!o.torque_recurrence) return RunTorqueGeneration<N>(law, model, gamma0, preview, o);
  TorqueProfile::Sequence sequence(torque, o.dt);
  return RunLoop<N>(
      law, model, gamma0, preview,
      [&](long k, double) {
        Vec3 u;
        sequence.Evaluate(k, u.data());
        return u;
      },
      o);
}

template TorqueRunResult RunTorqueGeneration<4>(const SteeringLaw<4>&, const ArrayModel<4>&,
                                                const VecN<4>&, const TorqueProfile&,
                                                const TorqueRunOptions&);
template TorqueRunResult RunTorqueGeneration<kDynamic>(const SteeringLaw<kDynamic>&,
                                                       const ArrayModel<kDynamic>&,
                                                       const VecN<kDynamic>&, const TorqueProfile&,
                                                       const TorqueRunOptions&);
template TorqueRunResult RunTorqueGeneration<4>(const SteeringLaw<4>&, const ArrayModel<4>&,
                                                const VecN<4>&, const std::function<Vec3(double)>&,
                                                const TorqueRunOptions&);
template TorqueRunResult RunTorqueGeneration<kDynamic>(const SteeringLaw<kDynamic>&,
                                                       const ArrayModel<kDynamic>&,
                                                       const VecN<kDynamic>&,
                                                       const std::function<Vec3(double)>&,
                                                       const TorqueRunOptions&);

}  // namespace cmglab
