// The Python module cmglab._cmglab (imported by the package cmglab): module set-up, error
// mapping, NumPy conversion helpers and the CMG arrays.
//
// Errors: the library throws std::invalid_argument (and the experiment runner ConfigError) with
// the messages the command-line program prints after "cmglab: error: "; both become ValueError
// carrying the same text. Anything else that fails while running is RuntimeError.
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "bindings.hpp"
#include "cmglab/solvers/registry.hpp"
#include "config.hpp"

namespace cmglab::py_bind {

Eigen::VectorXd ToVector(const DoubleArray& a, const std::string& what, int expected) {
  if (a.ndim() != 1)
    throw std::invalid_argument(what + ": expected a 1-D array, got " + std::to_string(a.ndim()) +
                                " dimensions");
  const int n = static_cast<int>(a.shape(0));
  if (expected >= 0 && n != expected)
    throw std::invalid_argument(what + ": expected " + std::to_string(expected) + " values, got " +
                                std::to_string(n));
  if (n == 0) throw std::invalid_argument(what + ": expected at least one value");
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = a.at(i);
  return v;
}

Eigen::Vector3d ToVec3(const DoubleArray& a, const std::string& what) {
  return ToVector(a, what, 3);
}

Eigen::Matrix3d ToInertia(const DoubleArray& a, const std::string& what) {
  if (a.ndim() == 1) return ToVec3(a, what).asDiagonal();
  return ToMatrix(a, what, 3, 3);
}

Eigen::MatrixXd ToMatrix(const DoubleArray& a, const std::string& what, int rows, int cols) {
  auto shape = [](long r, long c) {
    return "(" + (r < 0 ? std::string("any") : std::to_string(r)) + ", " +
           (c < 0 ? std::string("any") : std::to_string(c)) + ")";
  };
  if (a.ndim() != 2)
    throw std::invalid_argument(what + ": expected a 2-D array of shape " + shape(rows, cols) +
                                ", got " + std::to_string(a.ndim()) + " dimensions");
  const long r = a.shape(0), c = a.shape(1);
  if ((rows >= 0 && r != rows) || (cols >= 0 && c != cols))
    throw std::invalid_argument(what + ": expected shape " + shape(rows, cols) + ", got " +
                                shape(r, c));
  Eigen::MatrixXd m(r, c);
  for (long i = 0; i < r; ++i)
    for (long j = 0; j < c; ++j) m(i, j) = a.at(i, j);
  return m;
}

py::array_t<double> ToNumpy(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  auto w = a.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < v.size(); ++i) w(i) = v[i];
  return a;
}

py::array_t<double> ToNumpy(const Eigen::MatrixXd& m) {
  py::array_t<double> a({m.rows(), m.cols()});
  auto w = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) w(i, j) = m(i, j);
  return a;
}

py::array_t<double> SeriesToNumpy(const std::vector<double>& flat, size_t rows, size_t cols) {
  py::array_t<double> a = cols == 0 ? py::array_t<double>(static_cast<py::ssize_t>(rows))
                                    : py::array_t<double>({rows, cols});
  std::copy(flat.begin(), flat.begin() + static_cast<long>(rows * std::max<size_t>(cols, 1)),
            a.mutable_data());
  return a;
}

Array ResolveArray(const ArrayArg& array, const std::optional<double>& beta_deg) {
  if (const Array* a = std::get_if<Array>(&array)) {
    if (beta_deg)
      throw std::invalid_argument("beta_deg applies to a preset array name, not to array '" +
                                  a->name() + "'");
    return *a;
  }
  if (beta_deg && !std::isfinite(*beta_deg))
    throw std::invalid_argument("beta_deg: not a finite number");
  const double beta = beta_deg ? *beta_deg * std::numbers::pi / 180 : kDefaultSkew;
  return MakeArray(std::get<std::string>(array), beta);
}

namespace {
// Rows are CMGs: (N, 3) ↔ the library's 3 × N columns.
py::array_t<double> Rows(const Eigen::Matrix3Xd& m) {
  return ToNumpy(Eigen::MatrixXd(m.transpose()));
}
}  // namespace

void BindArrays(py::module_& m) {
  py::class_<Array>(m, "Array", R"doc(
A CMG array: gimbal axes g_i and rotor-momentum directions h_i(0) of N single-gimbal CMGs.

Construct a preset by name, ``Array("pyramid4")`` (the paper's 4-CMG pyramid, eqs. (1)-(2)),
``Array("pyramid6", beta_deg=60)``, ``Array("roof4")``, or a custom cluster with
``Array.custom(gimbal_axes, momentum_directions)``. Axes are NumPy arrays of shape (N, 3):
row i is CMG i. The torque direction is f_i = g_i x h_i; at gimbal angle gamma_i,
h_i = cos(gamma_i) h_i(0) + sin(gamma_i) f_i(0) (eq. 3).
)doc")
      .def(py::init([](const std::string& name, std::optional<double> beta_deg) {
             return ResolveArray(name, beta_deg);
           }),
           py::arg("name") = "pyramid4", py::arg("beta_deg") = py::none(),
           "A preset by name (see array_names()); beta_deg: skew angle in degrees, in (0, 90), "
           "default acos(1/sqrt(3)) = 54.7356.")
      .def_static(
          "custom",
          [](const DoubleArray& g, const DoubleArray& h, const std::string& name) {
            const Eigen::MatrixXd G = ToMatrix(g, "gimbal_axes", -1, 3);
            const Eigen::MatrixXd H = ToMatrix(h, "momentum_directions", G.rows(), 3);
            return Array(name, G.transpose(), H.transpose());
          },
          py::arg("gimbal_axes"), py::arg("momentum_directions"), py::arg("name") = "custom",
          R"doc(A custom array from gimbal axes and momentum directions at gamma = 0, each of shape
(N, 3) (row i: CMG i), unit vectors with g_i orthogonal to h_i (tolerance 1e-12), N >= 3.
Raises ValueError otherwise.)doc")
      .def_property_readonly("name", &Array::name, "Preset or custom name.")
      .def_property_readonly("size", &Array::size, "Number of CMGs N.")
      .def_property_readonly(
          "gimbal_axes", [](const Array& a) { return Rows(a.g()); }, "g_i, shape (N, 3).")
      .def_property_readonly(
          "momentum_directions", [](const Array& a) { return Rows(a.h0()); },
          "h_i at gamma = 0, shape (N, 3).")
      .def_property_readonly(
          "torque_directions", [](const Array& a) { return Rows(a.f0()); },
          "f_i = g_i x h_i at gamma = 0, shape (N, 3).")
      .def("__len__", &Array::size)
      .def("__repr__", [](const Array& a) {
        return "cmglab.Array('" + a.name() + "', N=" + std::to_string(a.size()) + ")";
      });
  m.def("array_names", &ArrayNames, "The preset names Array() accepts (pyramid<N>, roof<2k>).");
  m.attr("DEFAULT_BETA_DEG") = kDefaultSkew * 180 / std::numbers::pi;
}

}  // namespace cmglab::py_bind

PYBIND11_MODULE(_cmglab, m) {
  namespace py = pybind11;
  using namespace cmglab::py_bind;
  m.doc() = "Compiled core of the cmglab package (use `import cmglab`).";
  // ConfigError (experiment files) → ValueError, as std::invalid_argument already is.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const cmglab::ConfigError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  cmglab::solvers::RegisterAll();  // the compiled solver back-ends of eq. (8)
  // At import, under the GIL: pybind11's NumPy API table (npy_api::get) is a function-local static
  // whose first use imports numpy.core.multiarray, Python code that releases and retakes the GIL.
  // Left to the first array a binding returns, one Python thread initialises it while another,
  // holding the GIL, waits on the static's guard: a deadlock at 0 % CPU (four threads' first
  // concurrent simulate_torque). Python threads' tests: python/tests/test_threads.py.
  py::detail::npy_api::get();
  m.attr("__version__") = CMGLAB_VERSION;
  BindArrays(m);
  BindIndices(m);
  BindSteering(m);
  BindSimulations(m);
  BindScenario(m);  // after BindSimulations: run_scenario takes a TorqueProfile
  BindExperiments(m);
  BindSingularity(m);
}
