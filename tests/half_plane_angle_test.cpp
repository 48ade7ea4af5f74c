// HalfPlaneAngle (lib/include/cmglab/half_plane_angle.hpp): error in ulp against quadruple
// precision atan2 (libquadmath) over random points of the right half-plane at many scales, and the
// edges: the positive x axis, the y axis, tiny and subnormal |y|, points next to the y axis.
#include "cmglab/half_plane_angle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

// libquadmath (shipped with GCC), declared here because Clang does not see GCC's quadmath.h.
extern "C" {
__float128 atan2q(__float128, __float128);
}

namespace {

using cmglab::HalfPlaneAngle;

__float128 AbsQ(__float128 x) { return x < 0 ? -x : x; }

// |got − exact| in units of the last place of the exact value rounded to double.
double AngleUlpError(double got, __float128 exact) {
  const double e = static_cast<double>(exact);
  if (e == 0) return got == 0 ? 0 : std::numeric_limits<double>::infinity();
  const double ulp = std::nextafter(std::abs(e), INFINITY) - std::abs(e);
  return static_cast<double>(AbsQ(static_cast<__float128>(got) - exact)) / ulp;
}

// The bound, 7 ulp, is the header's error analysis (≤ 6.5 ulp) rounded up.
// Worst ulp error of HalfPlaneAngle over the points (x[k], y[k]), taken four at a time through
// Eigen::Array4d as the classification does.
double WorstUlp(const std::vector<double>& x, const std::vector<double>& y) {
  double worst = 0;
  for (std::size_t k = 0; k + 4 <= x.size(); k += 4) {
    const Eigen::Array4d xs(x[k], x[k + 1], x[k + 2], x[k + 3]);
    const Eigen::Array4d ys(y[k], y[k + 1], y[k + 2], y[k + 3]);
    const Eigen::Array4d d = HalfPlaneAngle(xs, ys);
    for (int i = 0; i < 4; ++i) {
      const double err = AngleUlpError(d[i], atan2q(static_cast<__float128>(ys[i]), xs[i]));
      EXPECT_LE(err, 7.0) << "x = " << xs[i] << ", y = " << ys[i] << ", got " << d[i];
      worst = std::max(worst, err);
    }
  }
  return worst;
}

TEST(HalfPlaneAngle, WithinSevenUlpOnRandomPoints) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-M_PI / 2, M_PI / 2), scale(-30.0, 30.0);
  std::vector<double> x, y;
  for (int k = 0; k < 400000; ++k) {
    const double r = std::pow(2.0, scale(rng)), a = angle(rng);
    x.push_back(std::max(0.0, r * std::cos(a)));
    y.push_back(r * std::sin(a));
  }
  const double worst = WorstUlp(x, y);
  std::printf("worst error over %zu random points: %.2f ulp\n", x.size(), worst);
  EXPECT_GT(worst, 0.0);  // the comparison is live: the series and the reductions round
}

TEST(HalfPlaneAngle, EdgesOfTheHalfPlane) {
  const double tiny = std::numeric_limits<double>::denorm_min();
  std::vector<double> x = {1, 0, 0, 1, 1, 1, 1e-300, 1, 2, 1e-20, 1, 3};
  std::vector<double> y = {0, 1, -1, tiny, -tiny, 1e-300, 1, 1e-8, -2, -1, 1e-20, 4};
  // Points next to the y axis and next to the diagonal, where the half-angle steps start at |t|
  // = 1.
  for (int k = 1; k <= 60; ++k) {
    x.push_back(std::ldexp(1.0, -k));
    y.push_back(k % 2 ? 1.0 : -1.0);
    x.push_back(1.0);
    y.push_back(std::nextafter(1.0, k % 2 ? 2.0 : 0.0));
  }
  while (x.size() % 4) {
    x.push_back(1.0);
    y.push_back(0.5);
  }
  WorstUlp(x, y);
  const Eigen::Array4d zero = Eigen::Array4d::Zero();
  EXPECT_TRUE((HalfPlaneAngle(zero, zero) == 0).all());  // the origin: 0, as std::atan2(0, 0)
  const Eigen::Array4d axis =
      HalfPlaneAngle(Eigen::Array4d::Zero().eval(), Eigen::Array4d(1, -1, 2, -3));
  EXPECT_DOUBLE_EQ(axis[0], M_PI / 2);
  EXPECT_DOUBLE_EQ(axis[1], -M_PI / 2);
}

// The dynamic-size path (the classification of N ≠ 4 arrays) gives the same bits.
TEST(HalfPlaneAngle, FixedAndDynamicSizesAgreeBitwise) {
  const Eigen::Array4d x(0.3, 1e-9, 2.0, 0.0), y(-0.7, 5.0, 1e-12, 0.25);
  const Eigen::ArrayXd xd = x, yd = y;
  const Eigen::Array4d fixed = HalfPlaneAngle(x, y);
  const Eigen::ArrayXd dyn = HalfPlaneAngle(xd, yd);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(fixed[i], dyn[i]) << i;
}

}  // namespace
