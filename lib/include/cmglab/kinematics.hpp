// Cluster kinematics: H(γ), F(γ) and A = F Fᵀ (paper eqs. 1–3), fixed-size for N = 4.
//
//   cmglab::ArrayModel<4> model(cmglab::MakePyramid(4, beta));
//   cmglab::Kinematics<4> k;
//   cmglab::ComputeKinematics(model, gamma, &k);   // k.H, k.F, k.A, no allocation
#pragma once

#include <stdexcept>
#include <string>

#include "cmglab/array.hpp"
#include "cmglab/sincos4.hpp"
#include "cmglab/types.hpp"

namespace cmglab {

// The array's axes in fixed-size storage when N is known at compile time.
template <int N>
struct ArrayModel {
  // The size is checked before the axes are copied (a 3×n matrix copied into 3×N storage reads
  // or writes past one of them; found by the sanitizer pass).
  explicit ArrayModel(const Array& a) : name(Checked(a).name()), g(a.g()), h0(a.h0()), f0(a.f0()) {}
  int size() const { return static_cast<int>(g.cols()); }
  std::string name;
  Mat3N<N> g, h0, f0;

 private:
  static const Array& Checked(const Array& a) {
    if (N != kDynamic && a.size() != N) {
      throw std::invalid_argument("array '" + a.name() + "' has " + std::to_string(a.size()) +
                                  " CMGs, expected " + std::to_string(N));
    }
    return a;
  }
};

template <int N>
struct Kinematics {
  Mat3N<N> H, F;  // columns h_i(γ), f_i(γ)
  Mat3 A;         // F Fᵀ
};

// h_i = c h0_i + s f0_i, f_i = c f0_i − s h0_i (eq. 3). Resizes k for dynamic N.
template <int N>
void ComputeKinematics(const ArrayModel<N>& m, const VecN<N>& gamma, Kinematics<N>* k) {
  const int n = m.size();
  if (gamma.size() != n) {
    throw std::invalid_argument("expected " + std::to_string(n) + " gimbal angles, got " +
                                std::to_string(gamma.size()));
  }
  if constexpr (N == 4) {
    // One dispatched pass: SinCos4, eq. (3) and A, the same bits as the loop below (sincos4.hpp).
    Kinematics4(gamma.data(), m.h0.data(), m.f0.data(), k->H.data(), k->F.data(), k->A.data());
    return;
  }
  k->H.resize(3, n);
  k->F.resize(3, n);
  // sin/cos four gimbals at a time (sincos4.hpp; ≤ 2 ulp, the same bits on every CPU).
  for (int i0 = 0; i0 < n; i0 += 4) {
    double x[4] = {0, 0, 0, 0}, sn[4], cs[4];
    const int count = n - i0 < 4 ? n - i0 : 4;
    for (int j = 0; j < count; ++j) x[j] = gamma[i0 + j];
    SinCos4(x, sn, cs);
    for (int j = 0; j < count; ++j) {
      const int i = i0 + j;
      const double s = sn[j], c = cs[j];
      k->H.col(i) = c * m.h0.col(i) + s * m.f0.col(i);
      k->F.col(i) = c * m.f0.col(i) - s * m.h0.col(i);
    }
  }
  k->A.noalias() = k->F * k->F.transpose();
}

// Total rotor-momentum direction sum Σ h_i (momentum in units of I_wh Ω).
template <int N>
Vec3 TotalMomentum(const Kinematics<N>& k) {
  return k.H.rowwise().sum();
}

}  // namespace cmglab
