// cmglab steer --law lee --index V3 --gamma-deg g1,g2,g3,g4 --torque u1,u2,u3 [--beta-deg B]
//   [--array …] [--c 0.001] [--rho 1] [--th 0.1] [--hessian exact|paper] [--time t]
//   [--rate-limit r] [--floor] [--backend analytic|ceres|ipopt|nlopt [--problem full|model]]
//   [--param NAME=VALUE]... (a parameter the law declares, e.g. --law dsea --param d0=2)
// A solver back-end solves eq. (8) (exact Hessian); the JSON then has a "solver" object.
#include "cli_util.hpp"
#include "cmglab/steering/law.hpp"
#include "cmglab/steering/problem.hpp"
#include "commands.hpp"
#include "options.hpp"

namespace cmglab::cli {

namespace {
struct SteerArgs {
  StateArgs state;
  LawOptions law;  // the options' defaults are the library's
  std::vector<double> torque;
  double time = 0;
  const CLI::Option* problem = nullptr;
  std::vector<std::string> params;  // NAME=VALUE, the law's own parameters
};

// The registries' own errors for a law or back-end name (the messages MakeSteeringLaw gives).
void CheckLaw(const std::string& name) {
  LawOptions o;
  o.law = name;
  MakeSteeringLaw<kDynamic>(o);
}
void CheckBackend(const std::string& name) {
  LawOptions o;
  o.law = "lee";
  o.backend = name;
  MakeSteeringLaw<kDynamic>(o);
}

std::vector<std::string> SolverBackends() {
  std::vector<std::string> v = SteeringBackendNames();
  v.erase(v.begin());  // "analytic"
  return v;
}

void AddLawOptions(CLI::App* cmd, SteerArgs* a) {
  LawOptions& o = a->law;
  AddNameOption(cmd, "--law", &o.law, SteeringLawNames(), CheckLaw, "steering law")->required();
  AddIndexOption(cmd, &o.index, "index of lee (either case, or an alias); default V3");
  AddNumber(cmd, "--c", &o.c, "c of eq. (8) (default 0.001)");
  AddNumber(cmd, "--rho", &o.rho, "null-motion gain rho of eq. (7) (default 1)");
  AddNumber(cmd, "--th", &o.limiter_threshold, "limiter threshold of eq. (22) (default off)");
  AddHessianOption(cmd, &o.hessian, "Hessian of lee (default paper, as the paper)");
  AddNumber(cmd, "--rate-limit", &o.rate_limit, "max |rate_i| (default off)");
  cmd->add_flag("--floor", o.b_eigenvalue_floor, "eigenvalue floor on an indefinite B (lee)");
  const std::string solvers = JoinNames(SolverBackends());
  AddNameOption(cmd, "--backend", &o.backend, SteeringBackendNames(), CheckBackend,
                "analytic (eq. 7) or a compiled solver back-end of eq. (8): " +
                    (solvers.empty() ? std::string("none compiled in") : solvers));
  a->problem = AddNameOption(
      cmd, "--problem", &o.problem, ProblemChoices(),
      [](const std::string& s) { ProblemKindFromString(s); },
      "eq. (8) as written or its quadratic model (solver back-ends; default full)");
  std::string declared;
  for (const auto& name : SteeringLawNames())
    for (const auto& p : FindSteeringLaw(name)->parameters)
      declared += (declared.empty() ? "" : ", ") + name + ": " + p.name;
  cmd->add_option("--param", a->params,
                  "NAME=VALUE, a parameter the law declares (repeatable; see "
                  "docs/steering.md#law-parameters): " +
                      declared)
      ->type_name("NAME=VALUE");
}

// --param NAME=VALUE into the law's parameters ("<law>.<name>"); MakeSteeringLaw checks them.
void ReadParams(const std::vector<std::string>& params, LawOptions* o) {
  for (const auto& p : params) {
    const size_t eq = p.find('=');
    double v = 0;
    size_t used = 0;
    try {
      if (eq != std::string::npos) v = std::stod(p.substr(eq + 1), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (eq == std::string::npos || eq == 0 || used == 0 || used != p.size() - eq - 1)
      throw UsageError("--param: expected NAME=NUMBER, got '" + p + "'");
    o->parameters[o->law + "." + p.substr(0, eq)] = v;
  }
}

nlohmann::ordered_json Steer(const SteerArgs& a) {
  if (a.problem->count() > 0 && a.law.backend == "analytic")
    throw UsageError("--problem needs a solver back-end (--backend " + JoinNames(SolverBackends()) +
                     ")");
  const State s = ReadState(a.state);
  const Vec3 u = ReadVec3("--torque", a.torque);
  const ArrayModel<kDynamic> model(s.array);
  LawOptions options = a.law;
  ReadParams(a.params, &options);
  const auto law = MakeSteeringLaw<kDynamic>(options);
  SteerWorkspace<kDynamic> ws;
  SteerResult<kDynamic> r;
  law->Compute(model, s.gamma, u, a.time, &ws, &r);
  nlohmann::ordered_json j;
  j["law"] = a.law.law;
  j["index"] = ToString(a.law.index);
  j["hessian_mode"] = ToString(law->options().hessian);  // back-ends use the exact one
  j["backend"] = a.law.backend;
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
    const SolverSummary& sv = d.solver;
    j["solver"] = {
        {"backend", a.law.backend},           {"problem", law->options().problem},
        {"status", ToString(sv.termination)}, {"iterations", sv.iterations},
        {"objective", Num(sv.objective)},     {"constraint_residual", Num(sv.constraint_residual)},
        {"time_us", Num(sv.time_us)},         {"fallback", sv.fallback}};
  }
  return j;
}
}  // namespace

Action AddSteer(CLI::App& app) {
  auto a = std::make_shared<SteerArgs>();
  CLI::App* cmd = app.add_subcommand("steer", "One steering-law step: gimbal rates for a torque");
  AddStateOptions(cmd, &a->state);
  AddList(cmd, "--torque", &a->torque, "commanded torque u1,u2,u3 (normalised by I_wh Omega)")
      ->required();
  AddNumber(cmd, "--time", &a->time, "time t (gsr dither), default 0");
  AddLawOptions(cmd, a.get());
  return JsonAction(cmd, [a] { return Steer(*a); });
}

}  // namespace cmglab::cli
