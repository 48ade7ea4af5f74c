// Helpers of the mpc tests (mpc_test.cpp): whether a formulation solver is
// compiled in, the law's options, and one run on a constant command from γ = 0 (the benchmark
// cases const-x/y/xy) with the kinematics plant's Euler step and torque error.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cmglab/solvers/registry.hpp"
#include "cmglab/steering/formulation.hpp"
#include "cmglab/steering/law.hpp"
#include "test_util.hpp"

namespace cmglab::test {

// fn throws std::invalid_argument whose message contains `name`.
inline void ExpectThrowNaming(const std::function<void()>& fn, const std::string& name) {
  try {
    fn();
    ADD_FAILURE() << "no exception for " << name;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

inline bool HaveSolver(const std::string& name) {
  solvers::RegisterAll();
  const auto names = FormulationSolverNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

// One run of the law on a constant command from γ = 0 (the benchmark cases const-x/y/xy), with
// the kinematics plant's Euler step and torque error (lib/src/sim/torque_simulation.cpp).
struct RunStats {
  double max_err = 0, rms_err = 0, min_sigma3 = 1e9;  // until t_end_error
  double min_sigma3_all = 1e9, max_err_all = 0;
  int solves = 0, fallbacks = 0;
  std::vector<double> solve_us, iterations;
  double window_max[3] = {0, 0, 0};  // max error over [0, 1), [1, 2), [2, t_end_error) s
  Eigen::Vector4d final_gamma;
};

inline RunStats RunConst(const LawOptions& o, const Vec3& u, double duration, double t_end_error) {
  const Array a = MakePyramid(4, std::acos(0.6));  // β = 53.13°
  const ArrayModel<4> model(a);
  const auto law = MakeSteeringLaw<4>(o);
  SteerWorkspace<4> ws;
  ws.command_preview = [u](double) { return u; };
  SteerResult<4> r;
  VecN<4> gamma = VecN<4>::Zero();
  Kinematics<4> next;
  RunStats st;
  const double dt = 1e-3;
  long counted = 0;
  double sum = 0;
  for (long k = 0; k < std::lround(duration / dt); ++k) {
    const double t = k * dt;
    law->Compute(model, gamma, u, t, &ws, &r);
    EXPECT_TRUE(r.rates.allFinite());
    const VecN<4> g1 = gamma + dt * r.rates;
    ComputeKinematics(model, g1, &next);
    const double err = (next.F * r.rates - u).norm(), s3 = ws.index_result.singular_values[2];
    st.max_err_all = std::max(st.max_err_all, err);
    st.min_sigma3_all = std::min(st.min_sigma3_all, s3);
    if (t < t_end_error) {
      st.max_err = std::max(st.max_err, err);
      double& w = st.window_max[t < 1 ? 0 : t < 2 ? 1 : 2];
      w = std::max(w, err);
      st.min_sigma3 = std::min(st.min_sigma3, s3);
      sum += err * err;
      ++counted;
    }
    if (r.diagnostics.solver_used) {
      ++st.solves;
      st.solve_us.push_back(r.diagnostics.solver.time_us);
      st.iterations.push_back(r.diagnostics.solver.iterations);
    }
    st.fallbacks += r.diagnostics.fallback;
    gamma = g1;
  }
  st.rms_err = counted ? std::sqrt(sum / counted) : 0;
  st.final_gamma = gamma;
  return st;
}

inline LawOptions MpcOptions(double K, double h, bool preview) {
  LawOptions o;
  o.law = "mpc";
  o.backend = "ipopt";
  o.rate_limit = 2.0;
  o.parameters = {{"mpc.K", K}, {"mpc.h", h}, {"mpc.preview", preview ? 1.0 : 0.0}};
  return o;
}

}  // namespace cmglab::test
