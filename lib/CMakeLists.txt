# The core: cluster model, indices, steering laws, simulations, dynamics. Eigen only.
# Every .cpp under src/ belongs to it (a new index or law is one new file).
file(GLOB_RECURSE CMGLAB_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cmglab_core ${CMGLAB_CORE_SOURCES})
target_include_directories(cmglab_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cmglab_core PUBLIC Eigen3::Eigen)
add_library(cmglab::core ALIAS cmglab_core)
# Unity build (CMGLAB_UNITY_BUILD): the files off the hot paths share two units, core_sim (the
# plants and the scenario engine) and core_misc (statistics, CSV, the envelope and surfaces, the
# eq. (8) problem). The hot-path files — the indices, the analytic laws, SinCos4, the
# classification, the array model — are compiled one by one, as before: GCC inlines differently
# in a large unit (its growth limits are per unit), and with them in unity units lee_V3 took
# 3.9 % and V1_hessian 5.7 % more instructions (tools/hot_path_counts.sh,
# docs/performance.md#build-time). A new file under sim/ or dynamics/ joins core_sim.
set_target_properties(cmglab_core PROPERTIES UNITY_BUILD_MODE GROUP)
foreach(f IN LISTS CMGLAB_CORE_SOURCES)
  if(f MATCHES "/src/(sim|dynamics)/")
    set_source_files_properties(${f} PROPERTIES UNITY_GROUP core_sim)
  elseif(f MATCHES "/src/(stats|io)/|/src/(util|finite_difference)\\.cpp$|/singularity/(envelope|surfaces)\\.cpp$|/steering/(problem|solver|formulation|eq8_formulation)\\.cpp$")
    set_source_files_properties(${f} PROPERTIES UNITY_GROUP core_misc)
  endif()
endforeach()
# Compiled on their own in a unity build: their explicitly instantiated loops pass lambdas that
# capture types of the file's anonymous namespace to header templates (Rk4Interval), which GCC
# flags (-Wsubobject-linkage) once the file is included into a unity source.
set_source_files_properties(src/sim/attitude_simulation.cpp src/sim/spacecraft_servo_loop.cpp
                            src/sim/torque_batch4.cpp
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
