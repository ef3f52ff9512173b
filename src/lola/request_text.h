// A line-based text interface for walk requests, so that a team can try the engine on the robot
// from a terminal (lipmwalk-lola reads it from stdin). A team's own software normally builds
// WalkRequest values itself and calls the library; this is for trying and testing only.
//
// Lines (units: m, rad, m/s, rad/s; '#' starts a comment):
//   stand                          stop walking and stand
//   speed VX VY VTHETA             walk at this forward, left and turning speed
//   target X Y THETA [RATIO]       walk to this pose (relative to the robot now), at most RATIO of
//                                  the speed limits (0 < RATIO <= 1, default 1)
//   steps X Y THETA [X Y THETA]... walk these steps (at most kMaxRequestedSteps), then stand
//   head YAW PITCH                 turn the head to these angles (the walk goes on as it was;
//                                  the engine clips them to the joint limits)
//   head off                       give the head back to the engine (0, 0)
//   quit                           stand, then end the program
//
// Bad input is rejected loudly and the previous request stays (ParseResult::kError with a message
// that names the value): words that are not numbers, NaN and infinity (also "1e999", which
// overflows), and values beyond the sanity bounds below. The bounds are not the walking limits
// (the engine clips a request to its planner's limits, config/default/walk.yaml): they are about
// three times those limits, so that a typo or a wrong unit ("speed 10 0 0" meant as cm/s,
// "target 1e308 1e308 0") is refused instead of being clipped silently.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>

#include "lipmwalk/walk_request.h"

namespace lipmwalk::lola {

/// Sanity bounds of request lines (absolute values; see above).
struct RequestTextLimits {
  static constexpr double kSpeedXy = 1.0;         ///< [m/s] speed VX, VY (planner: 0.30 forward)
  static constexpr double kSpeedTheta = 5.0;      ///< [rad/s] speed VTHETA (planner: 1.6)
  static constexpr double kTargetXy = 20.0;       ///< [m] target X, Y (an SPL field is 9 m long)
  static constexpr double kTargetTheta = 6.2832;  ///< [rad] target THETA (one turn)
  static constexpr double kStepXy = 0.3;          ///< [m] step X, Y (planner: 0.11 at most)
  static constexpr double kStepTheta = 3.1416;    ///< [rad] step THETA (planner: 0.9)
  static constexpr double kHeadAngle =
      3.1416;  ///< [rad] head YAW, PITCH (joints: yaw +-2.09, pitch -0.67..0.51)
};

enum class ParseResult : int {
  kRequest = 0,  ///< *request was replaced
  kEmpty,        ///< blank line or comment: nothing to do
  kQuit,         ///< `quit` (or `exit`)
  kError,        ///< *error says why; *request unchanged
};

/// Parses one line. `*request` is the current request on entry: a `target` or `steps` line takes
/// its id + 1, so that sending the same target again starts a new walk to it.
ParseResult ParseRequestLine(const std::string& line, WalkRequest* request, std::string* error);

/// One line describing a request's walk (not its head), in the syntax above.
std::string FormatRequest(const WalkRequest& request);

/// Hands requests from a reader thread to the control loop. The loop side never blocks: when
/// the reader holds the lock, TryFetch() fails and the loop keeps the request it has.
class RequestMailbox {
 public:
  void Post(const WalkRequest& request);
  /// Copies the latest request and its generation (incremented by every Post) if the lock is free.
  bool TryFetch(WalkRequest* request, std::uint64_t* generation) const;

 private:
  mutable std::mutex mutex_;
  WalkRequest request_;
  std::uint64_t generation_ = 0;
};

}  // namespace lipmwalk::lola
