// cmglab steer --law lee --index V3 --gamma-deg g1,g2,g3,g4 --torque u1,u2,u3 [--beta-deg B]
//   [--array …] [--c 0.001] [--rho 1] [--th 0.1] [--hessian exact|paper] [--time t]
//   [--rate-limit r] [--floor] [--backend analytic|ceres|ipopt|nlopt [--problem full|model]]
// A solver back-end solves eq. (8) (exact Hessian); the JSON then has a "solver" object.
#include <iostream>
#include <numbers>

#include "cli_util.hpp"
#include "cmglab/steering/law.hpp"
#include "commands.hpp"

namespace cmglab::cli {

namespace {
struct SteerArgs {
  std::string law, index, gamma, gamma_deg, torque, array = "pyramid4", hessian;
  std::string beta_deg, c, rho, th, time, rate_limit, backend = "analytic", problem;
  bool floor = false;
};
}  // namespace

Action AddSteer(CLI::App& app) {
  auto a = std::make_shared<SteerArgs>();
  CLI::App* cmd = app.add_subcommand("steer", "One steering-law step: gimbal rates for a torque");
  cmd->add_option("--law", a->law, "pinv, lee, sr, gsr, sda, lg")->required();
  cmd->add_option("--index", a->index, "index of lee (V1..V7); default V3");
  cmd->add_option("--gamma", a->gamma, "gimbal angles in radians, comma-separated");
  cmd->add_option("--gamma-deg", a->gamma_deg, "gimbal angles in degrees, comma-separated");
  cmd->add_option("--torque", a->torque, "commanded torque u1,u2,u3 (normalised by I_wh Omega)")
      ->required();
  cmd->add_option("--beta-deg", a->beta_deg, "skew angle in degrees");
  cmd->add_option("--array", a->array, "array preset");
  cmd->add_option("--c", a->c, "c of eq. (8) (default 0.001)");
  cmd->add_option("--rho", a->rho, "null-motion gain rho of eq. (7) (default 1)");
  cmd->add_option("--th", a->th, "limiter threshold of eq. (22) (default off)");
  cmd->add_option("--hessian", a->hessian, "exact | paper (default paper, as the paper)");
  cmd->add_option("--time", a->time, "time t (gsr dither), default 0");
  cmd->add_option("--rate-limit", a->rate_limit, "max |rate_i| (default off)");
  cmd->add_flag("--floor", a->floor, "eigenvalue floor on an indefinite B (lee)");
  cmd->add_option("--backend", a->backend,
                  "analytic (eq. 7) or a compiled solver back-end of eq. (8): ceres, ipopt, nlopt");
  cmd->add_option("--problem", a->problem,
                  "full | model: eq. (8) as written or its quadratic model (solver back-ends; "
                  "default full)");
  return [cmd, a]() -> int {
    if (!*cmd) return -1;
    LawOptions o;
    o.law = a->law;
    if (!a->index.empty()) o.index = IndexIdFromString(a->index);
    if (!a->hessian.empty()) o.hessian = HessianModeFromString(a->hessian);
    if (!a->c.empty()) o.c = ParseNumber("--c", a->c);
    if (!a->rho.empty()) o.rho = ParseNumber("--rho", a->rho);
    if (!a->th.empty()) o.limiter_threshold = ParseNumber("--th", a->th);
    if (!a->rate_limit.empty()) o.rate_limit = ParseNumber("--rate-limit", a->rate_limit);
    o.b_eigenvalue_floor = a->floor;
    o.backend = a->backend;
    if (!a->problem.empty()) {
      if (a->backend == "analytic")
        throw UsageError("--problem needs a solver back-end (--backend ceres|ipopt|nlopt)");
      if (a->problem != "full" && a->problem != "model")
        throw UsageError("--problem: expected full or model, got '" + a->problem + "'");
      o.problem = a->problem;
    }
    const double t = a->time.empty() ? 0.0 : ParseNumber("--time", a->time);
    double beta = kDefaultSkew;
    if (!a->beta_deg.empty())
      beta = ParseNumber("--beta-deg", a->beta_deg) * std::numbers::pi / 180;
    const Array array = MakeArray(a->array, beta);
    const Eigen::VectorXd gamma = ReadAngles(a->gamma, a->gamma_deg, array.size());
    const auto uv = ParseList("--torque", a->torque);
    if (uv.size() != 3)
      throw UsageError("--torque: expected 3 components, got " + std::to_string(uv.size()));
    const Vec3 u(uv[0], uv[1], uv[2]);
    const ArrayModel<kDynamic> model(array);
    const auto law = MakeSteeringLaw<kDynamic>(o);
    SteerWorkspace<kDynamic> ws;
    SteerResult<kDynamic> r;
    law->Compute(model, gamma, u, t, &ws, &r);
    nlohmann::ordered_json j;
    j["law"] = o.law;
    j["index"] = ToString(o.index);
    j["hessian_mode"] = ToString(law->options().hessian);  // back-ends use the exact one
    j["backend"] = o.backend;
    j["gimbal_rates"] = Vector(r.rates);
    j["torque"] = Vector(r.torque);
    j["index_value"] = Num(r.index_value);
    j["condition_number"] = Num(r.condition_number);
    const SteerDiagnostics& d = r.diagnostics;
    j["diagnostics"] = {{"b_indefinite", d.b_indefinite}, {"b_modified", d.b_modified},
                        {"epsilon", Num(d.epsilon)},      {"sr_lambda", Num(d.sr_lambda)},
                        {"fallback", d.fallback},         {"rate_limited", d.rate_limited},
                        {"singular", d.singular}};
    if (d.solver_used) {
      const SolverSummary& s = d.solver;
      j["solver"] = {{"backend", o.backend},
                     {"problem", law->options().problem},
                     {"status", ToString(s.termination)},
                     {"iterations", s.iterations},
                     {"objective", Num(s.objective)},
                     {"constraint_residual", Num(s.constraint_residual)},
                     {"time_us", Num(s.time_us)},
                     {"fallback", s.fallback}};
    }
    std::cout << j.dump() << std::endl;
    return 0;
  };
}

}  // namespace cmglab::cli
