// The index registry: names, aliases, families and evaluation functions of every index, the
// built-in V1–V7 and those added at run time by RegisterIndex; and the evaluation entry points.
//
// Adding a built-in index: one file lib/src/indices/vK_name.cpp defining
// `template <int N> void EvalName(IndexWorkspace<N>&, Order, const IndexOptions&,
// IndexResult<N>*)` with CMGLAB_INSTANTIATE_INDEX(EvalName), and one row in
// CMGLAB_BUILTIN_INDICES below. Nothing else lists the indices: case names, CLI help, error
// messages, tests, benchmarks and the evaluation read this registry.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <deque>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

#include "cmglab/symmetric_eigen3.hpp"
#include "cmglab/util.hpp"
#include "index_internal.hpp"

namespace cmglab {

namespace internal {
// One row per built-in index, in IndexId order (the first seven are kV1..kV7):
//   X(function, name, alias, description, family, → +∞ at singularity, paper mode differs)
#define CMGLAB_BUILTIN_INDICES(X)                                                               \
  X(EvalConditionNumber, "V1", "condition", "sigma1/sigma3 (condition number)", kSingularValue, \
    true, true)                                                                                 \
  X(EvalLogSigmaMin, "V2", "logsigma", "-ln sigma3", kSingularValue, true, true)                \
  X(EvalLogDet, "V3", "logdet", "-1/2 ln det(F F^T)", kDeterminant, true, false)                \
  X(EvalSigmaMin, "V4", "sigmamin", "-sigma3", kSingularValue, false, true)                     \
  X(EvalDet, "V5", "det", "-1/2 det(F F^T)", kDeterminant, false, false)                        \
  X(EvalSigmaGap, "V6", "sigmagap", "1/2 (sigma1 - sigma3)^2", kSingularValue, false, true)     \
  X(EvalGram, "V7", "gram", "1/2 sum_ij (f_i^T f_j)^2", kGram, false, false)

#define CMGLAB_DECLARE_INDEX_ROW(fn, ...) CMGLAB_DECLARE_INDEX(fn)
CMGLAB_BUILTIN_INDICES(CMGLAB_DECLARE_INDEX_ROW)
#undef CMGLAB_DECLARE_INDEX_ROW
}  // namespace internal

namespace {

// Owns the strings the IndexInfo pointers refer to (a deque never moves its elements).
struct Slot {
  IndexDefinition def;
};

struct Registry {
  std::mutex mutex;  // serialises registrations
  std::deque<Slot> slots;
  std::vector<IndexInfo> infos;
  std::vector<IndexEvalFn<4>> eval4;
  std::vector<IndexEvalFn<kDynamic>> eval_dynamic;
};

bool IsToken(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(),
                                   [](unsigned char c) { return std::isalnum(c) || c == '_'; });
}

std::string KnownNames(const Registry& r) {
  std::string s;
  for (const IndexInfo& i : r.infos) {
    s += (s.empty() ? "" : ", ") + std::string(i.name);
    if (*i.alias) s += std::string(" (") + i.alias + ")";
  }
  return s;
}

IndexId Append(Registry& r, const IndexDefinition& d) {
  auto fail = [&](const std::string& m) {
    throw std::invalid_argument("RegisterIndex('" + d.name + "'): " + m);
  };
  if (!IsToken(d.name)) fail("the name must be letters, digits or '_'");
  if (!d.alias.empty() && !IsToken(d.alias)) fail("the alias must be letters, digits or '_'");
  if (!d.eval4 || !d.eval_dynamic) fail("both evaluation functions are required");
  for (const IndexInfo& i : r.infos) {
    for (const std::string& s : {d.name, d.alias}) {
      if (!s.empty() && (Lower(s) == Lower(i.name) || Lower(s) == Lower(i.alias)))
        fail("'" + s + "' is already index " + i.name);
    }
  }
  r.slots.push_back({d});
  const IndexDefinition& own = r.slots.back().def;
  const IndexId id = static_cast<IndexId>(r.infos.size());
  r.infos.push_back({id, own.name.c_str(), own.alias.c_str(), own.description.c_str(), own.family,
                     own.infinite, own.modes_differ});
  r.eval4.push_back(own.eval4);
  r.eval_dynamic.push_back(own.eval_dynamic);
  return id;
}

Registry& TheRegistry() {
  // Never destroyed: static objects of other translation units may register or evaluate late.
  static Registry* const r = [] {
    auto* reg = new Registry;
#define CMGLAB_BUILTIN_ROW(fn, name, alias, description, family, infinite, differ)                 \
  Append(*reg, {name, alias, description, IndexFamily::family, infinite, differ, &internal::fn<4>, \
                &internal::fn<kDynamic>});
    CMGLAB_BUILTIN_INDICES(CMGLAB_BUILTIN_ROW)
#undef CMGLAB_BUILTIN_ROW
    return reg;
  }();
  return *r;
}

size_t Checked(IndexId id) {
  const size_t k = static_cast<size_t>(id);
  if (static_cast<int>(id) < 0 || k >= TheRegistry().infos.size())
    throw std::invalid_argument("unknown index id " + std::to_string(static_cast<int>(id)));
  return k;
}

}  // namespace

IndexId RegisterIndex(const IndexDefinition& definition) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return Append(r, definition);
}

const std::vector<IndexInfo>& AllIndices() { return TheRegistry().infos; }

const IndexInfo& GetIndexInfo(IndexId id) { return TheRegistry().infos[Checked(id)]; }

std::vector<std::string> IndexNames() {
  std::vector<std::string> v;
  for (const IndexInfo& i : AllIndices()) v.push_back(i.name);
  return v;
}

std::string ToString(IndexId id) { return GetIndexInfo(id).name; }
std::string ToString(HessianMode m) { return m == HessianMode::kExact ? "exact" : "paper"; }

IndexId IndexIdFromString(std::string_view s) {
  const std::string l = Lower(s);
  for (const auto& info : AllIndices()) {
    if (l == Lower(info.name) || (*info.alias && l == Lower(info.alias))) return info.id;
  }
  throw std::invalid_argument("unknown index '" + std::string(s) +
                              "' (known: " + KnownNames(TheRegistry()) + ")");
}

HessianMode HessianModeFromString(std::string_view s) {
  const std::string l = Lower(s);
  if (l == "exact") return HessianMode::kExact;
  if (l == "paper") return HessianMode::kPaper;
  throw std::invalid_argument("unknown Hessian mode '" + std::string(s) +
                              "' (known: exact, paper)");
}

template <int N>
void ComputeConditioning(IndexWorkspace<N>* ws, IndexResult<N>* out, bool determinant_current) {
  // Eigenvalues only, in closed form without libm for the 3×3 A (a per-step diagnostic; the
  // absolute error of a simple eigenvalue is O(ε‖A‖) like the iterative solver's,
  // symmetric_eigen3.hpp). σ3 is 0 below the same resolution floor as the indices use.
  if (!determinant_current) internal::ComputeDeterminantData(ws);
  const Vec3 lambda = SymmetricEigenvalues3(ws->kin.A);
  const double lam_tol = 16 * std::numeric_limits<double>::epsilon() * ws->kin.A.norm();
  for (int k = 0; k < 3; ++k) {
    const double l = lambda[k];
    out->singular_values[k] = l > lam_tol ? std::sqrt(l) : 0.0;
  }
  out->det = ws->det;
  const Vec3& s = out->singular_values;
  out->condition_number = s[2] > 0 ? s[0] / s[2] : std::numeric_limits<double>::infinity();
}

template <int N>
void EvaluateIndexOnKinematics(IndexId id, const IndexOptions& options, Order order,
                               IndexWorkspace<N>* ws, IndexResult<N>* out) {
  const Registry& reg = TheRegistry();
  const size_t k = Checked(id);
  internal::ComputeDeterminantData(ws);
  out->det = ws->det;
  out->singular = ws->det <= ws->det_tol;
  if (reg.infos[k].family == IndexFamily::kSingularValue) {
    internal::ComputeSigmaData(ws, order, options.hessian);
    out->singular_values = ws->sigma;
    out->singular = ws->sigma_singular;
    out->condition_number =
        ws->sigma[2] > 0 ? ws->sigma[0] / ws->sigma[2] : std::numeric_limits<double>::infinity();
  }
  if constexpr (N == 4) {
    reg.eval4[k](*ws, order, options, out);
  } else {
    reg.eval_dynamic[k](*ws, order, options, out);
  }
}

template <int N>
void EvaluateIndex(IndexId id, const IndexOptions& options, const ArrayModel<N>& model,
                   const VecN<N>& gamma, Order order, IndexWorkspace<N>* ws, IndexResult<N>* out) {
  for (int i = 0; i < gamma.size(); ++i) {
    if (!std::isfinite(gamma[i])) {
      throw std::invalid_argument("gimbal angle " + std::to_string(i + 1) + " is not finite");
    }
  }
  ComputeKinematics(model, gamma, &ws->kin);
  EvaluateIndexOnKinematics(id, options, order, ws, out);
}

#define CMGLAB_INSTANTIATE(N)                                                        \
  template void ComputeConditioning<N>(IndexWorkspace<N>*, IndexResult<N>*, bool);   \
  template void EvaluateIndexOnKinematics<N>(IndexId, const IndexOptions&, Order,    \
                                             IndexWorkspace<N>*, IndexResult<N>*);   \
  template void EvaluateIndex<N>(IndexId, const IndexOptions&, const ArrayModel<N>&, \
                                 const VecN<N>&, Order, IndexWorkspace<N>*, IndexResult<N>*);
CMGLAB_INSTANTIATE(4)
CMGLAB_INSTANTIATE(kDynamic)
#undef CMGLAB_INSTANTIATE

}  // namespace cmglab
