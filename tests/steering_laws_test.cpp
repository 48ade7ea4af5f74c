// Steering laws (paper eqs. 7–9, 22; docs/steering.md): torque exactness, eq. (7) against an
// independent KKT solve of the quadratic model of eq. (8), the baselines against their textbook
// formulas, and finiteness at exactly singular states.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include "cmglab/steering/law.hpp"
#include "law_check_suite.hpp"
#include "lib/src/steering/laws_internal.hpp"  // internal::AllFinite
#include "test_util.hpp"

namespace cmglab::test {
namespace {

struct Config {
  Eigen::VectorXd gamma;
  Eigen::MatrixXd F, H;
};

// Random configurations with σ3 ≥ 0.2 (well away from singularity).
std::vector<Eigen::VectorXd> NonSingularConfigs(const Array& a, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Eigen::VectorXd> v;
  while (static_cast<int>(v.size()) < count) {
    Eigen::VectorXd g = RandomGamma(rng, a.size());
    const RefKinematics k = RotatedKinematics(a, g);
    if (Svd(k.F).sigma[2] >= 0.2) v.push_back(g);
  }
  return v;
}

SteerResult<kDynamic> Steer(const LawOptions& o, const Array& a, const Eigen::VectorXd& g,
                            const Eigen::Vector3d& u, double t = 0) {
  const ArrayModel<kDynamic> model(a);
  auto law = MakeSteeringLaw<kDynamic>(o);
  SteerWorkspace<kDynamic> ws;
  SteerResult<kDynamic> r;
  law->Compute(model, g, u, t, &ws, &r);
  return r;
}

// B = W + c ∂²V (with the limiter's ε² if set) and n = ε ∂V, evaluated independently of the law.
void ModelTerms(const LawOptions& o, const Array& a, const Eigen::VectorXd& g, Eigen::MatrixXd* B,
                Eigen::VectorXd* n) {
  const auto r = Evaluate(o.index, {o.hessian, o.limiter_threshold}, a, g);
  *B = Eigen::MatrixXd::Identity(a.size(), a.size()) + o.c * r.hessian;
  *n = r.gradient;
}

Eigen::MatrixXd FOf(const Array& a, const Eigen::VectorXd& g) { return RotatedKinematics(a, g).F; }

struct LeeCase {
  IndexId index;
  HessianMode mode;
  double rho;
};
std::string LeeName(const ::testing::TestParamInfo<LeeCase>& p) {
  return ToString(p.param.index) + "_" + ToString(p.param.mode) + "_rho" +
         std::to_string(static_cast<int>(p.param.rho * 10));
}
std::vector<LeeCase> AllLeeCases() {
  std::vector<LeeCase> v;
  for (IndexId id : kAllIndexIds)
    for (HessianMode m : {HessianMode::kExact, HessianMode::kPaper})
      for (double rho : {0.0, 1.0, 3.0}) v.push_back({id, m, rho});
  return v;
}

class LeeLawTest : public ::testing::TestWithParam<LeeCase> {};

// Eq. (7) meets the torque exactly for any ρ (F S = 0), and satisfies the KKT conditions of the
// quadratic model of eq. (8): B γ̇ + ρ n + Fᵀλ = 0 for some λ, i.e. Bγ̇ + ρn ∈ range(Fᵀ).
TEST_P(LeeLawTest, MeetsTorqueAndKktOfQuadraticModel) {
  const LeeCase c = GetParam();
  for (const ArrayCase& ac : AllArrayCases()) {
    const Array array = ac.Make();
    const std::string ac_name = CaseName(ac);
    LawOptions o;
    o.law = "lee";
    o.index = c.index;
    o.hessian = c.mode;
    o.rho = c.rho;
    o.c = 0.01;
    std::mt19937_64 rng(Seed(ac_name + ToString(c.index)));
    for (const auto& g : NonSingularConfigs(array, 20, Seed(ac_name))) {
      const Eigen::Vector3d u = RandomUnit(rng, 3) * 2.0;
      const auto r = Steer(o, array, g, u);
      const Eigen::MatrixXd F = FOf(array, g);
      Eigen::MatrixXd B;
      Eigen::VectorXd n;
      ModelTerms(o, array, g, &B, &n);
      const double scale = std::max(1.0, r.rates.norm());
      EXPECT_LE((F * r.rates - u).norm(), 1e-10 * scale * u.norm())
          << ac_name << " gamma=" << Vec(g);
      if (r.diagnostics.b_indefinite) continue;  // KKT of a minimiser needs B > 0
      const Eigen::VectorXd res = B * r.rates + c.rho * n;
      // Project out range(Fᵀ): what remains must vanish.
      const Eigen::VectorXd lam = (F * F.transpose()).ldlt().solve(F * res);
      const Eigen::VectorXd perp = res - F.transpose() * lam;
      EXPECT_LE(perp.norm(), 1e-9 * std::max(1.0, res.norm() + B.norm() * r.rates.norm()))
          << ac_name << " gamma=" << Vec(g);
      EXPECT_FALSE(r.diagnostics.fallback);
    }
  }
}

// ρ = 0: eq. (7) is the B-weighted minimum-norm solution, here from the full KKT system.
class LeeRhoZeroTest : public ::testing::TestWithParam<LeeCase> {};

TEST_P(LeeRhoZeroTest, IsWeightedMinimumNorm) {
  const LeeCase c = GetParam();
  const Array a = MakePyramid(4, kPaperSkew);
  LawOptions o;
  o.law = "lee";
  o.index = c.index;
  o.hessian = c.mode;
  o.rho = 0.0;
  o.c = 0.05;
  std::mt19937_64 rng(Seed("minnorm" + ToString(c.index)));
  for (const auto& g : NonSingularConfigs(a, 30, Seed("minnorm"))) {
    const Eigen::Vector3d u = RandomUnit(rng, 3);
    Eigen::MatrixXd B;
    Eigen::VectorXd n;
    ModelTerms(o, a, g, &B, &n);
    if (B.selfadjointView<Eigen::Lower>().eigenvalues().minCoeff() <= 0) continue;
    const Eigen::MatrixXd F = FOf(a, g);
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(7, 7);
    K.topLeftCorner(4, 4) = B;
    K.topRightCorner(4, 3) = F.transpose();
    K.bottomLeftCorner(3, 4) = F;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(7);
    rhs.tail(3) = u;
    const Eigen::VectorXd x = K.fullPivLu().solve(rhs);
    const auto r = Steer(o, a, g, u);
    EXPECT_LE((r.rates - x.head(4)).norm(), 1e-10 * std::max(1.0, x.head(4).norm()))
        << "gamma=" << Vec(g) << " law " << Vec(r.rates) << " kkt " << Vec(x.head(4));
  }
}

INSTANTIATE_TEST_SUITE_P(AllIndices, LeeLawTest, ::testing::ValuesIn(AllLeeCases()), LeeName);
std::vector<LeeCase> RhoZeroCases() {
  std::vector<LeeCase> v;
  for (const LeeCase& c : AllLeeCases())
    if (c.rho == 0.0) v.push_back(c);
  return v;
}
INSTANTIATE_TEST_SUITE_P(AllIndices, LeeRhoZeroTest, ::testing::ValuesIn(RhoZeroCases()), LeeName);

TEST(PinvLaw, EqualsSvdPseudoInverseAndMeetsTorque) {
  for (const ArrayCase& ac : AllArrayCases()) {
    const Array array = ac.Make();
    const std::string ac_name = CaseName(ac);
    std::mt19937_64 rng(Seed("pinv" + ac_name));
    for (const auto& g : NonSingularConfigs(array, 30, Seed(ac_name + "p"))) {
      const Eigen::Vector3d u = RandomUnit(rng, 3);
      LawOptions o;
      o.law = "pinv";
      const auto r = Steer(o, array, g, u);
      const Eigen::MatrixXd F = FOf(array, g);
      const Eigen::VectorXd ref = F.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(u);
      EXPECT_LE((r.rates - ref).norm(), 1e-12 * std::max(1.0, ref.norm())) << ac_name;
      EXPECT_LE((F * r.rates - u).norm(), 1e-10 * u.norm()) << ac_name;
    }
  }
}

// Local gradient: γ̇ = F⁺u + k(I − F⁺F)∇m, ∇m = ∇det(FFᵀ) (independently: central differences
// of det over the rotated kinematics).
TEST(LgLaw, NullMotionFollowsDeterminantGradient) {
  const Array a = MakePyramid(4, kPaperSkew);
  std::mt19937_64 rng(Seed("lg"));
  for (const auto& g : NonSingularConfigs(a, 30, Seed("lg-configs"))) {
    const Eigen::Vector3d u = RandomUnit(rng, 3);
    LawOptions o;
    o.law = "lg";
    o.lg_gain = 0.7;
    const auto r = Steer(o, a, g, u);
    const Eigen::MatrixXd F = FOf(a, g);
    auto det = [&](const Eigen::VectorXd& x) {
      const Eigen::MatrixXd Fx = FOf(a, x);
      return (Fx * Fx.transpose()).determinant();
    };
    Eigen::VectorXd grad(4);
    for (int i = 0; i < 4; ++i) {
      Eigen::VectorXd p = g, m = g;
      p[i] += 1e-6;
      m[i] -= 1e-6;
      grad[i] = (det(p) - det(m)) / 2e-6;
    }
    const Eigen::MatrixXd Fp = F.transpose() * (F * F.transpose()).inverse();
    const Eigen::VectorXd ref = Fp * u + 0.7 * (Eigen::MatrixXd::Identity(4, 4) - Fp * F) * grad;
    EXPECT_LE((r.rates - ref).norm(), 1e-7 * std::max(1.0, ref.norm())) << "gamma=" << Vec(g);
    EXPECT_LE((F * r.rates - u).norm(), 1e-10) << "gamma=" << Vec(g);
    EXPECT_FALSE(r.diagnostics.fallback);
  }
}

// sr, gsr and sda trade torque error for bounded rates: with λ0 = 0 they are the exact
// pseudo-inverse; with the default λ their torque error is what the formulas of
// docs/steering.md#sr (and #gsr, #sda) give.
TEST(RobustInverses, ReduceToPseudoInverseWithoutDampingAndMatchFormulas) {
  const Array a = MakePyramid(4, kPaperSkew);
  std::mt19937_64 rng(Seed("sr"));
  for (const auto& g : NonSingularConfigs(a, 30, Seed("sr-configs"))) {
    const Eigen::Vector3d u = RandomUnit(rng, 3);
    const double t = 0.37;
    const Eigen::MatrixXd F = FOf(a, g);
    const Eigen::Matrix3d A = F * F.transpose();
    for (const std::string law : {"sr", "gsr", "sda"}) {
      LawOptions o;
      o.law = law;
      o.lambda0 = 0.0;
      const auto r0 = Steer(o, a, g, u, t);
      EXPECT_LE((F * r0.rates - u).norm(), 1e-10) << law << " gamma=" << Vec(g);
      o.lambda0 = 0.3;  // large enough to matter at these configurations
      o.mu = 2.0;
      const auto r = Steer(o, a, g, u, t);
      const double lambda = 0.3 * std::exp(-2.0 * A.determinant());
      EXPECT_NEAR(r.diagnostics.sr_lambda, lambda, 1e-15) << law;
      Eigen::VectorXd ref;
      if (law == "sr") {
        ref = F.transpose() * (A + lambda * Eigen::Matrix3d::Identity()).inverse() * u;
      } else if (law == "gsr") {
        Eigen::Vector3d e;
        for (int i = 0; i < 3; ++i) e[i] = 0.01 * std::sin(kPi / 2 * t + o.dither_phase[i]);
        Eigen::Matrix3d E;
        E << 1, e[2], e[1], e[2], 1, e[0], e[1], e[0], 1;
        ref = F.transpose() * (A + lambda * E).inverse() * u;
      } else {
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(F, Eigen::ComputeThinU | Eigen::ComputeThinV);
        const Eigen::Vector3d s = svd.singularValues();
        const Eigen::Vector3d d(1 / s[0], 1 / s[1], s[2] / (s[2] * s[2] + lambda));
        ref = svd.matrixV() * d.asDiagonal() * svd.matrixU().transpose() * u;
      }
      EXPECT_LE((r.rates - ref).norm(), 1e-10 * std::max(1.0, ref.norm())) << law;
      EXPECT_GT((F * r.rates - u).norm(), 1e-6) << law << ": the damping must show";
    }
  }
}

TEST(GsrLaw, DitherVariesWithTime) {
  const Array a = MakePyramid(4, kPaperSkew);
  LawOptions o;
  o.law = "gsr";
  const Eigen::VectorXd g = Deg({90, 0, -90, 0});
  const auto r0 = Steer(o, a, g, Eigen::Vector3d(1, 0, 0), 0.0);
  const auto r1 = Steer(o, a, g, Eigen::Vector3d(1, 0, 0), 1.0);
  EXPECT_GT((r0.rates - r1.rates).norm(), 1e-6);
}

// At exactly singular states every law returns finite rates; the limiter and the robust
// inverses do so without falling back.
TEST(AllLaws, FiniteAtExactlySingularStates) {
  const Array a = MakePyramid(4, kPaperSkew);
  for (const auto& g : {Deg({90, 0, -90, 0}), Deg({-90, 0, 90, 0})}) {
    for (const Eigen::Vector3d& u : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.3, -0.5, 0.8)}) {
      for (const std::string& law : SteeringLawNames()) {
        if (FindSteeringLaw(law)->takes_backend) continue;  // mpc: tests/solvers/
        for (IndexId id : kAllIndexIds) {
          for (double th : {0.0, 0.1}) {
            if (law != "lee" && (id != IndexId::kV3 || th > 0)) continue;
            LawOptions o;
            o.law = law;
            o.index = id;
            o.limiter_threshold = th;
            const auto r = Steer(o, a, g, u, 0.5);
            SCOPED_TRACE(law + " " + ToString(id) + " th=" + std::to_string(th));
            EXPECT_TRUE(r.rates.allFinite()) << Vec(r.rates);
            EXPECT_TRUE(r.torque.allFinite());
            EXPECT_FALSE(std::isnan(r.index_value));
            EXPECT_FALSE(std::isnan(r.condition_number));
            EXPECT_TRUE(std::isinf(r.condition_number));
            if (law == "sr" || law == "gsr" || law == "sda") {
              EXPECT_FALSE(r.diagnostics.fallback);
            }
            if (law == "pinv") {
              // A = FFᵀ is singular here: Fᵀ A⁻¹ u does not exist and the SVD pseudo-inverse
              // must be used and reported (law.hpp's promise).
              EXPECT_TRUE(r.diagnostics.fallback);
            }
            if (law == "lee" && th > 0) {
              // ε = J/Th with J = det A or σ3, zero to rounding here. F B⁻¹ Fᵀ is singular at a
              // singular F for any B, so eq. (7) has no solution: the SVD fallback is expected.
              EXPECT_LT(r.diagnostics.epsilon, 1e-12);
              EXPECT_TRUE(r.diagnostics.fallback);
            }
          }
        }
      }
    }
  }
}

// B = W + cB̂ turns indefinite for an infinite index near singularity when c is large: detected,
// and the eigenvalue floor gives the rates of B := V max(Λ, floor) Vᵀ.
TEST(LeeLaw, DetectsIndefiniteBAndFloorRemedy) {
  const Array a = MakePyramid(4, kPaperSkew);
  std::mt19937_64 rng(Seed("indefinite"));
  int indefinite = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd g = Deg({90, 0, -90, 0}) + 0.02 * RandomUnit(rng, 4);
    const Eigen::Vector3d u = RandomUnit(rng, 3);
    LawOptions o;
    o.law = "lee";
    o.index = IndexId::kV3;
    o.hessian = HessianMode::kPaper;
    o.c = 0.05;
    Eigen::MatrixXd B;
    Eigen::VectorXd n;
    ModelTerms(o, a, g, &B, &n);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(B);
    const bool expect_indefinite = es.eigenvalues().minCoeff() <= 0;
    const auto r = Steer(o, a, g, u);
    EXPECT_EQ(r.diagnostics.b_indefinite, expect_indefinite)
        << "min eig " << es.eigenvalues().minCoeff();
    EXPECT_TRUE(r.rates.allFinite());
    if (!expect_indefinite) continue;
    ++indefinite;
    o.b_eigenvalue_floor = true;
    o.b_floor = 0.2;
    const auto rf = Steer(o, a, g, u);
    EXPECT_TRUE(rf.diagnostics.b_modified);
    const Eigen::MatrixXd V = es.eigenvectors();
    const Eigen::MatrixXd Bf = V * es.eigenvalues().cwiseMax(0.2).asDiagonal() * V.transpose();
    const Eigen::MatrixXd F = FOf(a, g);
    const Eigen::MatrixXd Bi = Bf.inverse();
    const Eigen::VectorXd ref =
        Bi * F.transpose() * (F * Bi * F.transpose()).inverse() * (u + F * Bi * n) - Bi * n;
    EXPECT_LE((rf.rates - ref).norm(), 1e-8 * std::max(1.0, ref.norm()));
    EXPECT_LE((F * rf.rates - u).norm(), 1e-10 * std::max(1.0, F.norm() * rf.rates.norm()));
  }
  EXPECT_GT(indefinite, 5) << "the scenario must produce indefinite B";
}

TEST(RateLimit, ScalesWholeVectorKeepingDirection) {
  const Array a = MakePyramid(4, kPaperSkew);
  const Eigen::VectorXd g = Deg({0, -85, 0, 95});
  LawOptions o;
  o.law = "pinv";
  const auto free = Steer(o, a, g, Eigen::Vector3d(1, 0.5, 0));
  ASSERT_GT(free.rates.cwiseAbs().maxCoeff(), 0.5);
  o.rate_limit = 0.5;
  const auto lim = Steer(o, a, g, Eigen::Vector3d(1, 0.5, 0));
  EXPECT_TRUE(lim.diagnostics.rate_limited);
  EXPECT_NEAR(lim.rates.cwiseAbs().maxCoeff(), 0.5, 1e-14);
  EXPECT_NEAR(lim.rates.normalized().dot(free.rates.normalized()), 1.0, 1e-14);
}

// Torque, finiteness and fixed/dynamic agreement of every registered law (with every registered
// index for lee): law_check_suite.hpp.
INSTANTIATE_TEST_SUITE_P(Registry, RegisteredLawTest, ::testing::ValuesIn(RegisteredLawNames()),
                         LawParamName);

TEST(Registry, RejectsUnknownNamesAndBadOptions) {
  LawOptions o;
  o.law = "nope";
  EXPECT_THROW(MakeSteeringLaw<4>(o), std::invalid_argument);
  o.law = "lee";
  o.c = -1;
  EXPECT_THROW(MakeSteeringLaw<4>(o), std::invalid_argument);
  o.c = 0.001;
  o.backend = "no-such-solver";
  try {
    MakeSteeringLaw<4>(o);
    ADD_FAILURE() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not compiled in"), std::string::npos) << e.what();
  }
  o.backend = "analytic";
  auto law = MakeSteeringLaw<kDynamic>(o);
  const ArrayModel<kDynamic> m(MakePyramid(4, kPaperSkew));
  SteerWorkspace<kDynamic> ws;
  SteerResult<kDynamic> r;
  EXPECT_THROW(law->Compute(m, Eigen::VectorXd::Zero(3), Eigen::Vector3d(1, 0, 0), 0, &ws, &r),
               std::invalid_argument);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(4);
  g[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(law->Compute(m, g, Eigen::Vector3d(1, 0, 0), 0, &ws, &r), std::invalid_argument);
}

// internal::AllFinite (the laws' one-pass test) gives Eigen's allFinite answer with any special
// value at any entry: NaN, ±∞, ±0, subnormals and ±DBL_MAX among ordinary numbers.
TEST(AllFinite, IsAllFiniteForEverySpecialValueAtEveryEntry) {
  constexpr double kMax = std::numeric_limits<double>::max();
  const double specials[] = {std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(),
                             0.0,
                             -0.0,
                             std::numeric_limits<double>::denorm_min(),
                             -kMax,
                             kMax};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  for (const double x : specials) {
    for (int i = 0; i < 16; ++i) {
      Eigen::Matrix4d B = Eigen::Matrix4d::NullaryExpr([&] { return u(rng); });
      B(i / 4, i % 4) = x;
      EXPECT_EQ(internal::AllFinite(B), B.allFinite())
          << "B(" << i / 4 << ", " << i % 4 << ") = " << x;
      B.setConstant(kMax);  // every entry huge: x·0 is still 0
      B(i / 4, i % 4) = x;
      EXPECT_EQ(internal::AllFinite(B), B.allFinite()) << "huge B, entry " << i << " = " << x;
    }
    Eigen::Vector3d v(1, 2, 3);
    v[1] = x;
    EXPECT_EQ(internal::AllFinite(v), v.allFinite()) << x;
  }
}

// The 4-CMG path names a non-finite angle, torque or time, whichever entry it is in, and takes any
// finite one, however large.
TEST(SteeringLawInputs, NonFiniteInputsAreRejectedOnTheFixedSizePath) {
  const ArrayModel<4> m(MakePyramid(4, kPaperSkew));
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (const char* name : {"pinv", "lee"}) {
    LawOptions o;
    o.law = name;
    const auto law = MakeSteeringLaw<4>(o);
    SteerWorkspace<4> ws;
    SteerResult<4> r;
    const Eigen::Vector4d g0(0.1, -0.4, 1.2, 2.0);
    const Eigen::Vector3d u0(0.3, -0.2, 0.5);
    auto expect = [&](const std::function<void()>& f, const std::string& what) {
      try {
        f();
        ADD_FAILURE() << name << ": no error, expected '" << what << "'";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << name << ": " << e.what();
      }
    };
    for (const double x : bad) {
      for (int i = 0; i < 4; ++i) {
        Eigen::Vector4d g = g0;
        g[i] = x;
        expect([&] { law->Compute(m, g, u0, 0, &ws, &r); }, "gimbal angles must be finite");
      }
      for (int i = 0; i < 3; ++i) {
        Eigen::Vector3d u = u0;
        u[i] = x;
        expect([&] { law->Compute(m, g0, u, 0, &ws, &r); }, "commanded torque must be finite");
      }
      expect([&] { law->Compute(m, g0, u0, x, &ws, &r); }, "time must be finite");
      ComputeKinematics(m, g0, &ws.index.kin);
      ws.index.kin.F(2, 3) = x;
      expect([&] { law->ComputeOnKinematics(u0, 0, &ws, &r); }, "gimbal angles must be finite");
    }
    // Finite but huge: accepted, and the rates stay finite (or the law falls back).
    law->Compute(m, g0, Eigen::Vector3d(1e300, -1e300, 1e300), 0, &ws, &r);
    EXPECT_TRUE(r.rates.allFinite()) << name;
  }
}

}  // namespace
}  // namespace cmglab::test
