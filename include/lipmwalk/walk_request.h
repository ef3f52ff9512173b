// What the caller asks the walking engine to do, once per cycle.
//
// The engine checks every request at its boundary (src/core/engine/request_check.h):
//   - Rejected, the last valid request stays in force and MotionOutput::debug.faults carries
//     kFaultRequest (counted in debug.rejected_requests): a mode outside Mode; a NaN or infinity
//     in any field, also in those the mode does not use (speed, target, target_speed_ratio, all
//     kMaxRequestedSteps steps, upper_body); num_steps < 0 or > kMaxRequestedSteps;
//     target_speed_ratio <= 0. Before the first valid request the stand request is in force.
//   - Clipped, silently: the speed into the speed limits (as always); target_speed_ratio into
//     [0.05, 1]; a target farther than 100 m (engine::kMaxTargetDistance) to 100 m along its
//     direction; each step of the list into the step limits (planner.max_step_*).
#pragma once

#include <array>
#include <cstdint>

#include "lipmwalk/types.h"

namespace lipmwalk {

/// One explicit step: the pose of the next support phase's walking frame in the current one's
/// (doc/frames.md "Where Q lies": each frame on the ground, x forward, its origin
/// pendulum.pivot_x ahead of its support sole's origin and stance.foot_y from it towards the other
/// foot), i.e. the displacement and the change of heading from one support phase to the next. A
/// zero step steps in place.
struct StepRequest {
  Pose2 step;  ///< [m, m, rad], in the current walking frame
};

inline constexpr int kMaxRequestedSteps = 16;

/// Head and arm angles a caller commands through the engine (a behaviour's head control, arms
/// held back near an obstacle), in any mode. Their mass is part of the CoM placement: the legs
/// move so that the whole body's CoM stays where the gait puts it. The engine approaches the
/// requested angles (and, when a part is released, its own ones) at most at
/// body_motion.upper_body_speed, and never beyond the joint limits.
struct UpperBodyRequest {
  bool head = false;  ///< take head_yaw_rad / head_pitch_rad; false: the engine's head (0, 0)
  double head_yaw_rad = 0.0;
  double head_pitch_rad = 0.0;
  /// take left_arm_rad / right_arm_rad; false: the engine's arms (the stance with the gait's swing)
  bool arms = false;
  /// ShoulderPitch, ShoulderRoll, ElbowYaw, ElbowRoll, WristYaw [rad] (the Nao's own angles per
  /// side, not mirrored), then Hand (0 closed .. 1 open)
  std::array<double, 6> left_arm_rad{};
  std::array<double, 6> right_arm_rad{};
};

struct WalkRequest {
  enum class Mode : int {
    kStand = 0,   ///< stop (finishing the current step) and stand
    kSpeed = 1,   ///< walk with `speed` until told otherwise (a zero speed steps in place)
    kTarget = 2,  ///< walk to `target` and stop there
    kSteps = 3,   ///< execute `steps[0..num_steps)` in order, then stand
  };
  Mode mode = Mode::kStand;
  /// kSpeed: forward, left [m/s] and turning [rad/s] speed. Clipped to the engine's limits.
  Pose2 speed;
  /// kTarget: goal pose relative to the robot's walking frame at the cycle the request is first
  /// seen. A target is latched when it (or `id`) changes; resending the same request each cycle
  /// keeps walking to the latched goal.
  Pose2 target;
  /// Optional: kTarget speed cap as a fraction of the engine's limits in (0, 1]: above 1 taken
  /// as 1, below 0.05 as 0.05; zero, negative or non-finite rejects the request (any mode).
  double target_speed_ratio = 1.0;
  /// kSteps: the steps, latched like the target; each clipped to the step limits.
  std::array<StepRequest, kMaxRequestedSteps> steps{};
  int num_steps = 0;  ///< 0..kMaxRequestedSteps, else the request is rejected (any mode)
  /// Incremented by the caller to re-issue an identical target or step list.
  std::uint32_t id = 0;
  /// Head and arms (any mode); a non-finite angle rejects the whole request.
  UpperBodyRequest upper_body;
};

}  // namespace lipmwalk
