// Factories of the built-in laws (one file each), used by the registry in law.cpp.
#pragma once

#include <Eigen/Cholesky>
#include <utility>

#include "cmglab/small_cholesky.hpp"
#include "cmglab/steering/law.hpp"

namespace cmglab::internal {

#define CMGLAB_DECLARE_LAW(fn)                                              \
  template <int N>                                                          \
  std::unique_ptr<SteeringLaw<N>> fn(const LawOptions& options);            \
  extern template std::unique_ptr<SteeringLaw<4>> fn<4>(const LawOptions&); \
  extern template std::unique_ptr<SteeringLaw<kDynamic>> fn<kDynamic>(const LawOptions&);

#define CMGLAB_INSTANTIATE_LAW(fn)                                   \
  template std::unique_ptr<SteeringLaw<4>> fn<4>(const LawOptions&); \
  template std::unique_ptr<SteeringLaw<kDynamic>> fn<kDynamic>(const LawOptions&);

// Whether every entry of m is finite, as m.allFinite(), in one vectorised pass: x·0 is ±0 for a
// finite x and NaN for ±∞ or NaN, and a NaN carries through the sum. allFinite tests entry by
// entry (four instructions each, 64 for a 4×4 B); this is the same answer in a quarter of them.
template <class Derived>
inline bool AllFinite(const Eigen::MatrixBase<Derived>& m) {
  return (m.derived().array() * 0.0).sum() == 0.0;
}

// A built-in law is a rule, Rule::Rates<N>(options, u, t, ws, out): the law proper of
// SteeringLaw::Rates (same contract), with the law's options passed in. RuleLaw makes it a
// SteeringLaw; CMGLAB_DEFINE_LAW(fn, Rule) defines and instantiates the factory fn<N>. Rules
// declare Rates [[gnu::always_inline]], so that the virtual call runs the rule with no extra call
// (the steering hot path: same instructions per step as one class per law).
// A rule reads ws->index.kin and evaluates indices only on ws->index at those kinematics, so the
// determinant data there are current after any index evaluation it made (index_workspace_current_).
template <int N, class Rule>
class RuleLaw final : public SteeringLaw<N> {
 public:
  explicit RuleLaw(LawOptions options) : SteeringLaw<N>(std::move(options)) {
    this->index_workspace_current_ = true;
  }

 protected:
  bool Rates(const Vec3& u, double t, SteerWorkspace<N>* ws, SteerResult<N>* out) const override {
    return Rule::Rates(this->options_, u, t, ws, out);
  }
};

#define CMGLAB_DEFINE_LAW(fn, Rule)                               \
  template <int N>                                                \
  std::unique_ptr<SteeringLaw<N>> fn(const LawOptions& options) { \
    return std::make_unique<RuleLaw<N, Rule>>(options);           \
  }                                                               \
  CMGLAB_INSTANTIATE_LAW(fn)

CMGLAB_DECLARE_LAW(MakePinvLaw)              // pinv.cpp
CMGLAB_DECLARE_LAW(MakeLeeLaw)               // lee.cpp
CMGLAB_DECLARE_LAW(MakeSrLaw)                // sr.cpp (sr)
CMGLAB_DECLARE_LAW(MakeGsrLaw)               // sr.cpp (gsr)
CMGLAB_DECLARE_LAW(MakeSdaLaw)               // sda.cpp
CMGLAB_DECLARE_LAW(MakeLgLaw)                // lg.cpp
CMGLAB_DECLARE_LAW(MakeDseaLaw)              // dsea.cpp
CMGLAB_DECLARE_LAW(MakeWie2005Law)           // wie2005.cpp
CMGLAB_DECLARE_LAW(MakeMpcLaw)               // mpc_law.cpp
std::vector<LawParameter> MpcParameters();   // mpc_law.cpp
std::vector<LawParameter> DseaParameters();  // dsea.cpp

// Solves A x = b for the symmetric 3×3 A; returns false if A is singular to working precision
// (reciprocal condition below 1e-14) or the result is not finite.
bool SolveSymmetric3(const Mat3& A, const Vec3& b, Vec3* x);

// SolveSymmetric3 with its Cholesky fast path inlined (the same operations, so the same bits and
// the same answer): a rejected factorisation goes to SolveSymmetric3, whose Cholesky rejects it
// again and which then tries its LDLᵀ.
inline bool SolveSymmetric3Inline(const Mat3& A, const Vec3& b, Vec3* x) {
  SmallCholesky<3> chol;
  if (chol.Compute(A)) {
    const Vec3& d = chol.Pivots();
    if (d.minCoeff() >= 1e-14 * d.maxCoeff()) {
      *x = b;
      chol.SolveInPlace(x);
      return AllFinite(*x);
    }
  }
  return SolveSymmetric3(A, b, x);
}

// Y = B⁻¹Fᵀ and Bn = B⁻¹n by Cholesky; false (outputs untouched) if B is not positive definite.
// Fixed N: the unrolled SmallCholesky (LDLᵀ); dynamic N: Eigen's LLT.
template <int N>
bool FactorAndSolve(const MatN<N>& B, const Mat3N<N>& F, const VecN<N>& n,
                    Eigen::Matrix<double, N, 3>* Y, VecN<N>* Bn) {
  if constexpr (N != kDynamic) {
    SmallCholesky<N> chol;
    if (!chol.Compute(B)) return false;
    // [Fᵀ n] solved together, one row (f_iᵀ, n_i) per vector: the four right-hand sides side by
    // side in one GCC vector, the same operations per column as SolveInPlace.
    typedef double Row __attribute__((vector_size(32)));
    Row r[N];
    for (int i = 0; i < N; ++i) r[i] = Row{F(0, i), F(1, i), F(2, i), n[i]};
    chol.SolveRowsInPlace(r);
    for (int i = 0; i < N; ++i) {
      for (int c = 0; c < 3; ++c) (*Y)(i, c) = r[i][c];
      (*Bn)[i] = r[i][3];
    }
  } else {
    Eigen::LLT<MatN<N>> llt(B);
    if (llt.info() != Eigen::Success) return false;
    *Y = llt.solve(F.transpose());
    *Bn = llt.solve(n);
  }
  return true;
}

}  // namespace cmglab::internal
