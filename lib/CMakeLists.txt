# The core: cluster model, indices, steering laws, simulations, dynamics. Eigen only.
# Every .cpp under src/ belongs to it (a new index or law is one new file).
file(GLOB_RECURSE CMGLAB_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cmglab_core ${CMGLAB_CORE_SOURCES})
target_include_directories(cmglab_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cmglab_core PUBLIC Eigen3::Eigen)
add_library(cmglab::core ALIAS cmglab_core)
# Compiled on their own in a unity build: their explicitly instantiated loops pass lambdas that
# capture types of the file's anonymous namespace to header templates (Rk4Interval), which GCC
# flags (-Wsubobject-linkage) once the file is included into a unity source.
set_source_files_properties(src/sim/attitude_simulation.cpp src/sim/spacecraft_servo_loop.cpp
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
