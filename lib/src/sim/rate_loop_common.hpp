// Shared by the two §4.3 rate loops (spacecraft_simulation.cpp: the paper's idealised gimbals;
// spacecraft_servo_loop.cpp: the gimbal servo): the input checks and the recorded series.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "cmglab/sim/spacecraft_simulation.hpp"

namespace cmglab::internal {

// Throws std::invalid_argument naming the first bad input: controller options, dt, duration, the
// number of initial gimbal angles, non-finite initial state.
template <int N>
void CheckRateRunInputs(const SpacecraftModel<N>& m, const VecN<N>& gamma0, const Vec3& omega0,
                        const SpacecraftRunOptions& o) {
  std::string error;
  if (!o.control.IsValid(&error)) throw std::invalid_argument("spacecraft run: " + error);
  if (!(o.dt > 0) || !std::isfinite(o.dt) || !(o.duration >= 0) || !std::isfinite(o.duration))
    throw std::invalid_argument("spacecraft run: dt must be > 0 and duration >= 0");
  if (gamma0.size() != m.size())
    throw std::invalid_argument("spacecraft run: expected " + std::to_string(m.size()) +
                                " initial gimbal angles, got " + std::to_string(gamma0.size()));
  if (!gamma0.allFinite() || !omega0.allFinite())
    throw std::invalid_argument("spacecraft run: initial state must be finite");
}

// Room for `rows` rows of n gimbals (the loops then allocate nothing per step).
inline void ReserveSeries(int n, long rows, SpacecraftSeries* ser) {
  ser->n = n;
  for (auto* v : {&ser->t, &ser->condition_number, &ser->rate_norm, &ser->tracking_error,
                  &ser->torque_error, &ser->momentum_norm})
    v->reserve(rows);
  ser->omega.reserve(3 * rows);
  ser->omega_e.reserve(3 * rows);
  ser->gamma.reserve(n * rows);
  ser->rates.reserve(n * rows);
}

// The scalars of one row, in the order of SpacecraftSeries.
struct SeriesScalars {
  double t, condition_number, rate_norm, tracking_error, torque_error, momentum_norm;
};

template <int N>
void AppendSeriesRow(const SeriesScalars& v, const Vec3& omega, const Vec3& omega_e,
                     const VecN<N>& gamma, const VecN<N>& rates, SpacecraftSeries* ser) {
  ser->t.push_back(v.t);
  ser->condition_number.push_back(v.condition_number);
  ser->rate_norm.push_back(v.rate_norm);
  ser->tracking_error.push_back(v.tracking_error);
  ser->torque_error.push_back(v.torque_error);
  ser->momentum_norm.push_back(v.momentum_norm);
  for (int i = 0; i < 3; ++i) ser->omega.push_back(omega[i]);
  for (int i = 0; i < 3; ++i) ser->omega_e.push_back(omega_e[i]);
  for (Eigen::Index i = 0; i < gamma.size(); ++i) ser->gamma.push_back(gamma[i]);
  for (Eigen::Index i = 0; i < rates.size(); ++i) ser->rates.push_back(rates[i]);
}

}  // namespace cmglab::internal
