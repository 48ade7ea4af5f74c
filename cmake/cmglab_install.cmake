# Install rules and the CMake package `cmglab` (find_package(cmglab 0.2 CONFIG REQUIRED)).
#
# Installed tree (prefix P, GNUInstallDirs):
#   P/include/cmglab/**                    core headers (lib/include) and cmglab/solvers/*.hpp
#   P/lib/libcmglab_core.a, libcmglab_solvers.a, libcmglab_solver_<backend>.a
#   P/bin/cmglab                           the program (statically linked to the libraries)
#   P/share/cmglab/experiments/*.toml, plots/*.py, slurm/*.sbatch
#                                          what `cmglab reproduce`, the figures and slurm-submit
#                                          read; P/share/cmglab/lib/src/indices/*.cpp the index
#                                          sources that EVALUATION.md's LOC column counts. The
#                                          program finds them as <bin>/../share/cmglab, so a copied
#                                          prefix works; CMGLAB_DATA_DIR points elsewhere
#                                          (experiments/runner/output.hpp, DataDir).
#   P/lib/cmake/cmglab/cmglabConfig.cmake, cmglabConfigVersion.cmake, cmglabTargets*.cmake
# Exported targets (namespace cmglab::, the same names exist as aliases in the build tree):
#   cmglab::core            cluster model, indices, steering laws, simulations (Eigen3)
#   cmglab::solvers         registry of the compiled back-ends (RegisterAll, MakeBackend)
#   cmglab::ceres_backend, cmglab::ipopt_backend, cmglab::nlopt_backend   (those compiled in)
# Version compatibility: SameMinorVersion (0.x: a minor release may change the API), so
# find_package(cmglab 0.2) accepts 0.2.z only.
include(CMakePackageConfigHelpers)

set(CMGLAB_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/cmglab)
set(CMGLAB_EXPORTED_BACKENDS)
set(cmglab_install_targets cmglab_core cmglab_solvers)
set_target_properties(cmglab_core PROPERTIES EXPORT_NAME core)
set_target_properties(cmglab_solvers PROPERTIES EXPORT_NAME solvers)
foreach(backend ceres ipopt nlopt)
  if(TARGET cmglab_solver_${backend})
    set_target_properties(cmglab_solver_${backend} PROPERTIES EXPORT_NAME ${backend}_backend)
    list(APPEND cmglab_install_targets cmglab_solver_${backend})
    list(APPEND CMGLAB_EXPORTED_BACKENDS ${backend})
    install(FILES ${PROJECT_SOURCE_DIR}/solvers/${backend}/${backend}_backend.hpp
            DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cmglab/solvers COMPONENT cmglab_dev)
  endif()
endforeach()

install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib/include/ ${PROJECT_SOURCE_DIR}/solvers/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT cmglab_dev
        FILES_MATCHING PATTERN "*.hpp")
install(TARGETS ${cmglab_install_targets} EXPORT cmglabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT cmglab_dev
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT cmglab_dev
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS cmglab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cmglab_program)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/experiments/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/cmglab/experiments COMPONENT cmglab_program
        FILES_MATCHING PATTERN "*.toml" PATTERN "*.py" PATTERN "*.sbatch"
        PATTERN "cli" EXCLUDE PATTERN "runner" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib/src/indices/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/cmglab/lib/src/indices COMPONENT cmglab_program
        FILES_MATCHING PATTERN "*.cpp")
install(EXPORT cmglabTargets NAMESPACE cmglab:: DESTINATION ${CMGLAB_INSTALL_CMAKEDIR}
        COMPONENT cmglab_dev)

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/cmglabConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/cmglabConfig.cmake
                              INSTALL_DESTINATION ${CMGLAB_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmglabConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmglabConfig.cmake ${PROJECT_BINARY_DIR}/cmglabConfigVersion.cmake
        DESTINATION ${CMGLAB_INSTALL_CMAKEDIR} COMPONENT cmglab_dev)
