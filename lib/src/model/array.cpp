#include "cmglab/array.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace cmglab {

const double kDefaultSkew = std::acos(1.0 / std::sqrt(3.0));

Array::Array(std::string name, Eigen::Matrix3Xd gimbal_axes, Eigen::Matrix3Xd h_at_zero)
    : name_(std::move(name)), g_(std::move(gimbal_axes)), h0_(std::move(h_at_zero)) {
  if (g_.cols() != h0_.cols()) {
    throw std::invalid_argument("array '" + name_ + "': " + std::to_string(g_.cols()) +
                                " gimbal axes but " + std::to_string(h0_.cols()) +
                                " rotor directions");
  }
  if (g_.cols() < 3) {
    throw std::invalid_argument("array '" + name_ + "': needs at least 3 CMGs, got " +
                                std::to_string(g_.cols()));
  }
  f0_.resize(3, g_.cols());
  for (int i = 0; i < g_.cols(); ++i) {
    const double ng = g_.col(i).norm(), nh = h0_.col(i).norm(), gh = g_.col(i).dot(h0_.col(i));
    if (std::abs(ng - 1) > 1e-12 || std::abs(nh - 1) > 1e-12 || std::abs(gh) > 1e-12) {
      throw std::invalid_argument("array '" + name_ + "': CMG " + std::to_string(i + 1) +
                                  ": gimbal axis and rotor direction must be orthonormal");
    }
    f0_.col(i) = g_.col(i).cross(h0_.col(i));
  }
}

namespace {
void CheckSkew(const std::string& name, double beta) {
  if (!(beta > 0 && beta < std::numbers::pi / 2)) {
    throw std::invalid_argument("array '" + name +
                                "': skew angle beta must be in (0, 90) deg, got " +
                                std::to_string(beta * 180 / std::numbers::pi) + " deg");
  }
}
}  // namespace

Array MakePyramid(int n, double beta) {
  const std::string name = "pyramid" + std::to_string(n);
  CheckSkew(name, beta);
  if (n < 3) throw std::invalid_argument("array '" + name + "': a pyramid needs n >= 3");
  Eigen::Matrix3Xd g(3, n), h(3, n);
  const double sb = std::sin(beta), cb = std::cos(beta);
  for (int i = 0; i < n; ++i) {
    const double phi = 2 * std::numbers::pi * i / n;
    // Exact quarter turns for n = 4 so that eqs. (1)-(2) hold to the last bit.
    double sp = std::sin(phi), cp = std::cos(phi);
    if (n % 4 == 0 && (4 * i) % n == 0) {
      const int q = 4 * i / n;
      sp = (q == 1) ? 1 : (q == 3) ? -1 : 0;
      cp = (q == 0) ? 1 : (q == 2) ? -1 : 0;
    }
    g.col(i) << sb * cp, sb * sp, cb;
    h.col(i) << -sp, cp, 0;
  }
  return Array(name, g, h);
}

Array MakeRoof(int n, double beta) {
  const std::string name = "roof" + std::to_string(n);
  CheckSkew(name, beta);
  if (n < 4 || n % 2 != 0)
    throw std::invalid_argument("array '" + name + "': needs an even n >= 4");
  const int k = n / 2;
  Eigen::Matrix3Xd g(3, n), h(3, n);
  const double sb = std::sin(beta), cb = std::cos(beta);
  for (int side = 0; side < 2; ++side) {
    const Eigen::Vector3d gi(side == 0 ? sb : -sb, 0, cb);
    const Eigen::Vector3d u(0, 1, 0), v = gi.cross(u);
    for (int j = 0; j < k; ++j) {
      const double a = std::numbers::pi * (2 * j + side) / k;
      g.col(side * k + j) = gi;
      h.col(side * k + j) = std::cos(a) * u + std::sin(a) * v;
    }
  }
  return Array(name, g, h);
}

Array MakeArray(const std::string& name, double beta) {
  auto parse_n = [&](const std::string& prefix) -> int {
    const std::string rest = name.substr(prefix.size());
    if (rest.empty() || rest.size() > 3 ||
        rest.find_first_not_of("0123456789") != std::string::npos)
      throw std::invalid_argument("unknown array '" + name + "'");
    return std::stoi(rest);
  };
  if (name.rfind("pyramid", 0) == 0) return MakePyramid(parse_n("pyramid"), beta);
  if (name.rfind("roof", 0) == 0) return MakeRoof(parse_n("roof"), beta);
  throw std::invalid_argument("unknown array '" + name +
                              "' (known: pyramid4, pyramid6, pyramid<N>, roof4, roof<2k>)");
}

std::vector<std::string> ArrayNames() {
  return {"pyramid4", "pyramid6", "pyramid<N>", "roof4", "roof<2k>"};
}

}  // namespace cmglab
