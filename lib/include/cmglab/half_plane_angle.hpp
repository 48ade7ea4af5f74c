// The angle δ = atan2(y, x) of a point in the right half-plane (x ≥ 0, so |δ| ≤ π/2), for whole
// Eigen arrays at once, without a libm call.
//
// The singularity classification (lib/src/singularity/classify.cpp) turns every gimbal by such an
// angle; four scalar std::atan2 calls were about a quarter of a 4-CMG classification. Method:
//   1. with ρ = √(x² + y²), tan(δ/2) = y / (ρ + x) (half-angle formula; ρ + x ≥ ρ > 0);
//   2. twice the half-angle step on the tangent, tan(θ/2) = t / (1 + √(1 + t²)), which maps
//      |t| ≤ 1 to |t| ≤ tan(π/8) and then to |t| ≤ tan(π/16) ≈ 0.1989, so δ = 8 atan(t);
//   3. atan t from its Taylor series Σ (−1)ᵏ t²ᵏ⁺¹/(2k + 1) through t²¹; the first omitted term
//      is below 2·10⁻¹⁷ relative for |t| ≤ tan(π/16).
// Every step is IEEE arithmetic (+, ×, ÷, √) in a fixed order, so the result is the same on every
// x86-64 CPU, vectorised or not.
// Accuracy: ≤ 7 ulp of δ. Error analysis, in units u = 2⁻⁵³ of relative error: ρ ≤ 1.25u, ρ + x
// ≤ 1.75u, tan(δ/2) ≤ 2.25u, each half-angle step adds ≤ 1.5u (the error already in t is not
// amplified: d ln t′/d ln t = 1/√(1 + t²) ≤ 1), the series and the last product ≤ 1u: ≤ 6.5u in
// all, which is ≤ 6.5 ulp. Measured worst 5.8 ulp (tests/half_plane_angle_test.cpp, against
// quadruple-precision atan2 over random points and the edges y = 0, x = 0 and tiny |y|); the libm
// atan2 it replaces is within 1 ulp, and its callers need angles to about 10⁻¹⁴ rad.
//
//   Eigen::Array4d x = ..., y = ...;        // x ≥ 0
//   Eigen::Array4d d = cmglab::HalfPlaneAngle(x, y);   // d ≈ atan2(y, x)
#pragma once

#include <Eigen/Core>

namespace cmglab {

// δ = atan2(y, x) elementwise for x ≥ 0, given ρ = √(x² + y²) (which callers often have);
// δ = 0 where ρ = 0. x, y and rho are Eigen arrays of one shape; x < 0 or non-finite inputs are
// outside the contract.
template <class Derived>
typename Derived::PlainObject HalfPlaneAngle(const Eigen::ArrayBase<Derived>& x,
                                             const Eigen::ArrayBase<Derived>& y,
                                             const Eigen::ArrayBase<Derived>& rho) {
  using Plain = typename Derived::PlainObject;
  // ρ + x = 0 only at the origin, where y = 0 too: divide by 1 there to return 0.
  const Plain denom = rho + x;
  Plain t = y / (denom == 0).select(Plain::Ones(x.rows(), x.cols()), denom);  // tan(δ/2)
  t = t / (1.0 + (1.0 + t.square()).sqrt());                                  // tan(δ/4)
  t = t / (1.0 + (1.0 + t.square()).sqrt());                                  // tan(δ/8)
  const Plain z = t.square();
  // Horner in z = t² of Σ_{k=0}^{10} (−1)ᵏ zᵏ/(2k + 1).
  Plain p = Plain::Constant(x.rows(), x.cols(), 1.0 / 21.0);
  p = -1.0 / 19.0 + z * p;
  p = 1.0 / 17.0 + z * p;
  p = -1.0 / 15.0 + z * p;
  p = 1.0 / 13.0 + z * p;
  p = -1.0 / 11.0 + z * p;
  p = 1.0 / 9.0 + z * p;
  p = -1.0 / 7.0 + z * p;
  p = 1.0 / 5.0 + z * p;
  p = -1.0 / 3.0 + z * p;
  p = 1.0 + z * p;
  return 8.0 * (t * p);
}

// The same, computing ρ.
template <class Derived>
typename Derived::PlainObject HalfPlaneAngle(const Eigen::ArrayBase<Derived>& x,
                                             const Eigen::ArrayBase<Derived>& y) {
  const typename Derived::PlainObject rho = (x.square() + y.square()).sqrt();
  return HalfPlaneAngle(x, y, rho);
}

}  // namespace cmglab
