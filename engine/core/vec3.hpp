#pragma once
/// Vector types of the engine: Eigen fixed-size doubles. Every physical vector is SI.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dem {

using Vec3 = Eigen::Vector3d;     ///< a 3-vector (position [m], velocity [m s^-1], ...)
using Mat3 = Eigen::Matrix3d;     ///< a 3×3 matrix (rotation [1])
using Quat = Eigen::Quaterniond;  ///< a unit quaternion (orientation [1])

}  // namespace dem
