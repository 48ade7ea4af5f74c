// cmglab singular --gamma-deg g1,…,gN [--array A] [--beta-deg B] [--threshold K]
// Classify a state (docs/singularity.md#classification): singular test, singular direction u,
// the type from the inertia of Q = EᵀPE, and for a near-singular state (condition number > K) the
// type of its projection onto the singular set along u.
#include "cli_util.hpp"
#include "cmglab/singularity/classify.hpp"
#include "commands.hpp"
#include "options.hpp"

namespace cmglab::cli {

namespace {
struct SingularArgs {
  StateArgs state;
  SingularityOptions options;
};

nlohmann::ordered_json Classify(const SingularArgs& a) {
  const State s = ReadState(a.state);
  const SingularityInfo<kDynamic> info = ClassifySingularity(s.array, s.gamma, a.options);
  nlohmann::ordered_json j;
  j["singular"] = info.singular;
  j["sigma3"] = Num(info.sigma3);
  j["condition_number"] = Num(info.condition_number);
  j["direction"] = Vector(info.direction);
  j["type"] = ToString(info.type);
  j["q_eigenvalues"] = Vector(info.q_eigenvalues);
  j["momentum"] = Vector(info.momentum);
  j["degenerate_hyperbolic"] = info.degenerate_hyperbolic;
  j["array"] = s.array.name();
  j["threshold"] = Num(a.options.near_singular_condition);
  j["classified"] = info.singular ? "state" : (info.from_neighbour ? "neighbour" : "none");
  j["classified_gamma"] = Vector(info.classified_gamma);
  j["neighbour_distance"] = Num(info.neighbour_distance);
  return j;
}
}  // namespace

Action AddSingular(CLI::App& app) {
  auto a = std::make_shared<SingularArgs>();
  CLI::App* cmd = app.add_subcommand(
      "singular", "Classify a state: singular, elliptic, hyperbolic or degenerate (JSON)");
  AddStateOptions(cmd, &a->state);
  AddNumber(cmd, "--threshold", &a->options.near_singular_condition,
            "condition number above which a nonsingular state is classified by its nearby "
            "singular state (default 100, >= 1)",
            1);
  return JsonAction(cmd, [a] { return Classify(*a); });
}

}  // namespace cmglab::cli
