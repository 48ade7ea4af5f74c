# The core: cluster model, indices, steering laws, dynamics. Eigen only.
add_library(cmglab_core
  src/model/array.cpp
  src/finite_difference.cpp
  src/indices/intermediates.cpp
  src/indices/registry.cpp
  src/indices/v1_condition_number.cpp
  src/indices/v2_log_sigma_min.cpp
  src/indices/v3_log_det.cpp
  src/indices/v4_sigma_min.cpp
  src/indices/v5_det.cpp
  src/indices/v6_sigma_gap.cpp
  src/indices/v7_gram.cpp
)
target_include_directories(cmglab_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cmglab_core PUBLIC Eigen3::Eigen)
add_library(cmglab::core ALIAS cmglab_core)
