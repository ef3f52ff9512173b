// Walk request -> the next step: speed limits, acceleration limits, the outer-foot rule, target
// approach, explicit step lists, starting and stopping.
//
// A *step* s̄ is the pose of the next phase's walking frame Q̄ in the current phase's walking
// frame Q (paper section 2.1; x forward, origin pendulum.pivot_x ahead of the support sole and
// stance.foot_y from it towards the other foot: doc/frames.md). It is the motion of the swing
// foot, which becomes the next support foot: the swing sole lands at (−pivot_x, ±foot_y) in Q̄.
// Forward motion happens every phase; sideways motion and turning are taken only by the *outer*
// foot (the left foot when moving or turning left), so the inner foot never has to cross the CoM's
// path (that case has no solution for the support-change timing, doc/paper_notes.md). Speeds
// are real units: forward speed = s̄_x / T per phase of duration T; sideways speed =
// s̄_y / (2 T) and turn rate = s̄_θ / (2 T), as only every other phase moves sideways or turns.
#pragma once

#include <array>
#include <cstdint>

#include "lipmwalk/params.h"
#include "lipmwalk/types.h"
#include "lipmwalk/walk_request.h"

namespace lipmwalk::planner {

/// The smallest speed ratio of a target walk (WalkRequest::target_speed_ratio is clamped to
/// [this, 1]): a target is always approached.
inline constexpr double kMinTargetSpeedRatio = 0.05;

/// The walk request as the planner keeps it: targets and step lists latched in the odometry
/// frame W when first seen (see WalkRequest).
struct RequestState {
  WalkRequest::Mode mode = WalkRequest::Mode::kStand;
  Pose2 speed;                                    ///< kSpeed [m/s, m/s, rad/s]
  double target_speed_ratio = 1.0;                ///< kTarget speed cap (fraction of the limits)
  Pose2 X_WG;                                     ///< kTarget: goal pose in W
  std::array<Pose2, kMaxRequestedSteps> steps{};  ///< kSteps: remaining steps, in order
  int num_steps = 0;
  int next_step = 0;  ///< index of the next step of the list to execute
  // What was latched, to notice a new request.
  std::uint32_t latched_id = 0;
  Pose2 latched_target;
  int latched_num_steps = -1;
  WalkRequest::Mode latched_mode = WalkRequest::Mode::kStand;
};

/// Takes a new request into *state. A target or step list is latched, relative to the robot's
/// current walking frame X_WR, when it differs from the latched one (or `id` changed).
void LatchRequest(const WalkRequest& request, const Pose2& X_WR, RequestState* state);

/// True if the request asks a standing robot to walk: any speed request (zero speed walks in
/// place), a target beyond twice the target tolerances (a walk stops within them), remaining steps.
bool WantsToWalk(const PlannerParams& params, const RequestState& request, const Pose2& X_WR);

/// What the planner needs to know about the phase it plans for.
struct StepInput {
  SupportLeg next_support = SupportLeg::kLeft;  ///< support leg of the phase the step leads into
  Pose2 X_WQ;              ///< the current phase's walking frame in W (end orientation)
  double duration = 0.25;  ///< nominal single support duration of the next phase [s]
  /// The time the CoM takes over the step: from the current phase's pivot passage (its t = 0) to
  /// the next one's (t_e − t̄_b) [s]. Equal to `duration` for symmetric phases; a lateral step
  /// makes the phases asymmetric (Algorithm 1), and a forward step sized with the mean duration
  /// would then ask the x pendulum for a speed it does not walk.
  double duration_x = 0.25;
  /// While turning, the torso's heading (between the feet's) leads the walking frame (which turns
  /// only while the outer foot supports) by this share of the turning step on average [-]
  /// (engine::MeanTorsoLead: 1/4 when the feet turn over the whole phase).
  double heading_lead = 0.0;
  bool first_step = false;  ///< the step right after the start phase (from rest)
};

/// Walking speed of the last step, the planner's memory (Params and inputs are separate).
struct PlannerState {
  Pose2 speed;  ///< [m/s, m/s, rad/s]
};

struct StepPlan {
  Pose2 step;                  ///< s̄: Q̄ in Q [m, m, rad]
  double duration = 0.0;       ///< nominal single support duration of the next phase [s]
  bool stop = false;           ///< the next phase is the stop phase: s̄ = 0, CoM comes to rest
  bool step_consumed = false;  ///< kSteps: the step taken came from the list
};

/// Nominal single support duration for a step, growing with its size (planner.duration_per_*).
double StepDuration(const PlannerParams& params, double nominal_duration, const Pose2& step);

/// Clips a speed into the speed ellipsoid: (vx / vx_max)^2 + (vy / vy_max)^2 +
/// (vθ / vθ_max)^2 <= 1, with vx_max forward or backward by the sign of vx, and then to the
/// centripetal acceleration limit sqrt(vx^2 + vy^2) |vθ| <= max_centripetal_accel (scaling the
/// whole speed by sqrt(limit / (|v| |vθ|))). Keeps the direction.
Pose2 ClipToSpeedLimits(const PlannerParams& params, const Pose2& speed);

/// The shape of the speed region beyond the ellipsoid (issue 11, the soak: doc/soak.md): scales
/// a speed down, keeping its direction, into the superellipsoid
/// |vx / vx_max|^p + |vy / vy_max|^p + |vθ / vθ_max|^p <= 1 with p = speed_region_exponent
/// (vx_max forward or backward by the sign of vx). p = 2 is ClipToSpeedLimits' ellipsoid (no
/// change); p = 1 the octahedron: the shares of the limits a combined request uses add up, as the
/// step's reach does. The axes' limits stay where they are; only combinations are clipped more.
/// A direction whose limit is 0 does not count (ClipToSpeedLimits zeroes it). Apply after
/// ClipToSpeedLimits.
Pose2 ClipToSpeedRegion(const PlannerParams& params, const Pose2& speed);

/// The same shape for an explicit step of a step list: scales the step down, keeping its
/// direction, into |s̄x / s̄x_max|^p + |s̄y / s̄y_max|^p + |s̄θ / s̄θ_max|^p <= 1 with the step-size
/// limits (planner.max_step_*) and p = speed_region_exponent. p = 2 changes nothing (the step
/// lists keep the per-axis clamp of PlanStep, as before); apply after that clamp.
Pose2 ClipStepToRegion(const PlannerParams& params, const Pose2& step);

/// The planner's step for a speed v: (vx duration_x, vy 2 duration, vθ 2 duration). The sideways
/// and turning steps are the outer foot's, every other phase; the forward step is the CoM's over
/// duration_x. [m, m, rad] for [m/s, m/s, rad/s] and durations [s].
Pose2 StepOfSpeed(const Pose2& v, double duration_x, double duration);

/// The inverse of StepOfSpeed: (s̄x / duration_x, s̄y / (2 duration), s̄θ / (2 duration)).
Pose2 SpeedOfStep(const Pose2& step, double duration_x, double duration);

/// A step list's step as a speed: (s̄x / duration_x, s̄y / (2 duration), s̄θ / (2 duration)) (the
/// sideways and turning steps are the outer foot's, every other phase), clipped by
/// ClipToSpeedLimits and ClipToSpeedRegion and turned back into a step: a list walks no faster
/// than a speed request may (planner.step_list_speed_limit, issue 11). A step inside the speed
/// region is unchanged; a non-finite step or duration is returned as it is.
/// @param duration_x the time the CoM takes over the step (StepInput::duration_x) [s]
/// @param duration   single support duration T [s]
Pose2 ClipStepToSpeedRegion(const PlannerParams& params, const Pose2& step, double duration_x,
                            double duration);

/// The speed in the walking frame Q for a speed v in the torso's heading: the translation turned
/// by heading_lead times the turning step of a cycle (two phases), v_θ 2 T, the torso's mean lead
/// over Q. Walking (v_x, v_y) in Q would walk it turned by that lead, to the right of the request
/// when turning left [m/s, m/s, rad/s].
/// @param duration     single support duration T [s]
/// @param heading_lead share of the turning step [-] (StepInput::heading_lead)
Pose2 TorsoToWalkingFrameSpeed(const Pose2& v, double duration, double heading_lead);

/// Plans the next step s̄ from the request (speed, target, step list or stand). The speeds are the
/// torso's (TorsoToWalkingFrameSpeed with in.heading_lead); forward steps take in.duration_x,
/// sideways and turning steps 2 in.duration.
StepPlan PlanStep(const PlannerParams& params, const RequestState& request, const StepInput& in,
                  PlannerState* state);

/// The first swing foot for a request (the outer foot of its sideways or turning motion; left
/// when there is none). The start phase pivots under this foot.
SupportLeg FirstSwingLeg(const RequestState& request, const Pose2& X_WR);

}  // namespace lipmwalk::planner
