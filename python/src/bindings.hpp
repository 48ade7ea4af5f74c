// Shared helpers of the Python module cmglab (pybind11): NumPy ↔ Eigen conversion with shape
// checks, array resolution ("pyramid4" or an Array), and the steering-law handle used by the
// single-step calls (steering.cpp) and the simulations (sim.cpp).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "cmglab/array.hpp"
#include "cmglab/kinematics.hpp"
#include "cmglab/steering/law.hpp"

namespace cmglab::py_bind {

namespace py = pybind11;

// A float64 array, converted from any sequence of numbers (lists, int arrays, …).
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// 1-D input of `expected` entries (−1: any length ≥ 1). Throws std::invalid_argument
// "<what>: expected …" otherwise.
Eigen::VectorXd ToVector(const DoubleArray& a, const std::string& what, int expected = -1);
Eigen::Vector3d ToVec3(const DoubleArray& a, const std::string& what);
// 2-D input of shape (rows, cols) (−1: any).
Eigen::MatrixXd ToMatrix(const DoubleArray& a, const std::string& what, int rows, int cols);
// An inertia matrix: its diagonal (3,) or the whole (3, 3).
Eigen::Matrix3d ToInertia(const DoubleArray& a, const std::string& what);

py::array_t<double> ToNumpy(const Eigen::VectorXd& v);
py::array_t<double> ToNumpy(const Eigen::MatrixXd& m);
// A series of `rows` rows of `cols` values stored row after row (cols == 0: 1-D of length rows).
py::array_t<double> SeriesToNumpy(const std::vector<double>& flat, size_t rows, size_t cols);

// `array` argument of every function: a preset name or an Array object; beta_deg only with a
// name (default: the paper's skew angle).
using ArrayArg = std::variant<std::string, Array>;
Array ResolveArray(const ArrayArg& array, const std::optional<double>& beta_deg);

// A steering law bound to an array: the dynamic-size law (single steps, identical to
// `cmglab steer`) and, for 4 CMGs, the fixed-size one (simulations, identical to `cmglab run`).
struct LawHandle {
  LawHandle(const LawOptions& options, Array array);
  LawOptions options;  // as given
  Array array;
  ArrayModel<kDynamic> model;
  std::unique_ptr<SteeringLaw<kDynamic>> dynamic_law;
  std::unique_ptr<SteeringLaw<4>> law4;  // null unless array.size() == 4
  SteerWorkspace<kDynamic> workspace;
};

void BindArrays(py::module_& m);
void BindIndices(py::module_& m);
void BindSteering(py::module_& m);
void BindSimulations(py::module_& m);
void BindExperiments(py::module_& m);
void BindSingularity(py::module_& m);
void BindScenario(py::module_& m);  // scenario.cpp: run_scenario

}  // namespace cmglab::py_bind
