// The measurement of docs/solvers.md#measurements: the mpc law on const-x, const-y, const-xy
// (DISABLED: run with --gtest_also_run_disabled_tests; CMGLAB_MPC_K, _H, _WV, _WR, _PREVIEW,
// _TRACK, _INDEX, _DURATION, _WU0, _DISCOUNT, _STARTS, _SPREAD, _NUDGE set the parameters;
// CMGLAB_MPC_TRACE=1 prints every 25th step; CMGLAB_MPC_BACKEND=nlopt another solver;
// CMGLAB_MPC_LAW=pinv another law).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "mpc_test_util.hpp"

namespace cmglab::test {
namespace {

double EnvOr(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v ? std::atof(v) : fallback;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(MpcLaw, DISABLED_ConstTorqueCases) {
  if (!HaveSolver("ipopt")) GTEST_SKIP() << "Ipopt not compiled in";
  LawOptions o = MpcOptions(EnvOr("CMGLAB_MPC_K", 20), EnvOr("CMGLAB_MPC_H", 0.05),
                            EnvOr("CMGLAB_MPC_PREVIEW", 1) != 0);
  o.parameters["mpc.w_V"] = EnvOr("CMGLAB_MPC_WV", 1e-3);
  o.parameters["mpc.w_r"] = EnvOr("CMGLAB_MPC_WR", 1e-4);
  o.parameters["mpc.track"] = EnvOr("CMGLAB_MPC_TRACK", 0);
  o.parameters["mpc.nudge"] = EnvOr("CMGLAB_MPC_NUDGE", 0.1);
  o.parameters["mpc.w_u0"] = EnvOr("CMGLAB_MPC_WU0", 1);
  o.parameters["mpc.starts"] = EnvOr("CMGLAB_MPC_STARTS", 1);
  o.parameters["mpc.discount"] = EnvOr("CMGLAB_MPC_DISCOUNT", 0.85);
  o.parameters["mpc.spread"] = EnvOr("CMGLAB_MPC_SPREAD", 1);
  if (const char* id = std::getenv("CMGLAB_MPC_INDEX")) o.index = IndexIdFromString(id);
  if (const char* b = std::getenv("CMGLAB_MPC_BACKEND")) o.backend = b;
  if (const char* law = std::getenv("CMGLAB_MPC_LAW")) {  // a reference law, e.g. pinv
    o = LawOptions{};
    o.law = law;
    o.rate_limit = 2.0;
  }
  for (const auto& [name, u] :
       std::vector<std::pair<std::string, Vec3>>{{"const-x", Vec3(1, 0, 0)},
                                                 {"const-y", Vec3(0, 1, 0)},
                                                 {"const-xy", Vec3(0.7071, 0.7071, 0)}}) {
    const RunStats st = RunConst(o, u, EnvOr("CMGLAB_MPC_DURATION", 6.0), 3.2);
    const double max_us =
        st.solve_us.empty() ? 0 : *std::max_element(st.solve_us.begin(), st.solve_us.end());
    std::printf(
        "%s: until 3.2 s max err %.3g rms err %.3g min sigma3 %.3g (max err in [0,1) %.3g, "
        "[1,2) %.3g, [2,3.2) %.3g) | whole run max err %.3g "
        "min sigma3 %.3g | solves %d fallback steps %d | solve ms median %.2f max %.2f | "
        "iterations median %.0f max %.0f | final gamma deg %.1f %.1f %.1f %.1f\n",
        name.c_str(), st.max_err, st.rms_err, st.min_sigma3, st.window_max[0], st.window_max[1],
        st.window_max[2], st.max_err_all, st.min_sigma3_all, st.solves, st.fallbacks,
        Median(st.solve_us) / 1e3, max_us / 1e3, Median(st.iterations),
        st.iterations.empty() ? 0.0 : *std::max_element(st.iterations.begin(), st.iterations.end()),
        st.final_gamma[0] / kDeg, st.final_gamma[1] / kDeg, st.final_gamma[2] / kDeg,
        st.final_gamma[3] / kDeg);
  }
}

}  // namespace
}  // namespace cmglab::test
