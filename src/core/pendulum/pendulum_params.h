// The parameters of one step planning with the pendulum model (Graf & Röfer 2011, sections 2, 4):
// pendulum::StepPlanParams. Not to be confused with lipmwalk::PendulumParams (include/lipmwalk/
// params.h, the configuration's `pendulum.*` keys): the walking engine derives one StepPlanParams
// from the configuration for each phase it plans (engine::MakeStepPlanParams), choosing the
// nominal duration of that phase and which cap on r_x applies:
//
//   StepPlanParams field     <- lipmwalk::PendulumParams (key)
//   gravity, height_x/_y     <- pendulum.gravity, pendulum.height_x / height_y (same meaning)
//   pivot_y                  <- pendulum.pivot_y (same meaning)
//   single_support_duration  <- the phase's own nominal duration (the planner's, from
//                               pendulum.single_support_duration and the planner's
//                               duration_per_step_*), not the configured value itself
//   min_phase_span           <- pendulum.min_phase_span (same meaning)
//   r_x_min, r_x_max         <- pendulum.pivot_x_min / pivot_x_max while planning a step,
//                               pendulum.balance_pivot_x_min / _max while the observer corrects
//                               (paper section 3.2), or a fixed -0.05..0.07 m under both feet
//                               for the step out of the start phase (phase_queue.cc)
//
// The cap fields keep the paper's name r_x because they bound the pendulum origin r_x in the
// walking frame Q, whose x origin is the optimal pivot (the paper's r̄_x = 0; pendulum.pivot_x
// ahead of the support sole); any of these caps fills them, so they are not the configuration's
// pivot_x_min / _max. The defaults are the configuration's defaults (the planning cap).
#pragma once

#include "lipmwalk/params.h"

namespace lipmwalk::pendulum {

struct StepPlanParams {
  double gravity = lipmwalk::PendulumParams{}.gravity;  ///< g [m/s²], > 0
  /// Assumed pendulum height for the x motion h_x [m], > 0; lower -> larger k_x -> the CoM
  /// reacts faster to the pivot offset r_x (more acceleration for the same cap).
  double height_x = lipmwalk::PendulumParams{}.height_x;
  /// Assumed pendulum height for the y motion h_y [m], > 0; lower -> larger k_y -> shorter phases.
  double height_y = lipmwalk::PendulumParams{}.height_y;
  /// |r_y|: lateral distance of the optimal pivot (under the support foot) from Q's x axis [m],
  /// > 0.
  double pivot_y = lipmwalk::PendulumParams{}.pivot_y;
  /// Nominal single support duration T of the phase being planned [s], > 0. It sets the lateral
  /// amplitude of a walking phase, |(x0)_y| = pivot_y / cosh(k_y T / 2) (CalcAmplitudeY): walking
  /// in place then takes exactly T per phase. Longer -> smaller amplitude, more lateral sway.
  double single_support_duration = lipmwalk::PendulumParams{}.single_support_duration;
  /// The cap on the pivot r_x in Q [m]: r_x_min <= r_x <= r_x_max, r_x_min <= 0 <= r_x_max. It
  /// limits how fast the walk accelerates and decelerates (paper section 2.3: "a few
  /// millimeters (e.g. 4 mm)"); wider -> quicker speed changes, pivot further from the optimum.
  double r_x_min = lipmwalk::PendulumParams{}.pivot_x_min;
  double r_x_max = lipmwalk::PendulumParams{}.pivot_x_max;
  /// Beyond the paper: the shortest span t_e − t_b of a walk phase that PlanStep plans, >= 0 [s]
  /// (<- pendulum.min_phase_span). Where Algorithm 1 times the support change of a walk phase
  /// that leads into a walk phase earlier, PlanStep moves the landing foot outward until the
  /// support change falls at t_b + min_phase_span (CalcStepForSupportChange): the swing foot
  /// gets that long, and lands wider. 0 = off (the paper's timing).
  double min_phase_span = lipmwalk::PendulumParams{}.min_phase_span;
};

/// \brief Checks a parameter set.
/// @retval nullptr when valid; otherwise a static message naming the first offending field and
///         its rule (e.g. "height_x must be finite and > 0").
const char* FindInvalidStepPlanParam(const StepPlanParams& params) noexcept;

/// \brief The lateral amplitude |(x0)_y| of a walking phase that lasts T when walking in place:
/// eq. (3) reaching the middle between the pivots, |(x0)_y| cosh(k_y T / 2) = r_y, so
///
/// @f[ |(x_0)_y| = \frac{r_y}{\cosh(k_y T / 2)} @f]
///
/// @param params  uses gravity, height_y, pivot_y and single_support_duration
/// @retval |(x0)_y| [m], in (0, pivot_y); 0 for invalid parameters.
double CalcAmplitudeY(const StepPlanParams& params) noexcept;

}  // namespace lipmwalk::pendulum
