// The speed ramp of the evaluation (paper section 4, "maximum speed per direction"): requests of
// one direction in equal steps, v_i = i * step for i = 1, 2, ..., up to a hard cap, until two
// consecutive points do not hold. A point holds when none of its seeds fell.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace lipmwalk::eval {

/// The four directions of the ramp. Sideways is leftwards (+y), turning counter-clockwise (+).
enum class Direction : int { kForward = 0, kBackward = 1, kSideways = 2, kTurning = 3 };

inline constexpr int kNumDirections = 4;

/// "forward", "backward", "sideways", "turning".
const char* DirectionName(Direction direction);

/// One point of a ramp: a request and what its seeds measured. Speeds are magnitudes along the
/// direction, SI: [m/s] (forward, backward, sideways) or [rad/s] (turning).
struct RampPoint {
  double request = 0.0;  ///< requested speed magnitude
  int seeds = 0;         ///< runs made (one per seed)
  int falls = 0;         ///< runs that fell
  /// Mean over the seeds that did not fall of the true speed along the direction over the
  /// measured window; NaN when every seed fell.
  double measured_mean = std::numeric_limits<double>::quiet_NaN();
  double measured_min = std::numeric_limits<double>::quiet_NaN();  ///< over those seeds
  double measured_max = std::numeric_limits<double>::quiet_NaN();
  /// Mean over those seeds of mean |com_expected_y - com_measured_y| over the window [mm].
  double com_error_y_mm = std::numeric_limits<double>::quiet_NaN();
  /// Per seed, in the order of the runs (seed 1 first): the speed and the CoM y-error as above,
  /// NaN for a seed that fell (the seed statistics of the report, seed_stats.h).
  std::vector<double> measured_per_seed;
  std::vector<double> com_error_per_seed;

  bool holds() const { return seeds > 0 && falls == 0; }
};

/// The ramp of one direction: which request comes next, when to stop, and what it found.
class SpeedRamp {
 public:
  /// @param step  request increment (> 0) [m/s] or [rad/s]
  /// @param cap   largest request (hard cap, >= step) [m/s] or [rad/s]
  /// @param failures_to_stop  consecutive points that do not hold after which the ramp stops
  /// @throws std::invalid_argument for step <= 0, cap < step or failures_to_stop < 1
  SpeedRamp(double step, double cap, int failures_to_stop = 2);

  /// True when the cap is passed or the last failures_to_stop points did not hold.
  bool done() const;

  /// The request of the next point, (points().size() + 1) * step. @pre !done()
  double NextRequest() const;

  /// Records the result of NextRequest(); its request is set to NextRequest().
  /// @throws std::logic_error when done()
  void Add(RampPoint point);

  const std::vector<RampPoint>& points() const { return points_; }
  double step() const { return step_; }
  double cap() const { return cap_; }

  /// Index into points() of the holding point with the highest measured_mean; -1 if none holds.
  int MaxMeasuredIndex() const;

  /// Highest measured_mean among the holding points; NaN if none holds.
  double MaxMeasured() const;

  /// Index into points() of the holding point with the highest request; -1 if none holds.
  int HighestHoldingRequestIndex() const;

  /// True when the ramp ended at the cap with its last point holding (the walk may hold more).
  bool StoppedAtCap() const;

 private:
  int NumRequests() const;  // requests i * step <= cap

  double step_;
  double cap_;
  int failures_to_stop_;
  std::vector<RampPoint> points_;
};

}  // namespace lipmwalk::eval
