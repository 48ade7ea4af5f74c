// The scenario engine: one description of a simulation run and one entry point that runs it, for
// every experiment, the CLI and the Python module.
//
// A scenario is
//   array       the CMG cluster (cmglab/array.hpp) and its initial gimbal angles γ(0);
//   plant       what the law's rates drive (ScenarioPlant below):
//                 GimbalKinematicsPlant  γ̇ = the law's rates, γ integrated directly (§4.2);
//                 RateLoopPlant          the spacecraft rate loop of eq. (25) (§4.3);
//                 AttitudeManeuverPlant  an attitude slew under quaternion feedback
//                                        (docs/benchmarks.md#plant);
//   command     the function of time the plant tracks: u^c(t) for the kinematics plant, ω^e(t)
//               for the rate loop (TorqueProfile, three channels); the attitude plant tracks its
//               target attitude instead (the profile must be zero);
//   law         the steering law by name and options (LawOptions; any registered law or solver
//               back-end), with an optional gimbal-rate limit;
//   integrator  explicit Euler (eq. 24) for the kinematics plant, RK4 for the other two;
//   horizon     step Δt and duration;
//   recording   whether the per-step series are kept, and every how many steps (kinematics).
//
// RunScenario returns a typed result: the statistics every plant reports with one meaning
// (ScenarioSummary), the series every plant records (ScenarioSeries), and the plant's own full
// result (its statistics and series, ScenarioResult::detail). It runs the same code as the
// plant's Run function (RunTorqueGeneration, RunRateControl, RunAttitudeManeuver), so its numbers
// are those bit for bit. A new plant is one more alternative of ScenarioPlant, one Run branch and
// one conversion in scenario.cpp; the existing plants are untouched.
//
//   cmglab::Scenario s = cmglab::PaperTorqueScenario();   // §4.2: pyramid, u^c, lee-V3, 40 s
//   s.law.index = cmglab::IndexId::kV2;
//   cmglab::ScenarioResult r = cmglab::RunScenario(s);
//   double e = r.summary.max_torque_error;
//   const auto& detail = std::get<cmglab::TorqueRunResult>(r.detail);   // every §4.2 statistic
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "cmglab/sim/attitude_simulation.hpp"
#include "cmglab/sim/spacecraft_simulation.hpp"
#include "cmglab/sim/torque_profile.hpp"
#include "cmglab/sim/torque_simulation.hpp"
#include "cmglab/steering/law.hpp"

namespace cmglab {

// §4.2: γ̇ = the law's rates for u^c(t), γ by explicit Euler (eq. 24). `run` holds the event
// thresholds of TorqueRunStats (error_threshold, favourable_condition, ill_conditioned,
// encounter_condition); its dt, duration, sample_stride and record come from the scenario.
struct GimbalKinematicsPlant {
  TorqueRunOptions run;
};

// §4.3: the rate loop of eq. (25) on a spacecraft (cmglab/dynamics/spacecraft.hpp), RK4. `run`
// holds K_P, the τ_i and γ̈ choices, the servo and the control sampling; its dt, duration, record
// and control.reference (= the scenario's command, ω^e) come from the scenario.
struct RateLoopPlant {
  SpacecraftParameters params;
  TorqueProfile external_torque;   // τ_e (zero: the paper)
  Vec3 omega0{0.01, 0.05, -0.01};  // rad/s (§4.3)
  SpacecraftRunOptions run;
};

// An attitude manoeuvre (cmglab/sim/attitude_simulation.hpp): `run` holds q0, q_target, ω0, the
// feedback gains, the rate-limit mode, the acceleration limit and the settling band; its dt,
// duration, rate_limit and record come from the scenario.
struct AttitudeManeuverPlant {
  AttitudePlant plant;
  AttitudeRunOptions run;
};

using ScenarioPlant = std::variant<GimbalKinematicsPlant, RateLoopPlant, AttitudeManeuverPlant>;
// "gimbal_kinematics" | "rate_loop" | "attitude"
std::string PlantName(const ScenarioPlant& p);

enum class Integrator { kExplicitEuler, kRK4 };
std::string ToString(Integrator i);                   // "euler" | "rk4"
Integrator IntegratorFromString(std::string_view s);  // throws std::invalid_argument

struct ScenarioRecording {
  bool series = true;  // keep the per-step series (off for Monte Carlo and sweeps)
  // Kinematics plant: one row every `stride` steps, with the peaks of the steps it stands for
  // (TorqueSample). The other plants record every step (stride must be 1).
  long stride = 1;
};

struct Scenario {
  std::string name;  // for messages
  Array array = MakePyramid(4, kDefaultSkew);
  Eigen::VectorXd gamma0;  // rad; empty = zeros
  ScenarioPlant plant;
  TorqueProfile command;  // u^c (kinematics) or ω^e (rate loop); zero for the attitude plant
  LawOptions law;
  // Gimbal-rate limit (rad/s per gimbal; 0 = off). Kinematics and rate loop: the law's own limit
  // (LawOptions::rate_limit, the whole vector scaled) when the law sets none. Attitude: the
  // plant's limit (AttitudeRunOptions::rate_limit_mode), applied to the law's rates.
  double rate_limit = 0;
  Integrator integrator = Integrator::kExplicitEuler;
  double dt = 0.001, duration = 40;  // s
  ScenarioRecording recording;
};

// The paper's scenarios: §4.2 (pyramid at γ = 0, u^c of TorqueProfile::Paper(), lee-V3, explicit
// Euler, Δt = 0.001 s, 40 s, a row every 10 steps) and §4.3 (Table 1 spacecraft, ω^e = 0.1
// sin((0.1, 0.2, 0.3) t), RK4, Δt = 0.1 s, 200 s). The law is LawOptions' default (lee, V3).
Scenario PaperTorqueScenario();
Scenario PaperRateLoopScenario();
// The kinematics-plant scenario of a TorqueRunOptions: its dt, duration, sample_stride (as
// recording.stride), record and thresholds, explicit Euler, no scenario rate limit.
Scenario TorqueScenario(const Array& array, const Eigen::VectorXd& gamma0,
                        const TorqueProfile& command, const LawOptions& law,
                        const TorqueRunOptions& run);
// The rate-loop scenario of a plant (its run's dt, duration and record), the command ω^e taken
// from plant.run.control.reference, RK4, no scenario rate limit.
Scenario RateLoopScenario(const Array& array, const Eigen::VectorXd& gamma0, RateLoopPlant plant,
                          const LawOptions& law);

// Empty string if the scenario can run, else one line naming the field and what is wrong: the
// number of angles, a non-finite angle, dt or duration, more than 1e8 steps, an integrator the
// plant does not have, a command with other than three channels or one given to the attitude
// plant, a stride the plant does not record with, invalid law options.
std::string ValidateScenario(const Scenario& s);

// Statistics every plant reports, with one meaning.
struct ScenarioSummary {
  long steps = 0;
  double horizon = 0;  // s simulated
  // Torque error |F γ̇ − u| in units of the rotor momentum per second (h for the kinematics and
  // attitude plants, I_wh Ω for the rate loop): max and rms over the steps (rate loop: the rows
  // k = 0…steps).
  double max_torque_error = 0, rms_torque_error = 0;
  long fallback_steps = 0;
  // The steps whose law solved an optimisation problem (a solver back-end, mpc), the median and
  // largest wall time of a solve (µs; not bit-reproducible) and the median and largest iteration
  // count; −1 without any solve.
  long solves = 0;
  double solve_us_median = -1, solve_us_max = -1, iterations_median = -1, iterations_max = -1;
  // Rate-bounded eq. (8) steps whose torque equality was infeasible within the bound, solved as
  // the penalty problem instead (SolverSummary::torque_relaxed).
  long relaxed_solves = 0;
  // Relative angular-momentum drift (the plant's definition); absent for the kinematics plant,
  // which has no momentum.
  std::optional<double> momentum_drift;
  Eigen::VectorXd final_gamma;
  double seconds = 0;  // wall time of the loop (not bit-reproducible)
};

// One row per recorded step (every step for the rate loop and the attitude plant; every
// recording.stride-th step for the kinematics plant). Empty unless recording.series.
struct ScenarioSeries {
  int n = 0;  // CMGs
  std::vector<double> t;
  std::vector<double> torque_error;  // units as ScenarioSummary
  // |u| of the command the law was given. Rate loop: the series keeps |F γ̇ − u| but not u, so
  // this is the bound |F γ̇| + error ≥ |u|.
  std::vector<double> u_norm;
  std::vector<double> sigma3;        // smallest singular value of F(γ)
  std::vector<double> max_abs_rate;  // max_i |γ̇_i| (rad/s)
  // The rate limit acted: kinematics and rate loop: max_i |γ̇_i| reached it (within 1e-12);
  // attitude: the plant's limit or the servo changed the law's rates.
  std::vector<char> rate_limited;
  std::vector<double> gamma;               // n per row (rad)
  std::vector<double> attitude_error_deg;  // attitude plant only
  size_t size() const { return t.size(); }
};

struct ScenarioResult {
  std::string plant;  // PlantName
  LawOptions law;     // the options the law ran with (a back-end sets its own Hessian mode)
  ScenarioSummary summary;
  ScenarioSeries series;
  std::variant<TorqueRunResult, SpacecraftRunResult, AttitudeRunResult> detail;
};

// Runs the scenario with the law its options name (MakeSteeringLaw; the 4-CMG fixed-size path for
// a 4-CMG array, else the dynamic-size one — the same numbers either way). Throws
// std::invalid_argument with ValidateScenario's message for an invalid scenario, and what the law
// or the plant throws.
ScenarioResult RunScenario(const Scenario& s);
// The same with a law made by the caller (for N = 4 the array must have 4 CMGs); s.law is then
// ignored and the result reports the law's own options. For the kinematics and rate-loop plants a
// scenario rate limit must be the law's own (std::invalid_argument if the law has none).
template <int N>
ScenarioResult RunScenario(const Scenario& s, const SteeringLaw<N>& law);

}  // namespace cmglab
