// Central finite differences and a derivative checker (library code, as Ceres' GradientChecker).
//
// The library's evaluation path never uses these; tests and users call them to check analytic
// derivatives:
//   auto rep = cmglab::CheckIndexDerivatives(cmglab::IndexId::kV1, {}, array, gamma);
//   if (!rep.ok) std::cerr << rep.message;
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>

#include "cmglab/array.hpp"
#include "cmglab/indices/index.hpp"

namespace cmglab {

struct FiniteDifferenceOptions {
  // Central-difference step h. Truncation error is O(h²·f''') and rounding O(ε·f/h); 1e-5 balances
  // them for O(1) derivatives. Near a singularity the derivatives grow like 1/σ3ᵏ, so the step
  // should shrink with σ3 (CheckIndexDerivatives does this when scale_step_with_sigma is set).
  double step = 1e-5;
  bool scale_step_with_sigma = true;
  // With scale_step_with_sigma, CheckIndexDerivatives also tries the steps h·10^(k/2),
  // |k| ≤ ladder_rungs, and keeps the best agreement (0: the single step h). Without it, exactly
  // `step` is used.
  int ladder_rungs = 3;
  // Pass when |analytic − numeric| ≤ tolerance · max(1, max|analytic|) entrywise.
  double tolerance = 1e-6;
};

// ∇f by central differences of f.
Eigen::VectorXd CentralGradient(const std::function<double(const Eigen::VectorXd&)>& f,
                                const Eigen::VectorXd& x, double step);
// Jacobian of g: ℝⁿ → ℝᵐ by central differences (the Hessian when g is a gradient).
Eigen::MatrixXd CentralJacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& g,
                                const Eigen::VectorXd& x, double step);

struct DerivativeCheckReport {
  bool ok = false;
  double gradient_error = 0;  // max entrywise error divided by max(1, max|analytic gradient|)
  double hessian_error = 0;   // the same for the Hessian (numeric: differences of the gradient)
  double base_step = 0;       // h: `step`, scaled with σ3 when asked
  double step = 0;            // the step of the best gradient agreement
  double hessian_step = 0;    // the step of the best Hessian agreement
  Eigen::VectorXd gradient, numeric_gradient;
  Eigen::MatrixXd hessian, numeric_hessian;
  std::string message;  // human-readable summary
};

// Checks the analytic gradient (against differences of the value) and Hessian (against
// differences of the analytic gradient) of an index at γ. Values at the ±h points must be finite.
DerivativeCheckReport CheckIndexDerivatives(IndexId id, const IndexOptions& options,
                                            const Array& array, const Eigen::VectorXd& gamma,
                                            const FiniteDifferenceOptions& fd = {});

}  // namespace cmglab
