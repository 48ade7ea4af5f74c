// The checks every registered steering law gets: the parameterised suite RegisteredLawTest over
// the law names of the registry, instantiated by the binaries that include this header
// (steering_laws_test.cpp; registry_extension_test.cpp, where a test-only law and index are
// registered too). A law that steers with the index derivatives (lee) is checked with every
// registered index, in both Hessian modes.
//
//   - torque: F γ̇ = u at nonsingular states (σ3 ≥ 0.2) of three presets, with the damping of the
//     robust inverses off (λ0 = 0: they are exact then; their damped torque errors are checked
//     against their formulas in steering_laws_test.cpp);
//   - finite: at exactly singular states of the pyramid, rates, torque, index value and condition
//     number are never NaN (rates and torque finite), with the default options;
//   - paths: the fixed-size (N = 4) and general instantiations give the same rates.
//
// Registration and instantiation order: the generator (RegisteredLawNames) runs in
// InitGoogleTest, after the binary's static initialisers, so a law registered by a static object
// is in the list.
#pragma once

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "cmglab/steering/law.hpp"
#include "test_util.hpp"

namespace cmglab::test {

// A law that needs a solver back-end (takes_backend: mpc) has its own tests (tests/solvers/).
inline std::vector<std::string> RegisteredLawNames() {
  std::vector<std::string> v;
  for (const std::string& law : SteeringLawNames())
    if (!FindSteeringLaw(law)->takes_backend) v.push_back(law);
  return v;
}

inline std::string LawParamName(const ::testing::TestParamInfo<std::string>& info) {
  return Sanitize(info.param);
}

// The (index, mode) pairs a law is checked with: the default index for a law that only reports
// it, every registered index in both modes for one that steers with it.
inline std::vector<std::pair<IndexId, HessianMode>> LawIndexVariants(const std::string& law) {
  const SteeringLawDefinition* d = FindSteeringLaw(law);
  if (d == nullptr || !d->uses_index_derivatives)
    return {{LawOptions{}.index, LawOptions{}.hessian}};
  std::vector<std::pair<IndexId, HessianMode>> v;
  for (const IndexInfo& info : AllIndices())
    for (HessianMode m : {HessianMode::kExact, HessianMode::kPaper}) v.emplace_back(info.id, m);
  return v;
}

template <int N>
SteerResult<N> SteerOnce(const SteeringLaw<N>& law, const Array& a, const Eigen::VectorXd& g,
                         const Eigen::Vector3d& u, double t) {
  const ArrayModel<N> model(a);
  SteerWorkspace<N> ws;
  SteerResult<N> r;
  law.Compute(model, VecN<N>(g), u, t, &ws, &r);
  return r;
}

class RegisteredLawTest : public ::testing::TestWithParam<std::string> {
 protected:
  LawOptions Options(IndexId id, HessianMode mode) const {
    LawOptions o;
    o.law = GetParam();
    o.index = id;
    o.hessian = mode;
    return o;
  }
};

TEST_P(RegisteredLawTest, MeetsTorqueAtNonsingularStates) {
  for (const char* preset : {"pyramid4", "pyramid6", "roof4"}) {
    const Array a = MakeArray(preset, kPaperSkew);
    std::mt19937_64 rng(Seed("law-torque/" + GetParam() + preset));
    for (const auto& [id, mode] : LawIndexVariants(GetParam())) {
      LawOptions o = Options(id, mode);
      o.lambda0 = 0.0;  // the robust inverses' damping off: exact tracking is then the promise
      o.parameters["dsea.sigma_min"] = 0.0;  // dsea's own damping alpha (its declared parameter)
      const auto law = MakeSteeringLaw<kDynamic>(o);
      int checked = 0;
      while (checked < 10) {
        const Eigen::VectorXd g = RandomGamma(rng, a.size());
        const Eigen::MatrixXd F = RotatedKinematics(a, g).F;
        if (Svd(F).sigma[2] < 0.2) continue;
        const Eigen::Vector3d u = RandomUnit(rng, 3);
        const auto r = SteerOnce<kDynamic>(*law, a, g, u, 0.25 * checked);
        SCOPED_TRACE(GetParam() + " " + ToString(id) + " " + ToString(mode) + " " + preset +
                     " gamma=" + Vec(g));
        ASSERT_TRUE(r.rates.allFinite()) << Vec(r.rates);
        EXPECT_LE((F * r.rates - u).norm(), 1e-9 * std::max(1.0, F.norm() * r.rates.norm()));
        EXPECT_LE((r.torque - F * r.rates).norm(), 1e-12 * std::max(1.0, r.rates.norm()));
        EXPECT_FALSE(r.diagnostics.fallback);
        ++checked;
      }
    }
  }
}

TEST_P(RegisteredLawTest, FiniteAtExactlySingularStates) {
  const Array a = MakePyramid(4, kPaperSkew);
  for (const auto& [id, mode] : LawIndexVariants(GetParam())) {
    const auto law = MakeSteeringLaw<kDynamic>(Options(id, mode));
    for (const Eigen::VectorXd& g : {Deg({90, 0, -90, 0}), Deg({-90, 0, 90, 0})}) {
      for (const Eigen::Vector3d& u : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.3, -0.5, 0.8)}) {
        const auto r = SteerOnce<kDynamic>(*law, a, g, u, 0.5);
        SCOPED_TRACE(GetParam() + " " + ToString(id) + " " + ToString(mode) + " at " + Vec(g));
        EXPECT_TRUE(r.rates.allFinite()) << Vec(r.rates);
        EXPECT_TRUE(r.torque.allFinite());
        EXPECT_FALSE(std::isnan(r.index_value));
        EXPECT_FALSE(std::isnan(r.condition_number));
      }
    }
  }
}

TEST_P(RegisteredLawTest, FixedAndDynamicPathsAgree) {
  const Array a = MakePyramid(4, kPaperSkew);
  std::mt19937_64 rng(Seed("law-paths/" + GetParam()));
  for (const auto& [id, mode] : LawIndexVariants(GetParam())) {
    const LawOptions o = Options(id, mode);
    const auto l4 = MakeSteeringLaw<4>(o);
    const auto ld = MakeSteeringLaw<kDynamic>(o);
    for (int k = 0; k < 5; ++k) {
      const Eigen::VectorXd g = RandomGamma(rng, 4);
      const Eigen::Vector3d u = RandomUnit(rng, 3);
      const auto r4 = SteerOnce<4>(*l4, a, g, u, 0.1 * k);
      const auto rd = SteerOnce<kDynamic>(*ld, a, g, u, 0.1 * k);
      EXPECT_LE((r4.rates - rd.rates).norm(), 1e-12 * std::max(1.0, rd.rates.norm()))
          << GetParam() << " " << ToString(id) << " at " << Vec(g);
    }
  }
}

}  // namespace cmglab::test
