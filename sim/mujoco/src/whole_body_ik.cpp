// Whole-body IK: two-level differential IK on MuJoCo's Jacobians (docs/ik.md).

#include "cpwalk/mujoco/whole_body_ik.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "cpwalk/core/check.hpp"

namespace cpwalk::mujoco {

namespace {

// Rows of the level-1 task stack.
constexpr int kRowCom = 0;                 // CoM position (3)
constexpr int kRowLeftPosition = 3;        // left sole position (3)
constexpr int kRowLeftOrientation = 6;     // left sole orientation (3)
constexpr int kRowRightPosition = 9;       // right sole position (3)
constexpr int kRowRightOrientation = 12;   // right sole orientation (3)
constexpr int kRowPelvisOrientation = 15;  // pelvis orientation (3)
constexpr int kRows = 18;

// Regularisation of A Aᵀ in the null-space projector P = I − Aᵀ (A Aᵀ + εI)⁻¹ A.
constexpr double kProjectorEpsilon = 1e-10;
// Passes of "solve, lock the joints pushed out of their limits, solve again" per iteration.
constexpr int kLockPasses = 6;
// Iterations out: unreachable when the last kProgressWindow iterations reduced the weighted error
// by less than kProgressRatio.
constexpr int kProgressWindow = 5;
constexpr double kProgressRatio = 0.1;
// The posture step is halved whenever an iteration reduces the weighted level-1 error by less
// than this factor.
constexpr double kPostureBackoffRatio = 0.25;
// A joint closer than this to its (margin) bound is on the bound.
constexpr double kOnBound = 1e-9;

Mat3 rot_z(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Mat3 r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}

// MuJoCo's row-major xmat → Eigen.
Mat3 to_mat3(const mjtNum* xmat) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(xmat);
}

// Rotation vector (world frame) of R_target Rᵀ: the rotation that takes R onto R_target.
Vec3 orientation_error(const Mat3& target, const Mat3& r) {
  const Eigen::AngleAxisd aa(Eigen::Quaterniond(target * r.transpose()).normalized());
  double angle = aa.angle();
  Vec3 axis = aa.axis();
  if (angle > M_PI) {  // shortest rotation
    angle = 2.0 * M_PI - angle;
    axis = -axis;
  }
  return angle * axis;
}

bool finite3(const Vec3& v) { return v.allFinite(); }

int require_id(const mjModel* m, int type, const std::string& name, const char* what,
               const char* field) {
  const int id = name.empty() ? -1 : mj_name2id(m, type, name.c_str());
  if (id < 0)
    throw ConfigError(std::string("WholeBodyIk: the model has no ") + what + " named '" + name +
                      "' (WholeBodyIkSettings::" + field + ")");
  return id;
}

}  // namespace

const char* to_string(IkStatus s) {
  switch (s) {
    case IkStatus::kConverged:
      return "converged";
    case IkStatus::kMaxIterations:
      return "max_iterations";
    case IkStatus::kUnreachable:
      return "unreachable";
    case IkStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

WholeBodyIk::WholeBodyIk(const mjModel* model, WholeBodyIkSettings settings)
    : model_(model), settings_(std::move(settings)) {
  if (model_ == nullptr) throw ConfigError("WholeBodyIk: model = null: expected an mjModel");
  validate_settings();
  resolve_model_names();
  set_up_posture_and_limits();
  allocate_workspace();
  resolve_torso_yaw_sign();
}

// The torso-yaw joint's sense: +1 when its axis points up along the pelvis z axis at the
// posture, −1 when it points down (iCub's torso_yaw, models/icub/README.md), so that a positive
// IkTargets::torso_yaw always turns the chest counter-clockwise about the world's +z.
void WholeBodyIk::resolve_torso_yaw_sign() {
  if (torso_yaw_jnt_ < 0) return;
  mjData* d = data_.get();
  std::copy(posture_.data(), posture_.data() + nq_, d->qpos);
  mj_kinematics(model_, d);
  const mjtNum* axis = d->xaxis + 3 * torso_yaw_jnt_;
  const mjtNum* r = d->xmat + 9 * pelvis_;  // row-major: the z axis is column 2
  const double up = axis[0] * r[2] + axis[1] * r[5] + axis[2] * r[8];
  if (std::abs(up) < 0.9)
    throw ConfigError("WholeBodyIk: joint '" + settings_.torso_yaw_joint +
                      "' (torso_yaw_joint): axis · pelvis z = " + format_number(up) +
                      " at the posture: expected a vertical axis (|·| >= 0.9)");
  torso_yaw_sign_ = up > 0 ? 1.0 : -1.0;
}

void WholeBodyIk::validate_settings() const {
  const auto& s = settings_;
  require_positive("WholeBodyIkSettings::com_weight", s.com_weight);
  require_positive("WholeBodyIkSettings::foot_position_weight", s.foot_position_weight);
  require_positive("WholeBodyIkSettings::foot_orientation_weight", s.foot_orientation_weight);
  require_positive("WholeBodyIkSettings::pelvis_orientation_weight", s.pelvis_orientation_weight);
  require_range("WholeBodyIkSettings::posture_weight", s.posture_weight, 0.0, 1.0);
  require_nonnegative("WholeBodyIkSettings::posture_max_step", s.posture_max_step);
  require_positive("WholeBodyIkSettings::damping", s.damping);
  require_nonnegative("WholeBodyIkSettings::damping_error_gain", s.damping_error_gain);
  require_int_range("WholeBodyIkSettings::max_iterations", s.max_iterations, 0, 100000);
  require_positive("WholeBodyIkSettings::position_tolerance", s.position_tolerance);
  require_positive("WholeBodyIkSettings::orientation_tolerance", s.orientation_tolerance);
  require_positive("WholeBodyIkSettings::max_step", s.max_step);
  require_range("WholeBodyIkSettings::stall_ratio", s.stall_ratio, 0.0, 1.0);
  require_int_range("WholeBodyIkSettings::stall_iterations", s.stall_iterations, 1, 100000);
  require_nonnegative("WholeBodyIkSettings::joint_limit_margin", s.joint_limit_margin);

  require_range("WholeBodyIkSettings::upper_body_mobility", s.upper_body_mobility, 1e-3, 1.0);
}

void WholeBodyIk::resolve_model_names() {
  const auto& s = settings_;
  left_site_ = require_id(model_, mjOBJ_SITE, s.left_sole_site, "site", "left_sole_site");
  right_site_ = require_id(model_, mjOBJ_SITE, s.right_sole_site, "site", "right_sole_site");
  pelvis_ = require_id(model_, mjOBJ_BODY, s.pelvis_body, "body", "pelvis_body");
  const int free = require_id(model_, mjOBJ_JOINT, s.free_joint, "joint", "free_joint");
  if (model_->jnt_type[free] != mjJNT_FREE || model_->jnt_bodyid[free] != pelvis_)
    throw ConfigError("WholeBodyIk: joint '" + s.free_joint +
                      "' (free_joint) must be the free "
                      "joint of body '" +
                      s.pelvis_body + "'");
  if (model_->body_parentid[pelvis_] != 0)
    throw ConfigError("WholeBodyIk: body '" + s.pelvis_body +
                      "' (pelvis_body) must be a child of the world");
  free_qadr_ = model_->jnt_qposadr[free];
  free_vadr_ = model_->jnt_dofadr[free];
  mobility_.setConstant(model_->nv, s.upper_body_mobility);
  mobility_.segment<6>(free_vadr_).setOnes();
  for (const auto& name : s.leg_joints) {
    const int j = require_id(model_, mjOBJ_JOINT, name, "joint", "leg_joints");
    const int dofs = model_->jnt_type[j] == mjJNT_BALL   ? 3
                     : model_->jnt_type[j] == mjJNT_FREE ? 6
                                                         : 1;
    mobility_.segment(model_->jnt_dofadr[j], dofs).setOnes();
  }
  if (!s.torso_yaw_joint.empty()) {
    const int j = require_id(model_, mjOBJ_JOINT, s.torso_yaw_joint, "joint", "torso_yaw_joint");
    if (model_->jnt_type[j] != mjJNT_HINGE)
      throw ConfigError("WholeBodyIk: joint '" + s.torso_yaw_joint +
                        "' (torso_yaw_joint) must be a hinge");
    torso_yaw_qadr_ = model_->jnt_qposadr[j];
    torso_yaw_jnt_ = j;
  }
}

void WholeBodyIk::set_up_posture_and_limits() {
  const auto& s = settings_;
  nq_ = model_->nq;
  nv_ = model_->nv;

  // Posture reference: settings, else keyframe, else qpos0.
  posture_ = VecX::Map(model_->qpos0, nq_);
  if (s.posture.size() > 0) {
    if (s.posture.size() != nq_)
      fail_field("WholeBodyIkSettings::posture.size()", std::to_string(s.posture.size()),
                 "the model's nq = " + std::to_string(nq_));
    if (!s.posture.allFinite())
      throw ConfigError("WholeBodyIkSettings::posture: expected finite values");
    posture_ = s.posture;
  } else if (!s.posture_keyframe.empty()) {
    const int key = mj_name2id(model_, mjOBJ_KEY, s.posture_keyframe.c_str());
    if (key >= 0) posture_ = VecX::Map(model_->key_qpos + key * nq_, nq_);
  }

  // 1-DoF joints: limits (with margin) and posture.
  for (int j = 0; j < model_->njnt; ++j) {
    const int type = model_->jnt_type[j];
    if (type != mjJNT_HINGE && type != mjJNT_SLIDE) continue;
    if (!model_->jnt_limited[j]) continue;
    double lo = model_->jnt_range[2 * j] + s.joint_limit_margin;
    double hi = model_->jnt_range[2 * j + 1] - s.joint_limit_margin;
    if (lo > hi) lo = hi = 0.5 * (model_->jnt_range[2 * j] + model_->jnt_range[2 * j + 1]);
    lim_qadr_.push_back(model_->jnt_qposadr[j]);
    lim_vadr_.push_back(model_->jnt_dofadr[j]);
    lim_lo_.push_back(lo);
    lim_hi_.push_back(hi);
  }
  clamp_to_limits(posture_.data());
  posture_target_ = posture_;
}

void WholeBodyIk::allocate_workspace() {
  const auto& s = settings_;
  data_.reset(mj_makeData(model_));
  if (!data_) throw ConfigError("WholeBodyIk: mj_makeData failed");
  kin_model_ = kinematic_view(model_, std::max(left_site_, right_site_) + 1);
  kin_qpos_.setZero(nq_);
  subtree_mass_.assign(model_->nbody, 0.0);
  resolve_task_supports();

  sqrt_w_.segment<3>(kRowCom).setConstant(std::sqrt(s.com_weight));
  sqrt_w_.segment<3>(kRowLeftPosition).setConstant(std::sqrt(s.foot_position_weight));
  sqrt_w_.segment<3>(kRowLeftOrientation).setConstant(std::sqrt(s.foot_orientation_weight));
  sqrt_w_.segment<3>(kRowRightPosition).setConstant(std::sqrt(s.foot_position_weight));
  sqrt_w_.segment<3>(kRowRightOrientation).setConstant(std::sqrt(s.foot_orientation_weight));
  sqrt_w_.segment<3>(kRowPelvisOrientation).setConstant(std::sqrt(s.pelvis_orientation_weight));

  a_.setZero(kRows, nv_);
  error_.setZero();
  b_.setZero();
  m_.setZero();
  m_damped_.setZero();
  y_.setZero();
  rhs_.setZero();
  fixed_step_.setZero(nv_);
  dq_.setZero(nv_);
  dq_posture_.setZero(nv_);
  projected_.setZero(nv_);
  posture_err_.setZero(nv_);
  locked_.assign(nv_, 0);
  result_.qpos = posture_;
}

WholeBodyIk::~WholeBodyIk() = default;
WholeBodyIk::WholeBodyIk(WholeBodyIk&&) noexcept = default;
WholeBodyIk& WholeBodyIk::operator=(WholeBodyIk&&) noexcept = default;

void WholeBodyIk::clamp_to_limits(double* qpos) const {
  for (std::size_t i = 0; i < lim_qadr_.size(); ++i)
    qpos[lim_qadr_[i]] = std::clamp(qpos[lim_qadr_[i]], lim_lo_[i], lim_hi_[i]);
}

IkTargets WholeBodyIk::forward(const double* qpos) {
  mjData* d = data_.get();
  kin_valid_ = false;  // full-model kinematics of another qpos below
  std::copy(qpos, qpos + nq_, d->qpos);
  mj_kinematics(model_, d);
  mj_comPos(model_, d);
  IkTargets t;
  t.com = Vec3::Map(d->subtree_com + 3 * pelvis_);
  t.left_sole.position = Vec3::Map(d->site_xpos + 3 * left_site_);
  t.right_sole.position = Vec3::Map(d->site_xpos + 3 * right_site_);
  const auto yaw_of = [](const mjtNum* xmat) { return std::atan2(xmat[3], xmat[0]); };
  t.left_sole.yaw = yaw_of(d->site_xmat + 9 * left_site_);
  t.right_sole.yaw = yaw_of(d->site_xmat + 9 * right_site_);
  t.pelvis_yaw = yaw_of(d->xmat + 9 * pelvis_);
  return t;
}

void WholeBodyIk::evaluate(const IkTargets& t) {
  mjData* d = data_.get();
  // The bodies and the sole sites only (kinematic_view: no geoms; body_kinematics and
  // com_positions: what the Jacobians and errors read, fast_kinematics.hpp); not again for the
  // qpos they are already of (the seed is usually the last call's solution).
  if (!kin_valid_ || std::memcmp(kin_qpos_.data(), d->qpos, sizeof(mjtNum) * nq_) != 0) {
    if (!body_kinematics(&kin_model_, d)) mj_kinematics(&kin_model_, d);
    com_positions(&kin_model_, d, subtree_mass_.data());  // mj_comPos less the inertias
    std::copy(d->qpos, d->qpos + nq_, kin_qpos_.data());
    kin_valid_ = true;
  }
  // CoM (rows 0-2), sole positions (3-5, 9-11): target − current.
  error_.segment<3>(kRowCom) = t.com - Vec3::Map(d->subtree_com + 3 * pelvis_);
  error_.segment<3>(kRowLeftPosition) =
      t.left_sole.position - Vec3::Map(d->site_xpos + 3 * left_site_);
  error_.segment<3>(kRowRightPosition) =
      t.right_sole.position - Vec3::Map(d->site_xpos + 3 * right_site_);
  // Orientations (6-8, 12-14, 15-17): rotation vector of R_target Rᵀ, world frame.
  error_.segment<3>(kRowLeftOrientation) =
      orientation_error(target_rotation_[0], to_mat3(d->site_xmat + 9 * left_site_));
  error_.segment<3>(kRowRightOrientation) =
      orientation_error(target_rotation_[1], to_mat3(d->site_xmat + 9 * right_site_));
  error_.segment<3>(kRowPelvisOrientation) =
      orientation_error(target_rotation_[2], to_mat3(d->xmat + 9 * pelvis_));
  b_ = sqrt_w_.cwiseProduct(error_);

  result_.com_error = error_.segment<3>(kRowCom).norm();
  result_.left_foot_position_error = error_.segment<3>(kRowLeftPosition).norm();
  result_.left_foot_orientation_error = error_.segment<3>(kRowLeftOrientation).norm();
  result_.right_foot_position_error = error_.segment<3>(kRowRightPosition).norm();
  result_.right_foot_orientation_error = error_.segment<3>(kRowRightOrientation).norm();
  result_.pelvis_orientation_error = error_.segment<3>(kRowPelvisOrientation).norm();
}

bool WholeBodyIk::converged() const {
  const double p = settings_.position_tolerance, r = settings_.orientation_tolerance;
  return result_.com_error < p && result_.left_foot_position_error < p &&
         result_.right_foot_position_error < p && result_.left_foot_orientation_error < r &&
         result_.right_foot_orientation_error < r && result_.pelvis_orientation_error < r;
}

// ---- solve(): the phases (docs/ik.md) ----

bool WholeBodyIk::reject_invalid(const IkTargets& t, const double* qpos_seed) {
  const bool valid = finite3(t.com) && finite3(t.left_sole.position) &&
                     finite3(t.right_sole.position) && std::isfinite(t.left_sole.yaw) &&
                     std::isfinite(t.right_sole.yaw) && std::isfinite(t.pelvis_yaw) &&
                     (!t.torso_yaw || std::isfinite(*t.torso_yaw));
  const bool seed_valid =
      qpos_seed == nullptr ||
      std::all_of(qpos_seed, qpos_seed + nq_, [](double v) { return std::isfinite(v); });
  if (valid && seed_valid) return false;
  if (qpos_seed != nullptr && seed_valid)
    std::copy(qpos_seed, qpos_seed + nq_, result_.qpos.data());
  result_.status = IkStatus::kInvalidInput;
  result_.com_error = result_.left_foot_position_error = result_.right_foot_position_error = kNaN;
  result_.left_foot_orientation_error = result_.right_foot_orientation_error =
      result_.pelvis_orientation_error = kNaN;
  return true;
}

void WholeBodyIk::seed(const IkTargets& t, const double* qpos_seed) {
  mjData* d = data_.get();
  if (qpos_seed != nullptr)
    std::copy(qpos_seed, qpos_seed + nq_, d->qpos);
  else
    std::copy(result_.qpos.data(), result_.qpos.data() + nq_, d->qpos);
  mj_normalizeQuat(model_, d->qpos);
  clamp_to_limits(d->qpos);
  // The targets' rotations (the same for every iteration of the call).
  target_rotation_[0] = rot_z(t.left_sole.yaw);
  target_rotation_[1] = rot_z(t.right_sole.yaw);
  target_rotation_[2] = rot_z(t.pelvis_yaw);
  // Posture target: the torso-yaw joint follows the trunk yaw relative to the pelvis.
  if (torso_yaw_qadr_ >= 0)
    posture_target_[torso_yaw_qadr_] =
        t.torso_yaw ? torso_yaw_sign_ * wrap_angle(*t.torso_yaw - t.pelvis_yaw)
                    : posture_[torso_yaw_qadr_];
}

namespace {

// The dofs of `body`'s chain (mj_jac's: from the first ancestor with dofs back to the root).
std::vector<char> chain_dofs(const mjModel* m, int body) {
  std::vector<char> in(m->nv, 0);
  while (body && !m->body_dofnum[body]) body = m->body_parentid[body];
  if (!body) return in;
  for (int i = m->body_dofadr[body] + m->body_dofnum[body] - 1; i >= 0; i = m->dof_parentid[i])
    in[i] = 1;
  return in;
}

// The runs of consecutive dofs marked in `in`.
template <class Range>
std::vector<Range> runs_of(const std::vector<char>& in) {
  std::vector<Range> runs;
  for (int v = 0; v < static_cast<int>(in.size()); ++v) {
    if (!in[v]) continue;
    if (runs.empty() || runs.back().begin + runs.back().size != v) runs.push_back({v, 0});
    ++runs.back().size;
  }
  return runs;
}

}  // namespace

// Where each task block's Jacobian can be nonzero: the CoM on the pelvis subtree's dofs (its
// bodies' chains), a sole site's and the pelvis's on their body's chain (mj_jac). A Aᵀ, Aᵀ y
// and A p then skip the exact zeros (the arms are not in a sole's chain, the legs not in the
// other sole's, the pelvis's is the free joint's): the same sums less their zero terms.
void WholeBodyIk::resolve_task_supports() {
  const mjModel* m = model_;
  std::vector<char> com(nv_, 0);
  for (int v = 0; v < nv_; ++v) {
    int b = m->dof_bodyid[v];
    while (b > pelvis_) b = m->body_parentid[b];
    if (b != pelvis_) continue;
    com[v] = 1;
    com_dofs_.push_back(v);
    com_mass_ratio_.push_back(m->body_subtreemass[m->dof_bodyid[v]] / m->body_subtreemass[pelvis_]);
  }
  const std::vector<char> left = chain_dofs(m, m->site_bodyid[left_site_]);
  const std::vector<char> right = chain_dofs(m, m->site_bodyid[right_site_]);
  const std::vector<char> pelvis = chain_dofs(m, pelvis_);
  const std::vector<char>* in[kTaskBlocks] = {&com, &left, &left, &right, &right, &pelvis};
  for (int i = 0; i < kTaskBlocks; ++i) support_[i] = runs_of<DofRange>(*in[i]);
  for (int i = 0; i < kTaskBlocks; ++i)
    for (int j = i; j < kTaskBlocks; ++j) {
      std::vector<char> both(nv_, 0);
      for (int v = 0; v < nv_; ++v) both[v] = (*in[i])[v] && (*in[j])[v];
      for (const DofRange& r : runs_of<DofRange>(both)) shared_.push_back({i, j, r});
    }
}

// The CoM rows (0-2) of J: mj_jacSubtreeCom's Σ_b m_b J_b(xipos_b) / M regrouped per dof. The
// bodies whose chain holds dof v are the subtree of v's body k, so column v is
// (M_k / M) (cdof_lin_v + cdof_ang_v × (subtree_com_k − c)), c the root's subtree CoM (cdof's
// reference point): O(nv) instead of a sum over every body's chain.
void WholeBodyIk::com_rows(const mjData* d) {
  const Vec3 c = Vec3::Map(d->subtree_com + 3 * model_->body_rootid[pelvis_]);
  const Vec3 w = sqrt_w_.segment<3>(kRowCom);
  for (std::size_t k = 0; k < com_dofs_.size(); ++k) {
    const int v = com_dofs_[k];
    const mjtNum* cdof = d->cdof + 6 * v;
    const Vec3 offset = Vec3::Map(d->subtree_com + 3 * model_->dof_bodyid[v]) - c;
    const Vec3 lin = Vec3::Map(cdof + 3) + Vec3::Map(cdof).cross(offset);
    a_.col(v).segment<3>(kRowCom) = (com_mass_ratio_[k] * lin).cwiseProduct(w) * mobility_[v];
  }
}

// The rows of a point of `body` (mj_jac: cdof_lin + cdof_ang × (point − c) and cdof_ang, on the
// body's dof chain), scaled: the position rows at `row_p` (-1: none), the rotation rows at
// `row_r`.
void WholeBodyIk::point_rows(const mjData* d, int body, const mjtNum* point, int row_p, int row_r) {
  const Vec3 offset = Vec3::Map(point) - Vec3::Map(d->subtree_com + 3 * model_->body_rootid[body]);
  const Vec3 wr = sqrt_w_.segment<3>(row_r);
  for (const DofRange& r : support_[row_r / 3])
    for (int v = r.begin; v < r.begin + r.size; ++v) {
      const Vec3 ang = Vec3::Map(d->cdof + 6 * v);
      a_.col(v).segment<3>(row_r) = ang.cwiseProduct(wr) * mobility_[v];
      if (row_p < 0) continue;
      const Vec3 lin = Vec3::Map(d->cdof + 6 * v + 3) + ang.cross(offset);
      a_.col(v).segment<3>(row_p) = lin.cwiseProduct(sqrt_w_.segment<3>(row_p)) * mobility_[v];
    }
}

void WholeBodyIk::build_jacobian() {
  const mjData* d = data_.get();
  // ---- level-1 Jacobian A = √W J D (18 × nv): rows by the task weights, columns by the joint
  // mobility, on the blocks' supports (the rest stays zero) ----
  com_rows(d);  // CoM (rows 0-2): the subtree CoM of the root body
  // Left sole position (3-5) and orientation (6-8); right sole (9-11, 12-14).
  point_rows(d, model_->site_bodyid[left_site_], d->site_xpos + 3 * left_site_, kRowLeftPosition,
             kRowLeftOrientation);
  point_rows(d, model_->site_bodyid[right_site_], d->site_xpos + 3 * right_site_, kRowRightPosition,
             kRowRightOrientation);
  // Pelvis orientation (15-17): rotational Jacobian of the pelvis body.
  point_rows(d, pelvis_, d->xpos + 3 * pelvis_, -1, kRowPelvisOrientation);
}

// A Aᵀ over the blocks' common supports (the other terms are exact zeros).
void WholeBodyIk::gram() {
  m_.setZero();
  for (const SharedRange& s : shared_)
    m_.block<3, 3>(3 * s.i, 3 * s.j).noalias() +=
        a_.block(3 * s.i, s.dofs.begin, 3, s.dofs.size)
            .lazyProduct(a_.block(3 * s.j, s.dofs.begin, 3, s.dofs.size).transpose());
  for (int i = 0; i < kTaskBlocks; ++i)
    for (int j = i + 1; j < kTaskBlocks; ++j)
      m_.block<3, 3>(3 * j, 3 * i) = m_.block<3, 3>(3 * i, 3 * j).transpose();
}

// out = Aᵀ y (nv), over the supports.
void WholeBodyIk::transpose_times(const TaskVector& y, VecX& out) const {
  out.setZero();
  for (int i = 0; i < kTaskBlocks; ++i) {
    const Vec3 yi = y.segment<3>(3 * i);
    for (const DofRange& r : support_[i])
      for (int v = r.begin; v < r.begin + r.size; ++v)
        out[v] += a_.col(v).segment<3>(3 * i).dot(yi);
  }
}

// out = A x (18), over the supports.
void WholeBodyIk::times(const VecX& x, TaskVector& out) const {
  for (int i = 0; i < kTaskBlocks; ++i) {
    Vec3 sum = Vec3::Zero();
    for (const DofRange& r : support_[i])
      for (int v = r.begin; v < r.begin + r.size; ++v) sum += a_.col(v).segment<3>(3 * i) * x[v];
    out.segment<3>(3 * i) = sum;
  }
}

void WholeBodyIk::posture_error(double posture_scale) {
  const auto& s = settings_;
  const mjData* d = data_.get();
  // Posture error of the 1-DoF joints (rad), clipped; the free joint gets none.
  posture_err_.setZero();
  for (int j = 0; j < model_->njnt; ++j) {
    const int type = model_->jnt_type[j];
    if (type != mjJNT_HINGE && type != mjJNT_SLIDE) continue;
    const int qa = model_->jnt_qposadr[j], va = model_->jnt_dofadr[j];
    posture_err_[va] =
        posture_scale * std::clamp(s.posture_weight * (posture_target_[qa] - d->qpos[qa]),
                                   -s.posture_max_step, s.posture_max_step);
  }
}

void WholeBodyIk::two_level_step(double lambda2) {
  // Level 1: dq1 = D Aᵀ (A Aᵀ + λ²I)⁻¹ √W e.
  gram();
  m_damped_ = m_;
  m_damped_.diagonal().array() += lambda2;
  llt_.compute(m_damped_);
  y_ = rhs_;
  llt_.solveInPlace(y_);
  transpose_times(y_, dq_);
  dq_.array() *= mobility_.array();
  dq_ += fixed_step_;
  // Level 2: posture p projected on the null space of J in the D⁻² metric:
  //   p − D Aᵀ (A Aᵀ + εI)⁻¹ A D⁻¹ p.
  dq_posture_ = posture_err_.cwiseQuotient(mobility_);
  for (int v = 0; v < nv_; ++v)
    if (locked_[v]) dq_posture_[v] = 0.0;
  m_damped_ = m_;
  m_damped_.diagonal().array() += kProjectorEpsilon;
  llt_.compute(m_damped_);
  times(dq_posture_, y_);
  llt_.solveInPlace(y_);
  transpose_times(y_, projected_);
  dq_posture_ -= projected_;
  dq_posture_.array() *= mobility_.array();
  dq_ += dq_posture_;
}

bool WholeBodyIk::lock_joints_past_limits() {
  // Joints that the step would take past a bound: fix their step to reach the bound exactly,
  // remove them from the least squares (their motion moves to the right-hand side).
  const mjData* d = data_.get();
  bool newly_locked = false;
  for (std::size_t i = 0; i < lim_qadr_.size(); ++i) {
    const int v = lim_vadr_[i];
    if (locked_[v]) continue;
    const double q = d->qpos[lim_qadr_[i]];
    const double step = q + dq_[v] < lim_lo_[i]   ? lim_lo_[i] - q
                        : q + dq_[v] > lim_hi_[i] ? lim_hi_[i] - q
                                                  : kNaN;
    if (std::isnan(step)) continue;
    locked_[v] = 1;
    fixed_step_[v] = step;
    rhs_.noalias() -= a_.col(v) * (step / mobility_[v]);
    a_.col(v).setZero();
    newly_locked = true;
  }
  return newly_locked;
}

void WholeBodyIk::step_within_limits(double lambda2) {
  std::fill(locked_.begin(), locked_.end(), 0);
  fixed_step_.setZero();
  rhs_ = b_;
  // Solve, lock the joints pushed out of their limits, solve again.
  for (int pass = 0; pass < kLockPasses; ++pass) {
    two_level_step(lambda2);
    if (!lock_joints_past_limits()) break;
  }
  // Largest step: scale the whole step (keeps its direction).
  mjData* d = data_.get();
  const double largest = dq_.cwiseAbs().maxCoeff();
  if (largest > settings_.max_step) dq_ *= settings_.max_step / largest;
  mj_integratePos(model_, d->qpos, dq_.data(), 1.0);
  mj_normalizeQuat(model_, d->qpos);
  clamp_to_limits(d->qpos);
}

IkStatus WholeBodyIk::iterate(const IkTargets& t) {
  const auto& s = settings_;
  double previous_cost = kInf;
  int stalled = 0;
  double posture_scale = 1.0;
  double cost_history[kProgressWindow] = {};
  for (int it = 0;; ++it) {
    evaluate(t);
    const double cost = b_.squaredNorm();
    if (converged()) return IkStatus::kConverged;
    stalled = cost > (1.0 - s.stall_ratio) * previous_cost ? stalled + 1 : 0;
    // The posture backs off while level 1 converges slowly (its step, exact in the null space
    // of the current Jacobian, disturbs level 1 at second order and when limits switch).
    if (cost > kPostureBackoffRatio * previous_cost) posture_scale *= 0.5;
    previous_cost = std::min(previous_cost, cost);
    if (stalled >= s.stall_iterations) return IkStatus::kUnreachable;
    if (it >= s.max_iterations) {
      // Out of iterations: unreachable when the last kProgressWindow iterations reduced the
      // weighted error by less than kProgressRatio (progress too slow to get there).
      if (it >= kProgressWindow &&
          cost > (1.0 - kProgressRatio) * cost_history[(it - kProgressWindow) % kProgressWindow])
        return IkStatus::kUnreachable;
      return IkStatus::kMaxIterations;
    }
    cost_history[it % kProgressWindow] = cost;
    build_jacobian();
    // Levenberg-Marquardt damping: λ² = λ0² + k·Σ w‖e‖².
    const double lambda2 = s.damping * s.damping + s.damping_error_gain * cost;
    posture_error(posture_scale);
    step_within_limits(lambda2);
    result_.iterations = it + 1;
  }
}

const IkResult& WholeBodyIk::solve(const IkTargets& t, const double* qpos_seed) {
  const auto start = std::chrono::steady_clock::now();
  result_.iterations = 0;
  result_.joints_at_limit = 0;
  if (!reject_invalid(t, qpos_seed)) {
    seed(t, qpos_seed);
    const IkStatus status = iterate(t);
    const mjData* d = data_.get();
    for (std::size_t i = 0; i < lim_qadr_.size(); ++i) {
      const double q = d->qpos[lim_qadr_[i]];
      if (q <= lim_lo_[i] + kOnBound || q >= lim_hi_[i] - kOnBound) ++result_.joints_at_limit;
    }
    std::copy(d->qpos, d->qpos + nq_, result_.qpos.data());
    result_.status = status;
    have_solution_ = true;
  }
  result_.solve_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result_;
}

}  // namespace cpwalk::mujoco
