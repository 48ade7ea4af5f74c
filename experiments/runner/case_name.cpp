#include "case_name.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "cmglab/solvers/registry.hpp"
#include "cmglab/steering/formulation.hpp"

namespace cmglab {

namespace {
double ParsePositive(const std::string& name, const std::string& token, const std::string& prefix) {
  const std::string s = token.substr(prefix.size());
  double v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !(v > 0))
    throw std::invalid_argument("case '" + name + "': '" + token +
                                "' needs a positive number after '" + prefix + "'");
  return v;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string JoinNames(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// An index by registered name, either case (aliases are not case-name tokens).
std::optional<IndexId> FindIndexToken(const std::string& t) {
  for (const IndexInfo& info : AllIndices())
    if (Lower(t) == Lower(info.name)) return info.id;
  return std::nullopt;
}

}  // namespace

std::vector<std::string> BackendTokens() {
  std::vector<std::string> v = KnownSteeringBackendNames();
  for (const auto& b : solvers::KnownBackends())
    if (std::find(v.begin(), v.end(), b) == v.end()) v.push_back(b);
  return v;
}

std::string CaseNameRule() {
  return "law[-index][-exact|-paper][-th<Th>][-floor][-rl<rate>][-<backend>], "
         "lee[-index][-full|-model][-bounded][-tw<w>][-rl<rate>]-<backend>, "
         "mpc[-index]-k<K>-<preview|hold>-<backend>; laws: " +
         JoinNames(SteeringLawNames()) + "; indices: " + JoinNames(IndexNames()) +
         "; back-ends: " + JoinNames(BackendTokens());
}

namespace {
// A law that solves a formulation (mpc) names a back-end that can: a compiled back-end without a
// formulation adapter (ceres) or none at all is an error here, before anything runs; one that is
// not compiled in is left to the experiment's skip rule.
void CheckFormulationBackend(const std::string& name, const LawOptions& o) {
  solvers::RegisterAll();
  const std::vector<std::string> f = FormulationSolverNames();
  const std::vector<std::string> compiled = SteeringBackendNames();
  const bool is_compiled = std::find(compiled.begin(), compiled.end(), o.backend) != compiled.end();
  if (!is_compiled && o.backend != "analytic") return;
  if (std::find(f.begin(), f.end(), o.backend) != f.end()) {
    try {  // the solver must accept the law's formulation (Ceres: least squares only)
      MakeSteeringLaw<4>(o);
      return;
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("case '" + name + "': law '" + o.law + "' cannot use '" +
                                  o.backend + "': " + e.what() + "; not '" + o.backend + "'");
    }
  }
  throw std::invalid_argument(
      "case '" + name + "': law '" + o.law + "' needs a back-end that solves formulations (" +
      (f.empty() ? std::string("none compiled in") : JoinNames(f)) + "), not '" + o.backend + "'");
}
}  // namespace

LawOptions ParseCaseName(const std::string& name, const LawOptions& defaults) {
  std::vector<std::string> tokens;
  std::stringstream ss(name);
  for (std::string t; std::getline(ss, t, '-');) tokens.push_back(t);
  if (tokens.empty() || tokens[0].empty()) throw std::invalid_argument("empty case name");
  LawOptions o = defaults;
  o.law = tokens[0];
  const SteeringLawDefinition* law = FindSteeringLaw(o.law);
  if (law == nullptr)
    throw std::invalid_argument("case '" + name + "': unknown steering law '" + o.law +
                                "' (known: " + JoinNames(SteeringLawNames()) + ")");
  const std::vector<std::string> backends = BackendTokens();
  for (size_t i = 1; i < tokens.size(); ++i) {
    const std::string& t = tokens[i];
    if (const auto id = FindIndexToken(t)) {
      o.index = *id;
    } else if (t == "exact" || t == "paper") {
      o.hessian = HessianModeFromString(t);
    } else if (t.rfind("th", 0) == 0) {
      o.limiter_threshold = ParsePositive(name, t, "th");
    } else if (t == "floor") {
      o.b_eigenvalue_floor = true;
    } else if (t.rfind("rl", 0) == 0) {
      o.rate_limit = ParsePositive(name, t, "rl");
    } else if (o.law == "lee" && (t == "model" || t == "full")) {
      o.problem = t;  // the eq. (8) problem a solver back-end solves
    } else if (o.law == "lee" && t == "bounded") {
      o.rate_bounded = true;  // the rate limit as box constraints of eq. (8)
    } else if (o.law == "lee" && t.size() > 2 && t.rfind("tw", 0) == 0 &&
               (std::isdigit(t[2]) || t[2] == '.')) {
      o.parameters["lee.torque_weight"] = ParsePositive(name, t, "tw");
    } else if (o.law == "mpc" && t.size() > 1 && t[0] == 'k' && std::isdigit(t[1])) {
      const double k = ParsePositive(name, t, "k");  // mpc-k<K>: the horizon
      if (k != std::floor(k)) throw std::invalid_argument("case '" + name + "': K must be whole");
      o.parameters["mpc.K"] = k;
    } else if (o.law == "mpc" && (t == "preview" || t == "hold")) {
      o.parameters["mpc.preview"] = t == "preview" ? 1.0 : 0.0;
    } else if (std::find(backends.begin(), backends.end(), t) != backends.end()) {
      o.backend = t;  // MakeSteeringLaw (or the experiment's skip rule) checks it is compiled in
    } else {
      throw std::invalid_argument("case '" + name + "': unknown token '" + t +
                                  "' (rule: " + CaseNameRule() + ")");
    }
  }
  if (law->takes_backend) CheckFormulationBackend(name, o);
  const bool solver_tokens =
      o.rate_bounded || o.problem != defaults.problem ||
      o.parameters.count("lee.torque_weight") > defaults.parameters.count("lee.torque_weight");
  if (solver_tokens && o.backend == "analytic")
    throw std::invalid_argument("case '" + name +
                                "': -full, -model, -bounded and -tw<w> choose the eq. (8) problem "
                                "of a solver back-end; add one (-<backend>)");
  if (!law->uses_index_derivatives && (o.limiter_threshold > 0 || o.b_eigenvalue_floor))
    throw std::invalid_argument("case '" + name +
                                "': -th and -floor apply to a law that steers "
                                "with the index derivatives (lee), not '" +
                                o.law + "'");
  return o;
}

}  // namespace cmglab
