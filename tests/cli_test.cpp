// The command-line contract: JSON on stdout at full precision, "inf" for +∞, and bad input as
// one line on stderr with exit status 2 and nothing on stdout.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_test_util.hpp"
#include "cmglab/indices/index.hpp"
#include "cmglab/steering/law.hpp"
#include "test_util.hpp"

namespace cmglab::test {
namespace {

TEST(CliEval, PrintsOneJsonObjectThatRoundTrips) {
  const CliRun r = Cmglab("eval --index V3 --gamma-deg 10,55,45,-10");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Lines(r.out), 1);
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"index", "hessian_mode", "value", "gradient", "hessian", "singular_values",
                        "condition_number", "det"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["index"], "V3");
  EXPECT_EQ(j["hessian_mode"], "exact");
  const auto ref = Evaluate(IndexId::kV3, {}, MakePyramid(4, kPaperSkew), Deg({10, 55, 45, -10}));
  // Bit-exact round trip of every number.
  EXPECT_EQ(j["value"].get<double>(), ref.value);
  ASSERT_EQ(j["gradient"].size(), 4u);
  ASSERT_EQ(j["hessian"].size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(j["gradient"][i].get<double>(), ref.gradient[i]);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(j["hessian"][i][k].get<double>(), ref.hessian(i, k));
  }
  EXPECT_EQ(j["singular_values"].size(), 3u);
}

TEST(CliEval, AcceptsRadiansAliasesAndOtherArrays) {
  const CliRun a = Cmglab("eval --index logdet --gamma 0.1,0.2,0.3,0.4 --hessian paper");
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_EQ(nlohmann::json::parse(a.out)["index"], "V3");
  const CliRun b = Cmglab("eval --index v1 --array pyramid6 --gamma-deg 1,2,3,4,5,6 --beta-deg 60");
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(nlohmann::json::parse(b.out)["gradient"].size(), 6u);
}

TEST(CliEval, InfinityIsTheStringInf) {
  const CliRun r = Cmglab("eval --index V1 --gamma-deg 90,0,-90,0");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["value"], "inf");
  EXPECT_EQ(j["condition_number"], "inf");
  EXPECT_EQ(r.out.find("nan"), std::string::npos);
  EXPECT_EQ(r.out.find("null"), std::string::npos);
}

struct BadArgs {
  std::string name, args, expect;
};
class CliBadInput : public ::testing::TestWithParam<BadArgs> {};

TEST_P(CliBadInput, OneLineOnStderrExitTwoNothingOnStdout) {
  const CliRun r = Cmglab(GetParam().args);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(GetParam().expect), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliBadInput,
    ::testing::Values(
        BadArgs{"few_angles", "eval --index V3 --gamma-deg 1,2,3", "expected 4 angles, got 3"},
        BadArgs{"many_angles", "eval --index V3 --gamma 1,2,3,4,5", "expected 4 angles, got 5"},
        BadArgs{"unknown_index", "eval --index V8 --gamma-deg 1,2,3,4", "unknown index 'V8'"},
        BadArgs{"unknown_array", "eval --index V1 --array cube --gamma-deg 1,2,3,4",
                "unknown array 'cube'"},
        BadArgs{"not_number", "eval --index V1 --gamma-deg 1,2,abc,4",
                "'abc' is not a finite number"},
        BadArgs{"nan", "eval --index V1 --gamma-deg 1,2,nan,4", "'nan' is not a finite number"},
        BadArgs{"beta", "eval --index V1 --gamma-deg 1,2,3,4 --beta-deg 0", "skew angle"},
        BadArgs{"both_angles", "eval --index V1 --gamma 1,2,3,4 --gamma-deg 1,2,3,4",
                "exactly one"},
        BadArgs{"mode", "eval --index V1 --gamma-deg 1,2,3,4 --hessian approx",
                "unknown Hessian mode"},
        BadArgs{"no_index", "eval --gamma-deg 1,2,3,4", "--index"},
        BadArgs{"unknown_law", "steer --law magic --gamma-deg 1,2,3,4 --torque 1,0,0",
                "unknown steering law 'magic'"},
        BadArgs{"torque_size", "steer --law pinv --gamma-deg 1,2,3,4 --torque 1,0",
                "expected 3 components"},
        BadArgs{"no_torque", "steer --law pinv --gamma-deg 1,2,3,4", "--torque"},
        BadArgs{"bad_c", "steer --law lee --gamma-deg 1,2,3,4 --torque 1,0,0 --c -1", "c must be"},
        BadArgs{"backend", "steer --law lee --gamma-deg 1,2,3,4 --torque 1,0,0 --backend quantum",
                "not compiled in"},
        BadArgs{"subcommand", "frobnicate", "frobnicate"},
        BadArgs{"param_unknown", "steer --law dsea --gamma-deg 1,2,3,4 --torque 1,0,0 --param dd=1",
                "law 'dsea' has no parameter 'dd' (its parameters: sigma_acp"},
        BadArgs{"param_range", "steer --law dsea --gamma-deg 1,2,3,4 --torque 1,0,0 --param d0=-1",
                "parameter dsea.d0 = -1 is outside [0, inf]"},
        BadArgs{"param_syntax", "steer --law dsea --gamma-deg 1,2,3,4 --torque 1,0,0 --param d0",
                "--param: expected NAME=NUMBER, got 'd0'"},
        BadArgs{"param_other_law",
                "steer --law pinv --gamma-deg 1,2,3,4 --torque 1,0,0 --param d0=1",
                "law 'pinv' has no parameter 'd0' (its parameters: none)"},
        BadArgs{"missing_file", "run /nonexistent.toml --out /tmp/cmglab-never", "cannot open"}),
    [](const auto& p) { return p.param.name; });

// A law's declared parameter reaches it from --param: the rates equal the library's with the same
// parameter, and differ from the default's.
TEST(CliSteer, ParamSetsTheLawsOwnParameter) {
  const std::string base = "steer --law dsea --gamma-deg -90,180,90,0 --torque -1,0,0";
  const CliRun r = Cmglab(base + " --param d0=1.5"), d = Cmglab(base);
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_EQ(d.status, 0) << d.err;
  const auto j = nlohmann::json::parse(r.out), jd = nlohmann::json::parse(d.out);
  LawOptions o;
  o.law = "dsea";
  o.parameters["dsea.d0"] = 1.5;
  SteerWorkspace<kDynamic> ws;
  SteerResult<kDynamic> res;
  MakeSteeringLaw<kDynamic>(o)->Compute(ArrayModel<kDynamic>(MakePyramid(4, kPaperSkew)),
                                        Deg({-90, 180, 90, 0}), Eigen::Vector3d(-1, 0, 0), 0, &ws,
                                        &res);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(j["gimbal_rates"][i].get<double>(), res.rates[i]);
  EXPECT_NE(j["gimbal_rates"], jd["gimbal_rates"]) << "d0 changed nothing";
}

TEST(CliSteer, PrintsRatesTorqueAndDiagnostics) {
  const CliRun r =
      Cmglab("steer --law lee --index V3 --gamma-deg 10,55,45,-10 --torque 0.3,-0.2,0.5");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["law"], "lee");
  EXPECT_EQ(j["index"], "V3");
  ASSERT_EQ(j["gimbal_rates"].size(), 4u);
  ASSERT_EQ(j["torque"].size(), 3u);
  EXPECT_NEAR(j["torque"][0].get<double>(), 0.3, 1e-12);
  EXPECT_NEAR(j["torque"][2].get<double>(), 0.5, 1e-12);
  EXPECT_FALSE(j["diagnostics"]["b_indefinite"].get<bool>());
  EXPECT_EQ(j["diagnostics"]["epsilon"].get<double>(), 1.0);
  // Same numbers as the library.
  LawOptions o;
  o.law = "lee";
  auto law = MakeSteeringLaw<kDynamic>(o);
  SteerWorkspace<kDynamic> ws;
  SteerResult<kDynamic> res;
  law->Compute(ArrayModel<kDynamic>(MakePyramid(4, kPaperSkew)), Deg({10, 55, 45, -10}),
               Eigen::Vector3d(0.3, -0.2, 0.5), 0, &ws, &res);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(j["gimbal_rates"][i].get<double>(), res.rates[i]);
}

TEST(CliRun, MalformedTomlExitsTwoAndWritesNothing) {
  TempDir tmp("cli-run");
  const auto f = tmp.path() / "bad.toml";
  WriteFile(f, "experiment = \"index_comparison\"\n[trajectory]\nt_end = [\n");
  const CliRun r = Cmglab("run " + f.string() + " --out " + (tmp.path() / "out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("bad.toml:"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "out" / "index_comparison"));
}

}  // namespace
}  // namespace cmglab::test
