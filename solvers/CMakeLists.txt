# Solver back-ends for the steering optimisation (eq. 8), one target each behind its option, each
# linking its solver PRIVATELY (no solver header reaches lib/ or these targets' users), and
# cmglab_solvers, which registers whichever were built (it exists, empty, with all three off).
set(CMGLAB_SOLVER_BACKENDS)

# cmglab_add_solver_backend(<name> <found> <missing> <package> <solver-target>): the target
# cmglab_solver_<name> (alias cmglab::<name>_backend) from <name>/<name>_backend.cpp, linking
# <solver-target> privately; a FATAL_ERROR naming <missing> and the Debian <package> unless the
# variable <found> is true. Appends the upper-case name to CMGLAB_SOLVER_BACKENDS.
function(cmglab_add_solver_backend name found missing package solver_target)
  string(TOUPPER ${name} upper)
  if(NOT ${found})
    message(FATAL_ERROR "CMGLAB_WITH_${upper} is ON but ${missing} "
                        "(install ${package} or configure with -DCMGLAB_WITH_${upper}=OFF)")
  endif()
  add_library(cmglab_solver_${name} ${name}/${name}_backend.cpp)
  target_include_directories(cmglab_solver_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${name}>
                                                         $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/cmglab/solvers>)
  add_library(cmglab::${name}_backend ALIAS cmglab_solver_${name})
  target_link_libraries(cmglab_solver_${name} PUBLIC cmglab::core PRIVATE ${solver_target})
  set(CMGLAB_SOLVER_BACKENDS ${CMGLAB_SOLVER_BACKENDS} ${upper} PARENT_SCOPE)
endfunction()

if(CMGLAB_WITH_CERES)
  find_package(Ceres 2.1 QUIET)
  # The only Ceres translation unit (Ceres headers are template-heavy).
  cmglab_add_solver_backend(ceres Ceres_FOUND "Ceres 2.1 was not found" libceres-dev Ceres::ceres)
endif()

if(CMGLAB_WITH_IPOPT)
  # Ipopt 3.11 ships no CMake config; its ipopt.pc is in /usr/lib/pkgconfig.
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
  endif()
  cmglab_add_solver_backend(ipopt IPOPT_FOUND "Ipopt was not found by pkg-config"
                            coinor-libipopt-dev PkgConfig::IPOPT)
endif()

if(CMGLAB_WITH_NLOPT)
  find_package(NLopt 2.7 QUIET)
  cmglab_add_solver_backend(nlopt NLopt_FOUND "NLopt 2.7 was not found" libnlopt-cxx-dev
                            NLopt::nlopt)
endif()

add_library(cmglab_solvers registry.cpp)
target_include_directories(cmglab_solvers PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cmglab_solvers PUBLIC cmglab::core)
foreach(backend IN LISTS CMGLAB_SOLVER_BACKENDS)
  string(TOLOWER ${backend} lower)
  target_link_libraries(cmglab_solvers PRIVATE cmglab_solver_${lower})
  target_compile_definitions(cmglab_solvers PRIVATE CMGLAB_HAVE_${backend})
endforeach()
add_library(cmglab::solvers ALIAS cmglab_solvers)
message(STATUS "cmglab solver back-ends: ${CMGLAB_SOLVER_BACKENDS}")
