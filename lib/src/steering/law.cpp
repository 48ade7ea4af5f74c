// The steering-law base, the registry of laws and back-ends, and shared helpers.
// Adding a built-in law: one file lib/src/steering/<name>.cpp with its factory, a
// CMGLAB_DECLARE_LAW line in laws_internal.hpp and one row in TheLaws() below; a law from outside
// the library: RegisterSteeringLaw (law.hpp). Nothing else lists the laws.
#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <deque>
#include <mutex>
#include <stdexcept>

#include "cmglab/io/csv.hpp"
#include "cmglab/small_cholesky.hpp"
#include "cmglab/util.hpp"
#include "laws_internal.hpp"

namespace cmglab {

bool LawOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(c > 0) || !std::isfinite(c)) return fail("c must be a positive number");
  if (!(rho >= 0) || !std::isfinite(rho)) return fail("rho must be >= 0");
  if (!(limiter_threshold >= 0) || !std::isfinite(limiter_threshold))
    return fail("th (limiter threshold) must be >= 0");
  if (!(b_floor > 0) || !std::isfinite(b_floor)) return fail("b_floor must be > 0");
  if (!(lambda0 >= 0) || !std::isfinite(lambda0)) return fail("lambda0 must be >= 0");
  if (!std::isfinite(mu)) return fail("mu must be finite");
  if (!std::isfinite(dither_amplitude) || !std::isfinite(dither_frequency) ||
      !dither_phase.allFinite())
    return fail("gsr dither parameters must be finite");
  if (!std::isfinite(lg_gain)) return fail("lg gain k must be finite");
  if (!(rate_limit >= 0) || !std::isfinite(rate_limit)) return fail("rate limit must be >= 0");
  if (problem != "full" && problem != "model")
    return fail("problem must be 'full' or 'model', got '" + problem + "'");
  if (W.size() > 0) {
    if (W.rows() != W.cols()) return fail("W must be square");
    if (!W.allFinite()) return fail("W must be finite");
    if ((W - W.transpose()).norm() > 1e-12 * (1 + W.norm())) return fail("W must be symmetric");
  }
  return true;
}

namespace internal {
bool SolveSymmetric3(const Mat3& A, const Vec3& b, Vec3* x) {
  // Fast path: Cholesky, accepted when its pivots show a reciprocal condition ≥ 1e-14.
  SmallCholesky<3> chol;
  if (chol.Compute(A)) {
    const Vec3& d = chol.Pivots();  // d_j = (L_jj of the LLᵀ factor)²
    if (d.minCoeff() >= 1e-14 * d.maxCoeff()) {
      *x = b;
      chol.SolveInPlace(x);
      return AllFinite(*x);
    }
  }
  Eigen::LDLT<Mat3> ldlt(A);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() >= 1e-14)) return false;
  *x = ldlt.solve(b);
  return AllFinite(*x);
}
}  // namespace internal

template <int N>
VecN<N> PseudoInverseRates(const Mat3N<N>& F, const Vec3& u) {
  Eigen::JacobiSVD<Mat3N<N>> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  Vec3 w = svd.matrixU().transpose() * u;
  for (int k = 0; k < 3; ++k) w[k] = (s[k] > 1e-9 * s[0]) ? w[k] / s[k] : 0.0;
  return svd.matrixV().leftCols(3) * w;
}

template <int N>
bool ApplyRateLimit(double limit, VecN<N>* rates) {
  if (!(limit > 0)) return false;
  const double m = rates->cwiseAbs().maxCoeff();
  if (m <= limit) return false;
  *rates *= limit / m;
  return true;
}

template <int N>
void SteeringLaw<N>::Compute(const ArrayModel<N>& model, const VecN<N>& gamma, const Vec3& u,
                             double t, SteerWorkspace<N>* ws, SteerResult<N>* out) const {
  if (!internal::AllFinite(gamma)) throw std::invalid_argument("gimbal angles must be finite");
  ComputeKinematics(model, gamma, &ws->index.kin);
  ComputeOnKinematics(u, t, ws, out);
}

template <int N>
void SteeringLaw<N>::ComputeOnKinematics(const Vec3& u, double t, SteerWorkspace<N>* ws,
                                         SteerResult<N>* out) const {
  if (!internal::AllFinite(u)) throw std::invalid_argument("commanded torque must be finite");
  if (!std::isfinite(t)) throw std::invalid_argument("time must be finite");
  if (!internal::AllFinite(ws->index.kin.F))
    throw std::invalid_argument("gimbal angles must be finite");
  out->diagnostics = SteerDiagnostics{};
  IndexResult<N>& ir = ws->index_result;
  const bool have_index = Rates(u, t, ws, out);
  if (!internal::AllFinite(out->rates)) {
    out->rates = PseudoInverseRates<N>(ws->index.kin.F, u);
    out->diagnostics.fallback = true;
  }
  out->diagnostics.rate_limited = ApplyRateLimit<N>(options_.rate_limit, &out->rates);
  out->torque.noalias() = ws->index.kin.F * out->rates;
  if (!ws->diagnostics) {
    if (!have_index) out->index_value = 0.0;
    out->condition_number = 0.0;
    return;
  }
  const bool report = !have_index && ws->report_index;
  if (report) {
    EvaluateIndexOnKinematics<N>(options_.index, {options_.hessian, 0.0}, Order::kValue, &ws->index,
                                 &ir);
    out->index_value = ir.value;
  } else if (!have_index) {
    out->index_value = 0.0;
  }
  // An index just evaluated here on ws->index.kin left its determinant data current; so did one
  // the law evaluated if the law says it left them alone.
  ComputeConditioning<N>(&ws->index, &ir, report || (have_index && index_workspace_current_));
  out->condition_number = ir.condition_number;
  out->diagnostics.singular = ir.singular_values[2] == 0.0;
}

namespace {

struct Laws {
  std::mutex mutex;                        // serialises registrations
  std::deque<SteeringLawDefinition> laws;  // never moves its elements (FindSteeringLaw)
  std::vector<SteeringBackend> backends;
};

// Lee's own parameter: the form of eq. (8)'s torque for the solver back-ends (SolverOptions).
std::vector<LawParameter> LeeParameters() {
  return {{"torque_weight", 0, 0, 1e12, "",
           "solver back-ends: 0 = torque F rates = u an equality; > 0 = penalty weight w of "
           "(w/2) norm(F rates - u)^2 (case token -tw<w>)"}};
}

// The built-in laws, one row each; RegisterSteeringLaw appends to them.
Laws& TheLaws() {
  static Laws* const r = [] {
    using namespace internal;
    auto* l = new Laws;  // never destroyed: other static objects may use it late
    l->laws = {
        {"pinv",
         "Moore-Penrose pseudo-inverse",
         false,
         &MakePinvLaw<4>,
         &MakePinvLaw<kDynamic>,
         {},
         false},
        {"lee", "Lee et al. analytic law, eq. (7)", true, &MakeLeeLaw<4>, &MakeLeeLaw<kDynamic>,
         LeeParameters(), false},
        {"sr", "singularity-robust inverse", false, &MakeSrLaw<4>, &MakeSrLaw<kDynamic>, {}, false},
        {"gsr",
         "generalized SR inverse (dither)",
         false,
         &MakeGsrLaw<4>,
         &MakeGsrLaw<kDynamic>,
         {},
         false},
        {"sda",
         "singular direction avoidance",
         false,
         &MakeSdaLaw<4>,
         &MakeSdaLaw<kDynamic>,
         {},
         false},
        {"lg",
         "local-gradient null motion on det",
         false,
         &MakeLgLaw<4>,
         &MakeLgLaw<kDynamic>,
         {},
         false},
        {"dsea", "directional singularity escape and avoidance (Valk et al. 2018)", false,
         &MakeDseaLaw<4>, &MakeDseaLaw<kDynamic>, DseaParameters(), false},
        {"wie2005",
         "Wie's singularity escape logic (2005): off-diagonal W and dither",
         false,
         &MakeWie2005Law<4>,
         &MakeWie2005Law<kDynamic>,
         {},
         false},
        {"mpc", "receding-horizon optimisation of the gimbal path (needs a solver back-end)", false,
         &MakeMpcLaw<4>, &MakeMpcLaw<kDynamic>, MpcParameters(), true},
    };
    return l;
  }();
  return *r;
}

bool IsAlnumName(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isalnum(c) != 0; });
}

}  // namespace

double LawParameterValue(const LawOptions& o, const std::string& name) {
  if (const auto it = o.parameters.find(o.law + "." + name); it != o.parameters.end())
    return it->second;
  if (const SteeringLawDefinition* d = FindSteeringLaw(o.law))
    for (const auto& p : d->parameters)
      if (p.name == name) return p.default_value;
  throw std::invalid_argument("law '" + o.law + "' has no parameter '" + name + "'");
}

bool CheckLawParameters(const LawOptions& o, std::string* error) {
  for (const auto& [key, value] : o.parameters) {
    const size_t dot = key.find('.');
    const std::string law = key.substr(0, dot),
                      name = dot == std::string::npos ? "" : key.substr(dot + 1);
    const SteeringLawDefinition* d = FindSteeringLaw(law);
    const LawParameter* found = nullptr;
    if (d)
      for (const auto& p : d->parameters)
        if (p.name == name) found = &p;
    if (!found) {
      std::vector<std::string> names;
      if (d)
        for (const auto& p : d->parameters) names.push_back(p.name);
      if (error)
        *error = !d ? "parameter '" + key + "': no law '" + law + "'"
                    : "law '" + law + "' has no parameter '" + name + "' (its parameters: " +
                          (names.empty() ? std::string("none") : Join(names, ", ")) + ")";
      return false;
    }
    if (law == o.law && !(std::isfinite(value) && value >= found->min && value <= found->max)) {
      if (error)
        *error = "parameter " + key + " = " + FormatNumber(value) + " is outside [" +
                 FormatNumber(found->min) + ", " + FormatNumber(found->max) + "]";
      return false;
    }
  }
  return true;
}

std::string LawParameterTable() {
  std::string t =
      "| law | parameter | default | range | unit | meaning |\n| --- | --- | --- | --- | --- | --- "
      "|\n";
  for (const auto& law : TheLaws().laws)
    for (const auto& p : law.parameters)
      t += "| `" + law.name + "` | `" + p.name + "` | " + FormatNumber(p.default_value) + " | [" +
           FormatNumber(p.min) + ", " + FormatNumber(p.max) + "] | " + p.unit + " | " + p.doc +
           " |\n";
  return t;
}

void RegisterSteeringLaw(SteeringLawDefinition law) {
  Laws& r = TheLaws();
  std::lock_guard<std::mutex> lock(r.mutex);
  const std::string what = "RegisterSteeringLaw('" + law.name + "'): ";
  if (!IsAlnumName(law.name)) throw std::invalid_argument(what + "the name must be alphanumeric");
  if (!law.make4 || !law.make_dynamic)
    throw std::invalid_argument(what + "both factories are required");
  for (const auto& p : law.parameters) {
    const bool named = !p.name.empty() && std::all_of(p.name.begin(), p.name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    });
    if (!named || !(p.min <= p.default_value && p.default_value <= p.max))
      throw std::invalid_argument(what + "parameter '" + p.name +
                                  "' needs a name of letters, digits, '_' and a default in range");
  }
  for (const auto& l : r.laws)
    if (l.name == law.name) throw std::invalid_argument(what + "the name is taken");
  for (const auto& b : r.backends)
    if (b.name == law.name) throw std::invalid_argument(what + "the name is a back-end's");
  r.laws.push_back(std::move(law));
}

std::vector<std::string> SteeringLawNames() {
  std::vector<std::string> v;
  for (const auto& e : TheLaws().laws) v.push_back(e.name);
  return v;
}

const SteeringLawDefinition* FindSteeringLaw(const std::string& name) {
  for (const auto& e : TheLaws().laws)
    if (e.name == name) return &e;
  return nullptr;
}

void RegisterSteeringBackend(SteeringBackend backend) {
  Laws& r = TheLaws();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (auto& b : r.backends) {
    if (b.name == backend.name) {
      b = std::move(backend);
      return;
    }
  }
  r.backends.push_back(std::move(backend));
}

std::vector<std::string> SteeringBackendNames() {
  Laws& r = TheLaws();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> v = {"analytic"};
  for (const auto& b : r.backends)
    if (b.compiled()) v.push_back(b.name);
  return v;
}

std::vector<std::string> KnownSteeringBackendNames() {
  Laws& r = TheLaws();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> v = {"analytic"};
  for (const auto& b : r.backends) v.push_back(b.name);
  return v;
}

bool SteeringBackendIsThreadSafe(const std::string& name) {
  Laws& r = TheLaws();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& b : r.backends)
    if (b.name == name) return b.thread_safe;
  return true;
}

template <int N>
std::unique_ptr<SteeringLaw<N>> MakeSteeringLaw(const LawOptions& options) {
  std::string error;
  if (!options.IsValid(&error) || !CheckLawParameters(options, &error))
    throw std::invalid_argument("law '" + options.law + "': " + error);
  const SteeringLawDefinition* own = FindSteeringLaw(options.law);
  if (options.backend != "analytic" && !(own && own->takes_backend)) {
    if (options.law != "lee") {
      throw std::invalid_argument("back-end '" + options.backend +
                                  "' solves eq. (8) for law 'lee' only, not '" + options.law + "'");
    }
    Laws& r = TheLaws();
    std::unique_lock<std::mutex> lock(r.mutex);
    for (const auto& b : r.backends) {
      if (b.name != options.backend || !b.compiled()) continue;
      const SteeringBackend found = b;
      lock.unlock();
      if constexpr (N == 4)
        return found.make4(options);
      else
        return found.make_dynamic(options);
    }
    lock.unlock();
    throw std::invalid_argument(
        "back-end '" + options.backend +
        "' is not compiled in (available: " + Join(SteeringBackendNames(), ", ") + ")");
  }
  if (const SteeringLawDefinition* e = own) {
    if constexpr (N == 4)
      return e->make4(options);
    else
      return e->make_dynamic(options);
  }
  throw std::invalid_argument("unknown steering law '" + options.law +
                              "' (known: " + Join(SteeringLawNames(), ", ") + ")");
}

template class SteeringLaw<4>;
template class SteeringLaw<kDynamic>;
template std::unique_ptr<SteeringLaw<4>> MakeSteeringLaw<4>(const LawOptions&);
template std::unique_ptr<SteeringLaw<kDynamic>> MakeSteeringLaw<kDynamic>(const LawOptions&);
template VecN<4> PseudoInverseRates<4>(const Mat3N<4>&, const Vec3&);
template VecN<kDynamic> PseudoInverseRates<kDynamic>(const Mat3N<kDynamic>&, const Vec3&);
template bool ApplyRateLimit<4>(double, VecN<4>*);
template bool ApplyRateLimit<kDynamic>(double, VecN<kDynamic>*);

}  // namespace cmglab
