// The walk request's check at the engine's boundary (issue 11), the request's counterpart of
// CheckSensorFrame (sense.h): the first thing WalkingEngine::Update does with a request.
//
// Why: the planner's arithmetic (the speed ellipsoid, the approach speed to a target, the
// acceleration limits) propagates a NaN or an infinity into its stored speed, the pendulum phases
// and the joint targets, and a target 1e308 m away overflows the approach speed to infinity. Once
// in the state, nothing washes it out again. So nothing non-finite or out of its type's domain
// gets past this check, and what is finite but beyond what the planner can plan with is clipped.
//
// The rules (also in include/lipmwalk/walk_request.h, for the caller):
//   - Rejected (the last valid request stays in force, kFaultRequest is set): a mode outside the
//     enum; any NaN or infinity in any field (upper_body's too), the fields the mode does not use
//     included (a non-finite number is never a legitimate value, it means a corrupted request);
//     num_steps outside [0, kMaxRequestedSteps]; target_speed_ratio <= 0.
//   - Clipped (silently, like a speed beyond the limits always was): target_speed_ratio above 1
//     to 1 (below 0.05 the planner's latch raises it to 0.05, LatchRequest); a target farther
//     than kMaxTargetDistance to that distance along its direction (its heading is left as is:
//     the composition wraps it); the steps [0, num_steps) to the planner's step limits
//     (max_step_forward/backward/sideways/turn, the clip the planner applies anyway). Speeds are
//     clipped by the planner (ClipToSpeedLimits, step_planner.h), which takes any finite speed.
// No allocation, no exception, no I/O.
#pragma once

#include <cstdint>

#include "lipmwalk/params.h"
#include "lipmwalk/walk_request.h"

namespace lipmwalk::engine {

/// A target farther than this is clipped to it along its direction [m]. Beyond any field (an SPL
/// field is 9 m x 6 m) and beyond a walk of 5 minutes at the fastest forward speed of the default
/// limits (0.3 m/s); the odometry frame's doubles resolve it to 1e-14 m. The robot walks towards a
/// clipped target exactly as towards the original one until it comes within 100 m of it, which a
/// caller that resends the target each cycle never sees.
inline constexpr double kMaxTargetDistance = 100.0;

/// Why a request was rejected (kNone: accepted, possibly clipped).
enum class RequestError : int {
  kNone = 0,
  kMode,        ///< mode outside WalkRequest::Mode
  kNonFinite,   ///< a NaN or infinity in speed, target, target_speed_ratio or steps
  kNumSteps,    ///< num_steps < 0 or > kMaxRequestedSteps
  kSpeedRatio,  ///< target_speed_ratio <= 0
};

/// What the check did.
struct RequestVerdict {
  RequestError error = RequestError::kNone;
  bool clipped = false;  ///< an accepted request had a value clipped
};

/// Checks `request`. Valid: *in_force becomes the request, clipped where the rules above say so.
/// Rejected: *in_force is left as it was (the last valid request) and the verdict says why.
RequestVerdict ValidateRequest(const PlannerParams& params, const WalkRequest& request,
                               WalkRequest* in_force);

/// A short name of the error for logs ("mode", "non-finite", ...; "" for kNone).
const char* RequestErrorName(RequestError error);

}  // namespace lipmwalk::engine
