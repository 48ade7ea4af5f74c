# libFuzzer harnesses (-DCMGLAB_BUILD_FUZZERS=ON with Clang; the libraries and these harnesses are
# then compiled with -fsanitize=fuzzer-no-link for coverage feedback, everything with ASan + UBSan).
# Run: bash tests/fuzz/run.sh
# Each harness is a few lines around its contract (<harness>_contract.cpp, contracts.hpp), which
# tests/fuzz_regression_test.cpp replays in the normal suite.
function(cmglab_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()

# (a) The experiment TOML reader and every kind's validation.
cmglab_add_fuzzer(toml_fuzzer toml_fuzzer.cpp toml_contract.cpp)
target_link_libraries(toml_fuzzer PRIVATE cmglab_experiments)

# (b) The argument parsing of eval, steer, singular: the program's main() renamed (cli_main.cpp)
# and its subcommands (cmglab_cli).
cmglab_add_fuzzer(cli_fuzzer cli_fuzzer.cpp cli_contract.cpp cli_main.cpp)
target_link_libraries(cli_fuzzer PRIVATE cmglab_cli)

# (c) The CSV readers of merge.
cmglab_add_fuzzer(merge_csv_fuzzer merge_csv_fuzzer.cpp merge_csv_contract.cpp)
target_link_libraries(merge_csv_fuzzer PRIVATE cmglab_experiments)
