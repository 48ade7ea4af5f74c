// The TOML of experiment "spacecraft_control" (docs/experiments.md, spacecraft_control.toml keys):
// every key read and checked here, the rest of the experiment sees only Settings.
#include <algorithm>
#include <cctype>
#include <numbers>

#include "case_name.hpp"
#include "cmglab/util.hpp"
#include "spacecraft_control_internal.hpp"

namespace cmglab::spacecraft_control {

namespace {

constexpr double kDeg = std::numbers::pi / 180;
constexpr double kPreviousMinDt = 0.05;  // s, gamma_ddot = "previous" below it: a config error

bool ValidName(const std::string& s) {
  if (s.empty()) return false;
  for (unsigned char c : s)
    if (!std::isalnum(c) && c != '_') return false;
  return true;
}

// [spacecraft] gimbal_servo, servo_time_constant, servo_integral_gain, gimbal_rate_limit,
// gimbal_accel_limit, servo_max_step_ratio, servo_step_tolerance
// (cmglab/dynamics/gimbal_servo.hpp).
void ReadServo(const ConfigTable& sc, InertiaModel inertia, GimbalServoOptions* o) {
  try {
    o->mode = GimbalServoModeFromString(sc.String("gimbal_servo", "ideal"));
  } catch (const std::invalid_argument& e) {
    sc.Fail("gimbal_servo", e.what());
  }
  o->time_constant = sc.Number("servo_time_constant", 0.005, Range::Positive());
  o->integral_gain = sc.Number("servo_integral_gain", -1.0, Range::Any());
  o->rate_limit = sc.Number("gimbal_rate_limit", 0.0, Range::NonNegative());
  o->accel_limit = sc.Number("gimbal_accel_limit", 0.0, Range::NonNegative());
  o->max_step_ratio = sc.Number("servo_max_step_ratio", 0.5, Range{0, 2.5, true, false});
  o->step_tolerance = sc.Number("servo_step_tolerance", 1e-12, Range::Closed(0, 1e-3));
  if (o->mode != GimbalServoMode::kIdeal && inertia != InertiaModel::kConsistent)
    sc.Fail("gimbal_servo", "\"" + ToString(o->mode) +
                                "\" needs inertia_model = \"consistent\" (with the paper's "
                                "constant J_T the servo's exact gamma_ddot cannot conserve "
                                "angular momentum); use \"ideal\" to reproduce the paper");
}

// [spacecraft] and [external_torque].
void ReadSpacecraft(const ConfigTable& root, Settings& s) {
  const ConfigTable sc = root.Table("spacecraft");
  try {
    s.params.inertia = InertiaModelFromString(sc.String("inertia_model", "paper"));
  } catch (const std::invalid_argument& e) {
    sc.Fail("inertia_model", e.what());
  }
  const auto J = sc.Numbers("J_T_diag", std::vector<double>{90, 70, 120}, 3);
  for (double v : J)
    if (!(v > 0)) sc.Fail("J_T_diag", "entries must be > 0");
  s.params.J_T = Vec3(J[0], J[1], J[2]).asDiagonal();
  s.params.I_cf = sc.Number("I_cf", 0.07, Range::NonNegative());
  s.params.I_ch = sc.Number("I_ch", 0.13, Range::NonNegative());
  s.params.I_cg = sc.Number("I_cg", 0.08, Range::NonNegative());
  s.params.I_wh = sc.Number("I_wh", 0.13, Range::Positive());
  s.params.Omega = sc.Number("Omega", 600.0, Range::Positive());
  s.omega0 = ToVec3(sc.Numbers("omega0", std::vector<double>{0.01, 0.05, -0.01}, 3));
  ReadServo(sc, s.params.inertia, &s.run.servo);
  // control_sampling: when eq. (25) and the law are evaluated in a servo mode
  // (spacecraft_simulation.hpp). Default with a servo: "zero_order_hold", the mode that conserves
  // momentum (a continuous controller with the hard rate clip slides along the singular surface,
  // which error control resolves only at its floor: docs/spacecraft.md#control-sampling).
  const char* sampling_default =
      s.run.servo.mode == GimbalServoMode::kIdeal ? "continuous" : "zero_order_hold";
  try {
    s.run.control_sampling =
        ControlSamplingFromString(sc.String("control_sampling", sampling_default));
  } catch (const std::invalid_argument& e) {
    sc.Fail("control_sampling", e.what());
  }
  if (s.run.control_sampling != ControlSampling::kContinuous &&
      s.run.servo.mode == GimbalServoMode::kIdeal)
    sc.Fail("control_sampling", "\"" + ToString(s.run.control_sampling) +
                                    "\" needs a gimbal servo (gimbal_servo = \"first_order\" or "
                                    "\"pi\"): with \"ideal\" the rates are the law's output");
  try {
    SpacecraftModel<kDynamic> check(s.array, s.params);
  } catch (const std::invalid_argument& e) {
    sc.Fail("J_T_diag", e.what());
  }

  const ConfigTable te = root.Table("external_torque");
  const Vec3 te_constant = ToVec3(te.Numbers("constant", std::vector<double>{0, 0, 0}, 3));
  const Vec3 te_amplitude = ToVec3(te.Numbers("amplitude", std::vector<double>{0, 0, 0}, 3));
  const Vec3 te_frequency = ToVec3(te.Numbers("frequency", std::vector<double>{0, 0, 0}, 3));
  const Vec3 te_phase = ToVec3(te.Numbers("phase", std::vector<double>{0, 0, 0}, 3));
  try {
    s.tau_e =
        TorqueProfile::ConstantPlusSinusoids(te_constant, te_amplitude, te_frequency, te_phase);
  } catch (const std::invalid_argument& e) {
    te.Fail("amplitude", e.what());
  }
}

// [controller]: eq. (25) and the reference ω^e.
void ReadController(const ConfigTable& root, Settings& s) {
  const ConfigTable ct = root.Table("controller");
  RateControlOptions& c = s.run.control;
  c.K_P = ct.Number("K_P", 0.2, Range::NonNegative());
  const Vec3 ref_amplitude =
      ToVec3(ct.Numbers("omega_e_amplitude", std::vector<double>{0.1, 0.1, 0.1}, 3));
  const Vec3 ref_frequency =
      ToVec3(ct.Numbers("omega_e_frequency", std::vector<double>{0.1, 0.2, 0.3}, 3));
  const Vec3 ref_phase = ToVec3(ct.Numbers("omega_e_phase", std::vector<double>{0, 0, 0}, 3));
  try {
    c.reference = TorqueProfile::Sinusoids(ref_amplitude, ref_frequency, ref_phase);
  } catch (const std::invalid_argument& e) {
    ct.Fail("omega_e_amplitude", e.what());
  }
  try {
    c.tau_i = TauIModeFromString(ct.String("tau_i", "previous"));
  } catch (const std::invalid_argument& e) {
    ct.Fail("tau_i", e.what());
  }
  c.tau_i_iterations = static_cast<int>(ct.Integer("tau_i_iterations", 3, 1, 100));
  try {
    c.gamma_ddot = GammaDdotModeFromString(ct.String("gamma_ddot", "previous"));
  } catch (const std::invalid_argument& e) {
    ct.Fail("gamma_ddot", e.what());
  }
}

// [simulation]; the --quick horizon into *quick_duration.
void ReadSimulation(const ConfigTable& root, Settings& s, double* quick_duration) {
  const ConfigTable sim = root.Table("simulation");
  s.run.dt = sim.Number("dt", 0.1, Range::Positive());
  s.run.duration = sim.Number("duration", 200.0, Range::Positive());
  *quick_duration = sim.Number("quick_duration", 20.0, Range::Positive());
  // gamma_ddot = "previous" (ideal mode): its finite difference feeds back through tau_i with a
  // gain ~ 1/dt and diverges at small dt (docs/spacecraft.md#gimbal-acceleration).
  if (s.run.servo.mode == GimbalServoMode::kIdeal &&
      s.run.control.gamma_ddot == GammaDdotMode::kPrevious && s.run.dt < kPreviousMinDt)
    sim.Fail("dt",
             "gamma_ddot = \"previous\" is unstable below dt = 0.05 s; use gamma_ddot = "
             "\"neglect\" or an exact gamma_ddot with gimbal_servo = \"first_order\"");
  s.sample_every = sim.Number("sample_every", s.run.dt, Range::Positive());
  s.sample_stride = std::max(1L, std::lround(s.sample_every / s.run.dt));
  if (s.run.duration / s.run.dt > 1e7) sim.Fail("dt", "gives more than 1e7 steps");
  if (s.run.duration / s.run.dt * ServoSubsteps(s.run.servo, s.run.dt) > 1e8)
    sim.Fail("dt", "with the servo substeps gives more than 1e8 RK4 steps");
}

// [initial]: names and angles (deg).
void ReadInitials(const ConfigTable& root, int n, Settings& s) {
  const ConfigTable init = root.Table("initial", true);
  const auto names = init.Strings("names", std::nullopt);
  if (names.empty()) init.Fail("names", "needs at least one initial condition");
  for (const auto& name : names) {
    if (!ValidName(name) || name == "names")
      init.Fail("names", "'" + name + "' is not a valid name (letters, digits, _)");
    for (const auto& i : s.initials)
      if (i.name == name) init.Fail("names", "'" + name + "' is listed twice");
    const auto g = init.Numbers(name, std::nullopt, n);
    Initial ic{name, Eigen::VectorXd(n)};
    for (int i = 0; i < n; ++i) ic.gamma[i] = g[i] * kDeg;
    s.initials.push_back(ic);
  }
}

// [rho_sweep].
void ReadSweep(const ConfigTable& root, Settings& s) {
  const ConfigTable sw = root.Table("rho_sweep");
  s.sweep = sw.Bool("enabled", true);
  for (const auto& name :
       sw.Strings("indices", std::vector<std::string>{"V1", "V2", "V3", "V4", "V5", "V6", "V7"})) {
    try {
      const IndexId id = IndexIdFromString(name);
      if (std::find(s.sweep_indices.begin(), s.sweep_indices.end(), id) != s.sweep_indices.end())
        sw.Fail("indices", "index '" + name + "' is listed twice");
      s.sweep_indices.push_back(id);
    } catch (const std::invalid_argument& e) {
      sw.Fail("indices", e.what());
    }
  }
  s.rho.values = sw.Numbers("values", std::vector<double>{0.01, 0.03, 0.1, 0.3, 1, 3, 10});
  if (s.sweep && s.rho.values.empty()) sw.Fail("values", "needs at least one value");
  for (double v : s.rho.values)
    if (!(v >= 0)) sw.Fail("values", "entries must be >= 0");
  try {
    s.rho.criterion = RhoSweepCriterionFromString(sw.String("criterion", "mean_condition_number"));
  } catch (const std::invalid_argument&) {
    sw.Fail("criterion", "must be \"mean_condition_number\" or \"max_condition_number\"");
  }
  s.rho.rate_bound = sw.Number("rate_bound", 1.0, Range::Positive());
}

// [claims] and [figures].
void ReadClaimsAndFigures(const ConfigTable& root, Settings& s) {
  const ConfigTable cl = root.Table("claims");
  s.run.start_window = cl.Number("start_window", 10.0, Range::NonNegative());
  s.reference_case = cl.String("reference_case", "pinv");
  s.far_larger_factor = cl.Number("far_larger_factor", 3.0, Range::Positive());
  s.realisable_torque = cl.Number("realisable_torque", 1e-6, Range::Positive());
  s.tracking_tolerance = cl.Number("tracking_tolerance", 1e-6, Range::Positive());

  const ConfigTable figs = root.Table("figures");
  s.fig5_initial = figs.String("fig5_initial", s.initials.front().name);
  s.fig6_initial = figs.String("fig6_initial", s.initials.back().name);
  for (const auto& [key, f] : {std::pair<std::string, std::string>{"fig5_initial", s.fig5_initial},
                               {"fig6_initial", s.fig6_initial}}) {
    bool found = false;
    for (const auto& i : s.initials) found |= i.name == f;
    if (!found) figs.Fail(key, "initial condition '" + f + "' is not in initial.names");
  }
  s.figure_cases =
      figs.Strings("cases", std::vector<std::string>{"pinv", "lee-V1", "lee-V2", "lee-V3"});
}

}  // namespace

Settings Read(const Config& cfg, const ExperimentContext& ctx) {
  Settings s;
  const ConfigTable root = cfg.Root();
  s.folder = root.String("output", "spacecraft_control");
  if (!ValidName(s.folder)) root.Fail("output", "must be a folder name (letters, digits, _)");
  s.array = ReadArray(root.Table("array"));
  const int n = s.array.size();

  ReadSpacecraft(root, s);
  ReadController(root, s);
  double quick_duration = 0;
  ReadSimulation(root, s, &quick_duration);
  ReadInitials(root, n, s);
  s.defaults = ReadLawDefaults(root.Table("law"));
  if (s.defaults.W.size() > 0 && s.defaults.W.rows() != n)
    root.Table("law").Fail("W_diag", "expected " + std::to_string(n) + " entries");
  s.cases = ReadCases(root, "cases", s.defaults, &s.skipped);

  ReadSweep(root, s);
  ReadClaimsAndFigures(root, s);
  cfg.Finish();
  if (ctx.quick) s.run.duration = std::min(s.run.duration, quick_duration);
  return s;
}

}  // namespace cmglab::spacecraft_control
