// RunScenario for one law (cmglab/sim/scenario.hpp): each plant's Run function, and the
// conversion of its result into the summary and series every plant shares.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cmglab/sim/scenario.hpp"

namespace cmglab {

namespace {

// max_i |γ̇_i| of a row, and whether it reached `limit` (> 0).
void PushRates(const Eigen::Ref<const Eigen::VectorXd>& rates, double limit, ScenarioSeries* s) {
  const double m = rates.cwiseAbs().maxCoeff();
  s->max_abs_rate.push_back(m);
  s->rate_limited.push_back(limit > 0 && m >= limit * (1 - 1e-12));
}

// σ3 of F(γ) at every row: the square root of the smallest eigenvalue of A = F Fᵀ (clamped at 0).
void FillSigma3(const Array& array, ScenarioSeries* s) {
  const ArrayModel<kDynamic> model(array);
  Kinematics<kDynamic> k;
  const size_t rows = s->size();
  s->sigma3.reserve(rows);
  Eigen::SelfAdjointEigenSolver<Mat3> eig;
  Eigen::VectorXd g(s->n);
  for (size_t r = 0; r < rows; ++r) {
    g = Eigen::Map<const Eigen::VectorXd>(&s->gamma[r * s->n], s->n);
    ComputeKinematics(model, g, &k);
    eig.compute(k.A, Eigen::EigenvaluesOnly);
    s->sigma3.push_back(std::sqrt(std::max(0.0, eig.eigenvalues()[0])));
  }
}

// The summary fields every plant's statistics have under the same name; the torque error (max,
// rms) in units of the rotor momentum per second.
// Median (the mean of the two middle values for an even count) and maximum of v; v is reordered.
template <class T>
void MedianAndMax(std::vector<T> v, double* median, double* max) {
  const size_t n = v.size(), mid = n / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  double m = v[mid];
  if (n % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + mid));
  *median = m;
  *max = *std::max_element(v.begin(), v.end());
}

void SummariseSolves(const SolveRecord& r, ScenarioSummary* m) {
  m->solves = static_cast<long>(r.time_us.size());
  m->relaxed_solves = r.relaxed;
  if (r.time_us.empty()) return;
  MedianAndMax(r.time_us, &m->solve_us_median, &m->solve_us_max);
  MedianAndMax(r.iterations, &m->iterations_median, &m->iterations_max);
}

template <class Stats>
void Summarise(const Stats& st, double max_torque_error, double rms_torque_error,
               ScenarioSummary* m) {
  SummariseSolves(st.solves, m);
  m->steps = st.steps;
  m->max_torque_error = max_torque_error;
  m->rms_torque_error = rms_torque_error;
  m->fallback_steps = st.fallback_steps;
  m->final_gamma = st.final_gamma;
  m->seconds = st.seconds;
}

template <int N>
void Convert(const TorqueRunResult& r, double limit, ScenarioResult* out) {
  Summarise(r.stats, r.stats.max_torque_error, r.stats.rms_torque_error, &out->summary);
  ScenarioSeries& s = out->series;
  for (const TorqueSample& x : r.samples) {
    s.t.push_back(x.t);
    s.torque_error.push_back(x.torque_error);
    s.u_norm.push_back(x.uc.norm());
    PushRates(x.rates, limit, &s);
    for (int i = 0; i < s.n; ++i) s.gamma.push_back(x.gamma[i]);
  }
}

template <int N>
void Convert(const SpacecraftRunResult& r, const SpacecraftModel<N>& model, double limit,
             ScenarioResult* out) {
  const SpacecraftSeries& s = r.series;
  const double hw = model.wheel_momentum();
  Summarise(r.stats, r.stats.max_torque_error / hw, r.stats.rms_normalised_torque_error,
            &out->summary);
  out->summary.momentum_drift = r.stats.momentum_drift;
  ScenarioSeries& o = out->series;
  Kinematics<N> k;
  VecN<N> g(o.n), rates(o.n);
  for (size_t row = 0; row < s.size(); ++row) {
    o.t.push_back(s.t[row]);
    const double err = s.torque_error[row] / hw;  // units of I_wh Ω per second
    o.torque_error.push_back(err);
    g = Eigen::Map<const Eigen::VectorXd>(&s.gamma[row * o.n], o.n);
    rates = Eigen::Map<const Eigen::VectorXd>(&s.rates[row * o.n], o.n);
    ComputeKinematics(model.array, g, &k);
    o.u_norm.push_back((k.F * rates).norm() + err);  // |u| ≤ |F γ̇| + err
    PushRates(rates, limit, &o);
    for (int i = 0; i < o.n; ++i) o.gamma.push_back(g[i]);
  }
}

void Convert(const AttitudeRunResult& r, ScenarioResult* out) {
  const AttitudeSeries& s = r.series;
  Summarise(r.stats, r.stats.max_torque_error, r.stats.rms_torque_error, &out->summary);
  out->summary.momentum_drift = r.stats.momentum_drift;
  ScenarioSeries& o = out->series;
  o.t = s.t;
  o.torque_error = s.torque_error;
  o.u_norm = s.u_norm;
  o.gamma = s.gamma;
  o.attitude_error_deg = s.attitude_error_deg;
  for (size_t k = 0; k < s.size(); ++k) {
    o.max_abs_rate.push_back(
        Eigen::Map<const Eigen::VectorXd>(&s.rates[k * o.n], o.n).cwiseAbs().maxCoeff());
    o.rate_limited.push_back(s.rate_limited[k]);
  }
}

// The run of a validated scenario with its law.
template <int N>
ScenarioResult RunValid(const Scenario& s, const SteeringLaw<N>& law) {
  const int n = s.array.size();
  const VecN<N> g0 = s.gamma0.size() ? s.gamma0 : Eigen::VectorXd::Zero(n);
  const bool record = s.recording.series;
  ScenarioResult out;
  out.plant = PlantName(s.plant);
  out.law = law.options();
  out.series.n = n;
  const double limit = law.options().rate_limit;
  if (const auto* p = std::get_if<GimbalKinematicsPlant>(&s.plant)) {
    const ArrayModel<N> model(s.array);
    TorqueRunOptions run = p->run;
    run.dt = s.dt, run.duration = s.duration;
    run.sample_stride = static_cast<int>(s.recording.stride);
    run.record = record;
    auto r = RunTorqueGeneration<N>(law, model, g0, s.command, run);
    Convert<N>(r, limit, &out);
    out.detail = std::move(r);
  } else if (const auto* p = std::get_if<RateLoopPlant>(&s.plant)) {
    const SpacecraftModel<N> model(s.array, p->params, p->external_torque);
    SpacecraftRunOptions run = p->run;
    run.dt = s.dt, run.duration = s.duration, run.record = record;
    run.control.reference = s.command;
    auto r = RunRateControl<N>(law, model, g0, p->omega0, run);
    Convert<N>(r, model, limit, &out);
    out.detail = std::move(r);
  } else {
    const auto& a = std::get<AttitudeManeuverPlant>(s.plant);
    const SpacecraftModel<N> model = MakeAttitudeModel<N>(s.array, a.plant);
    AttitudeRunOptions run = a.run;
    run.dt = s.dt, run.duration = s.duration, run.rate_limit = s.rate_limit, run.record = record;
    auto r = RunAttitudeManeuver<N>(law, model, a.plant, g0, run);
    Convert(r, &out);
    out.detail = std::move(r);
  }
  out.summary.horizon = static_cast<double>(out.summary.steps) * s.dt;
  if (record) FillSigma3(s.array, &out.series);
  return out;
}

// The scenario's law: its options, with the scenario's rate limit unless the law sets its own
// (the attitude plant applies the limit itself).
template <int N>
ScenarioResult RunWithOwnLaw(const Scenario& s) {
  LawOptions o = s.law;
  if (!std::holds_alternative<AttitudeManeuverPlant>(s.plant) && o.rate_limit == 0)
    o.rate_limit = s.rate_limit;
  const auto law = MakeSteeringLaw<N>(o);
  return RunValid<N>(s, *law);
}

void Validate(const Scenario& s) {
  if (std::string e = ValidateScenario(s); !e.empty()) throw std::invalid_argument(e);
}

}  // namespace

ScenarioResult RunScenario(const Scenario& s) {
  Validate(s);
  return s.array.size() == 4 ? RunWithOwnLaw<4>(s) : RunWithOwnLaw<kDynamic>(s);
}

template <int N>
ScenarioResult RunScenario(const Scenario& s, const SteeringLaw<N>& law) {
  Validate(s);
  if (N != kDynamic && s.array.size() != N)
    throw std::invalid_argument("scenario: a " + std::to_string(N) + "-CMG law for a " +
                                std::to_string(s.array.size()) + "-CMG array");
  if (!std::holds_alternative<AttitudeManeuverPlant>(s.plant) && s.rate_limit > 0 &&
      law.options().rate_limit == 0)
    throw std::invalid_argument(
        "scenario: rate_limit: with a law made by the caller, set the limit in its options "
        "(LawOptions::rate_limit)");
  return RunValid<N>(s, law);
}

template ScenarioResult RunScenario<4>(const Scenario&, const SteeringLaw<4>&);
template ScenarioResult RunScenario<kDynamic>(const Scenario&, const SteeringLaw<kDynamic>&);

}  // namespace cmglab
