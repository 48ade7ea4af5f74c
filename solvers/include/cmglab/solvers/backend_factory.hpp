// The factory every back-end adapter exports, MakeXBackend<N>(options), for the 4-CMG pyramid
// (N = 4) and general arrays (kDynamic). An adapter's public header declares it with
// CMGLAB_DECLARE_SOLVER_BACKEND(MakeXBackend); its .cpp defines and instantiates it with
// CMGLAB_DEFINE_SOLVER_BACKEND(MakeXBackend, XBackend), XBackend<N> being its SolverBackend<N>
// with a constructor from SolverOptions. Use both inside namespace cmglab::solvers.
#pragma once

#include <memory>

#include "cmglab/steering/solver.hpp"

#define CMGLAB_DECLARE_SOLVER_BACKEND(fn)                                        \
  template <int N>                                                               \
  std::unique_ptr<SolverBackend<N>> fn(const SolverOptions& options);            \
  extern template std::unique_ptr<SolverBackend<4>> fn<4>(const SolverOptions&); \
  extern template std::unique_ptr<SolverBackend<kDynamic>> fn<kDynamic>(const SolverOptions&);

#define CMGLAB_DEFINE_SOLVER_BACKEND(fn, Backend)                         \
  template <int N>                                                        \
  std::unique_ptr<SolverBackend<N>> fn(const SolverOptions& options) {    \
    return std::make_unique<Backend<N>>(options);                         \
  }                                                                       \
  template std::unique_ptr<SolverBackend<4>> fn<4>(const SolverOptions&); \
  template std::unique_ptr<SolverBackend<kDynamic>> fn<kDynamic>(const SolverOptions&);

// For an adapter whose eq. (8) is the Eq8Formulation solved by its formulation solver
// (cmglab/steering/eq8_formulation.hpp, included by its .cpp): fn<N>(options) is
// MakeFormulationBackend<N>(make_solver(FormulationOptionsFor(options)), options).
#define CMGLAB_DEFINE_FORMULATION_SOLVER_BACKEND(fn, make_solver)                           \
  template <int N>                                                                          \
  std::unique_ptr<SolverBackend<N>> fn(const SolverOptions& options) {                      \
    return MakeFormulationBackend<N>(make_solver(FormulationOptionsFor(options)), options); \
  }                                                                                         \
  template std::unique_ptr<SolverBackend<4>> fn<4>(const SolverOptions&);                   \
  template std::unique_ptr<SolverBackend<kDynamic>> fn<kDynamic>(const SolverOptions&);
