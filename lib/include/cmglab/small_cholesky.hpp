// Root-free Cholesky factorisation A = L D Lᵀ (L unit lower triangular, D diagonal) of a small
// fixed-size symmetric matrix: the 3×3 FFᵀ of the pseudo-inverse and the 4×4 B of eq. (7).
//
// Eigen's LLT routes fixed-size 4×4 solves with several right-hand sides through its general
// blocked triangular solver, which was half of a steering step; this is the textbook column
// algorithm without square roots (their latency was the critical path). Its acceptance rule is
// Eigen's LLT's — every pivot d_j > 0, i.e. A positive definite to working precision — and it
// also rejects non-finite pivots (Eigen's LLT lets a NaN through).
//
//   cmglab::SmallCholesky<4> chol;
//   if (chol.Compute(B)) chol.SolveInPlace(&Y);   // Y := B⁻¹ Y, Y of size 4×m
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace cmglab {

template <int n>
class SmallCholesky {
 public:
  using Matrix = Eigen::Matrix<double, n, n>;
  using Vector = Eigen::Matrix<double, n, 1>;

  // Factorises from the lower triangle of A. Returns false if A is not positive definite.
  bool Compute(const Matrix& A) {
    ok_ = false;
#pragma GCC unroll 8  // fully: the inner bounds become constants (GCC kept the loops otherwise)
    for (int j = 0; j < n; ++j) {
      // w_k = L_jk d_k for k < j, so d_j = A_jj − Σ L_jk w_k and L_ij = (A_ij − Σ L_ik w_k)/d_j.
      double w[n > 0 ? n : 1];
      double d = A(j, j);
      for (int k = 0; k < j; ++k) {
        w[k] = L_(j, k) * d_[k];
        d -= L_(j, k) * w[k];
      }
      if (!(d > 0) || !std::isfinite(d)) return false;
      d_[j] = d;
      inv_d_[j] = 1.0 / d;
      for (int i = j + 1; i < n; ++i) {
        double s = A(i, j);
        for (int k = 0; k < j; ++k) s -= L_(i, k) * w[k];
        L_(i, j) = s * inv_d_[j];
      }
    }
    ok_ = true;
    return true;
  }

  bool ok() const { return ok_; }
  // The pivots d_j (squares of the Cholesky factor's diagonal); min/max bounds the reciprocal
  // condition number from above.
  const Vector& Pivots() const { return d_; }

  // B := A⁻¹ B for B with n rows (L y = b, then D Lᵀ x = y). The columns are independent: the
  // inner loops run across them, so they proceed side by side.
  template <typename Derived>
  void SolveInPlace(Eigen::MatrixBase<Derived>* b) const {
    Eigen::MatrixBase<Derived>& x = *b;
    const Eigen::Index m = x.cols();
#pragma GCC unroll 8
    for (int i = 1; i < n; ++i)
      for (int k = 0; k < i; ++k)
        for (Eigen::Index c = 0; c < m; ++c) x(i, c) -= L_(i, k) * x(k, c);
#pragma GCC unroll 8
    for (int i = n - 1; i >= 0; --i) {
      for (Eigen::Index c = 0; c < m; ++c) x(i, c) *= inv_d_[i];
      for (int k = i + 1; k < n; ++k)
        for (Eigen::Index c = 0; c < m; ++c) x(i, c) -= L_(k, i) * x(k, c);
    }
  }

  // The same solve on B given by its rows: rows[i] is row i, of any type with scalar · and −=
  // (double, or a GCC vector holding several right-hand sides). It performs the operations of
  // SolveInPlace in the same order, so each column's result is the same bits.
  template <typename Row>
  void SolveRowsInPlace(Row* rows) const {
#pragma GCC unroll 8
    for (int i = 1; i < n; ++i)
      for (int k = 0; k < i; ++k) rows[i] -= L_(i, k) * rows[k];
#pragma GCC unroll 8
    for (int i = n - 1; i >= 0; --i) {
      rows[i] *= inv_d_[i];
      for (int k = i + 1; k < n; ++k) rows[i] -= L_(k, i) * rows[k];
    }
  }

  // A⁻¹ b.
  template <typename Derived>
  typename Derived::PlainObject Solve(const Eigen::MatrixBase<Derived>& b) const {
    typename Derived::PlainObject x = b;
    SolveInPlace(&x);
    return x;
  }

 private:
  Matrix L_ = Matrix::Identity();
  Vector d_ = Vector::Zero(), inv_d_ = Vector::Zero();
  bool ok_ = false;
};

}  // namespace cmglab
