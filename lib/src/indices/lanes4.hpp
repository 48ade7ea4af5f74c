// Four-lane kernels of the indices for N = 4 (not part of the public API): GCC/Clang vector
// extensions, compiled into a baseline x86-64 and an AVX2 variant of each kernel and chosen at run
// time as SinCos4 is (sincos4.hpp: sincos_detail::Dispatch). Neither variant enables FMA and both
// perform the same IEEE operations in the same order, so they give the same bits; each kernel also
// reproduces the order of the Eigen expressions of the general path, to the bit (tested).
// A lane runs over the gimbals: row r of a 3×4 matrix is one vector, and so is a column of a 4×4
// product Lᵀ R.
#pragma once

#include <cstring>

namespace cmglab::internal::lanes4 {

typedef double V4d __attribute__((vector_size(32)));

#define CMGLAB_LANES4_INLINE inline __attribute__((always_inline))
#define CMGLAB_SHUF(a, b, i, j, k, l) __builtin_shufflevector(a, b, i, j, k, l)

// (Vectors are passed by pointer or reference only: no vector-typed arguments or results, so no
// ABI question arises for the baseline variant.)
CMGLAB_LANES4_INLINE void Load(const double* p, V4d* v) { std::memcpy(v, p, sizeof *v); }
CMGLAB_LANES4_INLINE void Store(const V4d& v, double* p) { std::memcpy(p, &v, sizeof v); }
// A column-major 4×4 matrix from its columns (one store each).
CMGLAB_LANES4_INLINE void StoreColumns(const V4d c[4], double* p) {
  for (int j = 0; j < 4; ++j) Store(c[j], p + 4 * j);
}

// The rows of a column-major 3×4 matrix M (flat entry r + 3i is M(r, i)).
CMGLAB_LANES4_INLINE void Rows(const double* m, V4d row[3]) {
  V4d m0, m1, m2;  // (M00 M10 M20 M01), (M11 M21 M02 M12), (M22 M03 M13 M23)
  Load(m, &m0);
  Load(m + 4, &m1);
  Load(m + 8, &m2);
  row[0] = CMGLAB_SHUF(CMGLAB_SHUF(m0, m1, 0, 3, 6, 6), m2, 0, 1, 2, 5);
  row[1] = CMGLAB_SHUF(CMGLAB_SHUF(m0, m1, 1, 4, 7, 7), m2, 0, 1, 2, 6);
  row[2] = CMGLAB_SHUF(CMGLAB_SHUF(m0, m1, 2, 5, 5, 5), m2, 0, 1, 4, 7);
}

// Rows of S M = Σ_k S(r, k) M(k, ·) for a column-major 3×3 S, in the orders of Eigen's 3×3 · 3×4
// product: rows 0 and 1 (p0 + p1) + p2, row 2 p0 + (p1 + p2).
CMGLAB_LANES4_INLINE void Mat3Times(const double* S, const V4d m[3], V4d out[3]) {
  for (int r = 0; r < 3; ++r) {
    const V4d p0 = S[r] * m[0], p1 = S[r + 3] * m[1], p2 = S[r + 6] * m[2];
    out[r] = r < 2 ? (p0 + p1) + p2 : p0 + (p1 + p2);
  }
}

// Rows of Sᵀ M = Σ_k S(k, r) M(k, ·) for a column-major 3×3 S, in the order of Eigen's
// Sᵀ · (3×4) product: (p0 + p1) + p2 for every row.
CMGLAB_LANES4_INLINE void Mat3TransposeTimes(const double* S, const V4d m[3], V4d out[3]) {
  for (int r = 0; r < 3; ++r)
    out[r] = (S[3 * r] * m[0] + S[3 * r + 1] * m[1]) + S[3 * r + 2] * m[2];
}

// A column-major 3×4 matrix from its rows (the inverse of Rows).
CMGLAB_LANES4_INLINE void StoreRows(const V4d row[3], double* m) {
  Store(CMGLAB_SHUF(CMGLAB_SHUF(row[0], row[1], 0, 4, 0, 1), row[2], 0, 1, 4, 3), m);
  Store(CMGLAB_SHUF(CMGLAB_SHUF(row[1], row[2], 1, 5, 2, 6), row[0], 0, 1, 6, 2), m + 4);
  Store(CMGLAB_SHUF(CMGLAB_SHUF(row[2], row[0], 2, 7, 3, 3), row[1], 0, 1, 7, 3), m + 8);
}

// The squared norm of each row, (a0² + a1²) + (a2² + a3²) as Eigen's squaredNorm of a 4-row.
CMGLAB_LANES4_INLINE void RowSquaredNorms(const V4d row[3], double* norms) {
  for (int r = 0; r < 3; ++r) {
    const V4d a = row[r] * row[r];
    const V4d pairs = a + CMGLAB_SHUF(a, a, 1, 0, 3, 2);
    norms[r] = pairs[0] + pairs[2];
  }
}

// Column j of Lᵀ R (4×4) for the rows l of L and r of R (3×4): Σ_k L(k, ·) R(k, j) in the order of
// Eigen's 4×3 · 3×4 product, (q0 + q1) + q2.
template <int j>
CMGLAB_LANES4_INLINE void ProductColumn(const V4d l[3], const V4d r[3], V4d* c) {
  *c = (l[0] * CMGLAB_SHUF(r[0], r[0], j, j, j, j) + l[1] * CMGLAB_SHUF(r[1], r[1], j, j, j, j)) +
       l[2] * CMGLAB_SHUF(r[2], r[2], j, j, j, j);
}

// The four columns of Lᵀ R.
CMGLAB_LANES4_INLINE void Product(const V4d l[3], const V4d r[3], V4d c[4]) {
  ProductColumn<0>(l, r, &c[0]);
  ProductColumn<1>(l, r, &c[1]);
  ProductColumn<2>(l, r, &c[2]);
  ProductColumn<3>(l, r, &c[3]);
}

// t = the transpose of the 4×4 matrix with columns c.
CMGLAB_LANES4_INLINE void Transpose(const V4d c[4], V4d t[4]) {
  const V4d a0 = CMGLAB_SHUF(c[0], c[1], 0, 4, 2, 6), a1 = CMGLAB_SHUF(c[0], c[1], 1, 5, 3, 7);
  const V4d a2 = CMGLAB_SHUF(c[2], c[3], 0, 4, 2, 6), a3 = CMGLAB_SHUF(c[2], c[3], 1, 5, 3, 7);
  t[0] = CMGLAB_SHUF(a0, a2, 0, 1, 4, 5);
  t[1] = CMGLAB_SHUF(a1, a3, 0, 1, 4, 5);
  t[2] = CMGLAB_SHUF(a0, a2, 2, 3, 6, 7);
  t[3] = CMGLAB_SHUF(a1, a3, 2, 3, 6, 7);
}

// The diagonal (c[0][0], c[1][1], c[2][2], c[3][3]) of the 4×4 matrix with columns c.
CMGLAB_LANES4_INLINE void Diagonal(const V4d c[4], V4d* d) {
  *d = CMGLAB_SHUF(CMGLAB_SHUF(c[0], c[1], 0, 5, 2, 3), CMGLAB_SHUF(c[2], c[3], 0, 1, 2, 7), 0, 1,
                   6, 7);
}

// Lane j of b, the other lanes of a.
template <int j>
CMGLAB_LANES4_INLINE void WithLane(const V4d& a, const V4d& b, V4d* out) {
  *out = CMGLAB_SHUF(a, b, j == 0 ? 4 : 0, j == 1 ? 5 : 1, j == 2 ? 6 : 2, j == 3 ? 7 : 3);
}

#undef CMGLAB_SHUF

}  // namespace cmglab::internal::lanes4
