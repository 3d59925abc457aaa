// What the cell's set-up needs to know of a robot's geometry, apart from
// its ODE model: where the tool centre is for given joint angles, the
// joints that put it somewhere, and the tool Jacobian. Each robot gives one
// (PagillaKinematics in pagilla_arm.hpp); the warm-up and the start pose
// use it, never a robot's formulas inlined elsewhere. Setup path only.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

namespace hil::plant {

class RobotKinematics {
 public:
  virtual ~RobotKinematics() = default;
  virtual std::size_t joint_count() const noexcept = 0;
  /// Tool centre p_WT_W [m] at joint positions q_rad.
  virtual Eigen::Vector3d tool_position_W(std::span<const double> q_rad) const = 0;
  /// Joint positions [rad] that put the tool centre at p_W [m], on the same
  /// branch (elbow, assembly mode) as `near_q_rad`. Throws PlantConfigError
  /// if p_W is out of reach.
  virtual std::vector<double> joints_for_tool(const Eigen::Vector3d& p_W, std::span<const double> near_q_rad) const = 0;
  /// ∂p_WT_W/∂q (3 × joint_count) at q_rad: τ = Jᵀ f exerts f at the tool.
  virtual Eigen::MatrixXd tool_jacobian_W(std::span<const double> q_rad) const = 0;
};

}  // namespace hil::plant
