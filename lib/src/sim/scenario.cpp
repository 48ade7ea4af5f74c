// The scenario engine (cmglab/sim/scenario.hpp): names, the paper's scenarios and validation; the
// runs are in scenario_run.cpp.
#include "cmglab/sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cmglab/util.hpp"

namespace cmglab {

std::string PlantName(const ScenarioPlant& p) {
  switch (p.index()) {
    case 0:
      return "gimbal_kinematics";
    case 1:
      return "rate_loop";
    default:
      return "attitude";
  }
}

std::string ToString(Integrator i) { return i == Integrator::kExplicitEuler ? "euler" : "rk4"; }

Integrator IntegratorFromString(std::string_view s) {
  if (s == "euler") return Integrator::kExplicitEuler;
  if (s == "rk4") return Integrator::kRK4;
  throw std::invalid_argument("unknown integrator '" + std::string(s) + "' (known: euler, rk4)");
}

Scenario PaperTorqueScenario() {
  Scenario s;
  s.name = "paper_4_2";
  s.gamma0 = Eigen::VectorXd::Zero(4);
  s.plant = GimbalKinematicsPlant{};
  s.command = TorqueProfile::Paper();
  s.integrator = Integrator::kExplicitEuler;
  s.dt = 0.001;
  s.duration = 40;
  s.recording.stride = 10;
  return s;
}

Scenario PaperRateLoopScenario() {
  Scenario s;
  s.name = "paper_4_3";
  s.gamma0 = Eigen::VectorXd::Zero(4);
  RateLoopPlant p;
  s.command = p.run.control.reference;  // ω^e = 0.1 sin((0.1, 0.2, 0.3) t)
  s.plant = std::move(p);
  s.integrator = Integrator::kRK4;
  s.dt = 0.1;
  s.duration = 200;
  return s;
}

Scenario TorqueScenario(const Array& array, const Eigen::VectorXd& gamma0,
                        const TorqueProfile& command, const LawOptions& law,
                        const TorqueRunOptions& run) {
  Scenario s;
  s.array = array;
  s.gamma0 = gamma0;
  s.plant = GimbalKinematicsPlant{run};
  s.command = command;
  s.law = law;
  s.integrator = Integrator::kExplicitEuler;
  s.dt = run.dt;
  s.duration = run.duration;
  s.recording.series = run.record;
  s.recording.stride = run.sample_stride;
  return s;
}

Scenario RateLoopScenario(const Array& array, const Eigen::VectorXd& gamma0, RateLoopPlant plant,
                          const LawOptions& law) {
  Scenario s;
  s.array = array;
  s.gamma0 = gamma0;
  s.command = plant.run.control.reference;
  s.law = law;
  s.integrator = Integrator::kRK4;
  s.dt = plant.run.dt;
  s.duration = plant.run.duration;
  s.recording.series = plant.run.record;
  s.plant = std::move(plant);
  return s;
}

namespace {

std::string Where(const Scenario& s) {
  return s.name.empty() ? std::string("scenario: ") : "scenario '" + s.name + "': ";
}

// The plant's integrator and recording rules; "" if they hold.
std::string CheckPlant(const Scenario& s) {
  const bool kinematics = std::holds_alternative<GimbalKinematicsPlant>(s.plant);
  const std::string plant = PlantName(s.plant);
  if (kinematics && s.integrator != Integrator::kExplicitEuler)
    return "integrator: the gimbal_kinematics plant integrates by explicit Euler (eq. 24), not " +
           ToString(s.integrator);
  if (!kinematics && s.integrator != Integrator::kRK4)
    return "integrator: the " + plant + " plant integrates by RK4, not " + ToString(s.integrator);
  if (s.recording.stride < 1) return "recording.stride: must be >= 1";
  if (!kinematics && s.recording.stride != 1)
    return "recording.stride: the " + plant + " plant records every step (stride 1)";
  const bool attitude = std::holds_alternative<AttitudeManeuverPlant>(s.plant);
  if (s.command.channels() != 3)
    return "command: expected 3 channels, got " + std::to_string(s.command.channels());
  if (attitude && !s.command.IsZero())
    return "command: the attitude plant tracks its target attitude (run.q_target); the profile "
           "must be zero";
  std::string error;
  if (const auto* r = std::get_if<RateLoopPlant>(&s.plant); r && !r->run.control.IsValid(&error))
    return "plant: " + error;
  if (const auto* a = std::get_if<AttitudeManeuverPlant>(&s.plant)) {
    if (!a->plant.IsValid(&error)) return "plant: " + error;
    if (!a->run.IsValid(&error)) return "plant.run: " + error;
  }
  return "";
}

}  // namespace

std::string ValidateScenario(const Scenario& s) {
  const int n = s.array.size();
  if (s.gamma0.size() != 0 && s.gamma0.size() != n)
    return Where(s) + "gamma0: expected " + std::to_string(n) + " angles, got " +
           std::to_string(s.gamma0.size());
  for (Eigen::Index i = 0; i < s.gamma0.size(); ++i)
    if (!std::isfinite(s.gamma0[i]))
      return Where(s) + "gamma0[" + std::to_string(i) + "]: not a finite number";
  if (!(s.dt > 0) || !std::isfinite(s.dt)) return Where(s) + "dt: must be a finite number > 0";
  if (!(s.duration > 0) || !std::isfinite(s.duration))
    return Where(s) + "duration: must be a finite number > 0";
  if (s.duration / s.dt > 1e8) return Where(s) + "dt: gives more than 1e8 steps";
  if (!(s.rate_limit >= 0) || !std::isfinite(s.rate_limit))
    return Where(s) + "rate_limit: must be a finite number >= 0";
  if (std::string e = CheckPlant(s); !e.empty()) return Where(s) + e;
  if (FindSteeringLaw(s.law.law) == nullptr)
    return Where(s) + "law: unknown steering law '" + s.law.law +
           "' (known: " + Join(SteeringLawNames(), ", ") + ")";
  const std::vector<std::string> backends = KnownSteeringBackendNames();
  if (std::find(backends.begin(), backends.end(), s.law.backend) == backends.end())
    return Where(s) + "law: unknown back-end '" + s.law.backend +
           "' (known: " + Join(backends, ", ") + ")";
  if (std::string e; !s.law.IsValid(&e)) return Where(s) + "law: " + e;
  return "";
}

}  // namespace cmglab
