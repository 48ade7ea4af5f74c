// The extension points hold: an index and a steering law registered from this test binary — no
// edit anywhere else — are valid in case names, listed in the names and help texts, and get the
// same derivative checks (index_derivative_suite.hpp) and law checks (law_check_suite.hpp) as the
// built-ins.
//
// Mechanism: the static object `registrar` below calls RegisterIndex and RegisterSteeringLaw
// during static initialisation of this binary. gtest evaluates the INSTANTIATE_TEST_SUITE_P
// generators in InitGoogleTest (called by gtest_main after static initialisation), so the
// registry-driven suites instantiated here include "VT" and "testnull". The test
// InstantiatedFromTheRegistry proves that they did.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <string>
#include <vector>

#include "case_name.hpp"
#include "cmglab/indices/limiter.hpp"
#include "cmglab/solvers/registry.hpp"
#include "config.hpp"
#include "experiment.hpp"
#include "index_derivative_suite.hpp"
#include "law_check_suite.hpp"
#include "test_util.hpp"

namespace cmglab::test {
namespace {

// clang-format off
// VT = ½ (eᵀ A e) = ½ Σ_i (eᵀ f_i)², e = (1, 2, 3)/√14: smooth and finite everywhere.
// With ∂f_i/∂γ_i = −h_i (eq. 3):
//   VT,i  = −(eᵀ f_i)(eᵀ h_i)
//   VT,ii = (eᵀ h_i)² − (eᵀ f_i)²,   VT,ij = 0 (i ≠ j)
// No paper approximation (both modes give this Hessian). Limiter quantity J = det A.
// clang-format on
template <int N>
void EvalTestIndex(IndexWorkspace<N>& ws, Order order, const IndexOptions& options,
                   IndexResult<N>* out) {
  const Vec3 e = Vec3(1, 2, 3).normalized();
  const auto ef = (e.transpose() * ws.kin.F).transpose().eval();  // eᵀ f_i
  const auto eh = (e.transpose() * ws.kin.H).transpose().eval();  // eᵀ h_i
  out->value = 0.5 * ef.squaredNorm();
  out->limiter_quantity = ws.det;
  out->epsilon = LimiterEpsilon(ws.det, options.limiter_threshold);
  if (order == Order::kValue) return;
  out->gradient = -ef.cwiseProduct(eh);
  if (order == Order::kHessian) {
    const int n = static_cast<int>(ef.size());
    out->hessian.setZero(n, n);
    out->hessian.diagonal() = eh.cwiseAbs2() - ef.cwiseAbs2();
  }
  ApplyLimiter<N>(out->epsilon, &out->gradient, order == Order::kHessian ? &out->hessian : nullptr);
}

// "testnull": γ̇ = F⁺u + k(I − F⁺F) e_1 with k its own declared parameter "gain" (a fixed
// null-motion direction): the law and its parameter live here and in one registration. At a
// singular F F ᵀ it returns NaN rates: the base class falls back to the SVD pseudo-inverse and
// counts it.
template <int N>
class TestNullLaw final : public SteeringLaw<N> {
 public:
  using SteeringLaw<N>::SteeringLaw;

 protected:
  bool Rates(const Vec3& u, double, SteerWorkspace<N>* ws, SteerResult<N>* out) const override {
    const auto& k = ws->index.kin;
    const int n = static_cast<int>(k.F.cols());
    VecN<N> e = VecN<N>::Zero(n);
    e[0] = 1.0;
    const Eigen::LDLT<Mat3> ldlt(k.A);
    if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-14)) {
      out->rates.setConstant(n, std::numeric_limits<double>::quiet_NaN());
      return false;
    }
    const double gain = LawParameterValue(this->options(), "gain");
    // F⁺u + k(e − F⁺F e) = Fᵀ A⁻¹ (u − k F e) + k e
    out->rates.noalias() = k.F.transpose() * ldlt.solve(u - gain * (k.F * e));
    out->rates += gain * e;
    return false;
  }
};

struct Registrar {
  IndexId vt;
  Registrar() {
    IndexDefinition d;
    d.name = "VT";
    d.alias = "testquadratic";
    d.description = "1/2 e^T F F^T e (test-only)";
    d.family = IndexFamily::kGram;
    d.eval4 = &EvalTestIndex<4>;
    d.eval_dynamic = &EvalTestIndex<kDynamic>;
    vt = RegisterIndex(d);
    RegisterSteeringLaw(
        {"testnull",
         "pseudo-inverse with a fixed null motion (test-only)",
         false,
         [](const LawOptions& o) { return std::make_unique<TestNullLaw<4>>(o); },
         [](const LawOptions& o) { return std::make_unique<TestNullLaw<kDynamic>>(o); },
         {{"gain", 1.0, -10.0, 10.0, "rad/s", "null-motion gain k along e_1 (test-only)"}},
         false});
  }
};
const Registrar registrar;

// The registry-driven suites, as the built-in binaries instantiate them (one array case here).
INSTANTIATE_TEST_SUITE_P(Registry, IndexDerivativesTest,
                         ::testing::ValuesIn(RegisteredIndexCases({ArrayCase{"pyramid4",
                                                                             kPaperSkew / kDeg}})),
                         IndexCaseName);
INSTANTIATE_TEST_SUITE_P(Registry, RegisteredLawTest, ::testing::ValuesIn(RegisteredLawNames()),
                         LawParamName);

bool HasTest(const std::string& suite, const std::string& name_prefix) {
  const ::testing::UnitTest& ut = *::testing::UnitTest::GetInstance();
  for (int i = 0; i < ut.total_test_suite_count(); ++i) {
    const ::testing::TestSuite& ts = *ut.GetTestSuite(i);
    if (ts.name() != suite) continue;
    for (int j = 0; j < ts.total_test_count(); ++j)
      if (std::string(ts.GetTestInfo(j)->name()).rfind(name_prefix, 0) == 0) return true;
  }
  return false;
}

TEST(RegistryExtension, InstantiatedFromTheRegistry) {
  EXPECT_TRUE(HasTest("Registry/IndexDerivativesTest",
                      "ExactGradientAndHessianMatchFiniteDifferences/VT_pyramid4"));
  EXPECT_TRUE(HasTest("Registry/IndexDerivativesTest",
                      "PaperModeGradientMatchesFiniteDifferencesAndExactMode/VT_pyramid4"));
  EXPECT_TRUE(HasTest("Registry/RegisteredLawTest", "MeetsTorqueAtNonsingularStates/testnull"));
  EXPECT_TRUE(HasTest("Registry/RegisteredLawTest", "FiniteAtExactlySingularStates/testnull"));
  // And the built-ins are there too: the same generators, not a list of this file.
  EXPECT_TRUE(HasTest("Registry/IndexDerivativesTest",
                      "ExactGradientAndHessianMatchFiniteDifferences/V3_pyramid4"));
  EXPECT_TRUE(HasTest("Registry/RegisteredLawTest", "MeetsTorqueAtNonsingularStates/lee"));
}

TEST(RegistryExtension, NamesAndLookups) {
  EXPECT_EQ(IndexIdFromString("VT"), registrar.vt);
  EXPECT_EQ(IndexIdFromString("vt"), registrar.vt);
  EXPECT_EQ(IndexIdFromString("testquadratic"), registrar.vt);
  EXPECT_EQ(ToString(registrar.vt), "VT");
  EXPECT_EQ(static_cast<int>(registrar.vt), 7) << "the first id after the built-ins";
  const auto names = IndexNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "VT"), names.end());
  const auto laws = SteeringLawNames();
  EXPECT_NE(std::find(laws.begin(), laws.end(), "testnull"), laws.end());
  // The help text of case names lists both, and the unknown-index error names VT.
  const std::string rule = CaseNameRule();
  EXPECT_NE(rule.find("VT"), std::string::npos) << rule;
  EXPECT_NE(rule.find("testnull"), std::string::npos) << rule;
  try {
    IndexIdFromString("V99");
    ADD_FAILURE() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("VT (testquadratic)"), std::string::npos) << e.what();
  }
}

TEST(RegistryExtension, CaseNamesParse) {
  const LawOptions lee = ParseCaseName("lee-VT", {});
  EXPECT_EQ(lee.law, "lee");
  EXPECT_EQ(lee.index, registrar.vt);
  const LawOptions limited = ParseCaseName("lee-VT-exact-th0.1", {});
  EXPECT_EQ(limited.index, registrar.vt);
  EXPECT_EQ(limited.hessian, HessianMode::kExact);
  EXPECT_EQ(limited.limiter_threshold, 0.1);
  const LawOptions t = ParseCaseName("testnull", {});
  EXPECT_EQ(t.law, "testnull");
  EXPECT_EQ(ParseCaseName("testnull-VT-rl2", {}).rate_limit, 2.0);
  // testnull does not steer with the index derivatives: -th/-floor are errors for it.
  EXPECT_THROW(ParseCaseName("testnull-th0.1", {}), std::invalid_argument);
  EXPECT_THROW(ParseCaseName("lee-VTX", {}), std::invalid_argument);
  // The receding-horizon law: mpc[-index]-k<K>-<preview|hold>-<backend>.
  const LawOptions mpc = ParseCaseName("mpc-k20-preview-ipopt", {});
  EXPECT_EQ(mpc.law, "mpc");
  EXPECT_EQ(mpc.backend, "ipopt");
  EXPECT_EQ(mpc.parameters.at("mpc.K"), 20.0);
  EXPECT_EQ(mpc.parameters.at("mpc.preview"), 1.0);
  const LawOptions mpc3 = ParseCaseName("mpc-V3-k20-hold-ipopt", {});
  EXPECT_EQ(mpc3.index, IndexId::kV3);
  EXPECT_EQ(mpc3.parameters.at("mpc.K"), 20.0);
  EXPECT_EQ(mpc3.parameters.at("mpc.preview"), 0.0);
  EXPECT_EQ(ParseCaseName("mpc-VT-k5-hold-ipopt", {}).index, registrar.vt);
  // Eq. (8)'s problem tokens (docs/solvers.md#the-eq-8-formulation), with a back-end only.
  const LawOptions bounded = ParseCaseName("lee-V3-model-bounded-tw1e4-nlopt", {});
  EXPECT_TRUE(bounded.rate_bounded);
  EXPECT_EQ(bounded.problem, "model");
  EXPECT_EQ(bounded.parameters.at("lee.torque_weight"), 1e4);
  EXPECT_EQ(bounded.backend, "nlopt");
  EXPECT_FALSE(ParseCaseName("lee-V3-nlopt", {}).rate_bounded);
  EXPECT_THROW(ParseCaseName("lee-V3-bounded", {}), std::invalid_argument);  // analytic
  EXPECT_THROW(ParseCaseName("pinv-bounded-nlopt", {}), std::invalid_argument);
  EXPECT_THROW(ParseCaseName("lee-V3-tw0-nlopt", {}), std::invalid_argument);
  EXPECT_THROW(ParseCaseName("mpc-k2.5-hold-ipopt", {}), std::invalid_argument);
  EXPECT_THROW(ParseCaseName("mpc-k0-hold-ipopt", {}), std::invalid_argument);
  EXPECT_THROW(ParseCaseName("lee-k20", {}), std::invalid_argument);  // mpc's tokens only
  EXPECT_THROW(ParseCaseName("pinv-preview", {}), std::invalid_argument);
  // mpc needs a back-end that solves formulations: none, or a compiled one without a formulation
  // adapter (Ceres), is an error when the name is read, naming the ones that do.
  EXPECT_THROW(ParseCaseName("mpc-k5-hold", {}), std::invalid_argument);
  const std::vector<std::string> compiled = solvers::CompiledBackends();
  if (std::find(compiled.begin(), compiled.end(), "ceres") != compiled.end()) {
    try {
      ParseCaseName("mpc-k5-hold-ceres", {});
      ADD_FAILURE() << "mpc with ceres accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("not 'ceres'"), std::string::npos) << e.what();
    }
  }
  // A law made from a parsed case runs (the lee law on VT here).
  const auto law = MakeSteeringLaw<4>(lee);
  const ArrayModel<4> model(MakePyramid(4, kPaperSkew));
  SteerWorkspace<4> ws;
  SteerResult<4> r;
  law->Compute(model, Eigen::Vector4d(0.1, 0.2, -0.3, 0.4), Eigen::Vector3d(0.1, 0, 0), 0, &ws, &r);
  EXPECT_TRUE(r.rates.allFinite());
  EXPECT_FALSE(r.diagnostics.fallback);
}

// A law's own parameter, declared once in its registration: its default, the [law.<law>] TOML key
// (range-checked, unknown keys refused), validation by MakeSteeringLaw, and the value reaching
// the law.
TEST(RegistryExtension, TestLawsOwnParameterComesFromItsDeclaration) {
  const ArrayModel<4> model(MakePyramid(4, kPaperSkew));
  const Eigen::Vector4d gamma(0.1, 0.2, -0.3, 0.4);
  auto rates = [&](const LawOptions& o) {
    SteerWorkspace<4> ws;
    SteerResult<4> r;
    MakeSteeringLaw<4>(o)->Compute(model, gamma, Eigen::Vector3d(0.1, 0, 0), 0, &ws, &r);
    return Eigen::Vector4d(r.rates);
  };
  LawOptions o;
  o.law = "testnull";
  EXPECT_EQ(LawParameterValue(o, "gain"), 1.0) << "the declared default";
  const Eigen::Vector4d k1 = rates(o);
  o.parameters["testnull.gain"] = 0.0;
  const Eigen::Vector4d k0 = rates(o);
  o.parameters["testnull.gain"] = 2.0;
  const Eigen::Vector4d k2 = rates(o);
  // γ̇ is affine in k: γ̇(2) − γ̇(1) = γ̇(1) − γ̇(0) = the null-space part, which is not zero.
  EXPECT_GT((k1 - k0).norm(), 1e-3);
  EXPECT_LT((k2 - 2 * k1 + k0).norm(), 1e-12);

  o.parameters["testnull.gain"] = 11.0;
  EXPECT_THROW(MakeSteeringLaw<4>(o), std::invalid_argument) << "outside the declared [-10, 10]";
  o.parameters = {{"testnull.gian", 1.0}};
  try {
    MakeSteeringLaw<4>(o);
    ADD_FAILURE() << "an undeclared parameter was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no parameter 'gian' (its parameters: gain)"),
              std::string::npos)
        << e.what();
  }
  o.parameters = {{"dsea.d0", -1.0}};  // another law's key: carried, not this law's business
  EXPECT_NO_THROW(MakeSteeringLaw<4>(o));

  const Config cfg = Config::Parse("[law]\nrho = 1\n[law.testnull]\ngain = 2.5\n", "t.toml");
  const LawOptions read = ReadLawDefaults(cfg.Root().Table("law"));
  EXPECT_EQ(read.parameters.at("testnull.gain"), 2.5);
  EXPECT_THROW(
      ReadLawDefaults(Config::Parse("[law.testnull]\ngain = 20\n", "t.toml").Root().Table("law")),
      ConfigError);
  const Config unknown = Config::Parse("[law.testnull]\ngian = 2\n", "t.toml");
  ReadLawDefaults(unknown.Root().Table("law"));
  EXPECT_THROW(unknown.Finish(), ConfigError) << "an undeclared key is an unknown key";
}

TEST(RegistryExtension, RejectsBadRegistrations) {
  IndexDefinition d;
  d.name = "V3";  // taken
  d.eval4 = &EvalTestIndex<4>;
  d.eval_dynamic = &EvalTestIndex<kDynamic>;
  EXPECT_THROW(RegisterIndex(d), std::invalid_argument);
  d.name = "logdet";  // another index's alias
  EXPECT_THROW(RegisterIndex(d), std::invalid_argument);
  d.name = "bad-name";
  EXPECT_THROW(RegisterIndex(d), std::invalid_argument);
  d.name = "VZ";
  d.eval_dynamic = nullptr;
  EXPECT_THROW(RegisterIndex(d), std::invalid_argument);
  SteeringLawDefinition law{"lee", "", false, nullptr, nullptr, {}, false};
  EXPECT_THROW(RegisterSteeringLaw(law), std::invalid_argument);
}

}  // namespace
}  // namespace cmglab::test
