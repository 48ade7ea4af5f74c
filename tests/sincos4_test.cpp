// SinCos4 (lib/include/cmglab/sincos4.hpp): error in ulp against quadruple precision (libquadmath)
// over random arguments, arguments next to multiples of π/2 (where the reduction cancels), the
// special values, and bit-identity of the baseline and AVX2 variants; Kinematics4 (eq. 3 and
// A = F Fᵀ in the same pass) against the Eigen expressions it replaced, to the bit.
#include "cmglab/sincos4.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

// libquadmath (shipped with GCC), declared here because Clang does not see GCC's quadmath.h.
extern "C" {
__float128 sinq(__float128);
__float128 cosq(__float128);
}

namespace {

using cmglab::SinCos4;

__float128 Abs(__float128 x) { return x < 0 ? -x : x; }
using cmglab::sincos_detail::HasAvx2;
using cmglab::sincos_detail::SinCos4Avx2;
using cmglab::sincos_detail::SinCos4Baseline;

// |got − exact| in units of the last place of the exact value rounded to double.
double UlpError(double got, __float128 exact) {
  const double e = static_cast<double>(exact);
  if (e == 0) return got == 0 ? 0 : std::numeric_limits<double>::infinity();
  const double ulp = std::nextafter(std::abs(e), INFINITY) - std::abs(e);
  return static_cast<double>(Abs(static_cast<__float128>(got) - exact)) / ulp;
}

struct WorstError {
  double sin = 0, cos = 0;
  void Add(const double* x, const double* s, const double* c) {
    for (int i = 0; i < 4; ++i) {
      const __float128 xq = x[i];
      sin = std::max(sin, UlpError(s[i], sinq(xq)));
      cos = std::max(cos, UlpError(c[i], cosq(xq)));
    }
  }
};

// SinCos4 on args (four at a time) within 2 ulp of sin and cos; the worst errors are printed for
// the performance notes (docs/performance.md), labelled `what`.
void ExpectWithinTwoUlp(const std::vector<double>& args, const char* what) {
  WorstError worst;
  for (std::size_t k = 0; k + 4 <= args.size(); k += 4) {
    double s[4], c[4];
    SinCos4(&args[k], s, c);
    worst.Add(&args[k], s, c);
  }
  EXPECT_LE(worst.sin, 2.0);
  EXPECT_LE(worst.cos, 2.0);
  std::printf("%s: worst sin %.3f ulp, worst cos %.3f ulp\n", what, worst.sin, worst.cos);
}

TEST(SinCos4, WithinTwoUlpOnRandomArguments) {
  std::mt19937_64 rng(7);
  std::vector<double> args;
  for (double range : {1e-8, 0.8, 4.0, 40.0, 1e3, 1e5}) {
    std::uniform_real_distribution<double> u(-range, range);
    for (int i = 0; i < 20000; ++i) args.push_back(u(rng));
  }
  ExpectWithinTwoUlp(args, "random");  // the worst error is below 1 ulp
}

TEST(SinCos4, WithinTwoUlpNextToMultiplesOfHalfPi) {
  // The nearest doubles to kπ/2 (and the doubles either side) for every third k, |k| ≤ 2¹⁶, where x
  // − kπ/2 cancels and sin or cos is tiny: the relative error there shows whether the reduction is
  // accurate.
  std::vector<double> args;
  // π/2 as the sum of three doubles (error ~1e-37, below quadruple precision's 1e-34).
  const __float128 half_pi =
      static_cast<__float128>(1.5707963267341256) + 6.077100506303966e-11 + 2.0222662487959506e-21;
  for (int k = -65536; k <= 65536; k += 3) {
    double x = static_cast<double>(k * half_pi);
    if (std::abs(x) > cmglab::kSinCos4MaxArgument) continue;
    x = std::nextafter(x, -INFINITY);
    for (int j = 0; j < 3; ++j, x = std::nextafter(x, INFINITY)) args.push_back(x);
  }
  while (args.size() % 4 != 0) args.push_back(0.5);
  ExpectWithinTwoUlp(args, "near k pi/2");
}

TEST(SinCos4, SpecialValuesAndLargeArguments) {
  const double inf = std::numeric_limits<double>::infinity();
  const double x[4] = {0.0, 3e7, inf, std::nan("")};
  double s[4], c[4];
  SinCos4(x, s, c);
  EXPECT_EQ(s[0], 0.0);
  EXPECT_EQ(c[0], 1.0);
  EXPECT_EQ(s[1], std::sin(3e7));  // outside the reduction's range: libm
  EXPECT_EQ(c[1], std::cos(3e7));
  EXPECT_TRUE(std::isnan(s[2]) && std::isnan(c[2]));
  EXPECT_TRUE(std::isnan(s[3]) && std::isnan(c[3]));
}

TEST(SinCos4, VariantsAreBitIdentical) {
  if (!HasAvx2()) GTEST_SKIP() << "no AVX2 on this CPU";
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-100, 100);
  for (int k = 0; k < 100000; ++k) {
    double x[4], s1[4], c1[4], s2[4], c2[4];
    for (double& xi : x) xi = u(rng);
    SinCos4Baseline(x, s1, c1);
    SinCos4Avx2(x, s2, c2);
    ASSERT_EQ(std::memcmp(s1, s2, sizeof s1), 0) << "at draw " << k;
    ASSERT_EQ(std::memcmp(c1, c2, sizeof c1), 0) << "at draw " << k;
  }
}

TEST(SinCos4, SinCosNMatchesSinCos4IncludingTheTail) {
  const double x[7] = {0.1, -0.2, 0.3, 2.5, -3.0, 7.0, 1e-3};
  double s[7], c[7];
  cmglab::SinCosN(x, 7, s, c);
  double s4[4], c4[4];
  SinCos4(x, s4, c4);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(s[i], s4[i]);
    EXPECT_EQ(c[i], c4[i]);
  }
  const double tail[4] = {-3.0, 7.0, 1e-3, 0.0};
  SinCos4(tail, s4, c4);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s[4 + i], s4[i]);
    EXPECT_EQ(c[4 + i], c4[i]);
  }
}

// The general path of ComputeKinematics (kinematics.hpp) for four gimbals: what Kinematics4 must
// reproduce bit for bit.
struct KinematicsReference {
  Eigen::Matrix<double, 3, 4> H, F;
  Eigen::Matrix3d A;
  KinematicsReference(const double* g, const Eigen::Matrix<double, 3, 4>& h0,
                      const Eigen::Matrix<double, 3, 4>& f0) {
    double s[4], c[4];
    SinCos4(g, s, c);
    for (int i = 0; i < 4; ++i) {
      H.col(i) = c[i] * h0.col(i) + s[i] * f0.col(i);
      F.col(i) = c[i] * f0.col(i) - s[i] * h0.col(i);
    }
    A.noalias() = F * F.transpose();
  }
};

using Kinematics4Fn = void (*)(const double*, const double*, const double*, double*, double*,
                               double*);

// Bit-identical H, F, A (NaN compared as NaN) of fn and the reference at random axes and angles,
// with every tenth draw carrying one angle beyond the kernel's range (libm) or a NaN.
void ExpectKinematicsBitIdentical(Kinematics4Fn fn, const char* what) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1), a(-40, 40);
  auto same = [](const double* x, const double* y, int n) {
    for (int i = 0; i < n; ++i)
      if (std::memcmp(&x[i], &y[i], sizeof(double)) != 0 && !(std::isnan(x[i]) && std::isnan(y[i])))
        return false;
    return true;
  };
  for (int k = 0; k < 50000; ++k) {
    Eigen::Matrix<double, 3, 4> h0, f0, H, F;
    Eigen::Matrix3d A;
    for (int i = 0; i < 12; ++i) h0(i) = u(rng), f0(i) = u(rng);
    double g[4];
    for (double& gi : g) gi = a(rng);
    if (k % 10 == 1) g[k % 4] = 1e7 * a(rng);
    if (k % 100 == 3) g[(k / 100) % 4] = std::nan("");
    fn(g, h0.data(), f0.data(), H.data(), F.data(), A.data());
    const KinematicsReference ref(g, h0, f0);
    ASSERT_TRUE(same(H.data(), ref.H.data(), 12)) << what << ": H at draw " << k;
    ASSERT_TRUE(same(F.data(), ref.F.data(), 12)) << what << ": F at draw " << k;
    ASSERT_TRUE(same(A.data(), ref.A.data(), 9)) << what << ": A at draw " << k << "\n"
                                                 << A - ref.A;
  }
}

TEST(Kinematics4, BitIdenticalToTheEigenExpressions) {
  ExpectKinematicsBitIdentical(&cmglab::Kinematics4, "dispatched");
  ExpectKinematicsBitIdentical(&cmglab::sincos_detail::Kinematics4Baseline, "baseline");
  if (HasAvx2()) ExpectKinematicsBitIdentical(&cmglab::sincos_detail::Kinematics4Avx2, "avx2");
}

}  // namespace
