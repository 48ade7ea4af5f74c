# Tests of eq. (8): the core problem description and SolverLaw (core only, with stand-in
# back-ends), and every compiled back-end (one suite, instantiated per back-end name; it
# instantiates nothing when all three are off). Added by tests/CMakeLists.txt when cmglab_solvers
# exists.
cmglab_add_test(steering_problem_test steering_problem_test.cpp)
cmglab_add_test(solver_law_test solver_law_test.cpp)
cmglab_add_test(solver_backends_test solver_backends_test.cpp LIBS cmglab_solvers)
foreach(t steering_problem_test solver_law_test solver_backends_test)
  target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)  # test_util.hpp
endforeach()
