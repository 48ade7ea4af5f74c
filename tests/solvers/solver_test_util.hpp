// Helpers shared by the solver tests: random non-singular configurations, the law options of
// eq. (8), and the analytic lee law (eq. 7, ρ = 1, exact Hessian) as the reference.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include "cmglab/steering/law.hpp"
#include "cmglab/steering/problem.hpp"
#include "test_util.hpp"

namespace cmglab::test {

// σ3 below this is "near singular" for these tests; far from it every index and eq. (7) are
// well-conditioned (κ ≤ 2/0.2 = 10).
inline constexpr double kMinSigma3 = 0.2;

struct Configuration {
  Eigen::VectorXd gamma;
  Vec3 u;
};

// Uniform γ with σ3 ≥ kMinSigma3 and a torque of random direction and magnitude in [0.2, 1.5].
inline Configuration RandomNonSingular(std::mt19937_64& rng, const Array& array) {
  std::uniform_real_distribution<double> mag(0.2, 1.5);
  for (;;) {
    Configuration c{RandomGamma(rng, array.size()), Vec3::Zero()};
    const RefKinematics k = RotatedKinematics(array, c.gamma);
    if (Svd(k.F).sigma[2] < kMinSigma3) continue;
    c.u = mag(rng) * Vec3(RandomUnit(rng, 3));
    return c;
  }
}

// law "lee" with index id, exact Hessian, c = 0.001, W = I, ρ = 1: eq. (8)'s parameters.
inline LawOptions LeeOptions(IndexId id) {
  LawOptions o;
  o.law = "lee";
  o.index = id;
  o.hessian = HessianMode::kExact;
  o.c = 0.001;
  o.rho = 1.0;
  return o;
}

// Rates of the analytic law (eq. 7) at a configuration; fails the test if it fell back.
template <int N>
VecN<N> AnalyticLeeRates(const LawOptions& o, const ArrayModel<N>& model, const VecN<N>& gamma,
                         const Vec3& u) {
  LawOptions a = o;
  a.backend = "analytic";
  const auto law = MakeSteeringLaw<N>(a);
  SteerWorkspace<N> ws;
  SteerResult<N> r;
  law->Compute(model, gamma, u, 0.0, &ws, &r);
  EXPECT_FALSE(r.diagnostics.fallback) << "eq. (7) fell back at gamma " << Vec(gamma);
  return r.rates;
}

// B = W + cB̂ restricted to null(F) is positive definite: eq. (7) is then the minimiser of the
// `model` problem (not only its stationary point).
template <int N>
bool ModelHasMinimiser(const SteeringProblem<N>& p) {
  const Eigen::MatrixXd Z = p.null_basis();
  const Eigen::MatrixXd R = Z.transpose() * p.model_hessian() * Z;
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(R).eigenvalues().minCoeff() > 0;
}

inline double RelativeError(const Eigen::VectorXd& a, const Eigen::VectorXd& ref) {
  return (a - ref).norm() / ref.norm();
}

// How finely a solver that compares objective values (every line search and filter does) can
// locate the minimiser at all. φ is rounded to about δf = 16ε × (the size of its terms) — for
// `full` that is V rounded to ε|V| and then divided by c, ~10³ times more — and near the minimum
// f(z* + e) − f(z*) ≈ ½ eᵀHe (H the reduced Hessian Zᵀ∇²φZ) is lost in δf for
// |e| < √(2δf/λmin(H)), where the reduced gradient He can still be as large as √(2λmax(H)δf).
struct Resolution {
  double objective = 0;         // δf
  double rates = 0;             // √(2δf/λmin(H))
  double reduced_gradient = 0;  // √(2λmax(H)δf)
};

template <int N>
Resolution ValueResolution(const SteeringProblem<N>& p, const VecN<N>& rates) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  double f = 0;
  VecN<N> g;
  MatN<N> H;
  EXPECT_TRUE(p.Evaluate(rates, &f, &g, &H));
  const double quadratic = 0.5 * std::abs(rates.dot(H * rates));
  Resolution r;
  if (p.kind() == ProblemKind::kFull) {
    r.objective =
        16 * kEps * (std::max(1.0, std::abs(p.index_at_gamma().value)) / p.c() + quadratic);
  } else {
    r.objective = 16 * kEps * (std::abs(p.index_at_gamma().gradient.dot(rates)) + quadratic);
  }
  const Eigen::MatrixXd Z = p.null_basis();
  const Eigen::VectorXd lambda =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Z.transpose() * H * Z).eigenvalues();
  r.rates = std::sqrt(2 * r.objective / lambda.minCoeff());
  r.reduced_gradient = std::sqrt(2 * lambda.maxCoeff() * r.objective);
  return r;
}

}  // namespace cmglab::test
