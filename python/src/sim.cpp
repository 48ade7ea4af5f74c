// cmglab.simulate_torque (paper §4.2, eq. 24) and cmglab.simulate_spacecraft (§4.3, eqs. 4–5 and
// 25): the library's simulations, with NumPy series and a dict of run statistics. For 4 CMGs they
// run the fixed-size law, as `cmglab run` does, so final angles agree with it bit for bit. The GIL
// is released over the run (a Python torque callable re-acquires it for each call).
#include <cmath>

#include "bindings.hpp"
#include "cmglab/sim/spacecraft_simulation.hpp"
#include "cmglab/sim/torque_simulation.hpp"

namespace cmglab::py_bind {

namespace {

struct TorqueRun {
  py::dict series, steps, stats;
};
struct SpacecraftRun {
  py::dict series, stats;
};

void CheckPositive(double x, const char* what) {
  if (!(x > 0) || !std::isfinite(x))
    throw std::invalid_argument(std::string(what) + ": must be a finite number > 0");
}

py::dict Stats(const TorqueRunStats& s) {
  py::dict d;
  d["steps"] = s.steps;
  d["max_torque_error"] = s.max_torque_error;
  d["rms_torque_error"] = s.rms_torque_error;
  d["max_condition_number"] = s.max_condition_number;
  d["mean_condition_number"] = s.mean_condition_number;
  d["max_rate_norm"] = s.max_rate_norm;
  d["min_sigma3"] = s.min_sigma3;
  d["max_index_value"] = s.max_index_value;
  d["b_indefinite_steps"] = s.b_indefinite_steps;
  d["b_modified_steps"] = s.b_modified_steps;
  d["fallback_steps"] = s.fallback_steps;
  d["limited_steps"] = s.limited_steps;
  d["rate_limited_steps"] = s.rate_limited_steps;
  d["singular_steps"] = s.singular_steps;
  d["nonfinite_steps"] = s.nonfinite_steps;
  d["solver_steps"] = s.solver_steps;
  d["solver_fallback_steps"] = s.solver_fallback_steps;
  d["solver_time_us"] = s.solver_time_us;
  d["max_solver_deviation"] = s.max_solver_deviation;
  d["final_gamma"] = ToNumpy(s.final_gamma);
  d["seconds"] = s.seconds;
  return d;
}

TorqueRun ToPython(const TorqueRunResult& r, int n) {
  TorqueRun out;
  const size_t m = r.samples.size();
  std::vector<double> t(m), gamma(m * n), rates(m * n), uc(m * 3), err(m), cond(m), idx(m);
  for (size_t k = 0; k < m; ++k) {
    const TorqueSample& s = r.samples[k];
    t[k] = s.t;
    for (int i = 0; i < n; ++i) gamma[k * n + i] = s.gamma[i], rates[k * n + i] = s.rates[i];
    for (int i = 0; i < 3; ++i) uc[k * 3 + i] = s.uc[i];
    err[k] = s.torque_error, cond[k] = s.condition_number, idx[k] = s.index_value;
  }
  out.series["t"] = SeriesToNumpy(t, m, 0);
  out.series["gamma"] = SeriesToNumpy(gamma, m, n);
  out.series["rates"] = SeriesToNumpy(rates, m, n);
  out.series["uc"] = SeriesToNumpy(uc, m, 3);
  out.series["torque_error"] = SeriesToNumpy(err, m, 0);
  out.series["condition_number"] = SeriesToNumpy(cond, m, 0);
  out.series["index_value"] = SeriesToNumpy(idx, m, 0);
  out.steps["torque_error"] = SeriesToNumpy(r.torque_error, r.torque_error.size(), 0);
  out.steps["condition_number"] = SeriesToNumpy(r.condition_number, r.condition_number.size(), 0);
  out.steps["index_value"] = SeriesToNumpy(r.index_value, r.index_value.size(), 0);
  out.stats = Stats(r.stats);
  return out;
}

// torque: None (the paper's u^c), a TorqueProfile (e.g. SinusoidTorque(...)), or a callable
// t -> 3 numbers.
std::function<Vec3(double)> TorqueFunction(const py::object& torque, const py::object* keep) {
  if (torque.is_none()) return TorqueProfile::Paper();
  if (py::isinstance<TorqueProfile>(torque)) {
    const TorqueProfile p = torque.cast<TorqueProfile>();
    if (p.channels() != 3) throw std::invalid_argument("torque: the profile needs 3 channels");
    return p;
  }
  if (!PyCallable_Check(torque.ptr()))
    throw std::invalid_argument(
        "torque: expected None, a TorqueProfile (SinusoidTorque) or a callable t -> (3,)");
  // Captures a pointer (no reference counting while the GIL is released).
  return [keep](double t) -> Vec3 {
    py::gil_scoped_acquire acquire;
    const py::object r = (*keep)(t);
    const Vec3 u = ToVec3(py::cast<DoubleArray>(r), "torque(t)");
    if (!u.allFinite())
      throw std::invalid_argument("torque(t): non-finite value at t = " + std::to_string(t));
    return u;
  };
}

template <int N>
TorqueRunResult RunTorque(const SteeringLaw<N>& law, const Array& array, const Eigen::VectorXd& g0,
                          const std::function<Vec3(double)>& torque, const TorqueRunOptions& o) {
  const ArrayModel<N> model(array);
  const VecN<N> gamma0 = g0;
  return RunTorqueGeneration<N>(law, model, gamma0, torque, o);
}

TorqueRun SimulateTorque(LawHandle& h, const std::optional<DoubleArray>& gamma0_in,
                         const py::object& torque, double dt, double duration, double sample_every,
                         bool record) {
  const int n = h.array.size();
  const Eigen::VectorXd g0 =
      gamma0_in ? ToVector(*gamma0_in, "gamma0", n) : Eigen::VectorXd::Zero(n);
  CheckPositive(dt, "dt");
  CheckPositive(duration, "duration");
  CheckPositive(sample_every, "sample_every");
  if (duration / dt > 1e8) throw std::invalid_argument("dt: gives more than 1e8 steps");
  TorqueRunOptions o;
  o.dt = dt;
  o.duration = duration;
  o.sample_stride =
      static_cast<int>(std::max(1L, std::lround(sample_every / dt)));  // as the runner
  o.record = record;
  const std::function<Vec3(double)> f = TorqueFunction(torque, &torque);
  TorqueRunResult r;
  {
    py::gil_scoped_release release;
    r = h.law4 ? RunTorque<4>(*h.law4, h.array, g0, f, o)
               : RunTorque<kDynamic>(*h.dynamic_law, h.array, g0, f, o);
  }
  return ToPython(r, n);
}

py::dict Stats(const SpacecraftRunStats& s) {
  py::dict d;
  d["steps"] = s.steps;
  d["law_evaluations"] = s.law_evaluations;
  d["max_condition_number"] = s.max_condition_number;
  d["mean_condition_number"] = s.mean_condition_number;
  d["max_rate_norm"] = s.max_rate_norm;
  d["mean_rate_norm"] = s.mean_rate_norm;
  d["max_rate_norm_start"] = s.max_rate_norm_start;
  d["rms_tracking_error"] = s.rms_tracking_error;
  d["max_tracking_error"] = s.max_tracking_error;
  d["final_tracking_error"] = s.final_tracking_error;
  d["max_torque_error"] = s.max_torque_error;
  d["momentum_drift"] = s.momentum_drift;
  d["initial_momentum_norm"] = s.initial_momentum_norm;
  d["fallback_steps"] = s.fallback_steps;
  d["b_indefinite_steps"] = s.b_indefinite_steps;
  d["rate_limited_steps"] = s.rate_limited_steps;
  d["nonfinite_steps"] = s.nonfinite_steps;
  d["final_gamma"] = ToNumpy(s.final_gamma);
  d["final_omega"] = ToNumpy(Eigen::VectorXd(s.final_omega));
  d["seconds"] = s.seconds;
  return d;
}

SpacecraftRun ToPython(const SpacecraftRunResult& r) {
  SpacecraftRun out;
  const SpacecraftSeries& s = r.series;
  const size_t m = s.size(), n = static_cast<size_t>(s.n);
  using Column = std::pair<const char*, const std::vector<double>*>;
  for (const auto& [name, v] : std::vector<Column>{{"t", &s.t},
                                                   {"condition_number", &s.condition_number},
                                                   {"rate_norm", &s.rate_norm},
                                                   {"tracking_error", &s.tracking_error},
                                                   {"torque_error", &s.torque_error},
                                                   {"momentum_norm", &s.momentum_norm}})
    out.series[name] = SeriesToNumpy(*v, m, 0);
  out.series["omega"] = SeriesToNumpy(s.omega, m, 3);
  out.series["omega_e"] = SeriesToNumpy(s.omega_e, m, 3);
  out.series["gamma"] = SeriesToNumpy(s.gamma, m, n);
  out.series["rates"] = SeriesToNumpy(s.rates, m, n);
  out.stats = Stats(r.stats);
  return out;
}

template <int N>
SpacecraftRunResult RunCraft(const SteeringLaw<N>& law, const Array& array,
                             const SpacecraftParameters& p, const TorqueProfile& tau_e,
                             const Eigen::VectorXd& g0, const Vec3& omega0,
                             const SpacecraftRunOptions& o) {
  const SpacecraftModel<N> model(array, p, tau_e);
  const VecN<N> gamma0 = g0;
  return RunRateControl<N>(law, model, gamma0, omega0, o);
}

TorqueProfile ReadExternalTorque(const std::optional<py::dict>& d) {
  Vec3 c = Vec3::Zero(), a = Vec3::Zero(), w = Vec3::Zero(), phi = Vec3::Zero();
  if (!d) return TorqueProfile::ConstantPlusSinusoids(c, a, w, phi);
  for (const auto& [k, v] : *d) {
    const std::string key = py::str(k);
    const Vec3 x = ToVec3(py::cast<DoubleArray>(v), "external_torque['" + key + "']");
    if (key == "constant")
      c = x;
    else if (key == "amplitude")
      a = x;
    else if (key == "frequency")
      w = x;
    else if (key == "phase")
      phi = x;
    else
      throw std::invalid_argument("external_torque: unknown key '" + key +
                                  "' (known: constant, amplitude, frequency, phase)");
  }
  return TorqueProfile::ConstantPlusSinusoids(c, a, w, phi);
}

// TorqueProfile and SinusoidTorque (the paper's u^c of Sec. 4.2 as a TorqueProfile).
void BindTorqueProfile(py::module_& m) {
  py::class_<TorqueProfile>(m, "TorqueProfile", R"doc(
A prescribed function of time with one or more channels (the library's TorqueProfile): per
channel an optional constant c_k, any number of sinusoids a sin(w t + phi), and an optional table
shared by the channels (piecewise 'linear' or 'hold'). p(t) gives an ndarray (channels,).)doc")
      .def(py::init<int>(), py::arg("channels") = 3, "All zero.")
      .def_static(
          "sinusoids",
          [](const DoubleArray& a, const DoubleArray& f, const DoubleArray& p) {
            return TorqueProfile::Sinusoids(ToVector(a, "amplitude"), ToVector(f, "frequency"),
                                            ToVector(p, "phase"));
          },
          py::arg("amplitude"), py::arg("frequency"), py::arg("phase"),
          "One sinusoid a_k sin(w_k t + phi_k) per channel.")
      .def_static(
          "constant",
          [](const DoubleArray& c) { return TorqueProfile::Constant(ToVector(c, "value")); },
          py::arg("value"))
      .def("set_constant", &TorqueProfile::SetConstant, py::arg("channel"), py::arg("value"),
           py::return_value_policy::reference_internal)
      .def("add_sinusoid", &TorqueProfile::AddSinusoid, py::arg("channel"), py::arg("amplitude"),
           py::arg("frequency"), py::arg("phase"), py::return_value_policy::reference_internal)
      .def(
          "set_table",
          [](TorqueProfile& self, const std::vector<double>& times, const DoubleArray& values,
             const std::string& interpolation) -> TorqueProfile& {
            if (interpolation != "linear" && interpolation != "hold")
              throw std::invalid_argument("interpolation: expected 'linear' or 'hold' (got '" +
                                          interpolation + "')");
            return self.SetTable(
                times, ToMatrix(values, "values", static_cast<int>(times.size()), self.channels()),
                interpolation == "linear" ? TorqueProfile::Interpolation::kLinear
                                          : TorqueProfile::Interpolation::kHold);
          },
          py::arg("times"), py::arg("values"), py::arg("interpolation") = "linear",
          py::return_value_policy::reference_internal)
      .def_property_readonly("channels", &TorqueProfile::channels)
      .def(
          "__call__",
          [](const TorqueProfile& s, double t) {
            Eigen::VectorXd v(s.channels());
            s.Evaluate(t, v.data());
            return ToNumpy(v);
          },
          py::arg("t"), "p(t), ndarray (channels,).");

  m.def(
      "SinusoidTorque",
      [](const std::optional<DoubleArray>& a, const std::optional<DoubleArray>& f,
         const std::optional<DoubleArray>& p) {
        const Vec3 amplitude = a ? ToVec3(*a, "amplitude") : Vec3(1, 1, 1);
        const Vec3 frequency =
            f ? ToVec3(*f, "frequency") : Vec3(1, std::sqrt(5.0), std::sqrt(3.0));
        const Vec3 phase = p ? ToVec3(*p, "phase") : Vec3(1, -1, 0);
        return TorqueProfile::Sinusoids(amplitude, frequency, phase);
      },
      py::arg("amplitude") = py::none(), py::arg("frequency") = py::none(),
      py::arg("phase") = py::none(), R"doc(
Commanded torque u_k(t) = amplitude_k sin(frequency_k t + phase_k), k = 1..3 (normalised by
I_wh Omega), as a TorqueProfile. The default is the paper's u^c of Sec. 4.2: amplitude (1, 1, 1),
frequency (1, sqrt 5, sqrt 3), phase (1, -1, 0). Calling it, u(t), gives an ndarray (3,).)doc");
}

// TorqueRun and simulate_torque (paper Sec. 4.2).
void BindTorqueSimulation(py::module_& m) {
  py::class_<TorqueRun>(m, "TorqueRun", "Result of simulate_torque: series, steps, stats.")
      .def_readonly("series", &TorqueRun::series,
                    "dict of ndarrays, one row per sample: t (M,), gamma (M, N), rates (M, N), "
                    "uc (M, 3), torque_error, condition_number, index_value (M,).")
      .def_readonly("steps", &TorqueRun::steps,
                    "dict of ndarrays over every step: torque_error, condition_number, "
                    "index_value (steps,) (empty with record=False).")
      .def_readonly("stats", &TorqueRun::stats,
                    "dict of run statistics over every step (the columns of the experiment's "
                    "summary.csv): max/rms torque error, max/mean condition number, step counts, "
                    "final_gamma (ndarray), seconds (wall time, not reproducible), ...");

  m.def("simulate_torque", &SimulateTorque, py::arg("law"), py::arg("gamma0") = py::none(),
        py::kw_only(), py::arg("torque") = py::none(), py::arg("dt") = 0.001,
        py::arg("duration") = 40.0, py::arg("sample_every") = 0.01, py::arg("record") = true,
        R"doc(
Torque generation (paper Sec. 4.2): integrate gamma under `law` (a SteeringLaw) by explicit Euler,
eq. (24), gamma_{k+1} = gamma_k + dt rates_k, for the commanded torque `torque`: None (the paper's
u^c), a SinusoidTorque, or any callable t -> 3 numbers (called once per step, holding the GIL).
gamma0: initial angles (radians, (N,), default zeros). Torque error
e_k = |F(gamma_{k+1}) rates_k - u^c(t_k)|. Samples every `sample_every` seconds.
Returns a TorqueRun (series, steps, stats). Final angles are bit-identical to `cmglab run`.)doc");
}

// SpacecraftRun and simulate_spacecraft (paper Sec. 4.3).
void BindSpacecraftSimulation(py::module_& m) {
  py::class_<SpacecraftRun>(m, "SpacecraftRun", "Result of simulate_spacecraft: series, stats.")
      .def_readonly("series", &SpacecraftRun::series,
                    "dict of ndarrays, one row per step boundary t_k: t, condition_number, "
                    "rate_norm, tracking_error, torque_error, momentum_norm (M,), omega, omega_e "
                    "(M, 3), gamma, rates (M, N).")
      .def_readonly("stats", &SpacecraftRun::stats,
                    "dict of run statistics: max/mean condition number and rate norm, tracking "
                    "errors, momentum_drift, step counts, final_gamma, final_omega, seconds.");

  m.def(
      "simulate_spacecraft",
      [](LawHandle& h, const DoubleArray& gamma0, const DoubleArray& omega0, double dt,
         double duration, double start_window, double K_P, const DoubleArray& ref_a,
         const DoubleArray& ref_f, const DoubleArray& ref_p, const std::string& tau_i,
         int tau_i_iterations, const std::string& gamma_ddot, const std::string& inertia_model,
         const DoubleArray& J_T, double I_cf, double I_ch, double I_cg, double I_wh, double Omega,
         const std::optional<py::dict>& external_torque, bool record) {
        SpacecraftRunOptions o;
        CheckPositive(dt, "dt");
        CheckPositive(duration, "duration");
        if (duration / dt > 1e8) throw std::invalid_argument("dt: gives more than 1e8 steps");
        o.dt = dt, o.duration = duration, o.start_window = start_window, o.record = record;
        o.control.K_P = K_P;
        o.control.reference = TorqueProfile::Sinusoids(ToVec3(ref_a, "reference_amplitude"),
                                                       ToVec3(ref_f, "reference_frequency"),
                                                       ToVec3(ref_p, "reference_phase"));
        o.control.tau_i = TauIModeFromString(tau_i);
        o.control.tau_i_iterations = tau_i_iterations;
        o.control.gamma_ddot = GammaDdotModeFromString(gamma_ddot);
        SpacecraftParameters p;
        p.J_T = ToInertia(J_T, "J_T");
        p.I_cf = I_cf, p.I_ch = I_ch, p.I_cg = I_cg, p.I_wh = I_wh, p.Omega = Omega;
        p.inertia = InertiaModelFromString(inertia_model);
        const TorqueProfile tau_e = ReadExternalTorque(external_torque);
        const Eigen::VectorXd g0 = ToVector(gamma0, "gamma0", h.array.size());
        const Vec3 w0 = ToVec3(omega0, "omega0");
        SpacecraftRunResult r;
        {
          py::gil_scoped_release release;
          r = h.law4 ? RunCraft<4>(*h.law4, h.array, p, tau_e, g0, w0, o)
                     : RunCraft<kDynamic>(*h.dynamic_law, h.array, p, tau_e, g0, w0, o);
        }
        return ToPython(r);
      },
      py::arg("law"), py::arg("gamma0"), py::kw_only(),
      py::arg("omega0") = std::vector<double>{0.01, 0.05, -0.01}, py::arg("dt") = 0.1,
      py::arg("duration") = 200.0, py::arg("start_window") = 10.0, py::arg("K_P") = 0.2,
      py::arg("reference_amplitude") = std::vector<double>{0.1, 0.1, 0.1},
      py::arg("reference_frequency") = std::vector<double>{0.1, 0.2, 0.3},
      py::arg("reference_phase") = std::vector<double>{0, 0, 0}, py::arg("tau_i") = "previous",
      py::arg("tau_i_iterations") = 3, py::arg("gamma_ddot") = "previous",
      py::arg("inertia_model") = "paper", py::arg("J_T") = std::vector<double>{90, 70, 120},
      py::arg("I_cf") = 0.07, py::arg("I_ch") = 0.13, py::arg("I_cg") = 0.08,
      py::arg("I_wh") = 0.13, py::arg("Omega") = 600.0, py::arg("external_torque") = py::none(),
      py::arg("record") = true, R"doc(
Spacecraft rate control (paper Sec. 4.3): the controller of eq. (25) asks `law` for the torque
that drives omega to omega^e(t) = a sin(b t + phi); the dynamics of eqs. (4)-(5) are integrated
by RK4 with step dt (the law is evaluated at every stage).
gamma0: initial gimbal angles (radians, (N,)); omega0: initial body rate (rad/s).
reference_*: a, b, phi of omega^e. tau_i: 'previous' | 'fixed_point' (tau_i_iterations per
stage); gamma_ddot: 'previous' | 'neglect'. inertia_model: 'paper' (J_T constant, momentum drift
reported) or 'consistent' (J_T(gamma)). J_T: diagonal (3,) or (3, 3), kg m^2; I_cf, I_ch, I_cg,
I_wh (kg m^2), Omega (rad/s): Table 1. external_torque: dict with any of constant, amplitude,
frequency, phase ((3,) each): tau_e = c + a sin(w t + phi).
Returns a SpacecraftRun (series, stats).)doc");
}

}  // namespace

void BindSimulations(py::module_& m) {
  BindTorqueProfile(m);  // first: the functions below take and return TorqueProfile
  BindTorqueSimulation(m);
  BindSpacecraftSimulation(m);
}

}  // namespace cmglab::py_bind
