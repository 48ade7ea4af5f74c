// Spacecraft dynamics with CMGs (paper eqs. 4–6, 25; lib/include/cmglab/dynamics/spacecraft.hpp):
//   - eqs. (4)–(5) against an independent transcription on independent kinematics;
//   - the consistent model against Euler's equation dL/dt + ω × L = τ_e by finite differences
//     (and the paper model failing it by exactly the (I_ch − I_cf) term);
//   - physics test 1: controller off, consistent inertia, no τ_e, gimbals at prescribed sinusoidal
//     rates — |L| conserved to ≤ 1e-9 relative over 1000 s with RK4 at Δt = 0.0025 s;
//   - physics test 2: the paper inertia model in the same run — its drift, printed;
//   - physics test 3: the closed loop of eq. (25) gives J_T ω̇ = −K_P J_T (ω − ω^e) when the law
//     meets the torque exactly, and does not when a rate limit cuts the torque;
//   - RK4 order, N = 4 against N = kDynamic, option checks.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "cmglab/dynamics/spacecraft.hpp"
#include "cmglab/sim/spacecraft_simulation.hpp"
#include "test_util.hpp"

namespace cmglab::test {
namespace {

void ReportDynamics(const std::string& key, double value) {
  ::testing::Test::RecordProperty(key, std::to_string(value));
  std::cout << "[ measured ] " << key << " = " << value << std::endl;
}

SpacecraftParameters Params(InertiaModel m) {
  SpacecraftParameters p;
  p.inertia = m;
  return p;
}

Array Pyramid() { return MakePyramid(4, kPaperSkew); }

// Total CMG inertia Σ (I_cg g gᵀ + I_ch h hᵀ + I_cf f fᵀ) on the reference kinematics.
Eigen::Matrix3d CmgInertia(const SpacecraftParameters& p, const Array& a, const RefKinematics& k) {
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  for (int i = 0; i < a.size(); ++i) {
    const Eigen::Vector3d g = a.g().col(i), h = k.H.col(i), f = k.F.col(i);
    s += p.I_cg * g * g.transpose() + p.I_ch * h * h.transpose() + p.I_cf * f * f.transpose();
  }
  return s;
}

// J_T as the test understands each model: constant (paper) or J_T − ΣI_c(0) + ΣI_c(γ).
Eigen::Matrix3d RefInertia(const SpacecraftParameters& p, const Array& a,
                           const Eigen::VectorXd& gamma) {
  if (p.inertia == InertiaModel::kPaper) return p.J_T;
  const RefKinematics k0 = RotatedKinematics(a, Eigen::VectorXd::Zero(a.size()));
  return p.J_T - CmgInertia(p, a, k0) + CmgInertia(p, a, RotatedKinematics(a, gamma));
}

// Eqs. (4)–(5) transcribed term by term with loops over the CMGs.
Eigen::Vector3d RefOmegaDot(const SpacecraftParameters& p, const Array& a,
                            const Eigen::VectorXd& gamma, const Eigen::Vector3d& w,
                            const Eigen::VectorXd& rate, const Eigen::VectorXd& acc,
                            const Eigen::Vector3d& tau_e) {
  const RefKinematics k = RotatedKinematics(a, gamma);
  const Eigen::Matrix3d J = RefInertia(p, a, gamma);
  const double hw = p.I_wh * p.Omega;
  Eigen::Vector3d tau_i = Eigen::Vector3d::Zero(), cmg = Eigen::Vector3d::Zero(),
                  sum_momentum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d turning = Eigen::Matrix3d::Zero();
  for (int i = 0; i < a.size(); ++i) {
    const Eigen::Vector3d g = a.g().col(i), h = k.H.col(i), f = k.F.col(i);
    tau_i -= p.I_cg * acc[i] * g;
    sum_momentum += p.I_cg * rate[i] * g + hw * h;
    turning += rate[i] * (f * h.transpose() + h * f.transpose());
    cmg += rate[i] * f;
  }
  tau_i -= w.cross(sum_momentum);
  tau_i -= (p.I_ch - p.I_cf) * turning * w;
  const Eigen::Vector3d rhs = -w.cross(J * w) - hw * cmg + tau_i + tau_e;
  return J.lu().solve(rhs);
}

// L = J_T ω + I_cg Σ γ̇_i g_i + I_wh Ω Σ h_i on the reference kinematics.
Eigen::Vector3d RefMomentum(const SpacecraftParameters& p, const Array& a,
                            const Eigen::VectorXd& gamma, const Eigen::Vector3d& w,
                            const Eigen::VectorXd& rate) {
  const RefKinematics k = RotatedKinematics(a, gamma);
  Eigen::Vector3d L = RefInertia(p, a, gamma) * w;
  for (int i = 0; i < a.size(); ++i)
    L += p.I_cg * rate[i] * a.g().col(i) + p.I_wh * p.Omega * k.H.col(i);
  return L;
}

struct State {
  Eigen::VectorXd gamma, rate, acc;
  Eigen::Vector3d omega;
};

State RandomState(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-1, 1);
  State s{RandomGamma(rng, n), Eigen::VectorXd(n), Eigen::VectorXd(n), {}};
  for (int i = 0; i < n; ++i) s.rate[i] = 0.5 * u(rng), s.acc[i] = 0.3 * u(rng);
  s.omega = Eigen::Vector3d(0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng));
  return s;
}

class ModelTest : public ::testing::TestWithParam<InertiaModel> {};

TEST_P(ModelTest, Eq4MatchesIndependentTranscription) {
  const SpacecraftParameters p = Params(GetParam());
  const Array a = Pyramid();
  const Eigen::Vector3d tau_e(0.01, -0.02, 0.03);
  const TorqueProfile te = TorqueProfile::Constant(tau_e);
  const SpacecraftModel<4> m4(a, p, te);
  const SpacecraftModel<kDynamic> md(a, p, te);
  std::mt19937_64 rng(Seed("eq4" + ToString(GetParam())));
  for (int trial = 0; trial < 50; ++trial) {
    const State s = RandomState(rng, 4);
    SpacecraftState<4> st4;
    SpacecraftState<kDynamic> std_;
    ComputeSpacecraftState<4>(m4, s.gamma, &st4);
    ComputeSpacecraftState<kDynamic>(md, s.gamma, &std_);
    const Eigen::Vector3d ref = RefOmegaDot(p, a, s.gamma, s.omega, s.rate, s.acc, tau_e);
    const Vec3 w4 = AngularAcceleration<4>(m4, st4, s.omega, s.rate, s.acc, te(0.0));
    const Vec3 wd = AngularAcceleration<kDynamic>(md, std_, s.omega, s.rate, s.acc, te(0.0));
    EXPECT_LT((w4 - ref).norm(), 1e-13 * (1 + ref.norm()))
        << "trial " << trial << ": library " << Vec(w4) << " reference " << Vec(ref);
    EXPECT_LT((wd - w4).norm(), 1e-14 * (1 + ref.norm())) << "N = kDynamic differs from N = 4";
    const Eigen::Vector3d Lref = RefMomentum(p, a, s.gamma, s.omega, s.rate);
    const Vec3 L = AngularMomentum<4>(m4, st4, s.omega, s.rate);
    EXPECT_LT((L - Lref).norm(), 1e-12 * Lref.norm()) << "momentum, trial " << trial;
    EXPECT_LT((st4.J - RefInertia(p, a, s.gamma)).norm(), 1e-12) << "J_T, trial " << trial;
  }
}

// dL/dt + ω × L = τ_e along γ(t) = γ + γ̇t + ½γ̈t², ω(t) = ω + ω̇t, by central differences, with L
// built on each model's own J_T. The consistent model satisfies it (it is derived from it). The
// paper model keeps the (I_ch − I_cf) term of τ_i — which is −J̇_T(γ)ω — but not a turning J_T on
// the left, so for it dL/dt + ω × L − τ_e = −J̇_T(γ) ω exactly, J̇_T = (I_ch − I_cf) Σ γ̇_i (f_i h_iᵀ
// + h_i f_iᵀ).
TEST_P(ModelTest, EulerEquationByFiniteDifferences) {
  const SpacecraftParameters p = Params(GetParam());
  const Array a = Pyramid();
  const Eigen::Vector3d tau_e(0.3, -0.1, 0.2);
  const TorqueProfile te = TorqueProfile::Constant(tau_e);
  const SpacecraftModel<4> m(a, p, te);
  std::mt19937_64 rng(Seed("euler" + ToString(GetParam())));
  const double h = 1e-4;
  for (int trial = 0; trial < 30; ++trial) {
    const State s = RandomState(rng, 4);
    SpacecraftState<4> st;
    ComputeSpacecraftState<4>(m, s.gamma, &st);
    const Vec3 wdot = AngularAcceleration<4>(m, st, s.omega, s.rate, s.acc, te(0));
    auto L = [&](double t) {
      const Eigen::VectorXd g = s.gamma + s.rate * t + 0.5 * s.acc * t * t;
      return RefMomentum(p, a, g, s.omega + wdot * t, s.rate + s.acc * t);
    };
    const Eigen::Vector3d dL = (L(-2 * h) - 8 * L(-h) + 8 * L(h) - L(2 * h)) / (12 * h);
    const Eigen::Vector3d L0 = L(0);
    const Eigen::Vector3d residual = dL + s.omega.cross(L0) - tau_e;
    const RefKinematics k = RotatedKinematics(a, s.gamma);
    Eigen::Matrix3d Jdot = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 4; ++i)
      Jdot += (p.I_ch - p.I_cf) * s.rate[i] *
              (k.F.col(i) * k.H.col(i).transpose() + k.H.col(i) * k.F.col(i).transpose());
    const Eigen::Vector3d missing = -Jdot * s.omega;
    if (GetParam() == InertiaModel::kConsistent) {
      EXPECT_LT(residual.norm(), 1e-9 * L0.norm())
          << "trial " << trial << ": dL/dt + w x L - tau_e = " << Vec(residual);
    } else {
      EXPECT_LT((residual - missing).norm(), 1e-9 * L0.norm())
          << "trial " << trial << ": paper-model residual " << Vec(residual) << " vs -Jdot w "
          << Vec(missing);
      EXPECT_GT(residual.norm(), 1e3 * 1e-9 * L0.norm()) << "the paper model should not conserve L";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Inertia, ModelTest,
                         ::testing::Values(InertiaModel::kPaper, InertiaModel::kConsistent),
                         [](const auto& info) { return ToString(info.param); });

// γ_i(t) = c_i + a_i sin(ω_i t + φ_i).
TorqueProfile Sinusoids() {
  return TorqueProfile::ConstantPlusSinusoids(
      Eigen::Vector4d(0.1, -1.4, 0.3, 1.6), Eigen::Vector4d(1.0, 0.7, 1.3, 0.5),
      Eigen::Vector4d(0.5, 0.9, 0.31, 1.3) /* rad/s */, Eigen::Vector4d(0, 1, 2, 3));
}

PrescribedRunResult Prescribed(InertiaModel model, double dt, double duration) {
  const SpacecraftModel<4> m(Pyramid(), Params(model));
  PrescribedRunOptions o;
  o.dt = dt;
  o.duration = duration;
  return RunPrescribedGimbals<4>(m, Eigen::Vector3d(0.01, 0.05, -0.01),
                                 GimbalMotion<4>(Sinusoids()), o);
}

// Physics test 1. Δt = 0.0025 s: the RK4 error in |L| scales as Δt⁵ here (see the next test);
// at 0.01 s it is ~3e-8, at 0.0025 s ~3e-11 — the bound 1e-9 with a margin of ~30.
TEST(SpacecraftConservation, ConsistentModelConservesMomentumOver1000s) {
  const PrescribedRunResult r = Prescribed(InertiaModel::kConsistent, 0.0025, 1000);
  ReportDynamics("consistent_momentum_norm", r.initial_momentum_norm);
  ReportDynamics("consistent_max_relative_drift_dt0.0025", r.max_relative_drift);
  ASSERT_EQ(r.steps, 400000);
  EXPECT_GT(r.initial_momentum_norm, 100) << "the CMG momentum should dominate |L|";
  EXPECT_LE(r.max_relative_drift, 1e-9) << "|L| drifted by " << r.max_relative_drift;
}

TEST(SpacecraftConservation, Rk4DriftConvergesAtFourthOrderOrBetter) {
  const double coarse = Prescribed(InertiaModel::kConsistent, 0.02, 200).max_relative_drift;
  const double fine = Prescribed(InertiaModel::kConsistent, 0.01, 200).max_relative_drift;
  ReportDynamics("drift_dt0.02_200s", coarse);
  ReportDynamics("drift_dt0.01_200s", fine);
  EXPECT_GT(coarse / fine, 14.0) << "halving dt should cut the RK4 error by ~16-32";
}

// Physics test 2: the paper's constant J_T in the same run. Reported, not hidden; the only
// assertions are that it is computed, finite, and far above the consistent model's.
TEST(SpacecraftConservation, PaperModelDriftIsReported) {
  const PrescribedRunResult paper = Prescribed(InertiaModel::kPaper, 0.0025, 1000);
  const PrescribedRunResult consistent = Prescribed(InertiaModel::kConsistent, 0.0025, 1000);
  ReportDynamics("paper_max_relative_drift_dt0.0025", paper.max_relative_drift);
  ReportDynamics("paper_final_relative_drift_dt0.0025", paper.final_relative_drift);
  EXPECT_TRUE(std::isfinite(paper.max_relative_drift));
  EXPECT_GT(paper.max_relative_drift, 100 * consistent.max_relative_drift)
      << "the paper model's drift is a model property, not RK4's";
}

// ---- Physics test 3: the closed loop of eq. (25) ------------------------------------------

struct LoopCase {
  std::string law;
  IndexId index;
  InertiaModel inertia;
};

class ClosedLoopTest : public ::testing::TestWithParam<LoopCase> {};

// The case's law with ρ = 0.1.
std::unique_ptr<SteeringLaw<4>> LoopLaw(const LoopCase& c) {
  LawOptions o;
  o.law = c.law;
  o.index = c.index;
  o.rho = 0.1;
  return MakeSteeringLaw<4>(o);
}

// Random states well away from singularity (σ3 ≥ 0.3).
std::vector<State> LoopStates(const Array& a, std::uint64_t seed, int count) {
  std::mt19937_64 rng(seed);
  std::vector<State> v;
  while (static_cast<int>(v.size()) < count) {
    State s = RandomState(rng, 4);
    if (Svd(RotatedKinematics(a, s.gamma).F).sigma[2] >= 0.3) v.push_back(s);
  }
  return v;
}

TEST_P(ClosedLoopTest, TorqueExactLawGivesFirstOrderTracking) {
  const LoopCase& c = GetParam();
  const Array a = Pyramid();
  const SpacecraftModel<4> m(a, Params(c.inertia));
  const auto law = LoopLaw(c);
  RateControlOptions ctrl;
  ctrl.tau_i = TauIMode::kFixedPoint;
  ctrl.tau_i_iterations = 12;  // converged: the map contracts by ~1e-3
  ClosedLoopWorkspace<4> ws;
  ClosedLoopEvaluation<4> e;
  int t_index = 0;
  for (const State& s : LoopStates(a, Seed("loop" + c.law), 25)) {
    const double t = 7.3 * t_index++;
    EvaluateClosedLoop<4>(*law, m, ctrl, t, s.omega, s.gamma, s.rate, s.acc, &ws, &e);
    const Eigen::Vector3d we = ctrl.reference(t);
    const Eigen::Vector3d expected = -ctrl.K_P * (s.omega - we);
    // Independent check of the ω̇ the library returns, from eqs. (4)–(5) on the law's rates.
    const Eigen::Vector3d ref =
        RefOmegaDot(m.params, a, s.gamma, s.omega, e.rates, s.acc, Eigen::Vector3d::Zero());
    EXPECT_LT((e.omega_dot - ref).norm(), 1e-12 * (1 + ref.norm())) << "eq. (4) mismatch";
    const Eigen::Matrix3d J = RefInertia(m.params, a, s.gamma);
    // J_T ω̇ = −K_P J_T (ω − ω^e)
    EXPECT_LT((J * e.omega_dot - J * expected).norm(), 1e-12 * (J * expected).norm() + 1e-15)
        << c.law << ": J w' = " << Vec(J * e.omega_dot)
        << ", -K_P J (w - w_e) = " << Vec(J * expected);
    EXPECT_LT((RotatedKinematics(a, s.gamma).F * e.rates - e.u).norm(), 1e-12 * e.u.norm())
        << "the law should meet F rate = u";
  }
}

// With τ_i = "previous" the controller's τ_i uses the estimate: the identity is off by exactly
// J_T⁻¹ (τ_i(γ̇) − τ_i(γ̇_est)).
TEST_P(ClosedLoopTest, PreviousRatesOffByTheTauIDifference) {
  const LoopCase& c = GetParam();
  const Array a = Pyramid();
  const SpacecraftModel<4> m(a, Params(c.inertia));
  const auto law = LoopLaw(c);
  RateControlOptions ctrl;  // tau_i = previous
  ClosedLoopWorkspace<4> ws;
  ClosedLoopEvaluation<4> e;
  for (const State& s : LoopStates(a, Seed("prev" + c.law), 10)) {
    EvaluateClosedLoop<4>(*law, m, ctrl, 1.0, s.omega, s.gamma, s.rate, s.acc, &ws, &e);
    SpacecraftState<4> st;
    ComputeSpacecraftState<4>(m, s.gamma, &st);
    const Vec3 dtau = InternalTorque<4>(m, st, s.omega, e.rates, s.acc) -
                      InternalTorque<4>(m, st, s.omega, s.rate, s.acc);
    const Vec3 expected = -ctrl.K_P * (s.omega - ctrl.reference(1.0)) + st.J.lu().solve(dtau);
    EXPECT_LT((e.omega_dot - expected).norm(), 1e-12 * expected.norm()) << c.law;
    EXPECT_GT(dtau.norm(), 0) << "the estimate differs from the rates, so tau_i should differ";
  }
}

INSTANTIATE_TEST_SUITE_P(Laws, ClosedLoopTest,
                         ::testing::Values(LoopCase{"pinv", IndexId::kV3, InertiaModel::kPaper},
                                           LoopCase{"pinv", IndexId::kV3,
                                                    InertiaModel::kConsistent},
                                           LoopCase{"lee", IndexId::kV1, InertiaModel::kPaper},
                                           LoopCase{"lee", IndexId::kV2, InertiaModel::kPaper},
                                           LoopCase{"lee", IndexId::kV3, InertiaModel::kPaper},
                                           LoopCase{"lee", IndexId::kV3, InertiaModel::kConsistent},
                                           LoopCase{"lg", IndexId::kV3, InertiaModel::kPaper}),
                         [](const auto& info) {
                           return info.param.law +
                                  (info.param.law == "lee" ? ToString(info.param.index) : "") +
                                  "_" + ToString(info.param.inertia);
                         });

// The same identity must fail when the law does not meet the torque: a rate limit that binds.
TEST(ClosedLoop, RateLimitBreaksTheIdentity) {
  const Array a = Pyramid();
  const SpacecraftModel<4> m(a, Params(InertiaModel::kPaper));
  LawOptions o;
  o.law = "pinv";
  o.rate_limit = 1e-3;
  const auto law = MakeSteeringLaw<4>(o);
  RateControlOptions ctrl;
  ctrl.tau_i = TauIMode::kFixedPoint;
  ClosedLoopWorkspace<4> ws;
  ClosedLoopEvaluation<4> e;
  for (const State& s : LoopStates(a, Seed("limit"), 10)) {
    EvaluateClosedLoop<4>(*law, m, ctrl, 0.0, s.omega, s.gamma, s.rate, s.acc, &ws, &e);
    ASSERT_TRUE(ws.steer_result.diagnostics.rate_limited);
    const Vec3 expected = -ctrl.K_P * (s.omega - ctrl.reference(0.0));
    EXPECT_GT((e.omega_dot - expected).norm(), 1e-2 * expected.norm())
        << "a binding rate limit should leave the torque unmet";
  }
}

// A whole closed-loop run, N = 4 against N = kDynamic.
TEST(ClosedLoop, FixedAndDynamicSizeRunsAgree) {
  const double d = kDeg;
  const Eigen::Vector4d g0(10 * d, 55 * d, 45 * d, -10 * d);
  for (InertiaModel im : {InertiaModel::kPaper, InertiaModel::kConsistent}) {
    LawOptions o;
    o.law = "lee";
    o.index = IndexId::kV3;
    o.rho = 0.1;
    SpacecraftRunOptions ro;
    ro.duration = 20;
    const SpacecraftRunResult r4 =
        RunRateControl<4>(*MakeSteeringLaw<4>(o), SpacecraftModel<4>(Pyramid(), Params(im)), g0,
                          Eigen::Vector3d(0.01, 0.05, -0.01), ro);
    const SpacecraftRunResult rd = RunRateControl<kDynamic>(
        *MakeSteeringLaw<kDynamic>(o), SpacecraftModel<kDynamic>(Pyramid(), Params(im)),
        Eigen::VectorXd(g0), Eigen::Vector3d(0.01, 0.05, -0.01), ro);
    ASSERT_EQ(r4.series.size(), 201u);
    ASSERT_EQ(rd.series.size(), r4.series.size());
    EXPECT_LT((r4.stats.final_gamma - rd.stats.final_gamma).norm(), 1e-10);
    EXPECT_LT((r4.stats.final_omega - rd.stats.final_omega).norm(), 1e-12);
    EXPECT_NEAR(r4.stats.max_condition_number, rd.stats.max_condition_number, 1e-9);
  }
}

// The run: RK4 of the ideal closed loop (pinv meets the torque) tracks the closed-form solution
// to RK4 accuracy when τ_i is iterated to convergence.
TEST(ClosedLoop, RunTracksClosedFormSolution) {
  const SpacecraftModel<4> m(Pyramid(), Params(InertiaModel::kConsistent));
  LawOptions o;  // pinv
  SpacecraftRunOptions ro;
  ro.duration = 100;
  ro.control.tau_i = TauIMode::kFixedPoint;
  ro.control.tau_i_iterations = 4;
  const Eigen::Vector3d w0(0.01, 0.05, -0.01);
  const SpacecraftRunResult r =
      RunRateControl<4>(*MakeSteeringLaw<4>(o), m,
                        Eigen::Vector4d(10 * kDeg, 55 * kDeg, 45 * kDeg, -10 * kDeg), w0, ro);
  double worst = 0;
  for (size_t j = 0; j < r.series.size(); ++j) {
    const Vec3 ideal = IdealClosedLoopRate(ro.control, w0, r.series.t[j]);
    for (int i = 0; i < 3; ++i)
      worst = std::max(worst, std::abs(r.series.omega[3 * j + i] - ideal[i]));
  }
  ReportDynamics("closed_loop_vs_closed_form_dt0.1", worst);
  EXPECT_LT(worst, 1e-8);
}

TEST(SpacecraftOptions, InvalidInputsAreRejected) {
  std::string err;
  SpacecraftParameters p;
  p.J_T(0, 1) = 5;  // not symmetric
  EXPECT_FALSE(p.IsValid(&err));
  EXPECT_NE(err.find("symmetric"), std::string::npos) << err;
  p = SpacecraftParameters{};
  p.Omega = 0;
  EXPECT_FALSE(p.IsValid(&err));
  p = SpacecraftParameters{};
  p.J_T = Eigen::Vector3d(0.1, 0.1, 0.1).asDiagonal();
  p.inertia = InertiaModel::kConsistent;  // J_body = J_T − ΣI_c(0) not positive definite
  EXPECT_THROW(SpacecraftModel<4>(Pyramid(), p), std::invalid_argument);
  p.inertia = InertiaModel::kPaper;
  EXPECT_NO_THROW(SpacecraftModel<4>(Pyramid(), p));
  EXPECT_THROW(SpacecraftModel<4>(MakePyramid(6, kPaperSkew), SpacecraftParameters{}),
               std::invalid_argument);
  RateControlOptions c;
  c.tau_i_iterations = 0;
  EXPECT_FALSE(c.IsValid(&err));
  EXPECT_EQ(InertiaModelFromString("Consistent"), InertiaModel::kConsistent);
  EXPECT_THROW(InertiaModelFromString("rigid"), std::invalid_argument);
  EXPECT_EQ(TauIModeFromString("fixed_point"), TauIMode::kFixedPoint);
  EXPECT_EQ(GammaDdotModeFromString("neglect"), GammaDdotMode::kNeglect);
  EXPECT_THROW(GammaDdotModeFromString("exact"), std::invalid_argument);
  const SpacecraftModel<4> m(Pyramid(), SpacecraftParameters{});
  const auto law = MakeSteeringLaw<4>(LawOptions{});
  SpacecraftRunOptions ro;
  EXPECT_THROW(
      RunRateControl<kDynamic>(*MakeSteeringLaw<kDynamic>(LawOptions{}),
                               SpacecraftModel<kDynamic>(Pyramid(), SpacecraftParameters{}),
                               Eigen::VectorXd::Zero(3), Eigen::Vector3d::Zero(), ro),
      std::invalid_argument);
}

// At γ = 0 the consistent J_T(γ) is the parameter J_T (the Table-1 value is the total there).
TEST(SpacecraftOptions, ConsistentInertiaEqualsTableAtZero) {
  const SpacecraftModel<4> m(Pyramid(), Params(InertiaModel::kConsistent));
  SpacecraftState<4> s;
  ComputeSpacecraftState<4>(m, Eigen::Vector4d::Zero(), &s);
  EXPECT_LT((s.J - m.params.J_T).norm(), 1e-12) << s.J;
}

}  // namespace
}  // namespace cmglab::test
