// Batched torque generation (lib/src/sim/torque_batch4.cpp) against the scalar loop: every field
// of every run's statistics the same bits, on both compiled variants, including runs whose steps
// leave the common path (the pseudo-inverse fallback at a singular start, the nearly repeated
// eigenvalue pair at γ = 0); a perturbed lane is caught; what the batch cannot reproduce is
// refused, not approximated.
#include "cmglab/sim/torque_batch.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cmglab/array.hpp"
#include "cmglab/sim/torque_profile.hpp"
#include "cmglab/sim/torque_simulation.hpp"
#include "cmglab/steering/law.hpp"

namespace {
namespace torque_batch {  // a unity batch shares the anonymous namespace with torque_loop_test
using namespace cmglab;

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The fields that differ between two runs' statistics ("" if none; `seconds` is wall time).
std::string Differences(const TorqueRunStats& a, const TorqueRunStats& b) {
  std::string d;
  auto real = [&](const char* name, double x, double y) {
    if (!SameBits(x, y)) d += std::string(" ") + name;
  };
  auto count = [&](const char* name, long x, long y) {
    if (x != y) d += std::string(" ") + name;
  };
  count("steps", a.steps, b.steps);
  real("max_torque_error", a.max_torque_error, b.max_torque_error);
  real("rms_torque_error", a.rms_torque_error, b.rms_torque_error);
  real("max_condition_number", a.max_condition_number, b.max_condition_number);
  real("mean_condition_number", a.mean_condition_number, b.mean_condition_number);
  real("max_rate_norm", a.max_rate_norm, b.max_rate_norm);
  real("min_sigma3", a.min_sigma3, b.min_sigma3);
  real("max_index_value", a.max_index_value, b.max_index_value);
  real("fraction_favourable", a.fraction_favourable, b.fraction_favourable);
  real("max_solver_deviation", a.max_solver_deviation, b.max_solver_deviation);
  real("solver_time_us", a.solver_time_us, b.solver_time_us);
  count("b_indefinite_steps", a.b_indefinite_steps, b.b_indefinite_steps);
  count("b_modified_steps", a.b_modified_steps, b.b_modified_steps);
  count("fallback_steps", a.fallback_steps, b.fallback_steps);
  count("limited_steps", a.limited_steps, b.limited_steps);
  count("rate_limited_steps", a.rate_limited_steps, b.rate_limited_steps);
  count("singular_steps", a.singular_steps, b.singular_steps);
  count("nonfinite_steps", a.nonfinite_steps, b.nonfinite_steps);
  count("solver_steps", a.solver_steps, b.solver_steps);
  count("solver_fallback_steps", a.solver_fallback_steps, b.solver_fallback_steps);
  count("encounters", a.encounters, b.encounters);
  count("excess_error_steps", a.excess_error_steps, b.excess_error_steps);
  count("excess_error_episodes", a.excess_error_episodes, b.excess_error_episodes);
  count("excess_error_ill_conditioned_steps", a.excess_error_ill_conditioned_steps,
        b.excess_error_ill_conditioned_steps);
  count("solves", static_cast<long>(a.solves.time_us.size()),
        static_cast<long>(b.solves.time_us.size()));
  bool gamma = a.final_gamma.size() == b.final_gamma.size();
  for (int i = 0; gamma && i < a.final_gamma.size(); ++i)
    gamma = SameBits(a.final_gamma[i], b.final_gamma[i]);
  if (!gamma) d += " final_gamma";
  return d;
}

// Two sinusoids per axis with random a, ω, φ (the Monte Carlo's kind of profile).
TorqueProfile RandomProfile(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> a(0.2, 0.6), w(1.0, 3.0), phi(-3.1, 3.1);
  TorqueProfile p;
  for (int c = 0; c < 3; ++c)
    for (int m = 0; m < 2; ++m) p.AddSinusoid(c, a(*rng), w(*rng), phi(*rng));
  return p;
}

// The Monte Carlo's settings (experiments/runner/monte_carlo_config.cpp).
TorqueRunOptions MonteCarloRun(double duration, bool recurrence) {
  TorqueRunOptions run;
  run.dt = 0.001;
  run.duration = duration;
  run.record = false;
  run.report_index = false;
  run.torque_recurrence = recurrence;
  return run;
}

struct Runs {
  std::vector<VecN<4>> starts;
  std::vector<TorqueProfile> torque;
};

// Eight runs: random starts, plus γ = 0 (κ = 2: a repeated pair of FFᵀ) and the pyramid's
// singular (90°, 0, −90°, 0) (the pseudo-inverse fallback).
Runs EightRuns() {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  Runs r;
  for (int k = 0; k < 8; ++k) {
    VecN<4> g;
    for (int i = 0; i < 4; ++i) g[i] = angle(rng);
    r.starts.push_back(g);
    r.torque.push_back(RandomProfile(&rng));
  }
  r.starts[1].setZero();
  r.starts[6] = VecN<4>(std::numbers::pi / 2, 0, -std::numbers::pi / 2, 0);
  return r;
}

TorqueRunStats Scalar(const LawOptions& o, const ArrayModel<4>& model, const VecN<4>& g0,
                      const TorqueProfile& u, const TorqueRunOptions& run) {
  const auto law = MakeSteeringLaw<4>(o);
  return RunTorqueGeneration<4>(*law, model, g0, u, run).stats;
}

std::vector<bool> Variants() {
  std::vector<bool> v = {false};
  if (torque_batch_detail::HasAvx2()) v.push_back(true);
  return v;
}

TEST(TorqueBatch, EveryLaneIsTheScalarRunBitForBit) {
  const ArrayModel<4> model(MakePyramid(4, kDefaultSkew));
  const Runs runs = EightRuns();
  LawOptions lee_v3, lee_v3_limited;
  lee_v3.law = lee_v3_limited.law = "lee";
  lee_v3.index = lee_v3_limited.index = IndexId::kV3;
  lee_v3_limited.limiter_threshold = 0.1;
  LawOptions lee_v5 = lee_v3, lee_v5_limited = lee_v3;
  lee_v5.index = lee_v5_limited.index = IndexId::kV5;
  lee_v5_limited.limiter_threshold = 0.1;
  LawOptions lee_v1 = lee_v3, lee_v2 = lee_v3, lee_v2_limited = lee_v3, lee_v4 = lee_v3,
             lee_v6 = lee_v3;
  lee_v1.index = IndexId::kV1;
  lee_v4.index = IndexId::kV4;
  lee_v6.index = IndexId::kV6;
  lee_v2.index = lee_v2_limited.index = IndexId::kV2;
  lee_v2_limited.limiter_threshold = 0.1;
  std::vector<std::pair<std::string, LawOptions>> laws = {{"lee-V1", lee_v1},
                                                          {"lee-V2", lee_v2},
                                                          {"lee-V2-th0.1", lee_v2_limited},
                                                          {"lee-V4", lee_v4},
                                                          {"lee-V6", lee_v6},
                                                          {"lee-V3", lee_v3},
                                                          {"lee-V3-th0.1", lee_v3_limited},
                                                          {"lee-V5", lee_v5},
                                                          {"lee-V5-th0.1", lee_v5_limited}};
  for (const char* law : {"pinv", "sr", "sda", "lg"}) {
    LawOptions o;
    o.law = law;
    laws.push_back({law, o});
  }
  for (const auto& [name, o] : laws) {
    long fallbacks = 0, limited = 0;
    for (bool recurrence : {true, false}) {
      const TorqueRunOptions run = MonteCarloRun(1.5, recurrence);
      ASSERT_TRUE(HasTorqueBatchKernel(o, run)) << name;
      std::vector<TorqueRunStats> scalar;
      for (size_t k = 0; k < runs.starts.size(); ++k)
        scalar.push_back(Scalar(o, model, runs.starts[k], runs.torque[k], run));
      for (bool avx2 : Variants()) {
        for (size_t group = 0; group < 8; group += 4) {
          const TorqueProfile* u[4];
          for (int j = 0; j < 4; ++j) u[j] = &runs.torque[group + j];
          TorqueRunStats batch[4];
          ASSERT_TRUE(
              torque_batch_detail::RunVariant(avx2, o, model, &runs.starts[group], u, run, batch));
          for (int j = 0; j < 4; ++j) {
            EXPECT_EQ(Differences(batch[j], scalar[group + j]), "")
                << name << ", run " << group + j << (avx2 ? ", avx2" : ", baseline")
                << (recurrence ? ", recurrence" : ", libm");
          }
        }
      }
      for (const TorqueRunStats& s : scalar)
        fallbacks += s.fallback_steps, limited += s.limited_steps;
    }
    // pinv, lg and lee fall back at the singular start (sr's and sda's λ keep their inverses
    // finite), and the
    // limiter acts: the comparison above covers the lanes that leave the common path.
    if (name != "sr" && name != "sda") {
      EXPECT_GT(fallbacks, 0) << name;
    }
    if (name.find("-th") != std::string::npos) {
      EXPECT_GT(limited, 0) << name;
    }
  }
}

// A perturbed lane is seen in that lane only: the lanes do not share state, and the comparison
// is sharp enough to notice one run that differs in its start by 1e-12 rad.
TEST(TorqueBatch, APerturbedLaneDiffersAndOnlyThatLane) {
  const ArrayModel<4> model(MakePyramid(4, kDefaultSkew));
  const Runs runs = EightRuns();
  LawOptions o;
  o.law = "pinv";
  const TorqueRunOptions run = MonteCarloRun(1.0, true);
  std::vector<VecN<4>> starts(runs.starts.begin() + 2, runs.starts.begin() + 6);
  starts[2][1] += 1e-12;
  const TorqueProfile* u[4];
  for (int j = 0; j < 4; ++j) u[j] = &runs.torque[2 + j];
  TorqueRunStats batch[4];
  ASSERT_TRUE(RunTorqueGenerationBatch4(o, model, starts.data(), u, run, batch));
  for (int j = 0; j < 4; ++j) {
    const std::string d =
        Differences(batch[j], Scalar(o, model, runs.starts[2 + j], runs.torque[2 + j], run));
    if (j == 2) {
      EXPECT_NE(d.find("final_gamma"), std::string::npos) << d;
    } else {
      EXPECT_EQ(d, "") << "lane " << j;
    }
  }
}

TEST(TorqueBatch, WhatTheKernelDoesNotReproduceIsRefused) {
  LawOptions o;
  o.law = "pinv";
  const TorqueRunOptions run = MonteCarloRun(1.0, true);
  std::string why;
  EXPECT_TRUE(HasTorqueBatchKernel(o, run, &why)) << why;
  LawOptions lee = o;
  lee.law = "lee";
  lee.index = IndexId::kV7;
  EXPECT_FALSE(HasTorqueBatchKernel(lee, run, &why));
  EXPECT_NE(why.find("lee-V1 to V6"), std::string::npos) << why;
  LawOptions exact = lee;
  exact.index = IndexId::kV1;
  EXPECT_TRUE(HasTorqueBatchKernel(exact, run));
  exact.hessian = HessianMode::kExact;
  EXPECT_FALSE(HasTorqueBatchKernel(exact, run));
  LawOptions weighted = lee;
  weighted.index = IndexId::kV3;
  EXPECT_TRUE(HasTorqueBatchKernel(weighted, run));
  weighted.W = Eigen::MatrixXd::Identity(4, 4);
  EXPECT_FALSE(HasTorqueBatchKernel(weighted, run));
  LawOptions floored = lee;
  floored.index = IndexId::kV3;
  floored.b_eigenvalue_floor = true;
  EXPECT_FALSE(HasTorqueBatchKernel(floored, run));
  LawOptions dsea = o;
  dsea.law = "dsea";
  EXPECT_FALSE(HasTorqueBatchKernel(dsea, run));
  LawOptions limited = o;
  limited.rate_limit = 1.0;
  EXPECT_FALSE(HasTorqueBatchKernel(limited, run));
  TorqueRunOptions recorded = run;
  recorded.record = true;
  EXPECT_FALSE(HasTorqueBatchKernel(o, recorded));
  TorqueRunOptions reported = run;
  reported.report_index = true;
  EXPECT_FALSE(HasTorqueBatchKernel(o, reported));
  TorqueRunOptions encounters = run;
  encounters.encounter_condition = 20;
  EXPECT_FALSE(HasTorqueBatchKernel(o, encounters));

  const ArrayModel<4> model(MakePyramid(4, kDefaultSkew));
  Runs runs = EightRuns();
  const TorqueProfile* u[4];
  for (int j = 0; j < 4; ++j) u[j] = &runs.torque[j];
  TorqueRunStats batch[4];
  EXPECT_THROW(RunTorqueGenerationBatch4(lee, model, runs.starts.data(), u, run, batch),
               std::invalid_argument);
  // Profiles of another shape in one lane, a non-finite or out-of-range angle: not run (the
  // scalar loop takes libm's sin/cos there, or throws).
  TorqueProfile three_terms = runs.torque[3];
  three_terms.AddSinusoid(1, 0.1, 2.0, 0.0);
  u[3] = &three_terms;
  EXPECT_FALSE(RunTorqueGenerationBatch4(o, model, runs.starts.data(), u, run, batch));
  u[3] = &runs.torque[3];
  runs.starts[2][0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(RunTorqueGenerationBatch4(o, model, runs.starts.data(), u, run, batch));
  runs.starts[2][0] = 2e5;
  EXPECT_FALSE(RunTorqueGenerationBatch4(o, model, runs.starts.data(), u, run, batch));
  EXPECT_EQ(batch[0].steps, 0);  // untouched
}

}  // namespace torque_batch
}  // namespace
