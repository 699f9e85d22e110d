#pragma once
/// @file
/// @brief Basic types: one Eigen convention for the whole library, planar poses, support feet.
///
/// Aliases, fixed-size types for 2-D/3-D quantities, Eigen::Ref for inputs. No `using namespace`
/// in headers.

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace cpwalk {

using Vec2 = Eigen::Vector2d;             ///< 2-D vector (horizontal plane)
using Vec3 = Eigen::Vector3d;             ///< 3-D vector
using Mat2 = Eigen::Matrix2d;             ///< 2×2 matrix
using Mat3 = Eigen::Matrix3d;             ///< 3×3 matrix
using VecX = Eigen::VectorXd;             ///< dynamic-size vector
using MatX = Eigen::MatrixXd;             ///< dynamic-size matrix
using RefVecX = Eigen::Ref<VecX>;         ///< writable view of a vector (output argument)
using CRefVecX = Eigen::Ref<const VecX>;  ///< read-only view of a vector (input argument)
using CRefMatX = Eigen::Ref<const MatX>;  ///< read-only view of a matrix (input argument)

/// @brief +∞ (an absent upper bound; −kInf an absent lower bound).
inline constexpr double kInf = std::numeric_limits<double>::infinity();
/// @brief Quiet NaN (a value not computed).
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// @brief Planar pose on the ground: position (m) and yaw (rad), world frame unless stated.
struct Pose2 {
  double x = 0.0;    ///< m
  double y = 0.0;    ///< m
  double yaw = 0.0;  ///< rad
  /** @brief The position (x, y), m. */
  Vec2 position() const { return {x, y}; }
  /** @brief Field-wise equality. */
  bool operator==(const Pose2&) const = default;
};

/// @brief Rotation of the plane by `yaw` (rad): R(θ) = [cos −sin; sin cos].
inline Mat2 rotation2(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Mat2 r;
  r << c, -s, s, c;
  return r;
}

/// @brief Angle `a` (rad) wrapped to (−π, π].
inline double wrap_angle(double a) {
  constexpr double kPi = 3.14159265358979323846;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

/// @brief Most footsteps in an MPC horizon (`steps_in_horizon`): the capacity of the MPCs' and the
/// controller's fixed-size arrays, and the bound of the setting's validation.
inline constexpr int kMaxSteps = 10;
/// @brief Fewest footsteps in an MPC horizon: with 2 the stride-averaged velocity rows (eq. 4,
/// 2·T_sp long) vanish for most of the step and nothing anchors the free end-of-horizon CP (the
/// ideal robot falls; `cpwalk bench --horizons`).
inline constexpr int kMinSteps = 3;

/// @brief Velocity command in the robot (CoM) frame.
struct VelocityCommand {
  double vx = 0.0;  ///< m/s, forward
  double vy = 0.0;  ///< m/s, left
  double wz = 0.0;  ///< rad/s, yaw rate
  /** @brief Field-wise equality. */
  bool operator==(const VelocityCommand&) const = default;
};

/// @brief Which foot carries the robot. The integer values are the ones written in log.csv.
enum class Support : int {
  kLeft = 0,   ///< single support on the left foot
  kRight = 1,  ///< single support on the right foot
  kDouble = 2  ///< double support (both feet)
};

/// @brief The other foot: kLeft ↔ kRight (kDouble gives kLeft).
inline Support other_foot(Support s) {
  return s == Support::kLeft ? Support::kRight : Support::kLeft;
}

}  // namespace cpwalk
