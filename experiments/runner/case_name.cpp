#include "case_name.hpp"

#include <algorithm>
#include <charconv>
#include <sstream>
#include <stdexcept>
#include <vector>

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
}  // namespace

LawOptions ParseCaseName(const std::string& name, const LawOptions& defaults) {
  std::vector<std::string> tokens;
  std::stringstream ss(name);
  for (std::string t; std::getline(ss, t, '-');) tokens.push_back(t);
  if (tokens.empty() || tokens[0].empty()) throw std::invalid_argument("empty case name");
  LawOptions o = defaults;
  o.law = tokens[0];
  const auto laws = SteeringLawNames();
  if (std::find(laws.begin(), laws.end(), o.law) == laws.end())
    throw std::invalid_argument("case '" + name + "': unknown steering law '" + o.law + "'");
  for (size_t i = 1; i < tokens.size(); ++i) {
    const std::string& t = tokens[i];
    if (t.size() == 2 && (t[0] == 'V' || t[0] == 'v') && t[1] >= '1' && t[1] <= '7') {
      o.index = IndexIdFromString(t);
    } else if (t == "exact" || t == "paper") {
      o.hessian = HessianModeFromString(t);
    } else if (t.rfind("th", 0) == 0) {
      o.limiter_threshold = ParsePositive(name, t, "th");
    } else if (t == "floor") {
      o.b_eigenvalue_floor = true;
    } else if (t.rfind("rl", 0) == 0) {
      o.rate_limit = ParsePositive(name, t, "rl");
    } else {
      // A solver back-end name (analytic, ceres, ipopt, nlopt); MakeSteeringLaw checks it exists.
      const bool known_backend = t == "analytic" || t == "ceres" || t == "ipopt" || t == "nlopt";
      if (!known_backend)
        throw std::invalid_argument(
            "case '" + name + "': unknown token '" + t +
            "' (rule: law[-index][-exact][-th<Th>][-floor][-rl<rate>][-<backend>])");
      o.backend = t;
    }
  }
  if (o.law != "lee" && (o.limiter_threshold > 0 || o.b_eigenvalue_floor))
    throw std::invalid_argument("case '" + name + "': -th and -floor apply to law 'lee' only");
  return o;
}

}  // namespace cmglab
