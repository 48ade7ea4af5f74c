# The Python module `cmglab` (pybind11 from Debian, NumPy in and out).
#
# Build tree: ${CMAKE_BINARY_DIR}/python/cmglab/ holds the package (__init__.py and the extension
# _cmglab.cpython-311-*.so), so `PYTHONPATH=build/python /usr/bin/python3 -c "import cmglab"`.
# Install: into <prefix>/${CMGLAB_PYTHON_INSTALL_DIR}, by default the interpreter's platlib
# relative to its installation root (sysconfig: platlib relative to 'data'), which for Debian's
# python3 is lib/python3.11/dist-packages, i.e. /usr/local/lib/python3.11/dist-packages with the
# default prefix — on its sys.path.
#
# The interpreter is Debian's /usr/bin/python3 unless Python_EXECUTABLE is given (a python3 from
# pyenv or conda earlier on PATH would lack Debian's numpy and pytest). Without pybind11 or the
# Python headers the module is skipped with a message, unless CMGLAB_REQUIRE_PYTHON is ON.
if(CMGLAB_SANITIZE)
  # An ASan-instrumented extension cannot be loaded by an uninstrumented interpreter.
  message(STATUS "cmglab: skipping the Python module in a sanitizer build (CMGLAB_SANITIZE)")
  return()
endif()
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the cmglab module")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.11 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 2.10 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  set(why "the Python module cmglab needs Python >= 3.11 with headers and pybind11 "
          "(Debian: python3-dev pybind11-dev python3-pybind11)")
  if(CMGLAB_REQUIRE_PYTHON)
    message(FATAL_ERROR "${why}")
  endif()
  message(STATUS "cmglab: skipping the Python module: ${why}")
  return()
endif()

# The static libraries go into a shared object.
set_target_properties(cmglab_core cmglab_solvers cmglab_experiments
                      PROPERTIES POSITION_INDEPENDENT_CODE ON)
foreach(backend ceres ipopt nlopt)
  if(TARGET cmglab_solver_${backend})
    set_target_properties(cmglab_solver_${backend} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
endforeach()

set(CMGLAB_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/cmglab)
# No link-time optimisation of the module (pybind11_add_module adds -flto in Release unless this
# is defined): the serial LTO link cost more build time than it gains in a module whose loops run
# in the static libraries (docs/performance.md#build-time).
if(NOT DEFINED CMAKE_INTERPROCEDURAL_OPTIMIZATION)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
endif()
pybind11_add_module(cmglab_python MODULE src/module.cpp src/indices.cpp src/steering.cpp
                    src/sim.cpp src/experiments.cpp src/singularity.cpp src/scenario.cpp)
target_link_libraries(cmglab_python PRIVATE cmglab_experiments cmglab_solvers)
target_compile_definitions(cmglab_python PRIVATE CMGLAB_VERSION="${PROJECT_VERSION}")
set_target_properties(cmglab_python PROPERTIES OUTPUT_NAME _cmglab
                      LIBRARY_OUTPUT_DIRECTORY ${CMGLAB_PYTHON_PACKAGE_DIR})
configure_file(cmglab/__init__.py ${CMGLAB_PYTHON_PACKAGE_DIR}/__init__.py COPYONLY)

if(NOT DEFINED CMGLAB_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python_EXECUTABLE} -c
            "import os, sysconfig; print(os.path.relpath(sysconfig.get_path('platlib'), sysconfig.get_path('data')))"
    OUTPUT_VARIABLE platlib OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0 OR platlib STREQUAL "")
    set(platlib lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages)
  endif()
  set(CMGLAB_PYTHON_INSTALL_DIR ${platlib} CACHE STRING
      "Where cmake --install puts the Python package, relative to the prefix")
endif()
install(TARGETS cmglab_python LIBRARY DESTINATION ${CMGLAB_PYTHON_INSTALL_DIR}/cmglab
        COMPONENT cmglab_python)
install(FILES cmglab/__init__.py DESTINATION ${CMGLAB_PYTHON_INSTALL_DIR}/cmglab
        COMPONENT cmglab_python)

if(CMGLAB_BUILD_TESTS)
  add_test(NAME python_tests
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES
    LABELS python
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CMGLAB_BINARY=$<TARGET_FILE:cmglab>;CMGLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
