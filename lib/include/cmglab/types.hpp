// Fixed- and dynamic-size Eigen aliases used throughout cmglab.
//
// Every algorithm is a template on the number of CMGs N. N = 4 (the paper's pyramid) runs on
// fixed-size matrices and allocates nothing per evaluation; N = kDynamic serves any array.
#pragma once

#include <Eigen/Core>

namespace cmglab {

inline constexpr int kDynamic = Eigen::Dynamic;

template <int N>
using VecN = Eigen::Matrix<double, N, 1>;
template <int N>
using MatN = Eigen::Matrix<double, N, N>;
template <int N>
using Mat3N = Eigen::Matrix<double, 3, N>;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

}  // namespace cmglab
