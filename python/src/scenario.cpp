// cmglab.run_scenario: the library's scenario engine (cmglab/sim/scenario.hpp) — one call for the
// three plants (gimbal kinematics §4.2, the rate loop of eq. (25) §4.3, an attitude slew), the
// same RunScenario the experiments use, so its numbers are theirs bit for bit. The GIL is
// released over the run (the command is a TorqueProfile: no Python is called while it runs).
#include "cmglab/sim/scenario.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <numbers>

#include "bindings.hpp"
#include "case_name.hpp"
#include "cmglab/util.hpp"

namespace cmglab::py_bind {

namespace {

struct ScenarioRun {
  std::string plant;
  py::dict summary, series;
};

// The plant keywords of run_scenario (None = not given).
struct PlantArgs {
  std::optional<DoubleArray> omega0, q0, q_target, axis;
  std::optional<double> angle_deg;
  std::optional<std::string> inertia_model;
  std::optional<py::dict> options;
};

// f(), with the message of a std::invalid_argument it throws prefixed by "<what>: ".
template <class F>
auto Named(const std::string& what, F f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(what + ": " + e.what());
  }
}

using Setter = std::function<void(const py::handle&)>;

// Applies plant_options through a table of setters; an unknown key names the known ones.
void ApplyOptions(const std::optional<py::dict>& d, const std::string& plant,
                  const std::map<std::string, Setter>& setters) {
  if (!d) return;
  for (const auto& [k, v] : *d) {
    const std::string key = py::str(k);
    const auto it = setters.find(key);
    if (it == setters.end()) {
      std::vector<std::string> known;
      for (const auto& [name, _] : setters) known.push_back(name);
      throw std::invalid_argument("plant_options: unknown key '" + key + "' for the " + plant +
                                  " plant (known: " + Join(known, ", ") + ")");
    }
    try {
      it->second(v);
    } catch (const py::cast_error&) {
      throw std::invalid_argument("plant_options['" + key + "']: wrong type");
    }
  }
}

Setter Number(double* x) {
  return [x](const py::handle& v) { *x = py::cast<double>(v); };
}

Setter Flag(bool* x) {
  return [x](const py::handle& v) {
    if (!py::isinstance<py::bool_>(v)) throw py::cast_error("expected True or False");
    *x = v.cast<bool>();
  };
}

// A mode from its string, the parser's message prefixed with the key.
template <class T, class F>
Setter Mode(T* x, const char* key, F from_string) {
  return [x, key, from_string](const py::handle& v) {
    const std::string name = py::cast<std::string>(v);
    *x = Named(std::string("plant_options['") + key + "']", [&] { return from_string(name); });
  };
}

Mat3 Inertia(const py::handle& v, const std::string& what) {
  return ToInertia(py::cast<DoubleArray>(v), what);
}

// A keyword that applies to other plants only.
void Reject(bool given, const char* key, const std::string& plant, const char* plants) {
  if (given)
    throw std::invalid_argument(std::string(key) + ": applies to the " + plants +
                                " plant, not to " + plant);
}

void RejectAttitude(const PlantArgs& a, const std::string& plant) {
  Reject(a.q0.has_value(), "q0", plant, "attitude");
  Reject(a.q_target.has_value(), "q_target", plant, "attitude");
  Reject(a.axis.has_value(), "axis", plant, "attitude");
  Reject(a.angle_deg.has_value(), "angle_deg", plant, "attitude");
}

Eigen::Quaterniond Quaternion(const DoubleArray& a, const char* what) {
  const Eigen::Vector4d v = ToVector(a, what, 4);  // (x, y, z, w)
  if (!v.allFinite() || std::abs(v.norm() - 1) > 1e-9)
    throw std::invalid_argument(std::string(what) +
                                ": expected a unit quaternion (x, y, z, w), |q| = 1 within 1e-9");
  return Eigen::Quaterniond(v[3], v[0], v[1], v[2]);
}

// q_target from (x, y, z, w), or from axis and angle_deg; default: the 47.16° roll to
// (0.4, 0, 0, √0.84) of the steering benchmarks (B. Wie, D. Bailey, C. Heiberg, JGCD 24(5), 2001).
Eigen::Quaterniond Target(const PlantArgs& a) {
  if (a.q_target && (a.axis || a.angle_deg))
    throw std::invalid_argument("q_target: give either q_target or axis and angle_deg, not both");
  if (a.q_target) return Quaternion(*a.q_target, "q_target");
  if (a.axis.has_value() != a.angle_deg.has_value())
    throw std::invalid_argument(a.axis ? "angle_deg: needed with axis"
                                       : "axis: needed with angle_deg");
  if (!a.axis) return Eigen::Quaterniond(std::sqrt(0.84), 0.4, 0, 0);
  const Vec3 axis = ToVec3(*a.axis, "axis");
  if (!axis.allFinite() || !(axis.norm() > 0))
    throw std::invalid_argument("axis: expected a finite, non-zero vector");
  if (!std::isfinite(*a.angle_deg)) throw std::invalid_argument("angle_deg: not a finite number");
  return Eigen::Quaterniond(
      Eigen::AngleAxisd(*a.angle_deg * std::numbers::pi / 180, axis.normalized()));
}

GimbalKinematicsPlant KinematicsPlant(const PlantArgs& a) {
  const std::string p = "gimbal_kinematics";
  Reject(a.omega0.has_value(), "omega0", p, "rate_loop and attitude");
  Reject(a.inertia_model.has_value(), "inertia_model", p, "rate_loop");
  RejectAttitude(a, p);
  GimbalKinematicsPlant k;
  TorqueRunOptions& r = k.run;
  ApplyOptions(a.options, p,
               {{"error_threshold", Number(&r.error_threshold)},
                {"favourable_condition", Number(&r.favourable_condition)},
                {"ill_conditioned", Number(&r.ill_conditioned)},
                {"encounter_condition", Number(&r.encounter_condition)},
                {"torque_recurrence", Flag(&r.torque_recurrence)}});
  return k;
}

RateLoopPlant RatePlant(const PlantArgs& a) {
  const std::string p = "rate_loop";
  RejectAttitude(a, p);
  RateLoopPlant r;
  if (a.omega0) r.omega0 = ToVec3(*a.omega0, "omega0");
  if (a.inertia_model)
    r.params.inertia =
        Named("inertia_model", [&] { return InertiaModelFromString(*a.inertia_model); });
  SpacecraftParameters& s = r.params;
  RateControlOptions& c = r.run.control;
  ApplyOptions(
      a.options, p,
      {{"K_P", Number(&c.K_P)},
       {"tau_i", Mode(&c.tau_i, "tau_i", TauIModeFromString)},
       {"tau_i_iterations", [&c](const py::handle& v) { c.tau_i_iterations = py::cast<int>(v); }},
       {"gamma_ddot", Mode(&c.gamma_ddot, "gamma_ddot", GammaDdotModeFromString)},
       {"start_window", Number(&r.run.start_window)},
       {"J_T", [&s](const py::handle& v) { s.J_T = Inertia(v, "plant_options['J_T']"); }},
       {"I_cf", Number(&s.I_cf)},
       {"I_ch", Number(&s.I_ch)},
       {"I_cg", Number(&s.I_cg)},
       {"I_wh", Number(&s.I_wh)},
       {"Omega", Number(&s.Omega)}});
  return r;
}

AttitudeManeuverPlant SlewPlant(const PlantArgs& a) {
  Reject(a.inertia_model.has_value(), "inertia_model", "attitude", "rate_loop");
  AttitudeManeuverPlant m;
  AttitudePlant& p = m.plant;
  AttitudeRunOptions& r = m.run;
  if (a.q0) r.q0 = Quaternion(*a.q0, "q0");
  r.q_target = Target(a);
  if (a.omega0) r.omega0 = ToVec3(*a.omega0, "omega0");
  QuaternionFeedbackOptions& q = r.control;
  ApplyOptions(
      a.options, "attitude",
      {{"J", [&p](const py::handle& v) { p.J = Inertia(v, "plant_options['J']"); }},
       {"h0", Number(&p.h0)},
       {"I_cg", Number(&p.I_cg)},
       {"I_ch", Number(&p.I_ch)},
       {"I_cf", Number(&p.I_cf)},
       {"servo", Mode(&p.servo.mode, "servo", GimbalServoModeFromString)},
       {"servo_time_constant", Number(&p.servo.time_constant)},
       {"rate_limit_mode", Mode(&r.rate_limit_mode, "rate_limit_mode", RateLimitModeFromString)},
       {"accel_limit", Number(&r.accel_limit)},
       {"settle_deg", Number(&r.settle_deg)},
       {"omega_n", Number(&q.omega_n)},
       {"zeta", Number(&q.zeta)},
       {"integral_time", Number(&q.integral_time)},
       {"slew_rate_limit", Number(&q.slew_rate_limit)},
       {"cancel_gyroscopic",
        [&q](const py::handle& v) { q.cancel_gyroscopic = py::cast<bool>(v); }}});
  return m;
}

// The plant by name with its default command, integrator and horizon (§4.2: u^c, Euler,
// 0.001 s / 40 s; §4.3: ω^e, RK4, 0.1 s / 200 s; attitude: zero, RK4, 0.01 s / 20 s).
void SetPlant(const std::string& name, const PlantArgs& a, Scenario* s) {
  if (name == "gimbal_kinematics") {
    s->plant = KinematicsPlant(a);
    s->command = TorqueProfile::Paper();
    s->integrator = Integrator::kExplicitEuler;
    s->dt = 0.001, s->duration = 40;
  } else if (name == "rate_loop") {
    RateLoopPlant p = RatePlant(a);
    s->command = p.run.control.reference;
    s->plant = std::move(p);
    s->integrator = Integrator::kRK4;
    s->dt = 0.1, s->duration = 200;
  } else if (name == "attitude") {
    s->plant = SlewPlant(a);
    s->command = TorqueProfile(3);
    s->integrator = Integrator::kRK4;
    s->dt = 0.01, s->duration = 20;
  } else {
    throw std::invalid_argument("plant: unknown plant '" + name +
                                "' (known: gimbal_kinematics, rate_loop, attitude)");
  }
}

py::array_t<bool> Flags(const std::vector<char>& v) {
  py::array_t<bool> a(static_cast<py::ssize_t>(v.size()));
  bool* w = a.mutable_data();
  for (size_t i = 0; i < v.size(); ++i) w[i] = v[i] != 0;
  return a;
}

ScenarioRun ToPython(const ScenarioResult& r) {
  ScenarioRun out;
  out.plant = r.plant;
  const ScenarioSummary& m = r.summary;
  out.summary["steps"] = m.steps;
  out.summary["horizon"] = m.horizon;
  out.summary["max_torque_error"] = m.max_torque_error;
  out.summary["rms_torque_error"] = m.rms_torque_error;
  out.summary["fallback_steps"] = m.fallback_steps;
  out.summary["solves"] = m.solves;
  out.summary["relaxed_solves"] = m.relaxed_solves;
  out.summary["momentum_drift"] =
      m.momentum_drift ? py::object(py::float_(*m.momentum_drift)) : py::object(py::none());
  out.summary["final_gamma"] = ToNumpy(m.final_gamma);
  out.summary["seconds"] = m.seconds;
  const ScenarioSeries& s = r.series;
  if (s.size() == 0) return out;  // record=False
  const size_t rows = s.size();
  out.series["t"] = SeriesToNumpy(s.t, rows, 0);
  out.series["torque_error"] = SeriesToNumpy(s.torque_error, rows, 0);
  out.series["u_norm"] = SeriesToNumpy(s.u_norm, rows, 0);
  out.series["sigma3"] = SeriesToNumpy(s.sigma3, rows, 0);
  out.series["max_abs_rate"] = SeriesToNumpy(s.max_abs_rate, rows, 0);
  out.series["rate_limited"] = Flags(s.rate_limited);
  out.series["gamma"] = SeriesToNumpy(s.gamma, rows, static_cast<size_t>(s.n));
  if (!s.attitude_error_deg.empty())
    out.series["attitude_error_deg"] = SeriesToNumpy(s.attitude_error_deg, rows, 0);
  return out;
}

struct HorizonArgs {
  std::optional<std::string> integrator;
  std::optional<double> dt, duration;
  bool record;
  long stride;
};

ScenarioRun Run(const std::string& plant, const std::optional<ArrayArg>& array,
                std::optional<double> beta_deg, const std::optional<DoubleArray>& gamma0,
                const py::object& law, const py::object& command, double rate_limit,
                const HorizonArgs& h, const PlantArgs& plant_args) {
  Scenario s;
  SetPlant(plant, plant_args, &s);
  const LawHandle* handle = nullptr;
  if (py::isinstance<LawHandle>(law)) {
    handle = &law.cast<const LawHandle&>();
    if (array || beta_deg)
      throw std::invalid_argument("array: a SteeringLaw brings its own array ('" +
                                  handle->array.name() + "'); give array to the SteeringLaw");
    s.array = handle->array;
    s.law = handle->dynamic_law->options();
    if (rate_limit > 0 && plant != "attitude" && s.law.rate_limit == 0)
      throw std::invalid_argument(
          "rate_limit: with a SteeringLaw, give the limit to the law (SteeringLaw(..., "
          "rate_limit=r)); the attitude plant takes it here");
  } else if (py::isinstance<py::str>(law)) {
    s.array = ResolveArray(array ? *array : ArrayArg(std::string("pyramid4")), beta_deg);
    s.law = Named("law", [&] { return ParseCaseName(law.cast<std::string>(), LawOptions{}); });
  } else {
    throw std::invalid_argument("law: expected a case name (e.g. 'lee-V3') or a SteeringLaw");
  }
  if (gamma0) s.gamma0 = ToVector(*gamma0, "gamma0");
  if (!command.is_none()) {
    if (!py::isinstance<TorqueProfile>(command))
      throw std::invalid_argument("command: expected None or a TorqueProfile");
    s.command = command.cast<TorqueProfile>();
  }
  s.rate_limit = rate_limit;
  if (h.integrator)
    s.integrator = Named("integrator", [&] { return IntegratorFromString(*h.integrator); });
  if (h.dt) s.dt = *h.dt;
  if (h.duration) s.duration = *h.duration;
  s.recording.series = h.record;
  s.recording.stride = h.stride;
  if (std::string e = ValidateScenario(s); !e.empty()) throw std::invalid_argument(e);
  ScenarioResult r;
  {
    py::gil_scoped_release release;
    if (!handle)
      r = RunScenario(s);
    else if (handle->law4)
      r = RunScenario<4>(s, *handle->law4);
    else
      r = RunScenario<kDynamic>(s, *handle->dynamic_law);
  }
  return ToPython(r);
}

constexpr const char* kRunDoc = R"doc(
Run one scenario of the library's scenario engine (the engine of the experiments):
array + gamma0 + plant + command + steering law (+ rate limit) + integrator + dt/duration.

plant: 'gimbal_kinematics' (Sec. 4.2: gamma' = the law's rates, explicit Euler, eq. (24)),
'rate_loop' (Sec. 4.3: the spacecraft rate loop of eq. (25), RK4) or 'attitude' (a slew under
quaternion feedback, RK4; docs/benchmarks.md#plant).
array / beta_deg: a preset name (default 'pyramid4', skew angle in degrees) or a cmglab.Array;
not with a SteeringLaw, which brings its own. gamma0: initial angles (radians, (N,); default 0).
law: an experiment case name ('lee-V3', 'pinv', 'lee-V2-th0.1', ...) or a SteeringLaw.
command: a TorqueProfile (3 channels); None = the paper's u^c (gimbal_kinematics; normalised by
the rotor momentum), the paper's omega^e = 0.1 sin((0.1, 0.2, 0.3) t) rad/s (rate_loop), zero
(attitude, which tracks its target attitude; another command is an error).
rate_limit: per-gimbal rate limit (rad/s, 0 = off): the law's own (whole vector scaled) unless it
sets one; the attitude plant applies it itself (plant_options rate_limit_mode).
integrator: None (the plant's), 'euler' or 'rk4' (only the plant's is accepted).
dt, duration: s; None = 0.001 / 40 (gimbal_kinematics), 0.1 / 200 (rate_loop), 0.01 / 20
(attitude). record: keep the series; stride: a row every stride steps (gimbal_kinematics only).
Plant keywords: omega0 (rad/s, (3,): rate_loop, default (0.01, 0.05, -0.01); attitude, default 0),
inertia_model ('paper' | 'consistent', rate_loop), q0, q_target ((x, y, z, w), attitude) or axis
and angle_deg (the target as a rotation from identity); default target (0.4, 0, 0, sqrt 0.84), a
47.16 deg roll (Wie, Bailey, Heiberg, JGCD 2001). plant_options: a dict of further settings;
gimbal_kinematics: error_threshold, favourable_condition, ill_conditioned, encounter_condition,
torque_recurrence (True: the command's sines by recurrence, as the Monte Carlo experiment);
rate_loop: K_P, tau_i, tau_i_iterations, gamma_ddot, start_window, J_T, I_cf, I_ch, I_cg, I_wh,
Omega; attitude: J, h0, I_cg, I_ch, I_cf, servo, servo_time_constant, rate_limit_mode,
accel_limit, settle_deg, omega_n, zeta, integral_time, slew_rate_limit, cancel_gyroscopic.

Returns a ScenarioRun (plant, summary, series). Torque errors |F gamma' - u| are in units of the
rotor momentum per second (h0 for gimbal_kinematics and attitude, I_wh Omega for rate_loop).
Raises ValueError naming the field for invalid input (the engine's ValidateScenario message).
)doc";

}  // namespace

void BindScenario(py::module_& m) {
  py::class_<ScenarioRun>(m, "ScenarioRun", "Result of run_scenario: plant, summary, series.")
      .def_readonly("plant", &ScenarioRun::plant, "'gimbal_kinematics', 'rate_loop' or 'attitude'.")
      .def_readonly("summary", &ScenarioRun::summary,
                    "dict: steps, horizon (s simulated), max_torque_error, rms_torque_error (units "
                    "of the rotor momentum per s), fallback_steps, solves and relaxed_solves (a "
                    "solver law's solves, and its rate-bounded steps relaxed to the torque "
                    "penalty), momentum_drift (relative; None "
                    "for gimbal_kinematics), final_gamma (ndarray (N,), rad), seconds (wall time, "
                    "not reproducible).")
      .def_readonly("series", &ScenarioRun::series,
                    "dict of ndarrays, one row per recorded step (empty with record=False): t, "
                    "torque_error, u_norm, sigma3 (smallest singular value of F), max_abs_rate "
                    "(rad/s), rate_limited (bool), gamma (M, N); attitude_error_deg (attitude).")
      .def("__repr__", [](const ScenarioRun& r) {
        return "cmglab.ScenarioRun('" + r.plant +
               "', steps=" + std::to_string(r.summary["steps"].cast<long>()) + ")";
      });
  m.def(
      "run_scenario",
      [](const std::string& plant, const std::optional<ArrayArg>& array,
         std::optional<double> beta_deg, const std::optional<DoubleArray>& gamma0,
         const py::object& law, const py::object& command, double rate_limit,
         const std::optional<std::string>& integrator, std::optional<double> dt,
         std::optional<double> duration, bool record, long stride,
         const std::optional<DoubleArray>& omega0, const std::optional<std::string>& inertia_model,
         const std::optional<DoubleArray>& q0, const std::optional<DoubleArray>& q_target,
         const std::optional<DoubleArray>& axis, std::optional<double> angle_deg,
         const std::optional<py::dict>& plant_options) {
        const PlantArgs a{omega0, q0, q_target, axis, angle_deg, inertia_model, plant_options};
        return Run(plant, array, beta_deg, gamma0, law, command, rate_limit,
                   HorizonArgs{integrator, dt, duration, record, stride}, a);
      },
      py::arg("plant"), py::kw_only(), py::arg("array") = py::none(),
      py::arg("beta_deg") = py::none(), py::arg("gamma0") = py::none(), py::arg("law") = "lee-V3",
      py::arg("command") = py::none(), py::arg("rate_limit") = 0.0,
      py::arg("integrator") = py::none(), py::arg("dt") = py::none(),
      py::arg("duration") = py::none(), py::arg("record") = true, py::arg("stride") = 1,
      py::arg("omega0") = py::none(), py::arg("inertia_model") = py::none(),
      py::arg("q0") = py::none(), py::arg("q_target") = py::none(), py::arg("axis") = py::none(),
      py::arg("angle_deg") = py::none(), py::arg("plant_options") = py::none(), kRunDoc);
}

}  // namespace cmglab::py_bind
