#pragma once
/// @file
/// @brief Bit-identical shortcuts for the kinematic copies of the IK and the state estimator
/// (docs/ik.md, "Speed"): the same MuJoCo arithmetic, less of it.

#include <mujoco/mujoco.h>

#include <vector>

namespace cpwalk::mujoco {

/// @brief A shallow copy of `model` (the same arrays, not owned, never to be deleted) with no
/// geoms and only the sites below `nsite`: mj_kinematics on it computes the bodies (and those
/// sites) exactly as on `model` and skips the rest. For a kinematic mjData that reads no geom.
mjModel kinematic_view(const mjModel* model, int nsite);

/// @brief mj_kinematics of what a kinematic copy's Jacobians and errors read: every body's
/// xpos, xquat, xmat, its joints' xanchor and xaxis, the inertial frames' positions xipos (not
/// ximat) and the sites below model->nsite (site_xpos, site_xmat); no geoms. The same
/// definitions as MuJoCo's (parent frame ∘ body offset ∘ each joint's motion; a hinge turns about
/// its anchor), inlined. False (and nothing computed) for a model with mocap bodies: use
/// mj_kinematics there.
bool body_kinematics(const mjModel* model, mjData* data);

/// @brief mj_comPos without the CoM-frame inertias (cinert): the subtree CoMs (subtree_com) and
/// the dofs' motion axes at the root's subtree CoM (cdof), from mj_kinematics's results, as
/// mj_comPos defines them: the mass-weighted sums of xipos up the tree, a hinge's
/// [axis; axis × (c − anchor)], a slide's [0; axis], a free or ball joint's body axes (the free
/// joint's translations the world axes). What the Jacobians of a kinematic copy need; no
/// allocation (`mass` is nbody scratch).
void com_positions(const mjModel* model, mjData* data, mjtNum* mass);

/// @brief The subtree-CoM Jacobian of one body, equal bit for bit to mj_jacSubtreeCom: the same
/// products and sums in the same order, over each body's dof chain only (mj_jacSubtreeCom zeroes
/// and accumulates a full 3 × nv Jacobian per body of the subtree). Needs mj_kinematics and
/// mj_comPos. No allocation after construction.
class SubtreeComJacobian {
 public:
  SubtreeComJacobian() = default;
  SubtreeComJacobian(const mjModel* model, int body);  ///< Bodies and dof chains of the subtree.
  /// @brief jacp: 3 × nv, row-major (as MuJoCo's).
  void compute(const mjModel* model, const mjData* data, mjtNum* jacp) const;

 private:
  int body_ = 0;
  std::vector<int> bodies_;       // the subtree's bodies that have dofs up their chain, ascending
  std::vector<int> chain_begin_;  // into chains_, bodies_.size() + 1 entries
  std::vector<int> chains_;       // each body's dofs, from its last dof back to the root
};

}  // namespace cpwalk::mujoco
