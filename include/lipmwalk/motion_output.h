// What the walking engine returns each cycle.
#pragma once

#include <array>
#include <cstdint>

#include "lipmwalk/joints.h"
#include "lipmwalk/types.h"

namespace lipmwalk {

/// Coarse state of the walk.
enum class WalkState : int {
  kStanding = 0,  ///< both feet on the ground, CoM at rest between them
  kStarting = 1,  ///< the first phase: CoM accelerating from rest onto the first support foot
  kWalking = 2,   ///< single support phases
  kStopping = 3,  ///< the last phase: CoM decelerating to rest between the feet
};

/// Faults the engine detected and handled this cycle (bit flags; counts are in WalkDebug).
enum SensorFault : std::uint32_t {
  kFaultNone = 0,
  kFaultJointPosition = 1u << 0,  ///< a joint angle was NaN/inf/out of range: model used instead
  kFaultImu = 1u << 1,            ///< gyro/accelerometer/angles invalid: orientation from model
  kFaultFsr = 1u << 2,            ///< FSR values invalid (ignored)
  kFaultTime = 1u << 3,           ///< timestamp not increasing: nominal cycle time assumed
  kFaultIkUnreachable = 1u << 4,  ///< a foot target was out of reach: nearest reachable pose used
  kFaultRateLimited = 1u << 5,    ///< a joint target moved faster than its motor can: slowed down
};

/// Internal quantities for logs and plots. Positions of the CoM are in the current support
/// phase's walking frame Q (paper section 2.1; x forward, y left, origin between the feet) [m].
struct WalkDebug {
  std::array<double, 2> com_expected{};   ///< pendulum CoM in sync with the measurement (eq. 10)
  std::array<double, 2> com_measured{};   ///< CoM from measured joints and torso orientation
  std::array<double, 2> com_estimated{};  ///< Kalman estimate (eq. 14)
  /// The innovation the filters used: measured minus expected, less the bias estimate, clipped
  std::array<double, 2> com_innovation{};
  std::array<double, 2> com_target{};     ///< CoM commanded to the joints (40 ms ahead, eq. 21)
  std::array<double, 2> pivot{};          ///< pendulum origin r in Q
  std::array<double, 2> x0{};             ///< pendulum x0 (CoM relative to r at t = 0)
  std::array<double, 2> xd0{};            ///< pendulum velocity at t = 0
  double t = 0.0;                         ///< phase time of the in-sync pendulum [s]
  double t_b = 0.0;                       ///< phase begin [s] (< 0)
  double t_e = 0.0;                       ///< phase end [s] (> 0)
  Pose2 step;                             ///< s: step that led into this phase
  Pose2 next_step;                        ///< s̄: step planned for the next phase
  Pose2 feet_measured;                    ///< right sole in the left sole's frame (measured)
  std::uint32_t faults = kFaultNone;      ///< SensorFault bits of this cycle
  std::uint32_t fault_count = 0;          ///< cycles with any fault since construction
  std::uint32_t planning_failures = 0;    ///< step plans or corrections that found no solution
  std::uint32_t rate_limited_joints = 0;  ///< joint targets slowed to the motor's speed this cycle
  double cycle_cost_us = 0.0;             ///< measured duration of this update() [µs]
};

struct MotionOutput {
  LolaJointArray joint_target{};  ///< target joint angles, LoLA order [rad]
  LolaJointArray stiffness{};     ///< 0..1, LoLA order
  Pose2 odometry_delta;           ///< motion of the robot's walking frame since the last cycle
  Pose2 odometry;                 ///< accumulated pose of the walking frame in the odometry frame
  SupportLeg support_leg = SupportLeg::kBoth;
  WalkState state = WalkState::kStanding;
  double phase = 0.0;  ///< progress of the current single support phase, 0..1
  WalkDebug debug;
};

}  // namespace lipmwalk
