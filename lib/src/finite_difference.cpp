#include "cmglab/finite_difference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace cmglab {

Eigen::VectorXd CentralGradient(const std::function<double(const Eigen::VectorXd&)>& f,
                                const Eigen::VectorXd& x, double step) {
  Eigen::VectorXd g(x.size()), xp = x, xm = x;
  for (int i = 0; i < x.size(); ++i) {
    xp[i] = x[i] + step;
    xm[i] = x[i] - step;
    g[i] = (f(xp) - f(xm)) / (2 * step);
    xp[i] = xm[i] = x[i];
  }
  return g;
}

Eigen::MatrixXd CentralJacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& g,
                                const Eigen::VectorXd& x, double step) {
  Eigen::MatrixXd J;
  Eigen::VectorXd xp = x, xm = x;
  for (int i = 0; i < x.size(); ++i) {
    xp[i] = x[i] + step;
    xm[i] = x[i] - step;
    const Eigen::VectorXd d = (g(xp) - g(xm)) / (2 * step);
    if (i == 0) J.resize(d.size(), x.size());
    J.col(i) = d;
    xp[i] = xm[i] = x[i];
  }
  return J;
}

DerivativeCheckReport CheckIndexDerivatives(IndexId id, const IndexOptions& options,
                                            const Array& array, const Eigen::VectorXd& gamma,
                                            const FiniteDifferenceOptions& fd) {
  const ArrayModel<kDynamic> model(array);
  IndexWorkspace<kDynamic> ws;
  IndexResult<kDynamic> r;
  EvaluateIndex<kDynamic>(id, options, model, gamma, Order::kHessian, &ws, &r);
  DerivativeCheckReport rep;
  rep.gradient = r.gradient;
  rep.hessian = r.hessian;
  double h = fd.step;
  if (fd.scale_step_with_sigma) {
    ComputeConditioning(&ws, &r);
    // σ-based derivatives of order k grow like 1/σ3ᵏ, so the step that balances truncation
    // (h/σ3)² against rounding shrinks in proportion to σ3.
    h *= std::clamp(r.singular_values[2], 1e-6, 1.0);
  }
  auto value = [&](const Eigen::VectorXd& x) {
    IndexResult<kDynamic> o;
    EvaluateIndex<kDynamic>(id, options, model, x, Order::kValue, &ws, &o);
    return o.value;
  };
  auto gradient = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    IndexResult<kDynamic> o;
    EvaluateIndex<kDynamic>(id, options, model, x, Order::kGradient, &ws, &o);
    return o.gradient;
  };
  const double gs = std::max(1.0, rep.gradient.cwiseAbs().maxCoeff());
  const double hs = std::max(1.0, rep.hessian.cwiseAbs().maxCoeff());
  // Near a singularity the values themselves carry rounding of order ε·κ² (they come from the Gram
  // matrix FFᵀ), so no single step is right everywhere. The checker tries a ladder of steps
  // around h and keeps, separately for gradient and Hessian, the one that agrees best: a wrong
  // derivative disagrees at every step, a right one agrees at the step that suits it.
  rep.gradient_error = rep.hessian_error = std::numeric_limits<double>::infinity();
  rep.base_step = h;
  const int rungs = fd.scale_step_with_sigma ? std::max(0, fd.ladder_rungs) : 0;
  for (int k = -rungs; k <= rungs; ++k) {
    const double hk = h * std::pow(10.0, 0.5 * k);
    const Eigen::VectorXd ng = CentralGradient(value, gamma, hk);
    const Eigen::MatrixXd nh = CentralJacobian(gradient, gamma, hk);
    const double ge = (rep.gradient - ng).cwiseAbs().maxCoeff() / gs;
    const double he = (rep.hessian - nh).cwiseAbs().maxCoeff() / hs;
    if (std::isfinite(ge) && !(ge >= rep.gradient_error)) {
      rep.gradient_error = ge;
      rep.numeric_gradient = ng;
      rep.step = hk;
    }
    if (std::isfinite(he) && !(he >= rep.hessian_error)) {
      rep.hessian_error = he;
      rep.numeric_hessian = nh;
      rep.hessian_step = hk;
    }
  }
  rep.ok = std::isfinite(rep.gradient_error) && std::isfinite(rep.hessian_error) &&
           rep.gradient_error <= fd.tolerance && rep.hessian_error <= fd.tolerance;
  std::ostringstream os;
  os << ToString(id) << " (" << ToString(options.hessian) << ") at gamma = [" << gamma.transpose()
     << "]: gradient error " << rep.gradient_error << " (h = " << rep.step << "), Hessian error "
     << rep.hessian_error << " (h = " << rep.hessian_step << ")"
     << (rep.ok ? " (ok)" : " (FAILED)");
  rep.message = os.str();
  return rep;
}

}  // namespace cmglab
