# Tests of eq. (8): the core problem description and SolverLaw (core only, with stand-in
# back-ends), eq. (8) as a formulation with rate bounds and its penalty and least-squares forms
# (eq8_formulation_test), the receding-horizon formulation and the mpc law (mpc_test), and
# every compiled back-end (one suite, instantiated per back-end name; it
# instantiates nothing when all three are off). Added by tests/CMakeLists.txt when cmglab_solvers
# exists. One program, one unity translation unit (cmglab_add_test_program).
cmglab_add_test_program(solver_tests SOURCES
  steering_problem_test.cpp solver_law_test.cpp solver_backends_test.cpp mpc_test.cpp
  eq8_formulation_test.cpp
  LIBS cmglab_solvers)
