// One (case, law) of the steering benchmark suite as a scenario of the library's engine.
#include <algorithm>

#include "cmglab/sim/scenario.hpp"
#include "steering_benchmarks.hpp"

namespace cmglab::bench {

std::string ToString(CaseKind k) {
  switch (k) {
    case CaseKind::kConstantTorque:
      return "constant_torque";
    case CaseKind::kAttitude:
      return "attitude";
    case CaseKind::kTorqueGeneration:
      return "paper_4_2";
    case CaseKind::kSpacecraftControl:
      return "paper_4_3";
  }
  return "?";
}

// The scenario of a (case, law) pair (cmglab/sim/scenario.hpp).
Scenario ToScenario(const CaseSpec& c, const LawOptions& law, double duration) {
  Scenario s;
  s.name = c.name;
  s.array = c.array;
  s.gamma0 = c.gamma0;
  s.law = law;
  // The case's gimbal-rate limit, unless the case name sets one (-rl<r>); applied by the
  // attitude plant itself for attitude cases.
  s.rate_limit = c.rate_limit;
  s.dt = c.dt;
  s.duration = duration;
  switch (c.kind) {
    case CaseKind::kConstantTorque:
    case CaseKind::kTorqueGeneration:
      // §4.2's explicit-Euler torque simulation (eq. 24) with a constant or sinusoidal u.
      s.plant = GimbalKinematicsPlant{};
      s.integrator = Integrator::kExplicitEuler;
      s.command =
          c.kind == CaseKind::kConstantTorque ? TorqueProfile::Constant(c.torque) : c.sinusoid;
      break;
    case CaseKind::kAttitude:
      s.plant = AttitudeManeuverPlant{c.plant, c.attitude};
      s.integrator = Integrator::kRK4;
      break;
    case CaseKind::kSpacecraftControl: {
      // §4.3: the rate loop of eq. (25) on the Table 1 spacecraft (RK4, Δt = 0.1 s).
      RateLoopPlant p;
      p.params.inertia = InertiaModelFromString(c.inertia_model);
      s.command = p.run.control.reference;
      s.plant = std::move(p);
      s.integrator = Integrator::kRK4;
      break;
    }
  }
  return s;
}

Trace RunBenchCase(const CaseSpec& c, const LawOptions& law, double max_duration) {
  const double duration = max_duration > 0 ? std::min(c.duration, max_duration) : c.duration;
  return RunScenario(ToScenario(c, law, duration));
}

}  // namespace cmglab::bench
