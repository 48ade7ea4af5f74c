# GoogleTest suite. One executable per test file; every TEST is registered with CTest.
#
# Adding a test file:
#   cmglab_add_test(my_feature_test my_feature_test.cpp)
#   cmglab_add_test(my_solver_test my_solver_test.cpp LIBS cmglab::some_backend)
#   cmglab_add_test(my_heavy_test my_heavy_test.cpp HOT)   # compiled at -O1 in the sanitizer pass
# Each test links cmglab::core and GTest::gtest_main and can include "test_util.hpp".
find_package(GTest REQUIRED)
include(GoogleTest)
# The test programs' own options (CMGLAB_TEST_COMPILE_OPTIONS, root CMakeLists.txt; -O0 in the
# sanitizer pass of tests/run.sh). A program marked HOT also gets CMGLAB_HOT_TEST_COMPILE_OPTIONS
# (-O1 there): it spends its time in header templates (Eigen, kinematics.hpp), and the linker keeps
# the test object's copies of those, so at -O0 the library itself would run at -O0 speed.
add_compile_options(${CMGLAB_TEST_COMPILE_OPTIONS})

function(cmglab_add_test name)
  cmake_parse_arguments(ARG "HOT" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  if(ARG_HOT)
    target_compile_options(${name} PRIVATE ${CMGLAB_HOT_TEST_COMPILE_OPTIONS})
  endif()
  target_link_libraries(${name} PRIVATE cmglab::core GTest::gtest_main ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # Listing the tests runs the executable at build time; allow for slow sanitizer builds.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120)
endfunction()

cmglab_add_test(array_test array_test.cpp)
cmglab_add_test(index_derivatives_test index_derivatives_test.cpp HOT)
cmglab_add_test(index_paper_mode_test index_paper_mode_test.cpp)
cmglab_add_test(index_special_points_test index_special_points_test.cpp)
cmglab_add_test(index_limiter_test index_limiter_test.cpp)
cmglab_add_test(index_identities_test index_identities_test.cpp)
cmglab_add_test(steering_laws_test steering_laws_test.cpp)
# A test-only index and law registered from the test binary reach case names and every suite.
cmglab_add_test(registry_extension_test registry_extension_test.cpp LIBS cmglab_experiments)
cmglab_add_test(small_cholesky_test small_cholesky_test.cpp)
cmglab_add_test(symmetric_eigen3_test symmetric_eigen3_test.cpp)
# SinCos4 against quadruple precision (libquadmath, part of GCC's runtime).
cmglab_add_test(sincos4_test sincos4_test.cpp LIBS quadmath)
cmglab_add_test(half_plane_angle_test half_plane_angle_test.cpp LIBS quadmath)
# No NaN in any index or law output at 10⁵ random and constructed singular states.
cmglab_add_test(no_nan_test no_nan_test.cpp HOT)
cmglab_add_test(experiment_config_test experiment_config_test.cpp LIBS cmglab_experiments)
cmglab_add_test(paper_claims_test paper_claims_test.cpp HOT LIBS cmglab_experiments)
target_compile_definitions(experiment_config_test PRIVATE CMGLAB_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(paper_claims_test PRIVATE CMGLAB_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cmglab_add_test(evaluation_test evaluation_test.cpp LIBS cmglab_experiments)
target_compile_definitions(evaluation_test PRIVATE CMGLAB_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_package(nlohmann_json REQUIRED)
cmglab_add_test(cli_test cli_test.cpp LIBS cmglab_experiments nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE CMGLAB_BINARY="$<TARGET_FILE:cmglab>"
                                            CMGLAB_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_test cmglab)

# Solver back-ends (eq. 8): tests/solvers.
if(TARGET cmglab_solvers)
  add_subdirectory(solvers)
endif()

# The statistics module (cmglab/stats/) against hand-worked values, and its NaN/empty policy.
cmglab_add_test(stats_test stats_test.cpp)
# The one CSV module (cmglab/io/csv.hpp): round trip, quoting, errors; merge reads through it.
cmglab_add_test(csv_test csv_test.cpp LIBS cmglab_experiments)
# Monte Carlo benchmark (experiments/runner/monte_carlo.cpp): determinism, shards, merge errors.
cmglab_add_test(monte_carlo_test monte_carlo_test.cpp LIBS cmglab_experiments)
target_compile_definitions(monte_carlo_test PRIVATE CMGLAB_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cmglab_add_test(mc_feasibility_test mc_feasibility_test.cpp LIBS cmglab_experiments)

# Slurm array shards (`sweep --shard slurm`) and the folders `merge` accepts.
cmglab_add_test(slurm_shard_test slurm_shard_test.cpp LIBS cmglab_experiments)
# A real one-node Slurm cluster (munged, slurmctld, slurmd in a temporary folder): array job +
# merge job = one-process sweep, byte for byte. Needs root; exit 77 (skip) prints why.
add_test(NAME slurm_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_sweep_test.sh
                                  $<TARGET_FILE:cmglab> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_sweep PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 240)

# Results survive interruption: atomic replacement, stale leftovers, and `run`/`sweep` killed at
# random moments with SIGINT, SIGTERM and SIGKILL (label crash).
cmglab_add_test(staged_directory_test staged_directory_test.cpp LIBS cmglab_experiments)
# Markdown summaries: 4 significant digits, wide tables split (experiments/runner/markdown.hpp).
cmglab_add_test(markdown_test markdown_test.cpp LIBS cmglab_experiments)
# Concurrent cases of one experiment: bit-identical by index, exclusive (Ipopt) cases one at a time.
cmglab_add_test(case_pool_test case_pool_test.cpp LIBS cmglab_experiments)
# reproduce: every experiment in its own process, concurrently; bit-identical to a serial run.
cmglab_add_test(reproduce_processes_test reproduce_processes_test.cpp LIBS cmglab_experiments)
target_compile_definitions(reproduce_processes_test PRIVATE CMGLAB_BINARY="$<TARGET_FILE:cmglab>")
add_dependencies(reproduce_processes_test cmglab)
add_executable(interrupt_test interrupt_test.cpp)
target_link_libraries(interrupt_test PRIVATE GTest::gtest_main)
target_compile_definitions(interrupt_test PRIVATE CMGLAB_BINARY="$<TARGET_FILE:cmglab>")
add_dependencies(interrupt_test cmglab)
gtest_discover_tests(interrupt_test PROPERTIES LABELS crash TIMEOUT 120)

# Spacecraft rate control with CMGs (paper §2.2, §4.3): dynamics, hot path, experiment, claims.
cmglab_add_test(spacecraft_dynamics_test spacecraft_dynamics_test.cpp)
cmglab_add_test(torque_profile_test torque_profile_test.cpp)
cmglab_add_test(scenario_test scenario_test.cpp)
# Series rows carry the peaks of the steps they stand for (figures agree with the summaries).
cmglab_add_test(torque_series_peak_test torque_series_peak_test.cpp)
cmglab_add_test(monte_carlo_draws_test monte_carlo_draws_test.cpp)
cmglab_add_test(ideal_closed_loop_test ideal_closed_loop_test.cpp)
cmglab_add_test(spacecraft_hot_path_test spacecraft_hot_path_test.cpp)
# Gimbal-rate servo plant and the servo-mode loop (issue 15): conservation, RK4 order, no NaN.
cmglab_add_test(gimbal_servo_test gimbal_servo_test.cpp)
cmglab_add_test(spacecraft_sampled_servo_test spacecraft_sampled_servo_test.cpp)
cmglab_add_test(spacecraft_experiment_test spacecraft_experiment_test.cpp LIBS cmglab_experiments)
target_compile_definitions(spacecraft_experiment_test PRIVATE CMGLAB_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cmglab_add_test(spacecraft_claims_test spacecraft_claims_test.cpp LIBS cmglab_experiments)
target_compile_definitions(spacecraft_claims_test PRIVATE CMGLAB_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Steering benchmark suite (experiments/runner/steering_benchmarks*.cpp): published outcomes,
# attitude plant, quaternion feedback.
cmglab_add_test(steering_benchmarks_test steering_benchmarks_test.cpp LIBS cmglab_experiments)
target_compile_definitions(steering_benchmarks_test PRIVATE CMGLAB_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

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

# Singularity analysis (lib/src/singularity): classification, singular surfaces, envelope.
cmglab_add_test(singularity_classify_test singularity_classify_test.cpp)
cmglab_add_test(singularity_closed_form_test singularity_closed_form_test.cpp)
cmglab_add_test(singularity_surfaces_test singularity_surfaces_test.cpp)
cmglab_add_test(singularity_null_motion_test singularity_null_motion_test.cpp)
cmglab_add_test(singularity_cli_test singularity_cli_test.cpp LIBS cmglab_experiments nlohmann_json::nlohmann_json)
target_compile_definitions(singularity_cli_test PRIVATE CMGLAB_BINARY="$<TARGET_FILE:cmglab>"
                                                     CMGLAB_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(singularity_cli_test cmglab)

# The fuzzers' contracts (tests/fuzz/contracts.hpp) replayed on their seed corpora and on every
# finding under tests/fuzz/regressions/, without libFuzzer.
cmglab_add_test(fuzz_regression_test fuzz_regression_test.cpp fuzz/toml_contract.cpp
                fuzz/cli_contract.cpp fuzz/cli_main.cpp fuzz/merge_csv_contract.cpp LIBS cmglab_cli)
target_compile_definitions(fuzz_regression_test PRIVATE CMGLAB_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
