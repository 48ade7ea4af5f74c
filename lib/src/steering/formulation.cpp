// The registry of formulation solvers (filled by solvers/) and the dense helpers of
// formulation.hpp.
#include "cmglab/steering/formulation.hpp"

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <utility>

namespace cmglab {

namespace {
struct Registry {
  std::mutex mutex;
  std::vector<std::pair<std::string, FormulationSolverFactory>> entries;
};
Registry& TheRegistry() {
  static Registry* const r = new Registry;  // never destroyed: static objects may use it late
  return *r;
}
}  // namespace

bool FormulationSolverOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (!(tolerance > 0) || !std::isfinite(tolerance)) return fail("tolerance must be > 0");
  if (!(constraint_tolerance > 0) || !std::isfinite(constraint_tolerance))
    return fail("constraint_tolerance must be > 0");
  if (!(objective_tolerance >= 0) || !std::isfinite(objective_tolerance))
    return fail("objective_tolerance must be >= 0");
  if (max_evaluations < 0) return fail("max_evaluations must be >= 0");
  if (!(bound_relax >= 0) || !std::isfinite(bound_relax)) return fail("bound_relax must be >= 0");
  return true;
}

void RegisterFormulationSolver(const std::string& name, FormulationSolverFactory factory) {
  if (name.empty() || !factory)
    throw std::invalid_argument("RegisterFormulationSolver: a name and a factory are required");
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (auto& e : r.entries) {
    if (e.first == name) {
      e.second = std::move(factory);
      return;
    }
  }
  r.entries.emplace_back(name, std::move(factory));
}

std::vector<std::string> FormulationSolverNames() {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> v;
  for (const auto& e : r.entries) v.push_back(e.first);
  return v;
}

std::unique_ptr<FormulationSolver> MakeFormulationSolver(const std::string& name,
                                                         const FormulationSolverOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("formulation solver: " + error);
  FormulationSolverFactory factory;
  std::string known;
  {
    Registry& r = TheRegistry();
    std::lock_guard<std::mutex> lock(r.mutex);
    for (const auto& e : r.entries) {
      if (e.first == name) factory = e.second;
      known += (known.empty() ? "" : ", ") + e.first;
    }
  }
  if (!factory)
    throw std::invalid_argument("no formulation solver '" + name + "' is compiled in (available: " +
                                (known.empty() ? std::string("none") : known) + ")");
  return factory(options);
}

Eigen::MatrixXd DenseJacobian(const Formulation& f, const Eigen::VectorXd& x) {
  const auto& s = f.JacobianStructure();
  std::vector<double> v(s.size());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(f.num_constraints(), f.num_variables());
  if (!f.JacobianValues(x, v.data())) J.setConstant(std::nan(""));
  for (size_t k = 0; k < s.size(); ++k) J(s[k].row, s[k].col) += v[k];
  return J;
}

Eigen::MatrixXd DenseHessian(const Formulation& f, const Eigen::VectorXd& x, double sigma,
                             const Eigen::VectorXd& lambda) {
  const auto& s = f.HessianStructure();
  std::vector<double> v(s.size());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(f.num_variables(), f.num_variables());
  if (!f.HessianValues(x, sigma, lambda, v.data())) H.setConstant(std::nan(""));
  for (size_t k = 0; k < s.size(); ++k) {
    H(s[k].row, s[k].col) += v[k];
    if (s[k].row != s[k].col) H(s[k].col, s[k].row) += v[k];
  }
  return H;
}

}  // namespace cmglab
