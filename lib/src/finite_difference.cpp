#include "cmglab/finite_difference.hpp"

#include <algorithm>
#include <cmath>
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
    // Truncation error grows like (h/σ3)², rounding like ε/(h σ3^k): a step ∝ √σ3 balances them.
    h *= std::sqrt(std::clamp(r.singular_values[2], 1e-6, 1.0));
  }
  rep.step = h;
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
  rep.numeric_gradient = CentralGradient(value, gamma, h);
  rep.numeric_hessian = CentralJacobian(gradient, gamma, h);
  const double gs = std::max(1.0, rep.gradient.cwiseAbs().maxCoeff());
  const double hs = std::max(1.0, rep.hessian.cwiseAbs().maxCoeff());
  rep.gradient_error = (rep.gradient - rep.numeric_gradient).cwiseAbs().maxCoeff() / gs;
  rep.hessian_error = (rep.hessian - rep.numeric_hessian).cwiseAbs().maxCoeff() / hs;
  rep.ok = std::isfinite(rep.gradient_error) && std::isfinite(rep.hessian_error) &&
           rep.gradient_error <= fd.tolerance && rep.hessian_error <= fd.tolerance;
  std::ostringstream os;
  os << ToString(id) << " (" << ToString(options.hessian) << ") at gamma = ["
     << gamma.transpose() << "], h = " << h << ": gradient error " << rep.gradient_error
     << ", Hessian error " << rep.hessian_error << (rep.ok ? " (ok)" : " (FAILED)");
  rep.message = os.str();
  return rep;
}

}  // namespace cmglab
