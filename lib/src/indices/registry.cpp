// The index registry: names, aliases and families of V1–V7, and the evaluation entry points.
// Adding an index: one file lib/src/indices/vK_name.cpp defining its Eval function, a
// CMGLAB_DECLARE_INDEX line in index_internal.hpp, an IndexId, and one row in each table below.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "index_internal.hpp"

namespace cmglab {

namespace {

template <int N>
struct Entry {
  IndexInfo info;
  internal::IndexEvalFn<N> eval;
};

template <int N>
const std::vector<Entry<N>>& Table() {
  using F = IndexFamily;
  static const std::vector<Entry<N>> table = {
      {{IndexId::kV1, "V1", "condition", "sigma1/sigma3 (condition number)", F::kSingularValue,
        true, true},
       &internal::EvalConditionNumber<N>},
      {{IndexId::kV2, "V2", "logsigma", "-ln sigma3", F::kSingularValue, true, true},
       &internal::EvalLogSigmaMin<N>},
      {{IndexId::kV3, "V3", "logdet", "-1/2 ln det(F F^T)", F::kDeterminant, true, false},
       &internal::EvalLogDet<N>},
      {{IndexId::kV4, "V4", "sigmamin", "-sigma3", F::kSingularValue, false, true},
       &internal::EvalSigmaMin<N>},
      {{IndexId::kV5, "V5", "det", "-1/2 det(F F^T)", F::kDeterminant, false, false},
       &internal::EvalDet<N>},
      {{IndexId::kV6, "V6", "sigmagap", "1/2 (sigma1 - sigma3)^2", F::kSingularValue, false, true},
       &internal::EvalSigmaGap<N>},
      {{IndexId::kV7, "V7", "gram", "1/2 sum_ij (f_i^T f_j)^2", F::kGram, false, false},
       &internal::EvalGram<N>},
  };
  return table;
}

std::string Lower(std::string_view s) {
  std::string r(s);
  std::transform(r.begin(), r.end(), r.begin(), [](unsigned char c) { return std::tolower(c); });
  return r;
}

}  // namespace

const std::vector<IndexInfo>& AllIndices() {
  static const std::vector<IndexInfo> infos = [] {
    std::vector<IndexInfo> v;
    for (const auto& e : Table<4>()) v.push_back(e.info);
    return v;
  }();
  return infos;
}

const IndexInfo& GetIndexInfo(IndexId id) { return AllIndices()[static_cast<int>(id)]; }

std::string ToString(IndexId id) { return GetIndexInfo(id).name; }
std::string ToString(HessianMode m) { return m == HessianMode::kExact ? "exact" : "paper"; }

IndexId IndexIdFromString(std::string_view s) {
  const std::string l = Lower(s);
  for (const auto& info : AllIndices()) {
    if (l == Lower(info.name) || l == info.alias) return info.id;
  }
  throw std::invalid_argument("unknown index '" + std::string(s) +
                              "' (known: V1..V7 or condition, logsigma, logdet, sigmamin, det, "
                              "sigmagap, gram)");
}

HessianMode HessianModeFromString(std::string_view s) {
  const std::string l = Lower(s);
  if (l == "exact") return HessianMode::kExact;
  if (l == "paper") return HessianMode::kPaper;
  throw std::invalid_argument("unknown Hessian mode '" + std::string(s) +
                              "' (known: exact, paper)");
}

template <int N>
void ComputeConditioning(IndexWorkspace<N>* ws, IndexResult<N>* out) {
  // Eigenvalues only, closed form for the 3×3 A (fast enough for a per-step diagnostic; its
  // absolute error is O(ε‖A‖) like the iterative solver's). σ3 is 0 below the same resolution
  // floor as the indices use.
  internal::ComputeDeterminantData(ws);
  Eigen::SelfAdjointEigenSolver<Mat3> es;
  es.computeDirect(ws->kin.A, Eigen::EigenvaluesOnly);
  const double lam_tol = 16 * std::numeric_limits<double>::epsilon() * ws->kin.A.norm();
  for (int k = 0; k < 3; ++k) {
    const double l = es.eigenvalues()[2 - k];
    out->singular_values[k] = l > lam_tol ? std::sqrt(l) : 0.0;
  }
  out->det = ws->det;
  const Vec3& s = out->singular_values;
  out->condition_number = s[2] > 0 ? s[0] / s[2] : std::numeric_limits<double>::infinity();
}

template <int N>
void EvaluateIndexOnKinematics(IndexId id, const IndexOptions& options, Order order,
                               IndexWorkspace<N>* ws, IndexResult<N>* out) {
  const Entry<N>& e = Table<N>()[static_cast<int>(id)];
  internal::ComputeDeterminantData(ws);
  out->det = ws->det;
  out->singular = ws->det <= ws->det_tol;
  if (e.info.family == IndexFamily::kSingularValue) {
    internal::ComputeSigmaData(ws, order, options.hessian);
    out->singular_values = ws->sigma;
    out->singular = ws->sigma_singular;
    out->condition_number =
        ws->sigma[2] > 0 ? ws->sigma[0] / ws->sigma[2] : std::numeric_limits<double>::infinity();
  }
  e.eval(*ws, order, options, out);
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
  template void ComputeConditioning<N>(IndexWorkspace<N>*, IndexResult<N>*);         \
  template void EvaluateIndexOnKinematics<N>(IndexId, const IndexOptions&, Order,    \
                                             IndexWorkspace<N>*, IndexResult<N>*);   \
  template void EvaluateIndex<N>(IndexId, const IndexOptions&, const ArrayModel<N>&, \
                                 const VecN<N>&, Order, IndexWorkspace<N>*, IndexResult<N>*);
CMGLAB_INSTANTIATE(4)
CMGLAB_INSTANTIATE(kDynamic)
#undef CMGLAB_INSTANTIATE

}  // namespace cmglab
