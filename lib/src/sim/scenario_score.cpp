// The scorecard of a scenario run (cmglab/sim/scenario_score.hpp).
#include "cmglab/sim/scenario_score.hpp"

#include <algorithm>
#include <cmath>

#include "cmglab/kinematics.hpp"
#include "cmglab/singularity/classify.hpp"
#include "cmglab/singularity/surfaces.hpp"

namespace cmglab {

namespace {

// The commands of the rows (3 per row) of the kinematics plant, whose command is a fixed function
// of time; empty for the others. The attitude plant's command is feedback: a law that cannot
// deliver it (stuck, or at its rate limit) is asked for more, and the integral of those commands
// runs past the envelope without any momentum the law could have reached.
std::vector<double> RowCommands(const ScenarioResult& run) {
  std::vector<double> u;
  if (const auto* k = std::get_if<TorqueRunResult>(&run.detail)) {
    u.reserve(3 * k->samples.size());
    for (const TorqueSample& s : k->samples) u.insert(u.end(), s.uc.data(), s.uc.data() + 3);
  }
  return u;
}

// A radius inside which no direction's envelope radius lies: for unit w, the support
// h(w) = Σ|g_i × w| ≥ (Σ|g_i × w|²)^½ = (N − wᵀGGᵀw)^½ ≥ (N − λ_max(GGᵀ))^½, and
// r(d) = min_{wᵀd = 1} h(w) ≥ min_{|w| = 1} h(w). λ_max is bounded by GGᵀ's largest absolute row
// sum (Gershgorin).
double EnvelopeInnerBound(const Array& array) {
  const Mat3 GGt = array.g() * array.g().transpose();
  const double lambda_max = GGt.cwiseAbs().rowwise().sum().maxCoeff();
  return std::sqrt(std::max(0.0, array.size() - lambda_max));
}

// CommandedMomentumRatio, except that rows with |H_c| < skip_below read 0 (their envelope radius
// is not computed).
std::vector<double> Ratios(const Array& array, const ScenarioResult& run, double dt_default,
                           double skip_below) {
  const ScenarioSeries& tr = run.series;
  const std::vector<double> u = RowCommands(run);
  const size_t rows = tr.size();
  if (rows == 0 || u.size() != 3 * rows || tr.gamma.size() != rows * tr.n || tr.n != array.size())
    return {};
  const double dt = rows > 1 ? tr.t[1] - tr.t[0] : dt_default;
  Kinematics<kDynamic> kin;  // H(γ_0), the momentum of the first row's angles (eq. 3)
  ComputeKinematics(ArrayModel<kDynamic>(array),
                    Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(tr.gamma.data(), tr.n)),
                    &kin);
  Vec3 H = TotalMomentum(kin);
  std::vector<double> ratio(rows, 0.0);
  Vec3 last_direction = Vec3::Zero();
  double last_radius = 0;
  for (size_t k = 0; k < rows; ++k) {
    H += dt * Eigen::Map<const Vec3>(&u[3 * k]);
    const double norm = H.norm();
    if (!(norm > 0) || !std::isfinite(norm) || norm < skip_below) continue;
    const Vec3 d = H / norm;
    if ((d - last_direction).norm() > 1e-12) {
      last_radius = EnvelopeRadius(array, d).radius;
      last_direction = d;
    }
    ratio[k] = norm / last_radius;
  }
  return ratio;
}

// Row flags of the commanded momentum's ratio to the envelope (CommandedMomentumRatio).
struct EnvelopeRows {
  bool known = false;
  std::vector<char> saturated;  // ratio ≥ 1 − 1e-12
  size_t near = 0;              // first row with ratio ≥ envelope_fraction (rows: never)
  size_t first_saturated = 0;   // first saturated row (rows: never)
};

EnvelopeRows ClassifyRows(const Array& array, const ScenarioResult& run, double dt,
                          double fraction) {
  EnvelopeRows e;
  // Below fraction × the inner bound a row is certainly below both thresholds.
  const std::vector<double> ratio = Ratios(array, run, dt, fraction * EnvelopeInnerBound(array));
  const size_t rows = run.series.size();
  e.near = e.first_saturated = rows;
  if (ratio.size() != rows || rows == 0) return e;
  e.known = true;
  e.saturated.resize(rows);
  for (size_t k = 0; k < rows; ++k) {
    e.saturated[k] = ratio[k] >= 1 - 1e-12;
    if (e.near == rows && ratio[k] >= fraction) e.near = k;
    if (e.first_saturated == rows && e.saturated[k]) e.first_saturated = k;
  }
  return e;
}

}  // namespace

std::vector<double> CommandedMomentumRatio(const Array& array, const ScenarioResult& run,
                                           double dt) {
  return Ratios(array, run, dt, 0.0);
}

std::string NearestSingularType(const Array& array, const Eigen::VectorXd& gamma) {
  SingularityOptions o;
  // Classify the nearest singular state whatever the condition number: the caller has already
  // decided that γ is a singular encounter (σ3 below the scoring threshold).
  o.near_singular_condition = 1.0;
  const SingularityType t = ClassifySingularity(array, gamma, o).type;
  return t == SingularityType::kNonsingular ? "" : ToString(t);
}

namespace {

// The torque figures of the rows: trapped and lost time (inside the envelope), saturated time,
// and the "inside" figures before the commanded momentum nears the envelope.
void ScoreTorque(const ScenarioSeries& tr, const EnvelopeRows& env, double dt,
                 const ScoringOptions& sc, ScenarioScore* r) {
  const size_t rows = tr.size();
  long span = 0, longest = 0, lost = 0, saturated = 0;
  double sum_squares = 0;
  for (size_t k = 0; k < rows; ++k) {
    const bool judged = tr.u_norm[k] > sc.u_floor;
    const bool missed = judged && tr.torque_error[k] > sc.trap_fraction * tr.u_norm[k];
    const bool beyond = env.known && env.saturated[k];
    saturated += missed && beyond;
    lost += missed && !beyond;
    span = missed && !beyond ? span + 1 : 0;
    longest = std::max(longest, span);
    if (env.known && k < env.near) {
      r->max_torque_error_inside = std::max(r->max_torque_error_inside, tr.torque_error[k]);
      r->min_sigma3_inside = k == 0 ? tr.sigma3[k] : std::min(r->min_sigma3_inside, tr.sigma3[k]);
      sum_squares += tr.torque_error[k] * tr.torque_error[k];
    }
  }
  r->trapped_time = longest * dt;
  r->trapped = r->trapped_time > sc.trap_time;
  r->lost_time = lost * dt;
  if (!env.known) return;
  r->saturated_time = saturated * dt;
  r->rms_torque_error_inside = env.near > 0 ? std::sqrt(sum_squares / env.near) : -1;
  if (env.near == 0) r->max_torque_error_inside = r->min_sigma3_inside = -1;
  if (env.near < rows) r->near_envelope_time = tr.t[env.near];
  if (env.first_saturated < rows) r->saturation_onset = tr.t[env.first_saturated];
}

}  // namespace

ScenarioScore ScoreScenario(const Array& array, const ScenarioResult& run, double dt_default,
                            const ScoringOptions& sc) {
  const ScenarioSeries& tr = run.series;
  ScenarioScore r;
  r.horizon = run.summary.horizon;
  r.max_torque_error = run.summary.max_torque_error;
  r.rms_torque_error = run.summary.rms_torque_error;
  r.fallback_steps = run.summary.fallback_steps;
  r.solves = run.summary.solves;
  r.relaxed_solves = run.summary.relaxed_solves;
  r.solve_us_median = run.summary.solve_us_median;
  r.solve_us_max = run.summary.solve_us_max;
  r.iterations_median = run.summary.iterations_median;
  r.iterations_max = run.summary.iterations_max;
  r.final_gamma = run.summary.final_gamma;
  r.seconds = run.summary.seconds;
  const size_t rows = tr.t.size();
  const double dt = rows > 1 ? tr.t[1] - tr.t[0] : dt_default;
  const double fraction = std::clamp(sc.envelope_fraction, 0.0, 1.0);
  ScoreTorque(tr, ClassifyRows(array, run, dt, fraction), dt, sc, &r);
  long limited = 0;
  r.min_sigma3 = rows ? tr.sigma3[0] : 0;
  size_t first = rows, min_at = rows;
  for (size_t k = 0; k < rows; ++k) {
    limited += tr.rate_limited[k];
    r.max_rate = std::max(r.max_rate, tr.max_abs_rate[k]);
    r.min_sigma3 = std::min(r.min_sigma3, tr.sigma3[k]);
    if (first == rows && tr.sigma3[k] < sc.singular_sigma3) first = min_at = k;
    if (first < rows && r.escape_time < 0) {
      if (tr.sigma3[k] >= sc.escape_sigma3)
        r.escape_time = tr.t[k];
      else if (tr.sigma3[k] < tr.sigma3[min_at])
        min_at = k;  // the deepest point of the first encounter is the one classified
    }
  }
  r.rate_limit_hit = limited > 0;
  r.rate_limited_time = limited * dt;
  if (first < rows) {
    r.first_singular_time = tr.t[first];
    const Eigen::Map<const Eigen::VectorXd> g(&tr.gamma[min_at * tr.n], tr.n);
    r.first_singular_type = NearestSingularType(array, g);
  }
  if (const auto* a = std::get_if<AttitudeRunResult>(&run.detail)) {
    r.settling_time = a->stats.settling_time;
    r.peak_attitude_error_deg = a->stats.peak_attitude_error_deg;
    r.final_attitude_error_deg = tr.attitude_error_deg.empty() ? -1 : tr.attitude_error_deg.back();
    r.momentum_drift = a->stats.momentum_drift;
  }
  return r;
}

}  // namespace cmglab
