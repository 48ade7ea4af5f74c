cmake_minimum_required(VERSION 3.22)
project(cmglab VERSION 0.2 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CMGLAB_WITH_CERES "Build the Ceres back-end (solvers/ceres)" ON)
option(CMGLAB_WITH_IPOPT "Build the Ipopt back-end (solvers/ipopt)" ON)
option(CMGLAB_WITH_NLOPT "Build the NLopt back-end (solvers/nlopt)" ON)
option(CMGLAB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CMGLAB_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(CMGLAB_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
# ThreadSanitizer (tests/tsan.sh, the CI's concurrency pass); not together with CMGLAB_SANITIZE.
option(CMGLAB_TSAN "Build with ThreadSanitizer (Clang)" OFF)
option(CMGLAB_BUILD_FUZZERS "Build the libFuzzer harnesses of tests/fuzz (Clang; implies CMGLAB_SANITIZE)" OFF)
# Compile options of the test programs only (tests/, after the build type's flags, so "-O0;-g0"
# wins over -O1 -g1). tests/sanitize.sh (the sanitizer pass) uses it: the libraries stay at -O1, while the
# test files, mostly gtest and Eigen template instantiation, build ~3x faster at -O0.
# In Release the test programs build at -O1 (-O3 is for the libraries and the benchmarks): GCC
# spends most of a test unit in template instantiation and the optimiser, and the tests spend
# their time in the libraries; at -O1 the test units took ~40 % less CPU
# (docs/performance.md#build-time).
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  set(cmglab_default_test_options "-O1")
else()
  set(cmglab_default_test_options "")
endif()
set(CMGLAB_TEST_COMPILE_OPTIONS "${cmglab_default_test_options}" CACHE STRING
    "Compile options added to the test programs only")
set(CMGLAB_HOT_TEST_COMPILE_OPTIONS "" CACHE STRING
    "Compile options added after those to the test programs marked HOT in tests/CMakeLists.txt")
option(CMGLAB_BUILD_PYTHON "Build the Python module cmglab (python/; skipped if pybind11 is missing)" ON)
option(CMGLAB_REQUIRE_PYTHON "Fail the configuration if the Python module cannot be built" OFF)

if(CMGLAB_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CMGLAB_BUILD_FUZZERS needs Clang: -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  set(CMGLAB_SANITIZE ON)
  # Coverage feedback for libFuzzer (-fsanitize=fuzzer-no-link) goes only into the code the
  # harnesses run (the targets of lib/, solvers/, experiments/, below, and tests/fuzz), not into
  # the test programs, which would only compile more slowly.
endif()
if(CMGLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CMGLAB_TSAN)
  if(CMGLAB_SANITIZE OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CMGLAB_TSAN needs Clang (-DCMAKE_CXX_COMPILER=clang++-14) and no CMGLAB_SANITIZE")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
add_compile_options(-Wall -Wextra)
# GCC 12's -Wrestrict reports a memcpy overlap inside libstdc++'s operator+(const char*, string&&)
# wherever that is inlined (GCC bug 105329, fixed in GCC 13): a false positive whose sites move
# with every inlining decision, so it is switched off for GCC 12 only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
option(CMGLAB_WERROR "Treat compiler warnings as errors (tests/run.sh with CMGLAB_WERROR=1, .ci/run)" OFF)
if(CMGLAB_WERROR)
  add_compile_options(-Werror)
endif()

# Build time (docs/performance.md#build-time). Unity builds: the sources of a target compiled as
# a few translation units, which share the parse of Eigen and most of their template
# instantiations (the core library: ~300 CPU-s one by one). Results are bit-identical: no
# floating-point contraction in ISO C++ mode, and Eigen's evaluation order does not depend on
# inlining. CMGLAB_UNITY_BUILD=OFF compiles file by file (for editing one file at a time).
option(CMGLAB_UNITY_BUILD "Compile each target as a few unity translation units" ON)
if(CMGLAB_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 16)
endif()
# ccache, when installed and no launcher was given (never in tools/compile_times.sh's figures).
option(CMGLAB_CCACHE "Use ccache when it is installed" ON)
if(CMGLAB_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(CMGLAB_CCACHE_PROGRAM ccache)
  if(CMGLAB_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMGLAB_CCACHE_PROGRAM})
  endif()
endif()
# A faster linker when one is installed: mold, else lld (GCC 12 and Clang 14 take -fuse-ld=).
option(CMGLAB_FAST_LINKER "Link with mold or lld when installed" ON)
if(CMGLAB_FAST_LINKER)
  find_program(CMGLAB_MOLD mold)
  find_program(CMGLAB_LLD ld.lld)
  if(CMGLAB_MOLD)
    add_link_options(-fuse-ld=mold)
  elseif(CMGLAB_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(GNUInstallDirs)  # CMAKE_INSTALL_INCLUDEDIR, … (install rules: cmake/cmglab_install.cmake)

add_subdirectory(lib)
add_subdirectory(solvers)
add_subdirectory(experiments)
if(CMGLAB_BUILD_FUZZERS)
  foreach(dir lib solvers experiments)
    get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    foreach(t IN LISTS targets)
      get_target_property(type ${t} TYPE)
      if(type MATCHES "^(STATIC_LIBRARY|SHARED_LIBRARY|OBJECT_LIBRARY|MODULE_LIBRARY|EXECUTABLE)$")
        target_compile_options(${t} PRIVATE -fsanitize=fuzzer-no-link)
      endif()
    endforeach()
  endforeach()
endif()
# cmake --install: headers, libraries, the program, the CMake package cmglab::
include(cmake/cmglab_install.cmake)

if(CMGLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CMGLAB_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(CMGLAB_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
# The Python module cmglab (after tests/: it registers its pytest suite with CTest).
if(CMGLAB_BUILD_PYTHON)
  add_subdirectory(python)
endif()
