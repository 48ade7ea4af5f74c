// cmglab eval --index V3 --gamma-deg 10,55,45,-10 [--beta-deg B] [--array pyramid4]
//             [--hessian exact|paper] [--th Th]
#include <iostream>

#include "cli_util.hpp"
#include "cmglab/indices/index.hpp"
#include "commands.hpp"
#include "options.hpp"

namespace cmglab::cli {

namespace {
struct EvalArgs {
  StateArgs state;
  IndexId index = IndexId::kV3;
  IndexOptions options{HessianMode::kExact, 0.0};
};

nlohmann::ordered_json Evaluate(const EvalArgs& a) {
  const State s = ReadState(a.state);
  const ArrayModel<kDynamic> model(s.array);
  IndexWorkspace<kDynamic> ws;
  IndexResult<kDynamic> r;
  EvaluateIndex<kDynamic>(a.index, a.options, model, s.gamma, Order::kHessian, &ws, &r);
  IndexResult<kDynamic> cond;
  ComputeConditioning(&ws, &cond);
  nlohmann::ordered_json j;
  j["index"] = ToString(a.index);
  j["hessian_mode"] = ToString(a.options.hessian);
  j["array"] = s.array.name();
  j["value"] = Num(r.value);
  j["gradient"] = Vector(r.gradient);
  j["hessian"] = Matrix(r.hessian);
  j["singular_values"] = Vector(cond.singular_values);
  j["condition_number"] = Num(cond.condition_number);
  j["det"] = Num(cond.det);
  j["singular"] = r.singular;
  j["limiter_threshold"] = Num(a.options.limiter_threshold);
  j["epsilon"] = Num(r.epsilon);
  return j;
}
}  // namespace

Action AddEval(CLI::App& app) {
  auto a = std::make_shared<EvalArgs>();
  CLI::App* cmd =
      app.add_subcommand("eval", "Evaluate a singularity index, its gradient and Hessian (JSON)");
  AddIndexOption(cmd, &a->index, "singularity index (either case, or an alias)")->required();
  AddStateOptions(cmd, &a->state);
  AddHessianOption(cmd, &a->options.hessian, "Hessian (default exact)");
  AddNumber(cmd, "--th", &a->options.limiter_threshold,
            "limiter threshold Th of eq. (22), >= 0 (default 0 = off)", 0);
  return JsonAction(cmd, [a] { return Evaluate(*a); });
}

}  // namespace cmglab::cli
