// One full step planning: from the current phase and a requested step to the next phase, with the
// support change time (Algorithm 1, y) and the pivot r_x with its cap (system (9), x)
// (Graf & Röfer 2011, sections 2.2, 2.3). The walking engine calls this when it plans a support
// change, and again after each correction of the current pendulum (section 3.2).
//
// Frames: Q as in pendulum_phase.h, its x origin at the optimal pivot: the next pivot is planned
// at r̄ = (0, ±pivot_y) (the paper's r̄_x = 0), the cap applies to r_x in Q.
#pragma once

#include <Eigen/Core>

#include "core/pendulum/pendulum_params.h"
#include "core/pendulum/pendulum_phase.h"
#include "core/pendulum/sagittal_pivot.h"
#include "core/pendulum/support_change_timing.h"
#include "lipmwalk/types.h"

namespace lipmwalk::pendulum {

/// What the next phase should be.
struct StepPlanRequest {
  /// Requested step s̄: the next walking frame Q̄'s origin in the current Q [m] (x forward, y left).
  Eigen::Vector2d s = Eigen::Vector2d::Zero();
  SupportLeg next_support = SupportLeg::kRight;  ///< the other leg than the current phase's
  PhaseType next_type = PhaseType::kWalk;        ///< kWalk or kStop
};

enum class StepPlanStatus : int {
  kOk = 0,
  kInvalidParams = 1,   ///< FindInvalidStepPlanParam(params) != nullptr
  kInvalidPhase = 2,    ///< the current phase has NaN/inf, k <= 0 or no support leg
  kInvalidRequest = 3,  ///< s̄ or the CoM state not finite, same leg again, or next_type kStart
  kTimingFailed = 4,    ///< Algorithm 1 failed: see StepPlan::timing.status (e.g. kNoSolution)
  kSupportChangePassed = 5,  ///< the new t_e is not after current.t: change the support now
  kSagittalFailed = 6,       ///< system (9) failed: see StepPlan::sagittal.status
};

const char* StatusName(StepPlanStatus status) noexcept;

/// The planned support change.
struct StepPlan {
  StepPlanStatus status = StepPlanStatus::kInvalidParams;
  /// The current phase with t_e and its x pendulum (r_x, (x0)_x, (ẋ0)_x) re-planned; its y
  /// pendulum and t are unchanged. A kStop phase that gets a successor becomes kWalk. On failure,
  /// a copy of the input phase.
  PendulumPhase current;
  /// The next phase at its begin (t = t_b = t̄_b): k from the parameters, r̄ = (0, ±pivot_y) by
  /// leg, (x̄0)_x = 0, (x̄0)_y = ∓CalcAmplitudeY(params) (kWalk) or −r̄_y (kStop), (x̄̇0)_x from
  /// eq. (8), s = the achieved step. t_e is provisional (−t̄_b, the mirrored phase) until it is
  /// planned itself; a kStop phase ends at t_e = 0. Valid only when status == kOk.
  PendulumPhase next;
  /// The achieved step s̄ (= next.s) [m]: x from system (9) (differs from the request where the
  /// cap binds, or for a stop); y the request minus Algorithm 1's eq. (4) residual (nm; up to µm
  /// for strongly asymmetric pendulums, see CalcSupportChangeTiming), so that the CoM is
  /// continuous to rounding.
  Eigen::Vector2d s = Eigen::Vector2d::Zero();
  SupportChangeTiming timing;  ///< Algorithm 1's report (iterations, residuals, status)
  SagittalPivot sagittal;      ///< system (9)'s report (capped flag, v_end, status)
};

/// \brief Beyond the paper: the floor on a walk phase's span t_e − t_b (issue 12's sideways
/// maximum: at wide sideways steps Algorithm 1 leaves the swing foot too little time to travel).
///
/// Where the converged *timing ends the phase (which began at t_b) before t_b + min_span, the
/// step s̄_y is moved outward to the one whose support change lies at the floor (the inverse of
/// Algorithm 1, CalcStepForSupportChange: eqs. (4), (6) solved for s̄_y) and Algorithm 1 is run
/// again from it, so that *timing is its report. Moving the landing foot outward lengthens the
/// phase (t_e grows monotonically with the foot distance |r̄_y + s̄_y − r_y| on the side (x0)_y
/// points to), so the floor never moves the foot inward.
/// @param min_span  the floor [s]; <= 0 leaves everything unchanged
/// @param t_b       the begin of the current phase [s]
/// @param input     Algorithm 1's input as planned (s_next the requested step)
/// @param options   Algorithm 1's stopping rule
/// @param timing    in: Algorithm 1's converged report for input; out: the report at the floor
/// @retval the step s̄_y to plan with [m]: input.s_next where the floor does not bind (or the
///         floor lies at or before the inflection point t = 0, or the re-timing fails).
double ApplyPhaseSpanFloor(double min_span, double t_b, const SupportChangeTimingInput& input,
                           const SupportChangeTimingOptions& options,
                           SupportChangeTiming* timing) noexcept;

/// \brief Plans the support change and the next phase from the current phase, whose CoM x state
/// at current.t is given (e.g. the observer's estimate, section 3.2).
///
/// Algorithm 1 (guess: GuessSupportChangeTime) gives t_e and t̄_b from the current lateral
/// pendulum, the next one and s̄_y; system (9) with the cap [params.r_x_min, params.r_x_max] gives
/// r_x and the x pendulums for s̄_x (the to-rest variant when next_type is kStop). Between two
/// walk phases, params.min_phase_span floors the current phase's span (ApplyPhaseSpanFloor).
/// Planning from a kStop phase continues its pendulum through the inflection point (it becomes a
/// walk phase).
///
/// @param params   pendulum parameters for the next phase (heights, pivot, nominal duration) and
///                 the cap on the current r_x; the current phase keeps its own k, r_y and (x0)_y
/// @param current  the current phase at its time current.t
/// @param p_QC_x   CoM x position at current.t, in Q [m]
/// @param v_QC_x   CoM x velocity at current.t [m/s]
/// @param request  requested step s̄, next leg and type
/// @param timing   Algorithm 1's stopping rule (default: as printed, 0.1 ms, 1 nm, 10 iterations)
/// @retval the re-planned current phase, the next phase, the achieved step and the reports.
///
/// Graf & Röfer 2011, Algorithm 1, eqs. (4)-(9), section 2.3 (cap on |r_x|).
StepPlan PlanStep(const StepPlanParams& params, const PendulumPhase& current, double p_QC_x,
                  double v_QC_x, const StepPlanRequest& request,
                  const SupportChangeTimingOptions& timing = {}) noexcept;

/// PlanStep with the CoM x state of the current phase's own pendulum at current.t (eq. (10)).
StepPlan PlanStep(const StepPlanParams& params, const PendulumPhase& current,
                  const StepPlanRequest& request,
                  const SupportChangeTimingOptions& timing = {}) noexcept;

/// \brief The start phase from standing on both feet, the CoM at rest at its inflection point.
///
/// t = t_b = t_e = 0 (t_e is set by PlanStep), k from the parameters, r = (p_x, ±pivot_y) by leg
/// (the pivot that pushes the CoM towards the other foot), x0 = (0, p_y − r_y), xd0 = 0, s = 0:
/// the CoM at rest at p_QC_rest = (p_x, p_y), over the x pivot. PlanStep then moves r_x within
/// the cap to set the CoM going.
/// @param params     pendulum parameters
/// @param support    kLeft or kRight (kBoth gives a phase that PlanStep rejects)
/// @param p_QC_rest  the CoM at rest, in Q [m]; the default is Q's origin
PendulumPhase MakeStartPhase(const StepPlanParams& params, SupportLeg support,
                             const Eigen::Vector2d& p_QC_rest = Eigen::Vector2d::Zero()) noexcept;

}  // namespace lipmwalk::pendulum
