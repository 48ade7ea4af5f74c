// The cluster model (docs/paper.md#cluster-model): the pyramid of paper eqs. (1)–(2), the
// identities of eq. (3), the other presets, the fixed-size vs dynamic paths, and input validation.
#include "cmglab/array.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "cmglab/finite_difference.hpp"
#include "cmglab/indices/index.hpp"
#include "cmglab/kinematics.hpp"
#include "test_util.hpp"

namespace cmglab::test {
namespace {

Eigen::Vector4d Gamma4(std::mt19937_64& rng) { return RandomGamma(rng, 4); }

// ---- Paper eqs. (1)–(2) --------------------------------------------------------------------

class PyramidEquationsTest : public ::testing::TestWithParam<double> {};

TEST_P(PyramidEquationsTest, KinematicsEqualPrintedEquations) {
  const double beta = GetParam() * kDeg;
  const Array array = MakePyramid(4, beta);
  const ArrayModel<4> model(array);
  EXPECT_EQ(array.size(), 4);
  std::mt19937_64 rng(Seed("eqs12/" + std::to_string(GetParam())));
  for (int s = 0; s < 200; ++s) {
    const Eigen::Vector4d g = Gamma4(rng);
    const PrintedPyramid p = PrintedPyramid4(beta, g);
    Kinematics<4> k;
    ComputeKinematics(model, VecN<4>(g), &k);
    // Entries are O(1); 1e-15 is a few ulps, any sign or index error in a formula is O(1).
    EXPECT_LE((k.H - p.H).cwiseAbs().maxCoeff(), 1e-15) << "H at gamma = " << Vec(g) << "\n"
                                                        << k.H << "\nprinted\n"
                                                        << p.H;
    EXPECT_LE((k.F - p.F).cwiseAbs().maxCoeff(), 1e-15) << "F at gamma = " << Vec(g) << "\n"
                                                        << k.F << "\nprinted\n"
                                                        << p.F;
    EXPECT_LE((k.A - p.F * p.F.transpose()).cwiseAbs().maxCoeff(), 1e-14)
        << "A = F F^T at gamma = " << Vec(g);
  }
  const PrintedPyramid p0 = PrintedPyramid4(beta, Eigen::Vector4d::Zero());
  EXPECT_LE((array.g() - p0.G).cwiseAbs().maxCoeff(), 1e-15) << "G\n"
                                                             << array.g() << "\nprinted\n"
                                                             << p0.G;
}

TEST_P(PyramidEquationsTest, QuarterTurnsAreExact) {
  // The library claims eqs. (1)–(2) hold to the last bit for the 4-pyramid (exact quarter-turn
  // azimuths): at γ = 0 the axes must be exactly 0, ±1, ±sβ, ±cβ. The singular states of
  // docs/paper.md#cluster-model rely on this.
  const double beta = GetParam() * kDeg;
  const Array array = MakePyramid(4, beta);
  const PrintedPyramid p = PrintedPyramid4(beta, Eigen::Vector4d::Zero());
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) {
      EXPECT_EQ(array.g()(i, j), p.G(i, j)) << "g(" << i << "," << j << ")";
      EXPECT_EQ(array.h0()(i, j), p.H(i, j)) << "h0(" << i << "," << j << ")";
      EXPECT_EQ(array.f0()(i, j), p.F(i, j)) << "f0(" << i << "," << j << ")";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Betas, PyramidEquationsTest,
                         ::testing::Values(10.0, 30.0, kPaperSkew / kDeg, 70.0, 85.0),
                         [](const auto& info) {
                           return Sanitize("b" + std::to_string(info.param));
                         });

TEST(DefaultSkew, IsAcosOneOverSqrt3) {
  EXPECT_NEAR(kDefaultSkew, kPaperSkew, 1e-15);
  EXPECT_NEAR(kDefaultSkew / kDeg, 54.7356, 1e-4);
}

// ---- Every preset: eq. (3), orthonormality, rank ------------------------------------------

class PresetTest : public ::testing::TestWithParam<ArrayCase> {
 protected:
  Array array_ = GetParam().Make();
  ArrayModel<kDynamic> model_{array_};
  std::mt19937_64 rng_{Seed("preset/" + CaseName(GetParam()))};

  Kinematics<kDynamic> Kin(const Eigen::VectorXd& g) const {
    Kinematics<kDynamic> k;
    ComputeKinematics(model_, g, &k);
    return k;
  }
};

TEST_P(PresetTest, DerivativesOfEq3ByFiniteDifferences) {
  const int n = array_.size();
  const double h = 1e-6;
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd g = RandomGamma(rng_, n);
    const Kinematics<kDynamic> k = Kin(g);
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd gp = g, gm = g;
      gp[i] += h;
      gm[i] -= h;
      const Kinematics<kDynamic> kp = Kin(gp), km = Kin(gm);
      const Eigen::Matrix3Xd dH = (kp.H - km.H) / (2 * h), dF = (kp.F - km.F) / (2 * h);
      // Central differences of unit-amplitude sinusoids: error ≈ h²/6 + ε/h ≈ 3e-10.
      EXPECT_LE((dH.col(i) - k.F.col(i)).norm(), 1e-9) << "dh_i/dgamma_i != f_i, i = " << i;
      EXPECT_LE((dF.col(i) + k.H.col(i)).norm(), 1e-9) << "df_i/dgamma_i != -h_i, i = " << i;
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        EXPECT_EQ((kp.H.col(j) - km.H.col(j)).norm(), 0.0)
            << "h_" << j << " depends on gamma_" << i;
        EXPECT_EQ((kp.F.col(j) - km.F.col(j)).norm(), 0.0)
            << "f_" << j << " depends on gamma_" << i;
      }
    }
  }
}

TEST_P(PresetTest, AxesOrthonormalTorqueIsGCrossHAndTraceIsN) {
  const int n = array_.size();
  for (int s = 0; s < 200; ++s) {
    const Eigen::VectorXd g = RandomGamma(rng_, n);
    const Kinematics<kDynamic> k = Kin(g);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d gi = array_.g().col(i), hi = k.H.col(i), fi = k.F.col(i);
      EXPECT_NEAR(gi.norm(), 1, 1e-14) << "|g_" << i << "|";
      EXPECT_NEAR(hi.norm(), 1, 1e-14) << "|h_" << i << "|";
      EXPECT_NEAR(fi.norm(), 1, 1e-14) << "|f_" << i << "|";
      EXPECT_NEAR(gi.dot(hi), 0, 1e-14) << "g.h, i = " << i;
      EXPECT_NEAR(gi.dot(fi), 0, 1e-14) << "g.f, i = " << i;
      EXPECT_NEAR(hi.dot(fi), 0, 1e-14) << "h.f, i = " << i;
      EXPECT_LE((fi - gi.cross(hi)).norm(), 1e-14) << "f_i != g_i x h_i, i = " << i;
    }
    EXPECT_NEAR((k.F * k.F.transpose()).trace(), n, 1e-13) << "tr(F F^T) at " << Vec(g);
    EXPECT_NEAR(k.A.trace(), n, 1e-13) << "tr A at " << Vec(g);
    EXPECT_LE((k.A - k.A.transpose()).cwiseAbs().maxCoeff(), 0.0) << "A not symmetric";
  }
}

TEST_P(PresetTest, MatchesRotationAboutGimbalAxis) {
  // h_i(γ) is h_i(0) turned by γ_i about g_i (right-handed): an independent construction.
  const int n = array_.size();
  for (int s = 0; s < 100; ++s) {
    const Eigen::VectorXd g = RandomGamma(rng_, n);
    const Kinematics<kDynamic> k = Kin(g);
    const RefKinematics r = RotatedKinematics(array_, g);
    EXPECT_LE((k.H - r.H).cwiseAbs().maxCoeff(), 1e-14) << Vec(g);
    EXPECT_LE((k.F - r.F).cwiseAbs().maxCoeff(), 1e-14) << Vec(g);
  }
}

TEST_P(PresetTest, FullRankAtRandomConfigurations) {
  // Full rank: σ3 well above rounding (≈1e-16). Singular configurations have measure zero, but
  // they form a hypersurface, so draws with σ3 ~ 1e-4 do occur (pyramid3); 1e-8 is a few orders
  // of magnitude above rounding and is reached by a random draw with probability ~1e-8.
  const int n = array_.size();
  for (int s = 0; s < 200; ++s) {
    const Eigen::VectorXd g = RandomGamma(rng_, n);
    const RefSvd svd = Svd(Kin(g).F);
    EXPECT_GT(svd.sigma[2], 1e-8) << "rank-deficient at " << Vec(g)
                                  << ", sigma = " << Vec(svd.sigma);
    EXPECT_NEAR(svd.sigma.squaredNorm(), n, 1e-12) << "sum sigma^2 = tr A = N";
    // docs/paper.md#cluster-model: bounds for tr A = N: σ1 ≥ √(N/3), σ3 ≤ √(N/3).
    EXPECT_GE(svd.sigma[0], std::sqrt(n / 3.0) - 1e-12);
    EXPECT_LE(svd.sigma[2], std::sqrt(n / 3.0) + 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Presets, PresetTest, ::testing::ValuesIn([] {
      std::vector<ArrayCase> v;
      for (const char* name : {"pyramid3", "pyramid4", "pyramid6", "roof4", "roof6"})
        for (double b : kBetasDeg) v.push_back({name, b});
      return v;
    }()),
    [](const auto& info) { return CaseName(info.param); });

// ---- Preset geometry as documented in array.hpp -----------------------------------------

TEST(PresetGeometry, PyramidAxesFollowTheirAzimuths) {
  for (int n : {3, 5, 6, 8}) {
    const double beta = 0.7;
    const Array a = MakeArray("pyramid" + std::to_string(n), beta);
    ASSERT_EQ(a.size(), n);
    EXPECT_EQ(a.name(), "pyramid" + std::to_string(n));
    for (int i = 0; i < n; ++i) {
      const double phi = 2 * kPi * i / n;
      const Eigen::Vector3d g(std::sin(beta) * std::cos(phi), std::sin(beta) * std::sin(phi),
                              std::cos(beta));
      const Eigen::Vector3d h(-std::sin(phi), std::cos(phi), 0);
      EXPECT_LE((a.g().col(i) - g).norm(), 1e-15) << "pyramid" << n << " g_" << i;
      EXPECT_LE((a.h0().col(i) - h).norm(), 1e-15) << "pyramid" << n << " h_" << i;
    }
  }
}

TEST(PresetGeometry, RoofHasTwoGroupsOfParallelAxesWithSpreadRotors) {
  for (int n : {4, 6, 8}) {
    const double beta = 0.9;
    const Array a = MakeArray("roof" + std::to_string(n), beta);
    ASSERT_EQ(a.size(), n);
    const int k = n / 2;
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector3d g(side == 0 ? std::sin(beta) : -std::sin(beta), 0, std::cos(beta));
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int j = 0; j < k; ++j) {
        EXPECT_LE((a.g().col(side * k + j) - g).norm(), 1e-15) << "roof" << n << " g";
        sum += a.h0().col(side * k + j);
        // Consecutive rotors of a group are 2π/k apart.
        const Eigen::Vector3d h1 = a.h0().col(side * k + j),
                              h2 = a.h0().col(side * k + (j + 1) % k);
        EXPECT_NEAR(h1.dot(h2), std::cos(2 * kPi / k), 1e-14) << "roof" << n << " spread";
      }
      EXPECT_LE(sum.norm(), 1e-14) << "roof" << n << ": rotors of a group not evenly spread";
    }
  }
}

// ---- Symmetries of the 4-pyramid used by other tests ----------------------------------------

TEST(PyramidSymmetry, CyclicPermutationRotatesABy90DegreesAndHalfTurnsLeaveAUnchanged) {
  const Array array = MakePyramid(4, kPaperSkew);
  const ArrayModel<4> model(array);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::mt19937_64 rng(Seed("symmetry"));
  for (int s = 0; s < 100; ++s) {
    const Eigen::Vector4d g = Gamma4(rng);
    const Eigen::Vector4d pg(g[3], g[0], g[1], g[2]);  // CMG i's angle moves to CMG i+1
    Kinematics<4> k, kp, ks;
    ComputeKinematics(model, VecN<4>(g), &k);
    ComputeKinematics(model, VecN<4>(pg), &kp);
    EXPECT_LE((kp.A - R * k.A * R.transpose()).cwiseAbs().maxCoeff(), 1e-14) << Vec(g);
    for (int i = 0; i < 4; ++i) {
      Eigen::Vector4d gs = g;
      gs[i] += kPi;
      ComputeKinematics(model, VecN<4>(gs), &ks);
      EXPECT_LE((ks.A - k.A).cwiseAbs().maxCoeff(), 1e-14) << Vec(g) << " + pi e" << i;
    }
  }
}

// ---- Fixed-size (N = 4) vs dynamic path ---------------------------------------------------

class FixedVsDynamicTest : public ::testing::TestWithParam<ArrayCase> {};

TEST_P(FixedVsDynamicTest, KinematicsAndEveryIndexOutputAgree) {
  const Array array = GetParam().Make();
  ASSERT_EQ(array.size(), 4);
  const ArrayModel<4> fixed(array);
  const ArrayModel<kDynamic> dynamic(array);
  IndexWorkspace<4> wf;
  IndexWorkspace<kDynamic> wd;
  std::mt19937_64 rng(Seed("fixed-dynamic/" + CaseName(GetParam())));
  // The two paths run the same formulas through different Eigen kernels (fixed-size unrolled vs
  // dynamic products), so they may round differently; 1e-13 relative is a few hundred ulps and
  // far below any formula difference.
  const double tol = 1e-13;
  for (int s = 0; s < 100; ++s) {
    const Eigen::Vector4d g = Gamma4(rng);
    Kinematics<4> kf;
    Kinematics<kDynamic> kd;
    ComputeKinematics(fixed, VecN<4>(g), &kf);
    ComputeKinematics(dynamic, Eigen::VectorXd(g), &kd);
    EXPECT_LE(RelError(kf.H, kd.H), tol);
    EXPECT_LE(RelError(kf.F, kd.F), tol);
    EXPECT_LE(RelError(kf.A, kd.A), tol);
    for (IndexId id : kAllIndexIds) {
      for (HessianMode mode : {HessianMode::kExact, HessianMode::kPaper}) {
        for (double th : {0.0, 0.5}) {
          const IndexOptions opt{mode, th};
          IndexResult<4> rf;
          IndexResult<kDynamic> rd;
          EvaluateIndex<4>(id, opt, fixed, VecN<4>(g), Order::kHessian, &wf, &rf);
          EvaluateIndex<kDynamic>(id, opt, dynamic, Eigen::VectorXd(g), Order::kHessian, &wd, &rd);
          const std::string what =
              ToString(id) + "/" + ToString(mode) + "/Th=" + std::to_string(th) + " at " + Vec(g);
          EXPECT_LE(std::abs(rf.value - rd.value), tol * std::max(1.0, std::abs(rd.value))) << what;
          EXPECT_LE(RelError(rf.gradient, rd.gradient), tol) << what;
          EXPECT_LE(RelError(rf.hessian, rd.hessian), tol) << what;
          EXPECT_LE(RelError(rf.singular_values, rd.singular_values), tol) << what;
          EXPECT_NEAR(rf.det, rd.det, tol) << what;
          EXPECT_EQ(rf.epsilon == 1.0, rd.epsilon == 1.0) << what;
          EXPECT_NEAR(rf.epsilon, rd.epsilon, tol) << what;
          EXPECT_EQ(rf.singular, rd.singular) << what;
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(FourCmgArrays, FixedVsDynamicTest,
                         ::testing::Values(ArrayCase{"pyramid4", kPaperSkew / kDeg},
                                           ArrayCase{"pyramid4", 30.0},
                                           ArrayCase{"roof4", kPaperSkew / kDeg}),
                         [](const auto& info) { return CaseName(info.param); });

// ---- Bad input ------------------------------------------------------------------------------

// Expects std::invalid_argument whose message contains `needle`.
template <typename Fn>
void ExpectInvalid(Fn fn, const std::string& needle, const std::string& what) {
  try {
    fn();
    ADD_FAILURE() << what << ": no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << what << ": message '" << e.what() << "' does not mention '" << needle << "'";
  } catch (...) {
    ADD_FAILURE() << what << ": threw something other than std::invalid_argument";
  }
}

TEST(BadInput, UnknownArrayNames) {
  for (const char* name : {"hexagon", "", "pyramid", "pyramidX", "pyramid-4", "Pyramid4", "roof",
                           "roof5", "roof2", "pyramid2", "pyramid4x"}) {
    ExpectInvalid([&] { MakeArray(name, kPaperSkew); }, std::string("'") + name + "'",
                  std::string("MakeArray(\"") + name + "\")");
  }
}

TEST(BadInput, SkewAngleOutsideOpenInterval) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double beta : {0.0, -0.1, kPi / 2, 2.0, nan, std::numeric_limits<double>::infinity()}) {
    for (const char* name : {"pyramid4", "pyramid6", "roof4"}) {
      ExpectInvalid([&] { MakeArray(name, beta); }, name,
                    std::string(name) + " beta = " + std::to_string(beta));
    }
    ExpectInvalid([&] { MakePyramid(4, beta); }, "pyramid4", "MakePyramid beta");
    ExpectInvalid([&] { MakeRoof(4, beta); }, "roof4", "MakeRoof beta");
  }
  // Just inside the interval is accepted.
  EXPECT_NO_THROW(MakeArray("pyramid4", 1e-6));
  EXPECT_NO_THROW(MakeArray("pyramid4", kPi / 2 - 1e-6));
}

TEST(BadInput, InvalidArrayAxes) {
  Eigen::Matrix3Xd g(3, 3), h(3, 3), h2(3, 2);
  g.setZero();
  h.setZero();
  g.row(2).setOnes();  // all g = z
  h.row(0).setOnes();  // all h = x
  EXPECT_NO_THROW(Array("ok", g, h));
  h2 = h.leftCols(2);
  ExpectInvalid([&] { Array("sizes", g, h2); }, "sizes", "3 axes, 2 rotors");
  ExpectInvalid([&] { Array("two", g.leftCols(2), h2); }, "two", "2 CMGs");
  Eigen::Matrix3Xd bad = h;
  bad(2, 1) = 0.1;  // h_2 not orthogonal to g_2 (and not unit)
  ExpectInvalid([&] { Array("ortho", g, bad); }, "ortho", "non-orthonormal");
  bad = h;
  bad(0, 2) = 1 + 1e-9;  // not unit length
  ExpectInvalid([&] { Array("unit", g, bad); }, "unit", "non-unit");
}

TEST(BadInput, WrongNumberOfAngles) {
  const Array p4 = MakeArray("pyramid4", kPaperSkew);
  const Array p6 = MakeArray("pyramid6", kPaperSkew);
  ExpectInvalid([&] { ArrayModel<4>{p6}; }, "pyramid6", "ArrayModel<4>(pyramid6)");
  // Fewer CMGs than N: the size is checked before the axes are copied (under ASan a copy first
  // was a heap-buffer-overflow read of the 3×4 axes; with Eigen's assertions, an abort).
  ExpectInvalid([&] { ArrayModel<6>{p4}; }, "pyramid4", "ArrayModel<6>(pyramid4)");
  const ArrayModel<kDynamic> model(p4);
  IndexWorkspace<kDynamic> ws;
  IndexResult<kDynamic> r;
  for (int n : {0, 3, 5, 6}) {
    const Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    Kinematics<kDynamic> k;
    ExpectInvalid([&] { ComputeKinematics(model, g, &k); }, "4", "ComputeKinematics n");
    for (IndexId id : kAllIndexIds) {
      ExpectInvalid([&] { EvaluateIndex<kDynamic>(id, {}, model, g, Order::kHessian, &ws, &r); },
                    "angles", "EvaluateIndex n = " + std::to_string(n));
    }
    ExpectInvalid([&] { CheckIndexDerivatives(IndexId::kV3, {}, p4, g); }, "angles",
                  "CheckIndexDerivatives n");
  }
}

TEST(BadInput, NonFiniteAngle) {
  const Array p4 = MakeArray("pyramid4", kPaperSkew);
  const ArrayModel<4> fixed(p4);
  const ArrayModel<kDynamic> dynamic(p4);
  IndexWorkspace<4> wf;
  IndexResult<4> rf;
  IndexWorkspace<kDynamic> wd;
  IndexResult<kDynamic> rd;
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    for (int pos = 0; pos < 4; ++pos) {
      VecN<4> g = VecN<4>::Constant(0.3);
      g[pos] = bad;
      for (IndexId id : kAllIndexIds) {
        for (Order order : {Order::kValue, Order::kGradient, Order::kHessian}) {
          ExpectInvalid([&] { EvaluateIndex<4>(id, {}, fixed, g, order, &wf, &rf); }, "not finite",
                        "fixed path");
          ExpectInvalid(
              [&] {
                EvaluateIndex<kDynamic>(id, {}, dynamic, Eigen::VectorXd(g), order, &wd, &rd);
              },
              "not finite", "dynamic path");
        }
      }
      ExpectInvalid([&] { CheckIndexDerivatives(IndexId::kV1, {}, p4, Eigen::VectorXd(g)); },
                    "not finite", "CheckIndexDerivatives");
    }
  }
}

}  // namespace
}  // namespace cmglab::test
