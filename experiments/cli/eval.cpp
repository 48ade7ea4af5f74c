// cmglab eval --index V3 --gamma-deg 10,55,45,-10 [--beta-deg B] [--array pyramid4]
//             [--hessian exact|paper] [--th Th]
#include <iostream>
#include <numbers>

#include "cli_util.hpp"
#include "cmglab/indices/index.hpp"
#include "commands.hpp"

namespace cmglab::cli {

namespace {
struct EvalArgs {
  std::string index, gamma, gamma_deg, array = "pyramid4", hessian = "exact";
  std::string beta_deg, th;
};
}  // namespace

Action AddEval(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd =
      app.add_subcommand("eval", "Evaluate a singularity index, its gradient and Hessian");
  cmd->add_option("--index", args->index, "V1..V7 (either case) or an alias")->required();
  cmd->add_option("--gamma", args->gamma, "gimbal angles in radians, comma-separated");
  cmd->add_option("--gamma-deg", args->gamma_deg, "gimbal angles in degrees, comma-separated");
  cmd->add_option("--beta-deg", args->beta_deg, "skew angle in degrees (default acos(1/sqrt 3))");
  cmd->add_option("--array", args->array,
                  "array preset: pyramid4, pyramid6, pyramid<N>, roof4, ...");
  cmd->add_option("--hessian", args->hessian, "exact | paper");
  cmd->add_option("--th", args->th, "limiter threshold Th of eq. (22) (default off)");
  return [cmd, args]() -> int {
    if (!*cmd) return -1;
    const IndexId id = IndexIdFromString(args->index);
    const HessianMode mode = HessianModeFromString(args->hessian);
    double beta = kDefaultSkew;
    if (!args->beta_deg.empty())
      beta = ParseNumber("--beta-deg", args->beta_deg) * std::numbers::pi / 180;
    const Array array = MakeArray(args->array, beta);
    const Eigen::VectorXd gamma = ReadAngles(args->gamma, args->gamma_deg, array.size());
    IndexOptions options{mode, 0.0};
    if (!args->th.empty()) {
      options.limiter_threshold = ParseNumber("--th", args->th);
      if (options.limiter_threshold < 0) throw UsageError("--th: must be >= 0");
    }
    const ArrayModel<kDynamic> model(array);
    IndexWorkspace<kDynamic> ws;
    IndexResult<kDynamic> r;
    EvaluateIndex<kDynamic>(id, options, model, gamma, Order::kHessian, &ws, &r);
    IndexResult<kDynamic> cond;
    ComputeConditioning(&ws, &cond);
    nlohmann::ordered_json j;
    j["index"] = ToString(id);
    j["hessian_mode"] = ToString(mode);
    j["array"] = array.name();
    j["value"] = Num(r.value);
    j["gradient"] = Vector(r.gradient);
    j["hessian"] = Matrix(r.hessian);
    j["singular_values"] = Vector(cond.singular_values);
    j["condition_number"] = Num(cond.condition_number);
    j["det"] = Num(cond.det);
    j["singular"] = r.singular;
    j["limiter_threshold"] = Num(options.limiter_threshold);
    j["epsilon"] = Num(r.epsilon);
    std::cout << j.dump() << std::endl;
    return 0;
  };
}

}  // namespace cmglab::cli
