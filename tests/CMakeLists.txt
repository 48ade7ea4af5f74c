# GoogleTest suite: a few test programs, each holding the test files of one area and compiled as
# one unity translation unit per program (CMGLAB_UNITY_BUILD, root CMakeLists.txt). The files of
# a program share their parse of gtest and Eigen and, above all, their template instantiations:
# compiled one by one as 48 programs, the test units took 628 CPU-s at -O3; as these nine unity
# units at -O1, 259 CPU-s (docs/performance.md#build-time).
# Every TEST is registered with CTest under its own name (gtest_discover_tests), as before.
#
# Adding a test file: append it to the program of its area below. A new area:
#   cmglab_add_test_program(my_area_tests SOURCES a_test.cpp b_test.cpp [HOT] [LIBS cmglab::x])
# A file's helpers live in an anonymous namespace that the program's other files share, so they
# need names of their own (the compiler says which collide). A test that changes global state (a
# registry entry, as registry_extension_test does) gets a program of its own.
find_package(GTest REQUIRED)
find_package(nlohmann_json REQUIRED)
include(GoogleTest)
# The test programs' own options (CMGLAB_TEST_COMPILE_OPTIONS, root CMakeLists.txt; -O0 in the
# sanitizer pass of tests/sanitize.sh). A program marked HOT also gets
# CMGLAB_HOT_TEST_COMPILE_OPTIONS (-O1 there): it spends its time in header templates (Eigen,
# kinematics.hpp), and the linker keeps the test object's copies of those, so at -O0 the library
# itself would run at -O0 speed.
add_compile_options(${CMGLAB_TEST_COMPILE_OPTIONS})

function(cmglab_add_test_program name)
  cmake_parse_arguments(ARG "HOT" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  if(ARG_HOT)
    target_compile_options(${name} PRIVATE ${CMGLAB_HOT_TEST_COMPILE_OPTIONS})
  endif()
  # One unity batch per program: the programs themselves are the units the two cores share.
  set_target_properties(${name} PROPERTIES UNITY_BUILD_BATCH_SIZE 0)
  target_link_libraries(${name} PRIVATE cmglab::core GTest::gtest_main ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests
                                             ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE CMGLAB_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Listing the tests runs the executable at build time; allow for slow sanitizer builds.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120)
endfunction()

# Singularity indices V1–V7 (lib/src/indices): derivatives against finite differences, the
# paper's approximation, special points, the limiter of eq. (22), identities between indices, and
# no NaN in any index or law output at 10⁵ random and constructed singular states.
cmglab_add_test_program(index_tests HOT SOURCES
  index_derivatives_test.cpp index_paper_mode_test.cpp index_special_points_test.cpp
  index_limiter_test.cpp index_identities_test.cpp no_nan_test.cpp)

# The cluster model, the steering laws (paper eqs. 7–9, 22) and the small numerical kernels
# (SinCos4 and the half-plane angle against quadruple precision: libquadmath, part of GCC's
# runtime), the statistics module.
cmglab_add_test_program(model_steering_tests SOURCES
  array_test.cpp steering_laws_test.cpp small_cholesky_test.cpp symmetric_eigen3_test.cpp
  sincos4_test.cpp half_plane_angle_test.cpp stats_test.cpp escape_laws_test.cpp
  LIBS quadmath)

# Singularity analysis (lib/src/singularity): classification, closed forms, singular surfaces,
# second-order null motion.
cmglab_add_test_program(singularity_tests SOURCES
  singularity_classify_test.cpp singularity_closed_form_test.cpp singularity_surfaces_test.cpp
  singularity_null_motion_test.cpp)

# Spacecraft rate control with CMGs (paper §2.2, §4.3) and the scenario engine: dynamics, torque
# profiles, series peaks, Monte Carlo draws, the ideal closed loop, the hot path, the gimbal-rate
# servo (conservation, RK4 order, no NaN).
cmglab_add_test_program(sim_tests SOURCES
  spacecraft_dynamics_test.cpp torque_profile_test.cpp scenario_test.cpp
  torque_series_peak_test.cpp torque_loop_test.cpp torque_batch_test.cpp monte_carlo_draws_test.cpp
  ideal_closed_loop_test.cpp
  spacecraft_hot_path_test.cpp gimbal_servo_test.cpp spacecraft_sampled_servo_test.cpp)

# The experiment runner and the `cmglab` program: TOML configs, the paper's claims (§4), the
# evaluation, the CLI, CSV, Monte Carlo (determinism, shards, merge errors, feasibility), Slurm
# shards, staged result folders, Markdown summaries, concurrent cases, reproduce in processes, the
# spacecraft experiment and its claims, the steering benchmark suite, the singularity CLI.
cmglab_add_test_program(experiment_tests HOT SOURCES
  experiment_config_test.cpp paper_claims_test.cpp evaluation_test.cpp cli_test.cpp csv_test.cpp
  monte_carlo_test.cpp mc_feasibility_test.cpp slurm_shard_test.cpp staged_directory_test.cpp
  markdown_test.cpp case_pool_test.cpp reproduce_processes_test.cpp
  spacecraft_experiment_test.cpp spacecraft_claims_test.cpp steering_benchmarks_test.cpp
  singularity_cli_test.cpp
  LIBS cmglab_experiments nlohmann_json::nlohmann_json)
target_compile_definitions(experiment_tests PRIVATE CMGLAB_BINARY="$<TARGET_FILE:cmglab>")
add_dependencies(experiment_tests cmglab)

# A test-only index and law registered from the test binary reach case names and every suite
# (its own program: the registrations would reach the other programs' "every law" suites).
cmglab_add_test_program(registry_extension_test SOURCES registry_extension_test.cpp
                        LIBS cmglab_experiments)

# Solver back-ends (eq. 8): tests/solvers.
if(TARGET cmglab_solvers)
  add_subdirectory(solvers)
endif()

# The fuzzers' contracts (tests/fuzz/contracts.hpp) replayed on their seed corpora and on every
# finding under tests/fuzz/regressions/, without libFuzzer.
cmglab_add_test_program(fuzz_regression_test SOURCES fuzz_regression_test.cpp
  fuzz/toml_contract.cpp fuzz/cli_contract.cpp fuzz/cli_main.cpp fuzz/merge_csv_contract.cpp
  LIBS cmglab_cli)

# A real one-node Slurm cluster (munged, slurmctld, slurmd in a temporary folder): array job +
# merge job = one-process sweep, byte for byte. Needs root; exit 77 (skip) prints why.
add_test(NAME slurm_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_sweep_test.sh
                                  $<TARGET_FILE:cmglab> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_sweep PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 240)

# Results survive interruption: `run`/`sweep` killed at random moments with SIGINT, SIGTERM and
# SIGKILL (label crash; atomic replacement and stale leftovers: staged_directory_test).
add_executable(interrupt_test interrupt_test.cpp)
target_link_libraries(interrupt_test PRIVATE GTest::gtest_main)
target_compile_definitions(interrupt_test PRIVATE CMGLAB_BINARY="$<TARGET_FILE:cmglab>")
add_dependencies(interrupt_test cmglab)
gtest_discover_tests(interrupt_test PROPERTIES LABELS crash TIMEOUT 120)

# Documentation (docs/): links and anchors in README.md and docs/*.md, docs references in the tree,
# nothing referring outside the repository. Python script with a self-check; Debian's interpreter.
if(EXISTS /usr/bin/python3)
  set(CMGLAB_DOCS_PYTHON /usr/bin/python3)
else()
  find_program(CMGLAB_DOCS_PYTHON python3 REQUIRED)
endif()
add_test(NAME docs_links
         COMMAND ${CMGLAB_DOCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs_links_test.py
                 --root ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_links PROPERTIES LABELS docs)

# Size limits (issue 9): no C++ function over 80 lines, no source file over 400, under lib/,
# solvers/, experiments/, python/src/, benchmarks/. Python script with a self-test on synthetic
# sources; prints path:line, name and length of each offender.
add_test(NAME function_length
         COMMAND ${CMGLAB_DOCS_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_function_length.py
                 --root ${PROJECT_SOURCE_DIR})
set_tests_properties(function_length PROPERTIES LABELS docs)

# The installed CMake package (cmake/cmglab_install.cmake): install to a temporary prefix, build
# tests/consumer against it and run it. Needs the whole build (cmake --install installs it all).
add_test(NAME package_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_consumer
                 -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(package_consumer PROPERTIES LABELS package TIMEOUT 600)


# The installed program without the source tree (tests/installed_program_test.sh): a copied
# install prefix, the source and build trees hidden in a private mount namespace, runs and
# reproduces from share/cmglab; CMGLAB_DATA_DIR errors. Needs the cmglab program (and root).
add_test(NAME installed_program
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/installed_program_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(installed_program PROPERTIES LABELS package TIMEOUT 900 SKIP_RETURN_CODE 77)
