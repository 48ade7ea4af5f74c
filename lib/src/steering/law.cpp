// The steering-law base, the registry of laws and back-ends, and shared helpers.
// Adding a law: one file lib/src/steering/<name>.cpp with its factory, a CMGLAB_DECLARE_LAW
// line in laws_internal.hpp and one row in Registry() below.
#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

#include "cmglab/small_cholesky.hpp"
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
      return x->allFinite();
    }
  }
  Eigen::LDLT<Mat3> ldlt(A);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() >= 1e-14)) return false;
  *x = ldlt.solve(b);
  return x->allFinite();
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
  if (!gamma.allFinite()) throw std::invalid_argument("gimbal angles must be finite");
  ComputeKinematics(model, gamma, &ws->index.kin);
  ComputeOnKinematics(u, t, ws, out);
}

template <int N>
void SteeringLaw<N>::ComputeOnKinematics(const Vec3& u, double t, SteerWorkspace<N>* ws,
                                         SteerResult<N>* out) const {
  if (!u.allFinite()) throw std::invalid_argument("commanded torque must be finite");
  if (!std::isfinite(t)) throw std::invalid_argument("time must be finite");
  if (!ws->index.kin.F.allFinite()) throw std::invalid_argument("gimbal angles must be finite");
  out->diagnostics = SteerDiagnostics{};
  IndexResult<N>& ir = ws->index_result;
  const bool have_index = Rates(u, t, ws, out);
  if (!out->rates.allFinite()) {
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
  if (!have_index) {
    EvaluateIndexOnKinematics<N>(options_.index, {options_.hessian, 0.0}, Order::kValue, &ws->index,
                                 &ir);
    out->index_value = ir.value;
  }
  ComputeConditioning<N>(&ws->index, &ir);
  out->condition_number = ir.condition_number;
  out->diagnostics.singular = ir.singular_values[2] == 0.0;
}

namespace {

struct LawEntry {
  const char* name;
  std::unique_ptr<SteeringLaw<4>> (*make4)(const LawOptions&);
  std::unique_ptr<SteeringLaw<kDynamic>> (*make_dynamic)(const LawOptions&);
};

const std::vector<LawEntry>& Registry() {
  using namespace internal;
  static const std::vector<LawEntry> r = {
      {"pinv", &MakePinvLaw<4>, &MakePinvLaw<kDynamic>},
      {"lee", &MakeLeeLaw<4>, &MakeLeeLaw<kDynamic>},
      {"sr", &MakeSrLaw<4>, &MakeSrLaw<kDynamic>},
      {"gsr", &MakeGsrLaw<4>, &MakeGsrLaw<kDynamic>},
      {"sda", &MakeSdaLaw<4>, &MakeSdaLaw<kDynamic>},
      {"lg", &MakeLgLaw<4>, &MakeLgLaw<kDynamic>},
  };
  return r;
}

std::mutex& BackendMutex() {
  static std::mutex m;
  return m;
}
std::vector<SteeringBackend>& Backends() {
  static std::vector<SteeringBackend> b;
  return b;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

std::vector<std::string> SteeringLawNames() {
  std::vector<std::string> v;
  for (const auto& e : Registry()) v.push_back(e.name);
  return v;
}

void RegisterSteeringBackend(SteeringBackend backend) {
  std::lock_guard<std::mutex> lock(BackendMutex());
  for (auto& b : Backends()) {
    if (b.name == backend.name) {
      b = std::move(backend);
      return;
    }
  }
  Backends().push_back(std::move(backend));
}

std::vector<std::string> SteeringBackendNames() {
  std::lock_guard<std::mutex> lock(BackendMutex());
  std::vector<std::string> v = {"analytic"};
  for (const auto& b : Backends()) v.push_back(b.name);
  return v;
}

template <int N>
std::unique_ptr<SteeringLaw<N>> MakeSteeringLaw(const LawOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("law '" + options.law + "': " + error);
  if (options.backend != "analytic") {
    if (options.law != "lee") {
      throw std::invalid_argument("back-end '" + options.backend +
                                  "' solves eq. (8) for law 'lee' only, not '" + options.law + "'");
    }
    std::lock_guard<std::mutex> lock(BackendMutex());
    for (const auto& b : Backends()) {
      if (b.name != options.backend) continue;
      if constexpr (N == 4)
        return b.make4(options);
      else
        return b.make_dynamic(options);
    }
    std::vector<std::string> names = {"analytic"};
    for (const auto& b : Backends()) names.push_back(b.name);
    throw std::invalid_argument("back-end '" + options.backend +
                                "' is not compiled in (available: " + Join(names) + ")");
  }
  for (const auto& e : Registry()) {
    if (options.law == e.name) {
      if constexpr (N == 4)
        return e.make4(options);
      else
        return e.make_dynamic(options);
    }
  }
  throw std::invalid_argument("unknown steering law '" + options.law +
                              "' (known: " + Join(SteeringLawNames()) + ")");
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
