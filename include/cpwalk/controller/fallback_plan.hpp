#pragma once
/// @file
/// @brief The walking controller's fallback plan (state, changes every cycle): the last safe
/// plan of the translation QP, its age, and the fallback ladder that acts when a QP fails or the
/// input is invalid (docs/formulation.md, "Infeasible or failed QP"): the plan shifted by one cycle
/// per cycle for at most kMaxPlanAge cycles, then the ZMP at the point of the support polygon
/// closest to the CP, then (the state unusable) the last ZMP held.

#include "cpwalk/core/types.hpp"
#include "cpwalk/model/lipm.hpp"
#include "cpwalk/model/support_polygon.hpp"
#include "cpwalk/mpc/translation_mpc.hpp"

namespace cpwalk {

/// @brief The rung of the fallback ladder that acted.
enum class FallbackRung : int {
  kShiftedPlan = 0,   ///< the last safe plan, shifted by its age
  kCapturePoint = 1,  ///< ZMP at the point of the support closest to the CP
  kHoldZmp = 2,       ///< no usable state: the ZMP reference held, CoM and CP references unchanged
};

/// @brief ZMP, CoM and CP references of one cycle (world frame, m).
struct FallbackReference {
  Vec2 zmp{0, 0};  ///< over [t, t+T]
  Vec2 com{0, 0};  ///< at t+T
  Vec2 cp{0, 0};   ///< at t+T
};

/// @brief The fallback plan (see the file comment).
class FallbackPlan {
 public:
  /// @brief Cycles the last safe plan is used for after it was made.
  static constexpr int kMaxPlanAge = 5;

  /// @brief Allocates room for plans of up to `horizon_samples` samples.
  explicit FallbackPlan(int horizon_samples);
  /// @brief Keeps a solved plan (its first `plan.samples` samples) as the last safe one, age 0.
  void keep(const TranslationMpcResult& plan);
  /// @brief No plan (standing: the balance law has none).
  void clear() { len_ = 0; }
  int length() const { return len_; }  ///< samples of the kept plan (0: none)
  int age() const { return age_; }     ///< cycles since the plan was made

  /// @brief One cycle of the ladder: ages the plan by one cycle; while it is at most kMaxPlanAge
  /// cycles old and long enough, `ref` is its sample at that age. Else, when `support` is given
  /// (the state is usable), the ZMP is the point of the support closest to the CP `cp` and the
  /// CoM/CP one LIPM step (eq. 3) from (`com`, `cp`) under it; else `ref.zmp = last_zmp` and the
  /// rest of `ref` is left as it is.
  FallbackRung next(const LipmDiscrete& lipm, const Polygon2* support, const Vec2& com,
                    const Vec2& cp, const Vec2& last_zmp, FallbackReference& ref);

 private:
  VecX zmp_x_, zmp_y_, com_x_, com_y_, cp_x_, cp_y_;
  int len_ = 0, age_ = 0;
};

}  // namespace cpwalk
