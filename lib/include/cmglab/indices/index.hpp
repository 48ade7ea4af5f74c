// Singularity indices V1–V7: value, gradient and Hessian with respect to γ, in closed form.
//
//   V1 = σ1/σ3 (eq. 10)        V2 = −ln σ3 (eq. 15)       V3 = −½ ln det A (eq. 18)
//   V4 = −σ3 (eq. 13)          V5 = −½ det A (eq. 23)
//   V6 = ½(σ1 − σ3)² (eq. 10)  V7 = ½ Σ_ij (f_iᵀ f_j)² = ½ tr A² (eq. 10)
// with A = F Fᵀ, σ1 ≥ σ2 ≥ σ3 the singular values of F. All are minimised by the steering laws.
//
// Two Hessian modes (the gradient is the same in both):
//   kExact — the true second derivatives (singular vectors turning with γ,
//            docs/derivatives.md#eigen-perturbation-route).
//   kPaper — the paper's appendix approximation (σ_k),ii = −y_ik x_kᵀ f_i, (σ_k),ij = 0 for i≠j,
//            put through the chain rule correctly. For V3, V5, V7 kPaper equals kExact.
// Repeated singular values (eigenvalues of A within 1e-9·λ1) form a group; each member gets the
// derivatives of the group mean, which do not depend on the SVD basis
// (docs/derivatives.md#repeated-singular-values).
//
// At and near singularity nothing is NaN:
//   - σ3 is reported 0 when λ3 ≤ 16ε‖A‖_F and det A is treated as 0 when det ≤ 16ε‖A‖_F³ (below
//     what floating point resolves); then V1, V2, V3 are +∞ and `singular` is set;
//   - derivatives of the infinite indices are then evaluated at that resolution floor (finite,
//   huge);
//   - with a limiter threshold Th > 0 (eq. 22) the gradient is scaled by ε and the Hessian by ε²,
//     ε = min(1, J/Th), J = σ3 (σ-based) or det A (determinant-based); for V3 this is done in the
//     adjugate form of eq. (21, corrected), exact and finite at det A = 0.
//
//   cmglab::IndexWorkspace<4> ws;  cmglab::IndexResult<4> r;
//   cmglab::EvaluateIndex(cmglab::IndexId::kV3, {}, model, gamma, cmglab::Order::kHessian,
//                         &ws, &r);
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "cmglab/kinematics.hpp"

namespace cmglab {

// The built-in indices. An index registered at run time (RegisterIndex) gets the next free value
// (IndexId is an open handle: only the registry enumerates the indices — AllIndices()).
enum class IndexId : int { kV1, kV2, kV3, kV4, kV5, kV6, kV7 };
enum class HessianMode { kExact, kPaper };
// What to compute: the value; value and gradient; value, gradient and Hessian.
enum class Order { kValue = 0, kGradient = 1, kHessian = 2 };
// What the index is built from; decides J of the limiter and which intermediates are needed.
enum class IndexFamily { kSingularValue, kDeterminant, kGram };

std::string ToString(IndexId id);     // "V1" ...
std::string ToString(HessianMode m);  // "exact" | "paper"
// Accept a registered name ("V1".."V7", …) in either case, or its alias (e.g. "condition",
// "logdet"). Throw std::invalid_argument naming the unknown string and listing the known names.
IndexId IndexIdFromString(std::string_view s);
HessianMode HessianModeFromString(std::string_view s);

struct IndexOptions {
  HessianMode hessian = HessianMode::kExact;
  // Eq. (22) limiter threshold Th; 0 disables the limiter (the paper uses 0.1 in Fig. 4).
  double limiter_threshold = 0.0;
};

template <int N>
struct IndexResult {
  double value = 0;
  VecN<N> gradient;  // ∂V/∂γ (limited if a threshold is set)
  MatN<N> hessian;   // ∂²V/∂γ∂γ (limited if a threshold is set)
  // σ1 ≥ σ2 ≥ σ3 and σ1/σ3 (+∞ at singularity): filled by the σ-based indices V1, V2, V4, V6;
  // the others do not pay for an eigen-solve — call ComputeConditioning for them.
  Vec3 singular_values = Vec3::Zero();
  double det = 0;  // det A (every index)
  double condition_number = 0;
  double limiter_quantity = 0;  // J of eq. (22)
  double epsilon = 1;           // ε of eq. (22) that was applied (1 without limiter)
  bool singular = false;        // below floating-point resolution of a singularity
};

// Per-evaluation intermediates, sized once; reuse across calls (no allocation for N = 4).
// EvaluateIndexOnKinematics fills the "inputs" before calling an index's evaluation function; the
// "scratch" blocks belong to the built-in index implementations (lib/src/indices/) and hold
// nothing meaningful between calls. An index added with RegisterIndex reads the inputs and may
// use any scratch field. Notation (docs/derivatives.md): A = F Fᵀ, Â = adj A, X = [x_1 x_2 x_3]
// the eigenvectors of A (descending eigenvalues λ_k = σ_k²).
template <int N>
struct IndexWorkspace {
  // ---- Inputs, always filled ----
  Kinematics<N> kin;   // H, F, A at γ
  Mat3 adj;            // Â = adj A (cofactors)
  double det = 0;      // det A
  double det_tol = 0;  // 16ε‖A‖_F³: det A at or below this is a singularity (below resolution)
  double det_floored = 0;  // max(det A, det_tol): a finite divisor for 1/det A
  // ---- Inputs for IndexFamily::kSingularValue only ----
  Vec3 lambda;         // eigenvalues λ_k of A, descending (group means at repeated values)
  Vec3 sigma;          // σ_k = √λ_k, 0 below the resolution floor
  Vec3 sigma_floored;  // max(σ_k, √(16ε‖A‖_F)): finite divisors for 1/σ_k
  bool sigma_singular = false;  // σ3 == 0
  Mat3 X;              // eigenvectors x_k of A (columns; filled when derivatives are asked)
  Mat3N<N> dsigma;     // row k: ∂σ_k/∂γ (rows 0 and 2)
  MatN<N> d2sigma[3];  // ∂²σ_k/∂γ² (k = 0 and 2 with Order::kHessian; σ2 is not needed)
  // ---- Scratch of the singular-value derivatives (intermediates.cpp) ----
  Mat3N<N> XtF, XtH;  // Xᵀ F and Xᵀ H: row k holds x_kᵀ f_i and x_kᵀ h_i
  VecN<N> coupling;  // entry i: −(x_lᵀ h_i x_mᵀ f_i + x_lᵀ f_i x_mᵀ h_i) = x_lᵀ A,i x_m / 2
  // ---- Scratch of the determinant and Gram indices (v3, v5, v7) ----
  Mat3N<N> adjF, adjH;             // Â F and Â H
  MatN<N> FtAdjF, HtAdjH, FtAdjH;  // Fᵀ Â F, Hᵀ Â H, Fᵀ Â H
  Mat3N<N> AF, AH;                 // A F and A H
  MatN<N> FtAF, HtAH, FtAH;        // Fᵀ A F, Hᵀ A H, Fᵀ A H
  MatN<N> FtF, HtH, FtH;           // Fᵀ F, Hᵀ H, Fᵀ H
};

struct IndexInfo {
  IndexId id;
  const char* name;         // "V1"
  const char* alias;        // "condition"
  const char* description;  // "σ1/σ3, condition number"
  IndexFamily family;
  bool infinite;      // → +∞ at singularity
  bool modes_differ;  // kPaper differs from kExact (the index has a paper approximation)
};

// ---- The registry -------------------------------------------------------------------------
// Every list of indices (case names, CLI help, error messages, the derivative tests, benchmarks,
// evaluation rows) comes from here. The built-ins are the rows of lib/src/indices/registry.cpp.

// An index's evaluation: fills out->value (and gradient / Hessian as `order` asks) from the
// inputs of the workspace, sets out->limiter_quantity (J of eq. 22) and applies the limiter of
// `options` (e.g. with LimiterEpsilon/ApplyLimiter of cmglab/indices/limiter.hpp).
template <int N>
using IndexEvalFn = void (*)(IndexWorkspace<N>&, Order, const IndexOptions&, IndexResult<N>*);

struct IndexDefinition {
  std::string name;         // unique, case-insensitively; a case-name token ("lee-<name>")
  std::string alias;        // unique too; may be empty
  std::string description;  // one line, ASCII
  IndexFamily family = IndexFamily::kDeterminant;  // kSingularValue fills the σ inputs first
  bool infinite = false;
  bool modes_differ = false;
  IndexEvalFn<4> eval4 = nullptr;                // the fixed-size (N = 4) instantiation
  IndexEvalFn<kDynamic> eval_dynamic = nullptr;  // the general one
};

// Appends an index and returns its id. Throws std::invalid_argument for an empty, duplicate or
// non-token name (letters, digits, '_' only) or alias, or a null evaluation function. Not safe
// concurrently with evaluation: register at static-initialisation time (a static object's
// constructor, as tests/registry_extension_test.cpp does) or before starting threads.
IndexId RegisterIndex(const IndexDefinition& definition);

// A snapshot of the registry, in id order (built-ins first).
const std::vector<IndexInfo>& AllIndices();
const IndexInfo& GetIndexInfo(IndexId id);  // throws std::invalid_argument for an unknown id
std::vector<std::string> IndexNames();      // "V1", …, in id order

// Evaluate index `id` at γ (radians). Throws std::invalid_argument if gamma has the wrong size
// or a non-finite entry.
template <int N>
void EvaluateIndex(IndexId id, const IndexOptions& options, const ArrayModel<N>& model,
                   const VecN<N>& gamma, Order order, IndexWorkspace<N>* ws, IndexResult<N>* out);

// The same on kinematics already in ws->kin (the steering laws compute F first).
template <int N>
void EvaluateIndexOnKinematics(IndexId id, const IndexOptions& options, Order order,
                               IndexWorkspace<N>* ws, IndexResult<N>* out);

// Singular values and det of the current ws->kin (no derivatives); fills out's σ, det, κ.
// determinant_current: ws->adj, det, det_tol already belong to ws->kin (an index was just
// evaluated on it), so they are not computed again (the same bits either way).
template <int N>
void ComputeConditioning(IndexWorkspace<N>* ws, IndexResult<N>* out,
                         bool determinant_current = false);

}  // namespace cmglab
