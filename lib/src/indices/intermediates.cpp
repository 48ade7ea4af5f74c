// Intermediates shared by the indices: det/adjugate of A and singular-value derivatives.
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include "cmglab/sincos4.hpp"
#include "cmglab/symmetric_eigen3.hpp"
#include "index_internal.hpp"
#include "lanes4.hpp"

namespace cmglab::internal {

namespace {
constexpr double kEps = std::numeric_limits<double>::epsilon();
// Eigenvalues of A closer than this (relative to λ1) form one group
// (docs/derivatives.md#repeated-singular-values).
constexpr double kGroupTolerance = 1e-9;
}  // namespace

template <int N>
void ComputeDeterminantData(IndexWorkspace<N>* ws) {
  const Mat3& A = ws->kin.A;
  Mat3& adj = ws->adj;
  adj(0, 0) = A(1, 1) * A(2, 2) - A(1, 2) * A(1, 2);
  adj(0, 1) = A(0, 2) * A(1, 2) - A(0, 1) * A(2, 2);
  adj(0, 2) = A(0, 1) * A(1, 2) - A(0, 2) * A(1, 1);
  adj(1, 1) = A(0, 0) * A(2, 2) - A(0, 2) * A(0, 2);
  adj(1, 2) = A(0, 1) * A(0, 2) - A(0, 0) * A(1, 2);
  adj(2, 2) = A(0, 0) * A(1, 1) - A(0, 1) * A(0, 1);
  adj(1, 0) = adj(0, 1);
  adj(2, 0) = adj(0, 2);
  adj(2, 1) = adj(1, 2);
  ws->det = A(0, 0) * adj(0, 0) + A(0, 1) * adj(1, 0) + A(0, 2) * adj(2, 0);
  const double a = A.norm();
  ws->det_tol = 16 * kEps * a * a * a;
  ws->det_floored = std::max(ws->det, ws->det_tol);
}

namespace {

// Fᵀ(ÂH) and, with `hessian`, Fᵀ(ÂF) and Hᵀ(ÂH), column-major 4×4.
inline __attribute__((always_inline)) void AdjugateProducts(const double* adj, const double* F,
                                                            const double* H, bool hessian,
                                                            double* FtAdjH, double* FtAdjF,
                                                            double* HtAdjH) {
  using namespace lanes4;
  V4d f[3], h[3], adj_h[3], c[4];
  Rows(F, f);
  Rows(H, h);
  Mat3Times(adj, h, adj_h);
  Product(f, adj_h, c);
  StoreColumns(c, FtAdjH);
  if (!hessian) return;
  V4d adj_f[3];
  Mat3Times(adj, f, adj_f);
  Product(f, adj_f, c);
  StoreColumns(c, FtAdjF);
  Product(h, adj_h, c);
  StoreColumns(c, HtAdjH);
}

// Xᵀ M (column-major 3×4) for the eigenvectors X (3×3) and M = F or H, and with `squared_norms`
// the squared norms of its rows.
inline __attribute__((always_inline)) void TransposeTimes(const double* X, const double* M,
                                                          double* XtM, double* squared_norms) {
  using namespace lanes4;
  V4d m[3], xtm[3];
  Rows(M, m);
  Mat3TransposeTimes(X, m, xtm);
  StoreRows(xtm, XtM);
  if (squared_norms) RowSquaredNorms(xtm, squared_norms);
}

}  // namespace

namespace simd_detail {

void TransposeTimes4Baseline(const double* X, const double* M, double* XtM, double* squared_norms) {
  TransposeTimes(X, M, XtM, squared_norms);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
__attribute__((target("avx2"))) void TransposeTimes4Avx2(const double* X, const double* M,
                                                         double* XtM, double* squared_norms) {
  TransposeTimes(X, M, XtM, squared_norms);
}
#else
void TransposeTimes4Avx2(const double* X, const double* M, double* XtM, double* squared_norms) {
  TransposeTimes(X, M, XtM, squared_norms);
}
#endif

void AdjugateProducts4Baseline(const double* adj, const double* F, const double* H, bool hessian,
                               double* FtAdjH, double* FtAdjF, double* HtAdjH) {
  AdjugateProducts(adj, F, H, hessian, FtAdjH, FtAdjF, HtAdjH);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
__attribute__((target("avx2"))) void AdjugateProducts4Avx2(const double* adj, const double* F,
                                                           const double* H, bool hessian,
                                                           double* FtAdjH, double* FtAdjF,
                                                           double* HtAdjH) {
  AdjugateProducts(adj, F, H, hessian, FtAdjH, FtAdjF, HtAdjH);
}
#else
void AdjugateProducts4Avx2(const double* adj, const double* F, const double* H, bool hessian,
                           double* FtAdjH, double* FtAdjF, double* HtAdjH) {
  AdjugateProducts(adj, F, H, hessian, FtAdjH, FtAdjF, HtAdjH);
}
#endif

}  // namespace simd_detail

namespace {
using AdjugateProducts4Fn = void (*)(const double*, const double*, const double*, bool, double*,
                                     double*, double*);
AdjugateProducts4Fn ChooseAdjugateProducts4() {
  return sincos_detail::HasAvx2() ? &simd_detail::AdjugateProducts4Avx2
                                  : &simd_detail::AdjugateProducts4Baseline;
}
using TransposeTimes4Fn = void (*)(const double*, const double*, double*, double*);
TransposeTimes4Fn ChooseTransposeTimes4() {
  return sincos_detail::HasAvx2() ? &simd_detail::TransposeTimes4Avx2
                                  : &simd_detail::TransposeTimes4Baseline;
}

// ws->XtM = Xᵀ M (and the squared norms of its rows into `squared_norms`, if given): the
// four-lane kernel for N = 4 (the same bits), Eigen otherwise.
template <int N>
inline void TransposeTimesX(IndexWorkspace<N>* ws, const Mat3N<N>& M, Mat3N<N>* XtM,
                            Vec3* squared_norms) {
  if constexpr (N == 4) {
    sincos_detail::Dispatch<TransposeTimes4Fn, &ChooseTransposeTimes4>::Call(
        ws->X.data(), M.data(), XtM->data(), squared_norms ? squared_norms->data() : nullptr);
  } else {
    XtM->noalias() = ws->X.transpose() * M;
    if (squared_norms)
      for (int k = 0; k < 3; ++k) (*squared_norms)[k] = XtM->row(k).squaredNorm();
  }
}
}  // namespace

namespace {

// Eigenvectors of A (closed form, symmetric_eigen3.hpp), then each eigenvalue as the Rayleigh
// quotient λ_k = x_kᵀ F Fᵀ x_k = ‖Fᵀx_k‖², computed from F rather than from the rounded A:
// σ3 then carries an absolute error O(ε‖F‖), as an SVD of F would, instead of O(ε‖A‖/σ3).
// Fills X, XtF and lambda, in descending order.
template <int N>
inline void SortedEigenpairs(IndexWorkspace<N>* ws) {
  SymmetricEigen3 es;
  es.Compute(ws->kin.A);
  ws->X = es.vectors();
  TransposeTimesX(ws, ws->kin.F, &ws->XtF, &ws->lambda);
  // Keep the order descending (Rayleigh quotients may swap within rounding of a repeated pair).
  auto order2 = [&](int i, int j) {
    if (ws->lambda[i] < ws->lambda[j]) {
      std::swap(ws->lambda[i], ws->lambda[j]);
      ws->X.col(i).swap(ws->X.col(j));
      ws->XtF.row(i).swap(ws->XtF.row(j));
    }
  };
  order2(0, 1), order2(1, 2), order2(0, 1);
}

// Groups of (numerically) repeated eigenvalues; group[k] is a label, members are contiguous.
// σ_k is the square root of its group's mean eigenvalue, 0 below the resolution floor.
template <int N>
inline void GroupedSigmas(IndexWorkspace<N>* ws, int group[3]) {
  group[0] = group[1] = group[2] = 0;
  for (int k = 1; k < 3; ++k) {
    group[k] =
        group[k - 1] + ((ws->lambda[k - 1] - ws->lambda[k]) > kGroupTolerance * ws->lambda[0]);
  }
  double mean_lambda[3];
  for (int k = 0; k < 3; ++k) {
    double s = 0;
    int c = 0;
    for (int m = 0; m < 3; ++m)
      if (group[m] == group[k]) s += ws->lambda[m], ++c;
    mean_lambda[k] = s / c;
  }
  const double lam_tol = 16 * kEps * ws->kin.A.norm();
  const double sigma_floor = std::sqrt(lam_tol);
  for (int k = 0; k < 3; ++k) {
    ws->sigma[k] = mean_lambda[k] > lam_tol ? std::sqrt(mean_lambda[k]) : 0.0;
    ws->sigma_floored[k] = std::max(ws->sigma[k], sigma_floor);
  }
  ws->sigma_singular = ws->sigma[2] == 0.0;
}

// Exact Hessian of eigenvalue m (a member of σ_k's group), added to d2sigma[k]:
// λ_m,ij = x_mᵀ A,ij x_m + 2 Σ_{l∉C} (x_lᵀA,i x_m)(x_lᵀA,j x_m)/(λ_m − λ_l),
// A,ii = 2(h_i h_iᵀ − f_i f_iᵀ), A,ij = 0 (i ≠ j).
template <int N>
inline void AddExactLambdaHessian(IndexWorkspace<N>* ws, const int group[3], int k, int m) {
  MatN<N>& h = ws->d2sigma[k];
  h.diagonal() +=
      2.0 *
      (ws->XtH.row(m).array().square() - ws->XtF.row(m).array().square()).matrix().transpose();
  for (int l = 0; l < 3; ++l) {
    if (group[l] == group[k]) continue;
    ws->coupling =
        -(ws->XtH.row(l).cwiseProduct(ws->XtF.row(m)) + ws->XtF.row(l).cwiseProduct(ws->XtH.row(m)))
             .transpose();
    h.noalias() +=
        (2.0 / (ws->lambda[m] - ws->lambda[l])) * ws->coupling * ws->coupling.transpose();
  }
}

// d2sigma[k] from the group mean of the members' Hessians; dsigma row k must still hold the
// mean λ̄,i (not yet divided by 2σ).
template <int N>
inline void SigmaHessian(IndexWorkspace<N>* ws, const int group[3], int k, int members,
                         HessianMode mode) {
  MatN<N>& h = ws->d2sigma[k];
  const int n = static_cast<int>(ws->kin.F.cols());
  h.resize(n, n);
  h.setZero();
  const double se = ws->sigma_floored[k];
  for (int m = 0; m < 3; ++m) {
    if (group[m] != group[k]) continue;
    if (mode == HessianMode::kExact) {
      AddExactLambdaHessian(ws, group, k, m);
    } else {
      // Paper appendix: (σ_m),ii = −y_im x_mᵀ f_i = −(x_mᵀ f_i)²/σ_m, cross terms zero.
      h.diagonal() -= (ws->XtF.row(m).array().square() / se).matrix().transpose();
    }
  }
  h /= members;
  if (mode == HessianMode::kExact) {
    // σ,ij = λ,ij/(2σ) − λ,i λ,j/(4σ³)
    h /= 2 * se;
    h.noalias() -= (1.0 / (4 * se * se * se)) * ws->dsigma.row(k).transpose() * ws->dsigma.row(k);
  }
}

}  // namespace

template <int N>
void ComputeSigmaData(IndexWorkspace<N>* ws, Order order, HessianMode mode) {
  SortedEigenpairs(ws);
  int group[3];
  GroupedSigmas(ws, group);
  if (order == Order::kValue) return;

  const int n = static_cast<int>(ws->kin.F.cols());
  TransposeTimesX(ws, ws->kin.H, &ws->XtH, nullptr);
  ws->dsigma.resize(3, n);
  ws->dsigma.setZero();
  for (int k : {0, 2}) {
    int members = 0;
    for (int m = 0; m < 3; ++m) {
      if (group[m] != group[k]) continue;
      ++members;
      // λ_m,i = x_mᵀ A,i x_m = −2 (x_mᵀ f_i)(x_mᵀ h_i)
      ws->dsigma.row(k) += -2.0 * ws->XtF.row(m).cwiseProduct(ws->XtH.row(m));
    }
    // dsigma row k holds Σ λ_m,i; make it the mean λ̄,i for now.
    ws->dsigma.row(k) /= members;
    if (order == Order::kHessian) SigmaHessian(ws, group, k, members, mode);
    ws->dsigma.row(k) /= 2 * ws->sigma_floored[k];  // σ,i = λ,i/(2σ)
  }
}

template <int N>
void ComputeAdjugateProducts(IndexWorkspace<N>* ws, Order order) {
  const auto& F = ws->kin.F;
  const auto& H = ws->kin.H;
  if constexpr (N == 4) {
    using Products = sincos_detail::Dispatch<AdjugateProducts4Fn, &ChooseAdjugateProducts4>;
    Products::Call(ws->adj.data(), F.data(), H.data(), order == Order::kHessian, ws->FtAdjH.data(),
                   ws->FtAdjF.data(), ws->HtAdjH.data());
  } else {
    ws->adjH.noalias() = ws->adj * H;
    ws->FtAdjH.noalias() = F.transpose() * ws->adjH;
    if (order != Order::kHessian) return;
    ws->adjF.noalias() = ws->adj * F;
    ws->FtAdjF.noalias() = F.transpose() * ws->adjF;
    ws->HtAdjH.noalias() = H.transpose() * ws->adjH;
  }
}

template void ComputeDeterminantData<4>(IndexWorkspace<4>*);
template void ComputeDeterminantData<kDynamic>(IndexWorkspace<kDynamic>*);
template void ComputeAdjugateProducts<4>(IndexWorkspace<4>*, Order);
template void ComputeAdjugateProducts<kDynamic>(IndexWorkspace<kDynamic>*, Order);
template void ComputeSigmaData<4>(IndexWorkspace<4>*, Order, HessianMode);
template void ComputeSigmaData<kDynamic>(IndexWorkspace<kDynamic>*, Order, HessianMode);

}  // namespace cmglab::internal
