// What the walking engine returns each cycle.
#pragma once

#include <array>
#include <cstdint>

#include "lipmwalk/joints.h"
#include "lipmwalk/types.h"

namespace lipmwalk {

/// Coarse state of the walk: that of the phase in sync with the measurement (the joints are
/// commanded observer.delay ahead of it).
enum class WalkState : int {
  kStanding = 0,  ///< both feet on the ground, CoM at rest between them
  kStarting = 1,  ///< the first phase: CoM accelerating from rest onto the first support foot
  kWalking = 2,   ///< single support phases
  kStopping = 3,  ///< the last phase: CoM decelerating to rest between the feet
};

/// Faults the engine detected and handled this cycle (bit flags; counts are in WalkDebug). The
/// request and output faults share the type with the sensor faults: one bit field per cycle.
enum SensorFault : std::uint32_t {
  kFaultNone = 0,
  kFaultJointPosition = 1u << 0,  ///< a joint angle was NaN/inf/out of range: model used instead
  kFaultImu = 1u << 1,            ///< gyro/accelerometer/angles invalid: orientation from model
  kFaultFsr = 1u << 2,            ///< FSR values invalid (ignored)
  kFaultTime = 1u << 3,           ///< timestamp not increasing: nominal cycle time assumed
  kFaultIkUnreachable = 1u << 4,  ///< a foot target was out of reach: nearest reachable pose used
  kFaultRateLimited = 1u << 5,    ///< a joint target moved faster than its motor can: slowed down
  /// The walk request was invalid (walk_request.h: a mode outside the enum, a NaN/inf anywhere,
  /// num_steps outside [0, kMaxRequestedSteps], target_speed_ratio <= 0): rejected, the last valid
  /// request stays in force.
  kFaultRequest = 1u << 6,
  /// The sensor frame (every joint angle, gyro, accelerometer and torso angle) was bit-identical to
  /// the previous one for more than kFrozenFrameRepeats cycles while the robot walks and its
  /// targets move (by more than a 12-bit encoder step per cycle): stale, the model used instead (as
  /// for kFaultJointPosition and kFaultImu together).
  kFaultFrozenFrame = 1u << 7,
  /// Last guard: a joint target or another output came out NaN/inf (no known input does this):
  /// the last good joint targets were sent, and the walk restarts from the measured posture into
  /// the stand (as after Reset(), the odometry kept).
  kFaultNonFinite = 1u << 8,
};

/// kFaultFrozenFrame: this many consecutive repeats of a frame are taken as they are (36 ms at
/// the V6's 12 ms cycle: a stale measurement is no worse than the observer's 40-60 ms delay); the
/// next repeat is the fault. While walking a real Nao never repeats a frame: the joints move by
/// more than a 12-bit encoder step (1.5 mrad) per cycle (in the kinematic echo the largest target
/// change per cycle is below that only in the first cycle of the start and the last cycles of a
/// stop phase, measured at 0-0.3 m/s), and the MEMS gyro and accelerometer carry noise
/// (*estimated* above their resolution). Standing or with targets at rest, a noise-free source
/// (the kinematic echo of the tests, the simulator without noise) legitimately repeats its frame,
/// and the stand uses the measurement for nothing but the gyro's bias: no fault then, the count
/// starts again.
inline constexpr int kFrozenFrameRepeats = 3;

/// Internal quantities for logs and plots. Positions of the CoM are in the walking frame Q (paper
/// section 2.1; x forward, y left) of the phase in sync with the measurement, also com_target
/// when it lies in the next phase; Q's origin is the optimal x pivot, pendulum.pivot_x ahead of
/// the support sole's origin, and stance.foot_y from that sole towards the other foot
/// (doc/frames.md "Where Q lies"). Standing: the stand frame, the soles at (−pivot_x, ±foot_y) [m].
struct WalkDebug {
  std::array<double, 2> com_expected{};   ///< pendulum CoM in sync with the measurement (eq. 10)
  std::array<double, 2> com_measured{};   ///< CoM from measured joints and torso orientation
  std::array<double, 2> com_estimated{};  ///< Kalman estimate (eq. 14)
  /// The innovation the filters used: measured minus expected, less the bias estimate, clipped
  std::array<double, 2> com_innovation{};
  /// CoM commanded to the joints: the pendulum observer.delay ahead of the measurement (eq. 21)
  std::array<double, 2> com_target{};
  std::array<double, 2> pivot{};      ///< pendulum origin r in Q
  std::array<double, 2> x0{};         ///< pendulum x0 (CoM relative to r at t = 0)
  std::array<double, 2> xd0{};        ///< pendulum velocity at t = 0
  double t = 0.0;                     ///< phase time of the in-sync pendulum [s]
  double t_b = 0.0;                   ///< phase begin [s] (< 0; 0 in the start phase)
  double t_e = 0.0;                   ///< phase end [s] (> 0; 0 in the stop phase)
  Pose2 step;                         ///< s: step that led into this phase
  Pose2 next_step;                    ///< s̄: step planned for the next phase
  Pose2 feet_measured;                ///< right sole in the left sole's frame (measured)
  std::uint32_t faults = kFaultNone;  ///< SensorFault bits of this cycle
  std::uint32_t fault_count = 0;      ///< cycles with any fault since construction or Reset()
  /// Step plans or corrections that found no solution, since the walk (re)started: construction,
  /// Reset() or a kFaultNonFinite restart
  std::uint32_t planning_failures = 0;
  std::uint32_t rate_limited_joints = 0;  ///< joint targets slowed to the motor's speed this cycle
  std::uint32_t rejected_requests = 0;  ///< cycles with kFaultRequest since construction or Reset()
  std::uint32_t frozen_frames = 0;  ///< cycles with kFaultFrozenFrame since construction or Reset()
  std::uint32_t non_finite_outputs =
      0;                       ///< cycles with kFaultNonFinite since construction or Reset()
  double cycle_cost_us = 0.0;  ///< measured duration of this update() [µs]
};

/// The balance the engine measures (src/core/engine/stability.h): the torso's tilt and the CoM's
/// distance from the pendulum's. For a team's fall protection and behaviour; the engine keeps
/// walking on its model whatever it says.
enum class Stability : int {
  kStable = 0,    ///< within what a walk shows
  kUnstable = 1,  ///< tilted by more than 17 deg or the CoM 30 mm off: it may not hold
  kFallen = 2,    ///< tilted by more than 46 deg: falling or down
};

struct MotionOutput {
  LolaJointArray joint_target{};  ///< target joint angles, LoLA order [rad]
  LolaJointArray stiffness{};     ///< 0..1, LoLA order
  Pose2 odometry_delta;           ///< motion of the robot's walking frame since the last cycle
  Pose2 odometry;                 ///< accumulated pose of the walking frame in the odometry frame
  /// Covariance of odometry_delta (x, y, θ in the walking frame of the last cycle), row-major 3x3
  /// [m², m rad, rad²]: the in-sync step's modelled covariance times the share of the step this
  /// cycle walked (the cycles of a step add up to its covariance; 0 standing). The model:
  /// core/odometry/odometry_model.h, its check against the simulator: doc/odometry.md.
  std::array<double, 9> odometry_delta_covariance{};
  /// Covariance of `odometry` in the odometry frame (x, y, θ), row-major 3x3, accumulated over the
  /// steps executed since construction or Reset() (updated at each support change) [m², m rad,
  /// rad²].
  std::array<double, 9> odometry_covariance{};
  /// "Upcoming odometry" (as B-Human's): where the walking frame (`odometry`'s frame) will be, in
  /// the odometry frame, when the in-sync step ends, and when the step after it ends (the planned
  /// step, or the planner's prediction for the current request before it is planned). Standing,
  /// both are `odometry`. The executed steps may differ by the measured steps' correction.
  Pose2 odometry_step_end;
  Pose2 odometry_next_step_end;
  double step_end_in_s = 0.0;  ///< time until the in-sync step ends [s] (0 standing)
  /// The support leg of the phase in sync with the measurement (the joints are commanded
  /// observer.delay ahead of it); kBoth while standing and in the start and stop phases.
  SupportLeg support_leg = SupportLeg::kBoth;
  WalkState state = WalkState::kStanding;
  double phase = 0.0;  ///< progress of the in-sync phase (start and stop phases too), 0..1
  Stability stability = Stability::kStable;  ///< this cycle's measurement (Stability)
  /// Another motion (a kick, a get-up, a special action) may take over now without cutting a
  /// step: the engine stands, blended into its stand posture. Set again once a stand request has
  /// brought the walk to rest.
  bool leaving_possible = false;
  WalkDebug debug;
};

/// True when every number of `out` is finite: the joint targets, the stiffnesses, the odometry,
/// the phase and each WalkDebug quantity (not cycle_cost_us). The engine's last guard
/// (kFaultNonFinite) makes this hold for every output; a fuzzer or a robot loop may check it.
bool IsFinite(const MotionOutput& out) noexcept;

}  // namespace lipmwalk
