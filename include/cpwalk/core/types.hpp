#pragma once
// One Eigen convention for the whole library: aliases, fixed-size types for 2-D/3-D quantities,
// Eigen::Ref for inputs. No `using namespace` in headers.

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace cpwalk {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using RefVecX = Eigen::Ref<VecX>;
using CRefVecX = Eigen::Ref<const VecX>;
using CRefMatX = Eigen::Ref<const MatX>;

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Planar pose on the ground: position (m) and yaw (rad), world frame unless stated.
struct Pose2 {
  double x = 0.0;    ///< m
  double y = 0.0;    ///< m
  double yaw = 0.0;  ///< rad
  Vec2 position() const { return {x, y}; }
  bool operator==(const Pose2&) const = default;
};

/// Rotation of the plane by `yaw` (rad): R(θ) = [cos −sin; sin cos].
inline Mat2 rotation2(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Mat2 r;
  r << c, -s, s, c;
  return r;
}

/// Angle wrapped to (−π, π].
inline double wrap_angle(double a) {
  constexpr double kPi = 3.14159265358979323846;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

/// Which foot carries the robot. The integer values are the ones written in log.csv.
enum class Support : int { kLeft = 0, kRight = 1, kDouble = 2 };

inline Support other_foot(Support s) {
  return s == Support::kLeft ? Support::kRight : Support::kLeft;
}

}  // namespace cpwalk
