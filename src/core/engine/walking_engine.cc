#include "lipmwalk/walking_engine.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/body/body_model.h"
#include "core/body/com_placement.h"
#include "core/body/leg_ik.h"
#include "core/engine/capture_step.h"
#include "core/engine/gait_geometry.h"
#include "core/engine/phase_queue.h"
#include "core/engine/posture.h"
#include "core/engine/push_reaction.h"
#include "core/engine/request_check.h"
#include "core/engine/sense.h"
#include "core/engine/stability.h"
#include "core/engine/swing_trajectory.h"
#include "core/engine/turn_limit.h"
#include "core/engine/walk_governor.h"
#include "core/observer/com_kalman.h"
#include "core/observer/gyro_odometry.h"
#include "core/observer/orientation_filter.h"
#include "core/observer/slow_loop.h"
#include "core/odometry/heading_hold.h"
#include "core/odometry/odometry_model.h"
#include "core/pendulum/pendulum_phase.h"
#include "core/pendulum/pendulum_refit.h"
#include "core/pendulum/support_change_timing.h"
#include "core/planner/step_planner.h"

namespace lipmwalk {
namespace {

using pendulum::PhaseType;

constexpr double kInitialBlendDuration = 1.0;  // [s] from the measured posture into the stand
// [s] a run-time parameter change (WalkingEngine::SetParams) blends over this long: two steps at
// the default phase of 0.25 s, so the posture it changes moves at most about as fast as a step
// moves the legs
constexpr double kParamBlendDuration = 0.5;
// [m/s] the resting CoM drifts back to the stand frame's origin at this speed
constexpr double kStandRecentreSpeed = 0.02;
// A refit that moves the phase time by more than this is implausible (the refit is ill-conditioned
// near the pivot, pendulum_refit.h) and is not taken [s].
constexpr double kMaxRefitTimeJump = 0.1;
// Beyond this share of its horizontal motion the commanded swing foot is not redirected any more
// (the correction waits for the next phase) [-].
constexpr double kMaxRetargetProgress = 0.9;
// The gyro's bias estimate (observer.gyro_odometry; core/observer/gyro_odometry.h,
// doc/odometry.md).
constexpr observer::GyroBiasParams kGyroBias{};
// A measured step rotation further than this from the commanded one is a foot not down [rad] (as
// gait_geometry.h CalcOdometryStep's translation check).
constexpr double kMaxMeasuredYawDeviation = 0.2;
// Above this planned forward speed the accelerating side of the balance pivot cap is narrowed
// (observer.accelerating_pivot_cap) [m/s].
constexpr double kPivotCapSpeed = 0.02;

Params WithPivotCap(const Params& p, int direction) {
  Params q = p;
  const double cap = p.observer.accelerating_pivot_cap;
  if (direction > 0)
    q.pendulum.balance_pivot_x_min = std::max(p.pendulum.balance_pivot_x_min, -cap);
  if (direction < 0) q.pendulum.balance_pivot_x_max = std::min(p.pendulum.balance_pivot_x_max, cap);
  return q;
}

std::array<double, 2> ToArray(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }

template <std::size_t N>
bool Finite(const std::array<double, N>& a) {
  for (double v : a) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

bool IsFinite(const MotionOutput& out) noexcept {
  const WalkDebug& d = out.debug;
  return Finite(out.joint_target) && Finite(out.stiffness) && IsFinite(out.odometry) &&
         IsFinite(out.odometry_delta) && std::isfinite(out.phase) && Finite(d.com_expected) &&
         Finite(d.com_measured) && Finite(d.com_estimated) && Finite(d.com_innovation) &&
         Finite(d.com_target) && Finite(d.pivot) && Finite(d.x0) && Finite(d.xd0) &&
         std::isfinite(d.t) && std::isfinite(d.t_b) && std::isfinite(d.t_e) && IsFinite(d.step) &&
         IsFinite(d.next_step) && IsFinite(d.feet_measured) &&
         Finite(out.odometry_delta_covariance) && Finite(out.odometry_covariance) &&
         IsFinite(out.odometry_step_end) && IsFinite(out.odometry_next_step_end) &&
         std::isfinite(out.step_end_in_s);
}

struct WalkingEngine::Impl {
  explicit Impl(const Params& p)
      : params(p),
        params_forward(WithPivotCap(p, 1)),
        params_backward(WithPivotCap(p, -1)),
        model(body::MakeBodyModel(p.robot_version == 5 ? body::RobotVersion::kV5
                                                       : body::RobotVersion::kV6)),
        stiffness(engine::MakeStiffness(p.stiffness)) {
    const body::RobotData& data =
        body::NaoData(p.robot_version == 5 ? body::RobotVersion::kV5 : body::RobotVersion::kV6);
    for (int i = 0; i < kNumJoints; ++i) {
      max_joint_step[i] = data.joints[i].motor.no_load_speed * p.cycle_time;
    }
    Reset();
  }

  void Reset() {
    ResetWalk();
    fault_count = 0;
    rejected_requests = 0;
    frozen_frames = 0;
    non_finite_outputs = 0;
    frame_repeats = engine::FrameRepeatState{};
    request_in_force = WalkRequest{};
    sole_tilt = observer::SoleTiltState{};  // the robot's calibration: kept by ResetWalk
  }

  // Forgets the walk (the next Update starts from the measured posture), keeping the counters.
  void ResetWalk() {
    initialized = false;
    target_motion = 0.0;
    walk_state = WalkState::kStanding;
    queue = engine::PhaseQueue{};
    X_WQ = Pose2{};
    odometry = Pose2{};
    stand_com = Eigen::Vector2d::Zero();
    request = planner::RequestState{};
    planner = planner::PlannerState{};
    filter = {observer::MakeAxisFilter(0.001, 0.01), observer::MakeAxisFilter(0.001, 0.01)};
    orientation = observer::OrientationState{};
    gyro_yaw = observer::GyroYawState{};
    heading_hold = odometry::HeadingHoldState{};
    cov_WQ = Eigen::Matrix3d::Zero();
    p_FT_valid = false;
    innovation_bias = Eigen::Vector2d::Zero();
    reaction = engine::PushReactionState{};
    capture = engine::CaptureStepState{};
    push_gate = engine::PushGateState{};
    brace = engine::BraceState{};
    com_offset = observer::ComOffsetState{};
    heat_relief = observer::HeatReliefState{};
    governor = engine::WalkGovernorState{};
    planned_duration = 0.0;
    duration_ratio = observer::RatioEstimate{};
    step_ratio_x = observer::RatioEstimate{};
    duration_ratio_y = observer::RatioEstimate{};
    lateral_sums = observer::LateralSums{};
    rhythm = observer::RhythmState{};
    sideways_T_next = sideways_T_landing = last_executed = 0.0;
    commanded_phase_id = 0;
    phase_id = 0;
    engine::SetArmsAndHead(params.stance, 0.0, &upper_q);
    upper_follows_own = true;
  }

  // A run-time parameter change (WalkingEngine::SetParams): taken over at the next step boundary
  // (a support change, the start or the end of a walk; at once while standing or before the first
  // cycle), then blended over kParamBlendDuration. Called first in each cycle.
  void AdvanceParamChange() {
    if (param_pending) {
      if (!initialized) {
        param_pending = false;
        param_to = param_next;
        params = param_to;
        param_progress = 1.0;
        stand_q = pending_stand_q;
        DeriveFromParams();
        return;
      }
      if (walk_state == WalkState::kStanding || phase_id != param_phase_at_request) {
        param_pending = false;
        param_from = params;
        param_to = param_next;
        param_progress = 0.0;
        stand_q = pending_stand_q;
      }
    }
    if (param_progress < 1.0) {
      param_progress = std::min(1.0, param_progress + param_to.cycle_time / kParamBlendDuration);
      InterpolateParams(param_from, param_to, engine::Blend(param_progress), &params);
      DeriveFromParams();
    }
  }

  // What the engine keeps derived from `params` (the constructor's initialisers; again after a
  // run-time change).
  void DeriveFromParams() {
    params_forward = WithPivotCap(params, 1);
    params_backward = WithPivotCap(params, -1);
    stiffness = engine::MakeStiffness(params.stiffness);
  }

  // The head and arm targets of this cycle (walk_request.h UpperBodyRequest): the request's where
  // it sets a part (within the joint limits), the engine's own (the stance with the arm swing)
  // elsewhere, approached at body_motion.upper_body_speed; once back on its own, exactly its own.
  void UpdateUpperBody(double arm_swing) {
    JointArray own{};
    engine::SetArmsAndHead(params.stance, arm_swing, &own);
    const UpperBodyRequest& ub = request_in_force.upper_body;
    if (upper_follows_own && !ub.head && !ub.arms) {
      upper_q = own;
      return;
    }
    JointArray want = own;
    auto set = [&](Joint j, double v) {
      const body::JointModel& m = model.joints[Index(j)];
      want[Index(j)] = std::clamp(v, m.q_min, m.q_max);
    };
    if (ub.head) {
      set(Joint::kHeadYaw, ub.head_yaw_rad);
      set(Joint::kHeadPitch, ub.head_pitch_rad);
    }
    if (ub.arms) {
      for (int k = 0; k < 5; ++k) {
        set(static_cast<Joint>(Index(Joint::kLShoulderPitch) + k), ub.left_arm_rad[k]);
        set(static_cast<Joint>(Index(Joint::kRShoulderPitch) + k), ub.right_arm_rad[k]);
      }
      set(Joint::kLHand, ub.left_arm_rad[5]);
      set(Joint::kRHand, ub.right_arm_rad[5]);
    }
    const double max_move = params.body_motion.upper_body_speed * params.cycle_time;
    bool reached = true;
    for (const Joint j : engine::kUpperBodyJoints) {
      const int i = Index(j);
      const double d = want[i] - upper_q[i];
      if (std::abs(d) > max_move) {
        upper_q[i] += d > 0.0 ? max_move : -max_move;
        reached = false;
      } else {
        upper_q[i] = want[i];
      }
    }
    upper_follows_own = reached && !ub.head && !ub.arms;
  }

  // the slow loop's lateral rhythm stretches it (slow_loop.h; factor 1 when off)
  double NominalDuration() const {
    const double T0 = params.pendulum.single_support_duration;
    const Pose2 asked = request.mode == WalkRequest::Mode::kSpeed ? request.speed : Pose2{};
    return T0 * observer::CapRhythmFactor(rhythm.factor, T0, planner.speed, asked, params.planner);
  }

  // The walking frame of the in-sync phase in W and the robot's frame for odometry.
  Pose2 RobotFrame() const {
    if (queue.count == 0) return X_WQ;
    const engine::PhaseSlot& s = queue.slot[0];
    const double u = engine::PhaseProgress(s.pendulum, s.pendulum.t);
    return Compose(X_WQ, engine::CalcRobotFrameInEndFrame(s.feet, u));
  }

  // The step a phase handed over with: the commanded one, or the measured one
  // (observer.measured_odometry).
  // Its rotation (observer.gyro_odometry, also in open loop: it moves nothing but the odometry
  // and the target mode's frame): the kinematic one (the measured feet's, else the commanded)
  // fused with the gyro's (core/odometry/odometry_model.h). The gyro's is the commanded rotation
  // corrected by what the gyro saw the torso turn over the phase beyond the commanded turn of the
  // torso. The torso sits at the mean yaw of the feet (the coupled HipYawPitch), so it turns by
  // half the swing foot's turn (none in the start and stop phases, which do not swing); the
  // walking frame's own rotation is not a measure per phase (turning on the spot, one step opens
  // the feet by the whole rotation, the next closes them without rotation). The step's
  // covariance goes into cov_WQ.
  Pose2 ExecutedStep(const engine::PhaseSlot& slot, const Pose2& X_LR, bool measurement_ok) {
    const Pose2& commanded = slot.feet.next_step;
    Pose2 step = commanded;
    double kinematic_theta = commanded.theta;
    if (params.observer.enabled && params.observer.measured_odometry && measurement_ok) {
      step = engine::CalcOdometryStep(params, slot.pendulum.support, commanded, X_LR);
      const Pose2 measured = engine::CalcMeasuredStep(params, slot.pendulum.support, X_LR);
      // the feet's measured relative yaw is the kinematic rotation the gyro is fused with; without
      // the gyro the commanded rotation stays (the measured yaw alone made the heading worse,
      // doc/engine.md)
      if (params.observer.gyro_odometry &&
          std::abs(WrapAngle(measured.theta - commanded.theta)) <= kMaxMeasuredYawDeviation) {
        kinematic_theta = measured.theta;
      }
    }
    const double slip_var = odometry::kSlipYawStd * odometry::kSlipYawStd;
    odometry::FusedRotation fused{kinematic_theta, slip_var, 0.0};
    if (params.observer.gyro_odometry) {
      const observer::GyroStep gyro =
          observer::TakeGyroStep(params.cycle_time, kGyroBias, &gyro_yaw);
      fused = odometry::FuseStepRotation(kinematic_theta, slip_var,
                                         WrapAngle(commanded.theta - TorsoTurn(slot) + gyro.yaw),
                                         gyro.step_var, gyro.valid, gyro.var);
    }
    step.theta = fused.theta;
    cov_WQ = odometry::PropagateCovariance(X_WQ, cov_WQ, step,
                                           odometry::StepCovariance(step, fused.var));
    return step;
  }

  // The torso's commanded turn over a phase [rad] (see ExecutedStep).
  static double TorsoTurn(const engine::PhaseSlot& slot) {
    if (!slot.feet.swing) return 0.0;
    return 0.5 * WrapAngle(slot.feet.next_step.theta + slot.feet.step.theta);
  }

  // The gyro's motion class of this cycle (its bias is learnt standing and walking in place).
  observer::GyroMotion GyroMotionNow() const {
    if (walk_state == WalkState::kStanding || queue.count == 0) {
      return observer::GyroMotion::kStanding;
    }
    const engine::PhaseSlot& s = queue.slot[0];
    auto zero = [](const Pose2& p) {
      return std::abs(p.x) < 1e-4 && std::abs(p.y) < 1e-4 && std::abs(p.theta) < 1e-4;
    };
    const bool in_place =
        s.pendulum.type == PhaseType::kWalk && zero(s.feet.step) && zero(s.feet.next_step);
    return in_place ? observer::GyroMotion::kWalkingInPlace : observer::GyroMotion::kWalking;
  }

  // The window over which a swing foot turns by `rotation` in a phase of `duration`.
  engine::TurnWindow TurnWindowFor(double rotation, double duration) const {
    return engine::CalcTurnWindow(params.swing, rotation, duration, HipYawPitchSpeed(),
                                  YawPerHipAngle());
  }
  // The HipYawPitch motor's no-load speed [rad/s] (the fastest a target may move).
  double HipYawPitchSpeed() const {
    return max_joint_step[Index(Joint::kLHipYawPitch)] / params.cycle_time;
  }
  // The feet's relative yaw per radian of HipYawPitch: both legs yaw by q cos b for a HipYawPitch
  // angle q (b the axes' tilt from the vertical) [-].
  double YawPerHipAngle() const { return 2.0 * std::cos(model.leg.hip_axis_tilt); }
  engine::TurnWindow NominalTurnWindow() const { return TurnWindowFor(0.0, NominalDuration()); }

  // Lift, sole pitch and turn window of a swing phase from its landing step.
  void SetSwingShape(engine::PhaseSlot* slot) const {
    const double T = slot->duration;
    const Pose2& s = slot->feet.next_step;
    // the swing foot turns from its lift-off yaw (−θ of this phase's step) to its landing yaw
    slot->feet.turn = TurnWindowFor(WrapAngle(s.theta + slot->feet.step.theta),
                                    slot->pendulum.t_e - slot->pendulum.t_b);
    const double rx = std::abs(s.x) / std::max(1e-6, params.planner.max_speed_forward * T);
    const double ry = std::abs(s.y) / std::max(1e-6, params.planner.max_speed_sideways * 2.0 * T);
    const double ratio = std::min(1.0, std::max(rx, ry));
    slot->feet.step_height =
        params.swing.step_height +
        ratio * (params.swing.step_height_full_speed - params.swing.step_height);
    slot->feet.sole_pitch = params.swing.sole_pitch_per_step * s.x;
  }

  // Plans the phase after the next one (its step is where slot 1's swing foot lands).
  // The speed -> step conversion uses the phases' real durations: Algorithm 1 lengthens a phase
  // whose lateral step widens the feet, so a step sized with the nominal duration would walk
  // slower than asked. A few fixed-point iterations on that duration. A forward step takes the
  // time between the two phases' pivot passages (StepInput::duration_x): with a lateral step the
  // phases are asymmetric about their pivot passage, and the forward steps must alternate in
  // length to walk a constant speed.
  static constexpr int kDurationIterations = 3;

  void PlanAhead() {
    const engine::PhaseQueue saved_queue = queue;
    const planner::PlannerState saved_planner = planner;
    planner::StepInput in;
    in.next_support = engine::OtherLeg(queue.slot[1].pendulum.support);
    in.X_WQ = Compose(X_WQ, queue.slot[0].feet.next_step);
    in.first_step = queue.slot[0].pendulum.type == PhaseType::kStart;
    in.heading_lead = engine::MeanTorsoLead(NominalTurnWindow());
    double duration = NominalDuration();
    double duration_x = NominalDuration();
    double duration_used = duration;
    planner::StepPlan plan;
    Pose2 achieved;
    for (int i = 0; i < kDurationIterations; ++i) {
      queue = saved_queue;
      planner = saved_planner;
      // the slow loop (slow_loop.h): steps sized with the duration that will be executed, the
      // forward step divided by the servos' measured / commanded step ratio (both 1 when off)
      in.duration = duration * duration_ratio_y.ratio;
      duration_used = duration;
      in.duration_x = duration_x * duration_ratio.ratio / step_ratio_x.ratio;
      plan =
          planner::PlanStep(params.planner, engine::GovernRequest(governor, request), in, &planner);
      // the lateral amplitude always comes from the nominal duration (and the step size)
      const double amplitude_duration =
          planner::StepDuration(params.planner, NominalDuration(), plan.step);
      achieved = engine::PlanThirdPhase(params, plan.step, amplitude_duration, plan.stop, &queue);
      if (plan.stop) break;
      // the time between two steps: this phase and the next (its provisional duration)
      const pendulum::PendulumPhase& p1 = queue.slot[1].pendulum;
      const pendulum::PendulumPhase& p2 = queue.slot[2].pendulum;
      const double real = 0.5 * ((p1.t_e - p1.t_b) + (p2.t_e - p2.t_b));
      const double real_x = p1.t_e - p2.t_b;  // pivot passage to pivot passage
      if (!(real > 0.05) || !(real_x > 0.05)) break;
      const bool converged =
          std::abs(real - duration) < 0.002 && std::abs(real_x - duration_x) < 0.002;
      duration = real;
      duration_x = real_x;
      if (converged) break;
    }
    if (plan.step_consumed) ++request.next_step;
    // the step just planned lands at the end of slot 1 (slow loop: UpdateSlowRatios)
    sideways_T_next = plan.stop ? 0.0 : duration_used;
    planned_x_next = plan.stop ? 0.0 : achieved.x;
    // the r_x cap may have shortened the step: the planner accelerates from what was achieved.
    // Where the cap lengthened it (the pendulum was faster than planned), the planner keeps its
    // own speed: taking that one would raise the next step again, a runaway to the reach limit.
    if (!plan.stop) {
      const double v_achieved = achieved.x / in.duration_x;
      if (std::abs(v_achieved) < std::abs(planner.speed.x)) planner.speed.x = v_achieved;
    }
    SetSwingShape(&queue.slot[1]);
  }

  // The slow loop's ratios at a support change (slow_loop.h): the phase's executed over its
  // planned duration, the measured over the commanded forward step. Walk phases of the closed loop
  // only; a step shorter than 2 cm or a measured step the odometry finds implausible gives no
  // sample.
  void UpdateSlowRatios(const engine::PhaseSlot& slot, const Pose2& X_LR, bool measurement_ok) {
    const ObserverParams& ob = params.observer;
    if (!ob.enabled || !measurement_ok || slot.pendulum.type != PhaseType::kWalk) return;
    const double executed = slot.pendulum.t_e - slot.pendulum.t_b;  // the refit moves t and t_b
    if (planned_duration > 0.05) {
      observer::UpdateRatio(executed / planned_duration, executed, ob.duration_ratio_time_constant,
                            ob.max_duration_change, &duration_ratio);
    }
    const Pose2& commanded = slot.feet.next_step;
    // a sideways step (the outer foot's, every other phase) was sized for 2 T by the planner
    // (PlanAhead's duration, provisional for the phase after it); the two phases it spans took
    // the executed durations of this phase and the one before
    if (std::abs(commanded.y) > 0.02 && sideways_T_landing > 0.05 && last_executed > 0.05) {
      observer::UpdateRatio(0.5 * (executed + last_executed) / sideways_T_landing, executed,
                            ob.duration_ratio_time_constant, ob.max_duration_change,
                            &duration_ratio_y);
    }
    last_executed = executed;
    if (std::abs(slot.feet.next_step.theta) <= observer::kRhythmMaxTurnStep) {
      observer::UpdateRhythm(observer::LateralSlope(lateral_sums), executed,
                             ob.rhythm_time_constant, ob.min_lateral_tracking, ob.max_rhythm_change,
                             &rhythm);
    }
    if (ob.step_ratio_time_constant > 0.0) {
      const Pose2 m = engine::CalcOdometryStep(params, slot.pendulum.support, commanded, X_LR);
      if (m.x != commanded.x || m.y != commanded.y) {
        // over the planned step (observer.step_ratio_planned): the corrections' persistent
        // shortening of the steps is compensated with the servos' lag
        const double ref = ob.step_ratio_planned ? planned_x_landing : commanded.x;
        if (std::abs(commanded.x) > 0.02 && std::abs(ref) > 0.02) {
          observer::UpdateRatio(m.x / ref, executed, ob.step_ratio_time_constant,
                                ob.max_step_ratio_change, &step_ratio_x);
        }
      }
    }
  }

  // 0. Request (engine/request_check.h): the walk request checked at the boundary; an invalid one
  // leaves the last valid one in force (non-finite or out of its fields' domains: kFaultRequest),
  // a target beyond 100 m and steps beyond the step limits are clipped. Writes request_in_force,
  // rejected_requests, debug->faults.
  void CheckRequest(const WalkRequest& walk_request, WalkDebug* debug) {
    const engine::RequestVerdict verdict =
        engine::ValidateRequest(params.planner, walk_request, &request_in_force);
    if (verdict.error != engine::RequestError::kNone) {
      debug->faults |= kFaultRequest;
      ++rejected_requests;
    }
  }

  // What Sense measured in this cycle.
  struct Sensed {
    const engine::CheckedSensors& sensors;  // the checked frame (CheckFrame, engine/sense.h)
    double roll;                            // the torso's roll and pitch the engine uses [rad]
    double pitch;
    engine::MeasuredCom measured;  // the CoM from the measured joints and the torso's tilt
    bool measurement_ok;           // joints and IMU valid (else no correction in this cycle)
  };

  // 1. Sense, on the checked frame (CheckFrame): the torso's roll and pitch (LoLA's angles, or
  // the orientation filter: observer.orientation_source), the gyro's heading rate (its bias
  // estimated standing and walking in place; standing, the rotation it still sees, the walk's last
  // turn with the servos lagging, goes into the odometry), the measured CoM relative to each sole
  // (section 3.1). Writes orientation, gyro_yaw, X_WQ.theta (standing), debug->feet_measured.
  Sensed Sense(const engine::CheckedSensors& sensors, WalkDebug* debug) {
    const double dt = params.cycle_time;
    double roll = sensors.torso_angles[0], pitch = sensors.torso_angles[1];
    if (params.observer.orientation_source == 1 && sensors.imu_valid) {
      observer::UpdateOrientation(sensors.gyroscope, sensors.accelerometer, dt,
                                  params.pendulum.gravity, params.observer.orientation_filter_gain,
                                  &orientation);
      roll = orientation.roll;
      pitch = orientation.pitch;
    }
    if (params.observer.gyro_odometry) {
      const double standing_turn =
          observer::UpdateGyroYaw(sensors.gyroscope, roll, pitch, dt, sensors.imu_valid,
                                  GyroMotionNow(), kGyroBias, &gyro_yaw);
      if (queue.count == 0) X_WQ.theta = WrapAngle(X_WQ.theta + standing_turn);
    }
    const bool sole_axes = params.observer.enabled && params.observer.sole_tilt_time_constant > 0.0;
    const Sensed s{sensors, roll, pitch,
                   engine::MeasureCom(model, sensors.q, roll, pitch, sole_axes),
                   !(sensors.faults & (kFaultJointPosition | kFaultImu))};
    debug->feet_measured = s.measured.X_LR;
    return s;
  }

  // The frame checked (engine/sense.h CheckSensorFrame) against the fallback: the last targets and
  // the commanded torso tilt (on the first cycle the measured joints, the stand posture where they
  // are not usable). A frame repeated bit for bit while walking is stale (kFrozenFrameRepeats,
  // motion_output.h): the whole measurement is replaced by the model. Only the repeats while the
  // robot walks and its targets move count (a frame frozen in the stand is caught once it walks;
  // the last cycles of a stop phase move by less than an encoder step, body::kJointEncoderStep).
  // Writes frame_repeats, frozen_frames, last_frame_time.
  engine::CheckedSensors CheckFrame(const SensorFrame& frame) {
    engine::SensorFallback fallback;
    fallback.q = initialized ? last_q : FromLola(frame.joint_position);
    fallback.roll = commanded_roll;
    fallback.pitch = commanded_pitch;
    fallback.last_time = initialized ? last_frame_time : -1e300;
    if (!initialized) {
      for (int i = 0; i < kNumJoints; ++i) {
        if (!std::isfinite(fallback.q[i])) fallback.q[i] = stand_q[i];
      }
    }
    engine::CheckedSensors sensors = engine::CheckSensorFrame(model, frame, fallback);
    const int repeats = engine::CountFrameRepeats(frame, &frame_repeats);
    if (!initialized || walk_state == WalkState::kStanding ||
        !(target_motion > body::kJointEncoderStep)) {
      frame_repeats.repeats = 0;
    } else if (repeats > kFrozenFrameRepeats) {
      engine::DiscardStaleMeasurement(fallback, &sensors);
      ++frozen_frames;
    }
    if (!(sensors.faults & kFaultTime)) last_frame_time = frame.time;
    return sensors;
  }

  // The first cycle: the walk starts from the measured posture q, within the joint limits from
  // the first cycle on (a measured posture beyond them, which the check accepts up to 0.2 rad past
  // a limit, starts from the nearest limit). Writes initialized, initial_q, blend, last_q,
  // last_output.
  void StartFromMeasuredPosture(const JointArray& q) {
    initialized = true;
    initial_q = q;
    body::ClampToLimits(model, &initial_q);
    blend = 0.0;
    last_q = initial_q;
    last_output = ToLola(initial_q);
  }

  // The request in force latched in the odometry frame (planner::LatchRequest), and walking
  // straight in the speed mode its heading held on the odometry's (heading_hold.h; closed loop
  // only: open loop is the model alone, no gyro feedback), the turn rate clipped to what the
  // HipYawPitch turns (turn_limit.h, open and closed loop: a limit of the motor). Reads
  // request_in_force and the robot's frame (after Sense's standing turn); writes request,
  // heading_hold.
  void TakeRequest() {
    planner::LatchRequest(request_in_force, RobotFrame(), &request);
    request.speed.theta = odometry::HeadingHoldTurn(
        params.observer.enabled ? params.observer.heading_hold_gain : 0.0,
        request.mode == WalkRequest::Mode::kSpeed, walk_state != WalkState::kStanding,
        request.speed, RobotFrame().theta, &heading_hold);
    // the turn rate the HipYawPitch walks (turn_limit.h; issue 12: asking for more turn never
    // turns slower)
    if (request.mode == WalkRequest::Mode::kSpeed && request.speed.theta != 0.0 &&
        params.reaction.turn_rate_share > 0.0) {
      const double hip_rate =
          engine::HipTurnRate(params.swing, HipYawPitchSpeed(), YawPerHipAngle());
      request.speed.theta =
          engine::ClipTurnRate(request.speed.theta, params.reaction.turn_rate_share, hip_rate);
    }
  }

  // Beyond the paper: the push gate (push_reaction.h), from the last cycle's deviation; true while
  // a push's deviation lasts (and gate_hold after): the slow loop's estimates and the innovation
  // bias hold. Writes push_gate.
  bool PushGateHolds() {
    return engine::UpdatePushGate(params.reaction,
                                  reaction.have_last ? reaction.e : Eigen::Vector2d::Zero(),
                                  params.cycle_time, &push_gate);
  }

  // 2. Observe, the model's part (the prediction of eq. 12): the in-sync phase one cycle on.
  // Standing, a walk starts when the request wants one (StartWalkIfWanted); walking, the in-sync
  // phase's time advances by the cycle, the queue hands over at its support change (HandOver) and
  // the robot comes to rest at the stop phase's end (ComeToRest). Reads s (the measured step at a
  // support change), push_hold; writes queue, walk_state and what those write.
  void AdvancePhase(const Sensed& s, bool push_hold) {
    if (walk_state == WalkState::kStanding) {
      StartWalkIfWanted();
      return;
    }
    pendulum::PendulumPhase& ph = queue.slot[0].pendulum;
    ph.t += params.cycle_time;
    if (ph.type != PhaseType::kStop && ph.t >= ph.t_e && queue.count >= 2) {
      HandOver(s, push_hold);
    } else if (ph.type == PhaseType::kStop && ph.t >= ph.t_e) {
      ComeToRest();
    }
    if (queue.count > 0) SetWalkState();
  }

  // Standing (blended into the stand): a start phase when the request wants a walk, its first
  // swing leg from the request. Writes planner, queue, walk_state, gyro_yaw, phase_id.
  void StartWalkIfWanted() {
    if (blend >= 1.0 && planner::WantsToWalk(params.planner, request, RobotFrame())) {
      const SupportLeg first_swing = planner::FirstSwingLeg(request, RobotFrame());
      planner = planner::PlannerState{};
      if (engine::StartWalk(params, first_swing, stand_com, NominalDuration(), &queue)) {
        walk_state = WalkState::kStarting;
        observer::StartGyroStep(&gyro_yaw);
        ++phase_id;
      }
    }
  }

  // The in-sync phase's support change: the slow loop's ratios sampled (UpdateSlowRatios; not
  // while the push gate holds), the executed step (ExecutedStep: commanded or measured) moves
  // X_WQ, the queue shifts and the new in-sync phase starts at its begin plus the overshoot.
  // Writes the ratios, sideways_T_landing, X_WQ, cov_WQ, gyro_yaw, queue, planned_duration,
  // phase_id.
  void HandOver(const Sensed& s, bool push_hold) {
    const pendulum::PendulumPhase& ph = queue.slot[0].pendulum;
    const double overshoot = ph.t - ph.t_e;
    UpdateSlowRatios(queue.slot[0], s.measured.X_LR, s.measurement_ok && !push_hold);
    lateral_sums = observer::LateralSums{};
    sideways_T_landing = sideways_T_next;
    planned_x_landing = planned_x_next;
    X_WQ = Compose(X_WQ, ExecutedStep(queue.slot[0], s.measured.X_LR, s.measurement_ok));
    engine::ShiftQueue(&queue);
    queue.slot[0].pendulum.t = queue.slot[0].pendulum.t_b + overshoot;
    planned_duration = queue.slot[0].pendulum.t_e - queue.slot[0].pendulum.t_b;
    ++phase_id;
  }

  // The stop phase's end: the robot stands where the stop phase left the CoM; the torso's turn
  // over the stop phase (the feet stand: what the gyro saw is the last step's lagging turn) goes
  // into the odometry (observer.gyro_odometry). Writes gyro_yaw, X_WQ.theta, stand_com, queue,
  // walk_state, phase_id.
  void ComeToRest() {
    const pendulum::PendulumPhase& ph = queue.slot[0].pendulum;
    if (params.observer.gyro_odometry) {
      const observer::GyroStep gyro =
          observer::TakeGyroStep(params.cycle_time, kGyroBias, &gyro_yaw);
      if (gyro.valid && std::abs(gyro.yaw) <= odometry::kMaxGyroDeviation) {
        X_WQ.theta = WrapAngle(X_WQ.theta + gyro.yaw);
      }
    }
    stand_com = engine::EvalCom(ph, ph.t_e).p_QC;
    queue.count = 0;
    walk_state = WalkState::kStanding;
    ++phase_id;
  }

  // The walk state of the in-sync phase's type. Writes walk_state.
  void SetWalkState() {
    switch (queue.slot[0].pendulum.type) {
      case PhaseType::kStart:
        walk_state = WalkState::kStarting;
        break;
      case PhaseType::kWalk:
        walk_state = WalkState::kWalking;
        break;
      case PhaseType::kStop:
        walk_state = WalkState::kStopping;
        break;
    }
  }

  // What Observe found, for Correct.
  struct Observation {
    double u = 0.0;               // progress of the in-sync phase (0 standing)
    pendulum::ComState expected;  // the in-sync pendulum's CoM (eq. 10)
    Eigen::Vector2d innovation = Eigen::Vector2d::Zero();  // for the Kalman step [m]
    bool correct = false;                                  // the correction runs in this cycle
  };

  // 2. Observe: walking, ObserveWalk; standing, the resting CoM against the CoM measured from the
  // left sole (no correction). Writes debug's com_expected, com_measured, com_estimated.
  Observation Observe(const Sensed& s, bool push_hold, WalkDebug* debug) {
    Observation o;
    if (queue.count == 0) {
      debug->com_expected = ToArray(stand_com);
      debug->com_measured = ToArray(engine::SupportSolePoint(params, SupportLeg::kLeft) +
                                    s.measured.p_SC[0].head<2>());
      debug->com_estimated = debug->com_expected;
      UpdateStandingSoleTilt(s);
    } else {
      ObserveWalk(s, push_hold, &o, debug);
    }
    return o;
  }

  // Standing (tilt14, observer.sole_tilt_standing): each leg's sole tilt measured and low-passed
  // while both feet are loaded, without the FSR veto (observer/slow_loop.h). Reads s; writes
  // sole_tilt.
  void UpdateStandingSoleTilt(const Sensed& s) {
    const ObserverParams& ob = params.observer;
    if (!ob.enabled || !ob.sole_tilt_standing || !(ob.sole_tilt_time_constant > 0.0) ||
        !s.measurement_ok) {
      return;
    }
    const std::array<double, 8>& f = s.sensors.fsr;  // LFoot FL, FR, RL, RR, then RFoot
    std::array<observer::SoleLoad, 2> load;
    for (int i = 0; i < 2; ++i) {
      load[i] = observer::SoleLoadShares(f[4 * i], f[4 * i + 1], f[4 * i + 2], f[4 * i + 3]);
      if (!load[i].valid) return;  // both feet loaded, or neither leg learns
    }
    for (int i = 0; i < 2; ++i) {
      observer::UpdateSoleTilt(i, observer::SoleTilt(s.measured.z_S[i]), load[i], params.cycle_time,
                               ob.sole_tilt_time_constant, ob.max_sole_tilt, 0.0,
                               ob.sole_tilt_pitch, &sole_tilt);
    }
  }

  // The measured CoM in the in-sync walking frame Q(u) against the in-sync pendulum's (eq. 10);
  // the innovation is their difference less the bias estimate (UpdateOffsets), clipped to
  // observer.max_error. The correction runs in the walk phases of the closed loop with a valid
  // measurement, until the commanded time passes the support change. Reads s, queue; writes *o,
  // debug's com_expected, com_measured, com_estimated, com_innovation and what UpdateOffsets
  // writes. (A function of its own, beside Observe, so that GCC inlines both into Update.)
  void ObserveWalk(const Sensed& s, bool push_hold, Observation* out, WalkDebug* debug) {
    Observation& o = *out;
    const engine::PhaseSlot& s0 = queue.slot[0];
    o.u = engine::PhaseProgress(s0.pendulum, s0.pendulum.t);
    o.expected = engine::EvalCom(s0.pendulum, s0.pendulum.t);
    const int side = s0.pendulum.support == SupportLeg::kRight ? 1 : 0;
    const Eigen::Vector2d c = engine::SupportSolePoint(params, s0.pendulum.support);
    const double alpha = engine::FrameRotation(s0.feet.step.theta, o.u);
    // the support sole sits at R(α) c with yaw α in Q(u) (gait_geometry.h)
    const Eigen::Vector2d x_m = Eigen::Rotation2Dd(alpha) * (c + s.measured.p_SC[side].head<2>());
    const Eigen::Vector2d raw = x_m - o.expected.p_QC;
    const bool walk = s0.pendulum.type == PhaseType::kWalk;
    UpdateOffsets(raw, walk && s.measurement_ok && !push_hold);
    if (params.observer.enabled && params.observer.sole_tilt_time_constant > 0.0 && walk &&
        s.measurement_ok && !push_hold && o.u >= observer::kSoleTiltPhaseBegin &&
        o.u <= observer::kSoleTiltPhaseEnd &&
        std::abs(s0.feet.step.theta) <= observer::kSoleTiltMaxTurnStep) {
      const std::array<double, 8>& f = s.sensors.fsr;  // LFoot FL, FR, RL, RR, then RFoot
      const int k = 4 * side;
      const observer::SoleLoad load = observer::SoleLoadShares(f[k], f[k + 1], f[k + 2], f[k + 3]);
      // tilt14: only while the sole is flat by its FSRs (observer.sole_tilt_flat_share)
      if (observer::SoleIsFlat(load, params.observer.sole_tilt_flat_share)) {
        observer::UpdateSoleTilt(
            side, observer::SoleTilt(s.measured.z_S[side]), load, params.cycle_time,
            params.observer.sole_tilt_time_constant, params.observer.max_sole_tilt,
            params.observer.sole_tilt_edge_share, params.observer.sole_tilt_pitch, &sole_tilt);
      }
    }
    const double tau = params.observer.bias_time_constant;
    const double e = params.observer.max_error;
    o.innovation =
        (raw - (tau > 0.0 ? innovation_bias : Eigen::Vector2d::Zero())).cwiseMax(-e).cwiseMin(e);
    debug->com_innovation = ToArray(o.innovation);
    if (walk && s.measurement_ok) {
      observer::AccumulateLateral(o.expected.p_QC.y(), x_m.y(), &lateral_sums);
    }
    debug->com_expected = ToArray(o.expected.p_QC);
    debug->com_measured = ToArray(x_m);
    debug->com_estimated = debug->com_expected;
    const bool commanded_crossed = s0.pendulum.t + params.observer.delay >= s0.pendulum.t_e;
    o.correct = params.observer.enabled && s.measurement_ok && walk && queue.count >= 2 &&
                !commanded_crossed;
  }

  // Beyond the paper, from the raw error x_m − x_e of a valid walk-phase measurement (`sample`;
  // none while the push gate holds): the innovation's bias estimate (observer.bias_time_constant:
  // the constant part of the error is a bias, not a motion to correct) and the slow loop's
  // persistent CoM offset, which the commanded CoM absorbs (slow_loop.h). Writes innovation_bias,
  // com_offset.
  void UpdateOffsets(const Eigen::Vector2d& raw, bool sample) {
    const double dt = params.cycle_time;
    const double tau = params.observer.bias_time_constant;
    if (tau > 0.0 && sample) innovation_bias += std::min(1.0, dt / tau) * (raw - innovation_bias);
    if (params.observer.enabled && sample) {
      observer::UpdateComOffset(raw, dt, params.observer.offset_time_constant,
                                params.observer.max_offset, &com_offset);
    }
  }

  // The Kalman estimate of the CoM per axis [x, y] (EstimateCom).
  struct ComEstimate {
    observer::AxisEstimate x;
    observer::AxisEstimate y;
  };

  // 2. Observe, the Kalman step per axis (eqs. 12-14; observer/com_kalman.h): the in-sync
  // pendulum's prediction updated with the innovation; only where the correction runs (Observe's
  // `correct`). Reads expected, innovation; writes filter and debug->com_estimated.
  ComEstimate EstimateCom(const Eigen::Vector2d& innovation, const pendulum::ComState& expected,
                          WalkDebug* debug) {
    const ObserverParams& ob = params.observer;
    const observer::AxisNoise nx{ob.process_std_position, ob.process_std_velocity,
                                 ob.measurement_std_x};
    const observer::AxisNoise ny{ob.process_std_position, ob.process_std_velocity,
                                 ob.measurement_std_y};
    const double dt = params.cycle_time;
    const observer::AxisEstimate ex = observer::UpdateAxis(dt, expected.p_QC.x(), expected.v_QC.x(),
                                                           innovation.x(), nx, &filter[0]);
    const observer::AxisEstimate ey = observer::UpdateAxis(dt, expected.p_QC.y(), expected.v_QC.y(),
                                                           innovation.y(), ny, &filter[1]);
    debug->com_estimated = {ex.position, ey.position};
    return {ex, ey};
  }

  // 3. Correct (paper sections 3.1, 3.2; doc/engine.md "One cycle"): the in-sync pendulum through
  // the estimate of EstimateCom — y by the refit (eqs. 17-20), x by system 9 when the successor is
  // rebuilt from the corrected end state — and the swing foot redirected to the new landing point.
  // Writes queue (on failure the uncorrected plan, counted in queue.planning_failures). Three
  // snapshots of the queue: `saved` (uncorrected), `refit_only` (slot 0 refit, the successor not
  // rebuilt), and AdjustStep's trial.
  void Correct(const ComEstimate& est) {
    // a capture step moved this phase's landing point: the commanded CoM stays until it lands
    if (engine::CaptureStepHoldsCorrection(capture, phase_id)) return;
    const engine::PhaseQueue saved = queue;
    const Params& cp = CorrectionParams(est.x.velocity);
    RefitY(est.y);
    const Pose2 old_step = queue.slot[0].feet.next_step;
    const engine::PhaseQueue refit_only = queue;
    bool ok = engine::ReplanSuccessor(cp, 0, est.x.position, est.x.velocity, true,
                                      params.observer.max_step_adjustment, &queue);
    if (ok && params.observer.step_adjust_ratio > 0.0) AdjustStep(cp, est.x, saved, refit_only);
    if (ok) ok = RedirectSwing(cp, est.x, old_step, refit_only);
    KeepOrRevert(ok, saved);
  }

  // The parameters the correction plans with: the slow loop's pivot cap (walking forward
  // (backward) the balance cap on r_x is narrowed to observer.accelerating_pivot_cap on the side
  // that accelerates the CoM along the walk, a pivot behind (ahead of) the CoM's path; the braking
  // side keeps the full cap). Only while the CoM estimate moves along the walk too (v_x, the
  // estimate's Q-frame velocity [m/s], beyond kPivotCapSpeed on the planned speed's side): a CoM
  // running against the walk (random:4's forward runaway in a backward walk, doc/soak.md; a push
  // from the front while walking forward) needs exactly the narrowed side to brake, and with it
  // narrowed system 9 lengthens the steps instead, ever more (0.12 m steps for a backward request,
  // then the fall). Reads planner.speed.
  const Params& CorrectionParams(double v_x) const {
    const double vx = planner.speed.x;
    if (vx > kPivotCapSpeed && v_x > kPivotCapSpeed) return params_forward;
    if (vx < -kPivotCapSpeed && v_x < -kPivotCapSpeed) return params_backward;
    return params;
  }

  // The y pendulum of the in-sync phase through the estimate (eqs. 17-20, pendulum_refit.h),
  // unless the refit is implausible (a time jump beyond kMaxRefitTimeJump, or x0 changing side).
  // Writes queue.slot[0].pendulum (x0.y, t, t_b: the phase's begin moves with its time, so its
  // progress, the feet, does not jump).
  void RefitY(const observer::AxisEstimate& ey) {
    pendulum::PendulumPhase& ph = queue.slot[0].pendulum;
    const pendulum::PendulumYRefit refit =
        pendulum::RefitPendulumY(ph.k.y(), ph.r.y(), ey.position, ey.velocity);
    if (refit.status == pendulum::PendulumRefitStatus::kOk &&
        std::abs(refit.t - ph.t) < kMaxRefitTimeJump && refit.x0 * ph.x0.y() > 0.0) {
      ph.x0.y() = refit.x0;
      ph.t_b += refit.t - ph.t;
      ph.t = refit.t;
    }
  }

  // Beyond the paper (observer.step_adjust_ratio): keep (part of) the time left until the support
  // change and move the landing foot instead, the step for that time by the inverse of Algorithm
  // 1, within observer.max_step_adjustment of the planned step. Reads saved (the uncorrected
  // plan: the time left before), refit_only (the planned step, slot 0's refit pendulum) and the
  // corrected queue; writes queue when the adjusted successor has a solution.
  void AdjustStep(const Params& cp, const observer::AxisEstimate& ex,
                  const engine::PhaseQueue& saved, const engine::PhaseQueue& refit_only) {
    const double lambda = params.observer.step_adjust_ratio;
    const double widening = params.observer.max_step_adjustment;
    const pendulum::PendulumPhase& before = saved.slot[0].pendulum;
    const pendulum::PendulumPhase& p0 = queue.slot[0].pendulum;
    const pendulum::PendulumPhase& p1 = queue.slot[1].pendulum;
    const double left_before = before.t_e - before.t;
    const double left_now = p0.t_e - p0.t;
    const double t_e = p0.t + left_now + lambda * (left_before - left_now);
    const pendulum::SupportChangeTimingInput in = pendulum::LateralTimingInput(p0, p1);
    const double planned = refit_only.slot[1].pendulum.s.y();
    const double s_y = std::clamp(pendulum::CalcStepForSupportChange(in, t_e, nullptr),
                                  planned - widening, planned + widening);
    engine::PhaseQueue adjusted = queue;
    adjusted.slot[1].pendulum.s.y() = s_y;
    adjusted.slot[0].pendulum = refit_only.slot[0].pendulum;
    if (engine::ReplanSuccessor(cp, 0, ex.position, ex.velocity, true, 0.0, &adjusted)) {
      queue = adjusted;
    }
  }

  // The swing foot redirected to the corrected landing point without a jump
  // (engine::RetargetSwing); beyond kMaxRetargetProgress of its motion it is too late: the
  // successor is re-planned from refit_only without widening and the landing point old_step kept.
  // Writes queue; returns whether a plan remains.
  bool RedirectSwing(const Params& cp, const observer::AxisEstimate& ex, const Pose2& old_step,
                     const engine::PhaseQueue& refit_only) {
    engine::PhaseFeet& feet = queue.slot[0].feet;
    const Pose2 new_step = feet.next_step;
    feet.next_step = old_step;
    const pendulum::PendulumPhase& ph = queue.slot[0].pendulum;
    const double u = engine::PhaseProgress(ph, ph.t + params.observer.delay);
    if (engine::RetargetSwing(params, new_step, u, kMaxRetargetProgress, &feet)) return true;
    queue = refit_only;
    const bool ok = engine::ReplanSuccessor(cp, 0, ex.position, ex.velocity, true, 0.0, &queue);
    if (ok) engine::KeepStep(0, old_step, &queue);
    return ok;
  }

  // The correction taken or not: without a plan the uncorrected one (saved) stays and the failure
  // is counted; the slow loop's retiming bound drops a correction that would end the phase more
  // than observer.max_phase_shortening before its planned duration (the refit and Algorithm 1
  // answer a persistent deviation by ever shorter phases, which walk faster than asked; the next
  // cycle's correction is tried again). Reads planned_duration; writes queue.
  void KeepOrRevert(bool ok, const engine::PhaseQueue& saved) {
    if (!ok) {
      queue = saved;
      ++queue.planning_failures;
      return;
    }
    if (planned_duration > 0.0) {
      const pendulum::PendulumPhase& p0 = queue.slot[0].pendulum;
      if (p0.t_e - p0.t_b < planned_duration - params.observer.max_phase_shortening) {
        queue = saved;
      }
    }
  }

  // 3. Correct, beyond the paper: the fast loop, a capture step within the running swing
  // (push_reaction.h), from this cycle's measured deviation e = x_m − x_e − bias. Reads debug's
  // com_measured and com_expected; writes queue, reaction.
  void FastLoop(bool measurement_ok, const WalkDebug& debug) {
    if (!params.observer.enabled || queue.count == 0) return;
    const Eigen::Vector2d bias =
        params.observer.bias_time_constant > 0.0 ? innovation_bias : Eigen::Vector2d::Zero();
    const Eigen::Vector2d e(debug.com_measured[0] - debug.com_expected[0] - bias.x(),
                            debug.com_measured[1] - debug.com_expected[1] - bias.y());
    engine::ReactToPush(params, e, measurement_ok, phase_id, &queue, &reaction);
  }

  // 4. Plan, beyond the paper: the capture step forward/backward (capture_step.h) after the
  // planning (slot 2 exists once the commanded time has crossed the support change), from the
  // fast loop's deviation e and capture point deviation ξ of this cycle. Writes queue, capture.
  void CaptureStep(bool measurement_ok) {
    if (!params.observer.enabled || !params.capture.step || queue.count == 0) return;
    const bool walk = queue.slot[0].pendulum.type == PhaseType::kWalk && OnTheSpot();
    // the capture point deviation with the rate's share capture.rate_weight (ė is noisy)
    const double xi =
        reaction.e.x() + params.capture.rate_weight * (reaction.xi.x() - reaction.e.x());
    engine::UpdateCaptureStep(params, reaction.e.x(), xi,
                              measurement_ok && walk && reaction.have_last, phase_id, &queue,
                              &capture);
  }

  // Stepping on the spot, for the capture step and the backward brace (capture.max_speed, the
  // requested and the planned speed: the walk governor slows a pushed walk): walking, holding the
  // correction costs more than the step gains (doc/balance.md "The capture step"); and not
  // turning (capture.max_turn_rate: a turn's own x deviation started both, and a braced robot
  // cannot turn, doc/balance.md "The backward brace").
  bool OnTheSpot() const {
    return engine::StepsOnTheSpot(params.capture, planner.speed, AskedSpeed());
  }
  // the asked speed: the request's in speed mode, the planner's for a target or a step list
  Pose2 AskedSpeed() const {
    return request.mode == WalkRequest::Mode::kSpeed ? request.speed : planner.speed;
  }

  // Beyond the paper: the braces on the spot, backward and forward (capture_step.h UpdateBrace),
  // from the last cycle's deviation (as PushGateHolds) and, for the rate start
  // (capture.hold_rate_threshold), this cycle's gyro: true while one holds (the paper's
  // correction then holds too unless capture.hold_keeps_correction); the swing lift's share for
  // CommandWalk. Writes brace.
  bool BraceHolds(const Sensed& sensed) {
    const bool spot = engine::BraceOnTheSpot(
        params.capture, request.mode == WalkRequest::Mode::kSpeed, planner.speed, AskedSpeed());
    const bool valid = params.observer.enabled && reaction.have_last && queue.count > 0 &&
                       queue.slot[0].pendulum.type == PhaseType::kWalk;
    const double pitch_rate = sensed.sensors.imu_valid ? sensed.sensors.gyroscope[1]
                                                       : std::numeric_limits<double>::quiet_NaN();
    return engine::UpdateBrace(params.capture, reaction.e.x(), pitch_rate, spot, valid,
                               params.cycle_time, &brace);
  }

  // 4. Plan: once the commanded time passes the in-sync phase's support change, slot 1 is being
  // commanded and the phase after it (slot 2, where slot 1's swing foot lands) is needed
  // (PlanAhead). Writes queue, planner, request and what PlanAhead writes.
  void PlanWhenDue() {
    const pendulum::PendulumPhase& p0 = queue.slot[0].pendulum;
    if (queue.count == 2 && p0.type != PhaseType::kStop && p0.t + params.observer.delay >= p0.t_e &&
        queue.slot[1].pendulum.type != PhaseType::kStop) {
      // a capture step (capture_step.h): the planning from the plan's geometry, then the prop
      const bool capture_step = engine::CaptureStepPlanning(capture, phase_id);
      if (capture_step) engine::UndoCaptureStep(capture, &queue);
      PlanAhead();
      if (capture_step) engine::PropAfterCaptureStep(capture, params.capture.prop_down, &queue);
    }
  }

  // What Control commands: the posture target, and the phase it is in (phase_id + 1 once the
  // commanded time has crossed the in-sync phase's support change, frame_shift the step into that
  // phase's frame).
  struct Command {
    engine::PostureTarget target;
    int phase_id = 0;
    Eigen::Vector3d frame_shift = Eigen::Vector3d::Zero();  // [m]
  };

  // 5. Control: the commanded CoM, the feet and the torso observer.delay ahead of the in-sync
  // phase (CommandWalk) or the stand (CommandStand), then what every posture gets (CommandBody).
  // Reads the frame's joint temperatures (the heat relief); writes debug->com_target and what the
  // three write.
  Command Control(const LolaJointArray& joint_temperature, WalkDebug* debug) {
    Command c;
    c.phase_id = phase_id;
    if (queue.count > 0) {
      CommandWalk(&c, debug);
    } else {
      CommandStand(&c.target, debug);
    }
    CommandBody(joint_temperature, &c.target);
    return c;
  }

  // The walk's command (eq. 21): the CoM observer.delay ahead, crossing into slot 1 once the
  // commanded time passes the support change (then in slot 1's frame), the feet at that time
  // (gait_geometry.h, swing_trajectory.h: raised-cosine move and lift), the CoM's lift with the
  // swing and, with body_motion.torso_roll_planned, the planned torso roll (posture.h
  // PlannedTorsoRoll). Reads queue; writes *c, debug->com_target.
  void CommandWalk(Command* c, WalkDebug* debug) const {
    const double delay = params.observer.delay;
    const engine::PhaseSlot& s0 = queue.slot[0];
    const engine::PhaseSlot& s1 = queue.slot[queue.count >= 2 ? 1 : 0];
    const pendulum::ComState predicted = pendulum::PredictCom(s0.pendulum, s1.pendulum, delay);
    debug->com_target = ToArray(predicted.p_QC);
    const double tau = s0.pendulum.t + delay;
    const bool crossed =
        s0.pendulum.type != PhaseType::kStop && tau >= s0.pendulum.t_e && queue.count >= 2;
    const engine::PhaseSlot& sc = crossed ? s1 : s0;
    const double tau_c = crossed ? s1.pendulum.t_b + (tau - s0.pendulum.t_e) : tau;
    const Eigen::Vector2d p_C =
        predicted.p_QC - (crossed ? s1.pendulum.s : Eigen::Vector2d::Zero());
    const double u = engine::PhaseProgress(sc.pendulum, tau_c);
    // a brace brings the swing foot down (capture.hold_lift_scale)
    const engine::FeetPoses feet =
        engine::CalcFeetPoses(params, engine::BracedFeet(sc.feet, brace.lift_scale), u);
    engine::PostureTarget& target = c->target;
    target.left = feet.left;
    target.right = feet.right;
    const double lift = sc.pendulum.type == PhaseType::kWalk ? engine::LiftProfile(u) : 0.0;
    target.p_FC = {p_C.x(), p_C.y(), params.stance.com_height + params.body_motion.com_lift * lift};
    if (params.body_motion.torso_roll_planned) {
      // the planned roll (posture.h PlannedTorsoRoll): the paper's roll of the posture the phase
      // plans for its middle, the pendulum's CoM (less the slow loop's offset, as CommandBody
      // takes it) and the feet at u = 0.5 (their y alone counts: no brace); none in the start
      // phase (both feet down)
      double amplitude = 0.0;
      if (sc.pendulum.type != PhaseType::kStart) {
        const double t_mid = 0.5 * (sc.pendulum.t_b + sc.pendulum.t_e);
        const engine::FeetPoses mid_feet = engine::CalcFeetPoses(params, sc.feet, 0.5);
        engine::PostureTarget mid;
        mid.left = mid_feet.left;
        mid.right = mid_feet.right;
        mid.p_FC.y() = pendulum::CalcComState(sc.pendulum, t_mid).p_QC.y() - com_offset.offset.y();
        amplitude = engine::CalcTorsoRoll(params.body_motion, mid, 2.0 * params.stance.foot_y);
      }
      target.planned_torso_roll =
          engine::PlannedTorsoRoll(amplitude, u, params.body_motion.torso_roll_ramp_share);
    }
    if (crossed) {
      c->phase_id = phase_id + 1;
      c->frame_shift << s1.pendulum.s.x(), s1.pendulum.s.y(), 0.0;
    }
  }

  // The stand's command: both feet down where the stand frame puts them, the resting CoM drifting
  // back to the stand frame's origin (midway between the feet, pendulum.pivot_x ahead of the
  // soles' origins) and the slow loop's offset fading the same way (the stand is the stand
  // posture). Writes stand_com, com_offset, *target, debug->com_target.
  void CommandStand(engine::PostureTarget* target, WalkDebug* debug) {
    const double max_move = kStandRecentreSpeed * params.cycle_time;
    stand_com -= stand_com.cwiseMax(-max_move).cwiseMin(max_move);
    com_offset.offset -= com_offset.offset.cwiseMax(-max_move).cwiseMin(max_move);
    engine::PhaseFeet feet;
    feet.swing = false;
    const engine::FeetPoses poses = engine::CalcFeetPoses(params, feet, 0.0);
    target->left = poses.left;
    target->right = poses.right;
    target->p_FC = {stand_com.x(), stand_com.y(), params.stance.com_height};
    debug->com_target = ToArray(stand_com);
  }

  // What every posture gets: the slow loop's CoM offset absorbed and its heat relief (a hot knee
  // gets a higher stance; slow_loop.h; both zero when off), the torso's yaw (the feet's mean),
  // pitch and roll (section 4: tied to the lateral CoM offset, or the walk's planned roll
  // where CommandWalk set one, body_motion.torso_roll_planned; its speed limited from last
  // cycle's commanded_roll, body_motion.max_torso_roll_rate), the arm swing, the head and the
  // arms (UpdateUpperBody). Writes heat_relief, upper_q, upper_follows_own, *target.
  void CommandBody(const LolaJointArray& joint_temperature, engine::PostureTarget* target) {
    const ObserverParams& ob = params.observer;
    target->p_FC.x() -= com_offset.offset.x();
    target->p_FC.y() -= com_offset.offset.y();
    observer::UpdateHeatRelief(ob.enabled ? observer::HottestKnee(joint_temperature)
                                          : std::numeric_limits<double>::quiet_NaN(),
                               params.cycle_time, ob.heat_relief_start_c, ob.heat_relief_full_c,
                               ob.heat_relief_height, &heat_relief);
    target->p_FC.z() += heat_relief.raise_m;
    target->torso_yaw = 0.5 * (target->left.yaw + target->right.yaw);
    target->torso_pitch = params.stance.torso_pitch;
    const double roll =
        std::isnan(target->planned_torso_roll)
            ? engine::CalcTorsoRoll(params.body_motion, *target, 2.0 * params.stance.foot_y)
            : target->planned_torso_roll;
    target->torso_roll = engine::LimitTorsoRollRate(
        roll, commanded_roll, params.body_motion.max_torso_roll_rate, params.cycle_time);
    target->arm_swing =
        params.body_motion.arm_swing_per_step * 0.5 * (target->right.x - target->left.x);
    UpdateUpperBody(target->arm_swing);
    target->has_upper_body = true;
    target->upper_body = upper_q;
  }

  // 6. Act: the joint angles that put the whole-body CoM on the target (PlaceCom), the closed
  // loop's feedback into the joints (AddJointFeedback), the motors' speed limit
  // (LimitJointRates), the first second's blend from the measured posture (BlendIntoOutput).
  // Writes commanded_roll, commanded_pitch, out->joint_target, out->stiffness and what the four
  // write.
  void Act(const engine::CheckedSensors& sensors, bool push_hold, const Command& c,
           MotionOutput* out) {
    JointArray q = PlaceCom(c, &out->debug);
    AddJointFeedback(sensors, push_hold, &q);
    AddSoleTilt(&q);
    LimitJointRates(&q, &out->debug);
    commanded_roll = c.target.torso_roll;
    commanded_pitch = c.target.torso_pitch;
    BlendIntoOutput(q, out);
  }

  // The CoM placement and leg IK (posture.h, com_placement.h, leg_ik.h), warm-started from the
  // last joint targets and the last torso position, moved into this cycle's commanded frame (cold
  // after a jump by more than one phase). Writes p_FT, p_FT_valid, commanded_phase_id,
  // debug->faults (kFaultIkUnreachable).
  JointArray PlaceCom(const Command& c, WalkDebug* debug) {
    if (c.phase_id != commanded_phase_id) {
      if (c.phase_id == commanded_phase_id + 1) {
        p_FT -= c.frame_shift;  // the new commanded frame sits at its step in the old one
      } else {
        p_FT_valid = false;
      }
      commanded_phase_id = c.phase_id;
    }
    const engine::PostureTarget& target = c.target;
    if (!p_FT_valid) {
      p_FT = body::ColdStartTorsoPosition(
          model, target.p_FC,
          engine::TorsoRotation(target.torso_roll, target.torso_pitch, target.torso_yaw));
      p_FT_valid = true;
    }
    JointArray q = last_q;
    const body::ComPlacementResult placed =
        engine::SolvePosture(model, params.stance, target, &p_FT, &q);
    if (placed.ik_status == body::IkStatus::kUnreachable) debug->faults |= kFaultIkUnreachable;
    return q;
  }

  // Beyond the paper, the closed loop's feedback into the joints (observer.enabled = false is the
  // model alone, without any sensor feedback): the torso's rate into the support ankle
  // (observer.gyro_ankle_*_gain), the push damping while the push gate holds (push_hold) and the
  // fast loop's hip strategy (push_reaction.h). Writes *q, reaction.
  void AddJointFeedback(const engine::CheckedSensors& sensors, bool push_hold, JointArray* q) {
    const ObserverParams& ob = params.observer;
    if (!ob.enabled || queue.count == 0) return;
    const pendulum::PendulumPhase& p0 = queue.slot[0].pendulum;
    if (sensors.imu_valid && (ob.gyro_ankle_pitch_gain != 0.0 || ob.gyro_ankle_roll_gain != 0.0)) {
      const bool left = p0.support != SupportLeg::kRight;
      const Joint ap = left ? Joint::kLAnklePitch : Joint::kRAnklePitch;
      const Joint ar = left ? Joint::kLAnkleRoll : Joint::kRAnkleRoll;
      (*q)[Index(ap)] += ob.gyro_ankle_pitch_gain * sensors.gyroscope[1];
      (*q)[Index(ar)] += ob.gyro_ankle_roll_gain * sensors.gyroscope[0];
      body::ClampToLimits(model, q);
    }
    // the push damping while the push gate holds (push_reaction.h)
    if (push_hold &&
        (params.reaction.damping_pitch_gain != 0.0 || params.reaction.damping_roll_gain != 0.0)) {
      const bool left = p0.support != SupportLeg::kRight;
      const Eigen::Vector2d d =
          engine::PushDampingOffset(params.reaction, push_hold, sensors.imu_valid,
                                    {sensors.gyroscope[0], sensors.gyroscope[1]});
      (*q)[Index(left ? Joint::kLAnklePitch : Joint::kRAnklePitch)] += d.x();
      (*q)[Index(left ? Joint::kLAnkleRoll : Joint::kRAnkleRoll)] += d.y();
      body::ClampToLimits(model, q);
    }
    if (params.reaction.hip_roll_gain != 0.0) {
      const double hip =
          engine::HipRollOffset(params.reaction, engine::SideSign(p0.support), sensors.gyroscope[0],
                                sensors.imu_valid && p0.type == PhaseType::kWalk, &reaction);
      (*q)[Index(Joint::kLHipRoll)] += hip;
      (*q)[Index(Joint::kRHipRoll)] += hip;
      body::ClampToLimits(model, q);
    }
  }

  // Beyond the paper (the slow loop's sole tilt, observer/slow_loop.h): each leg's ankle roll and
  // pitch targets take that leg's sole tilt estimate, standing and walking (the estimate is learnt
  // in mid single support and held otherwise), so that the true sole-to-torso orientation is the
  // commanded one. Closed loop only (observer.enabled), off with sole_tilt_time_constant 0.
  void AddSoleTilt(JointArray* q) const {
    const ObserverParams& ob = params.observer;
    if (!ob.enabled || !(ob.sole_tilt_time_constant > 0.0)) return;
    const std::array<Eigen::Vector2d, 2> c =
        observer::SoleTiltCorrection(sole_tilt, ob.sole_tilt_common_deadband, ob.max_sole_tilt);
    const Eigen::Vector2d& l = c[0];
    const Eigen::Vector2d& r = c[1];
    (*q)[Index(Joint::kLAnkleRoll)] += l.x();
    (*q)[Index(Joint::kLAnklePitch)] += l.y();
    (*q)[Index(Joint::kRAnkleRoll)] += r.x();
    (*q)[Index(Joint::kRAnklePitch)] += r.y();
    body::ClampToLimits(model, q);
  }

  // Safety: no joint target moves faster than its motor's no-load speed (kFaultRateLimited when it
  // slows one); the shared HipYawPitch is one joint. Writes *q, last_q, debug's
  // rate_limited_joints and faults.
  void LimitJointRates(JointArray* q, WalkDebug* debug) {
    JointArray& qa = *q;
    std::uint32_t limited = 0;
    for (int i = 0; i < kNumJoints; ++i) {
      const double step = max_joint_step[i];
      const double d = qa[i] - last_q[i];
      if (std::abs(d) > step) {
        qa[i] = last_q[i] + (d > 0.0 ? step : -step);
        ++limited;
      }
    }
    qa[Index(Joint::kRHipYawPitch)] = qa[Index(Joint::kLHipYawPitch)];
    debug->rate_limited_joints = limited;
    if (limited > 0) debug->faults |= kFaultRateLimited;
    last_q = qa;
  }

  // The joint targets that go out: the first second blends from the measured posture
  // (kInitialBlendDuration), within the joint limits; the stiffness per group. Writes blend,
  // out->joint_target, out->stiffness.
  void BlendIntoOutput(const JointArray& q, MotionOutput* out) {
    JointArray q_out = q;
    if (blend < 1.0) {
      blend = std::min(1.0, blend + params.cycle_time / kInitialBlendDuration);
      const double b = engine::Blend(blend);
      for (int i = 0; i < kNumJoints; ++i) q_out[i] = initial_q[i] + b * (q[i] - initial_q[i]);
    }
    body::ClampToLimits(model, &q_out);  // a no-op but for rounding: the targets are within
    out->joint_target = ToLola(q_out);
    out->stiffness = stiffness;
  }

  // The odometry from the executed steps: the robot's frame now, its motion since the last cycle,
  // the covariances and the upcoming odometry (WriteOdometryModel). Writes odometry and out's
  // odometry fields.
  void WriteOdometry(MotionOutput* out) {
    const Pose2 X_WR = RobotFrame();
    out->odometry_delta = Compose(Inverse(odometry), X_WR);
    odometry = X_WR;
    out->odometry = odometry;
    WriteOdometryModel(out);
  }

  // The rest of the output: the walk state, the in-sync phase's progress u, the stability class
  // (stability.h: the torso's tilt and the CoM's error), whether another motion may take over,
  // the in-sync pendulum's debug values, the sensor fault bits and the planning failures; the walk
  // governor learns from the same balance input and push_hold (the push gate). Writes *out,
  // governor.
  void WriteStatus(const Sensed& s, double u, bool push_hold, MotionOutput* out) {
    WalkDebug& debug = out->debug;
    out->state = walk_state;
    out->phase = u;
    engine::StabilityInput balance;
    balance.imu_valid = s.sensors.imu_valid && !(s.sensors.faults & kFaultImu);
    balance.roll = s.roll;
    balance.pitch = s.pitch;
    balance.pitch_held = params.stance.torso_pitch;
    balance.joints_valid = s.measurement_ok;
    balance.com_error = Eigen::Vector2d(debug.com_measured[0] - debug.com_expected[0],
                                        debug.com_measured[1] - debug.com_expected[1]);
    out->stability = engine::ClassifyStability(balance);
    // the walk governor (walk_governor.h): the closed loop slows the walk while the torso tilts
    // and, with planner.governor_push_scale, while the push gate holds
    if (params.observer.enabled) {
      engine::UpdateWalkGovernor(params.planner, balance, params.cycle_time, &governor, push_hold);
    }
    out->leaving_possible = walk_state == WalkState::kStanding && blend >= 1.0;
    if (queue.count > 0) {
      const engine::PhaseSlot& s0 = queue.slot[0];
      out->support_leg =
          s0.pendulum.type == PhaseType::kWalk ? s0.pendulum.support : SupportLeg::kBoth;
      debug.pivot = ToArray(s0.pendulum.r);
      debug.x0 = ToArray(s0.pendulum.x0);
      debug.xd0 = ToArray(s0.pendulum.xd0);
      debug.t = s0.pendulum.t;
      debug.t_b = s0.pendulum.t_b;
      debug.t_e = s0.pendulum.t_e;
      debug.step = s0.feet.step;
      debug.next_step = s0.feet.next_step;
    }
    debug.faults |= s.sensors.faults;
    debug.planning_failures = static_cast<std::uint32_t>(queue.planning_failures);
  }

  // The last guard: nothing non-finite ever leaves the engine (no known input gets here;
  // GuardNonFinite), else these targets are the last good ones; then the counters and the cycle's
  // cost since t_start. Writes target_motion, last_output, last_odometry, fault_count, debug's
  // counters and cycle_cost_us.
  void Guard(std::chrono::steady_clock::time_point t_start, MotionOutput* out) {
    WalkDebug& debug = out->debug;
    if (!IsFinite(*out) || !IsFinite(planner.speed) || !IsFinite(X_WQ)) {
      GuardNonFinite(out);
    } else {
      target_motion = 0.0;
      for (int j = 0; j < kNumLolaJoints; ++j) {
        target_motion = std::max(target_motion, std::abs(out->joint_target[j] - last_output[j]));
      }
      last_output = out->joint_target;
      last_odometry = out->odometry;
    }
    if (debug.faults != kFaultNone) ++fault_count;
    debug.fault_count = fault_count;
    debug.rejected_requests = rejected_requests;
    debug.frozen_frames = frozen_frames;
    debug.non_finite_outputs = non_finite_outputs;
    debug.cycle_cost_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t_start)
            .count();
  }

  // One cycle (doc/engine.md "One cycle"): a waiting parameter change, then the stages in order
  // (0 request, 1 sense, 2 observe, 3 correct, 4 plan, 5 control, 6 act), then the output and its
  // last guard. Allocation-free, no I/O, no exceptions.
  MotionOutput Update(const SensorFrame& frame, const WalkRequest& walk_request) {
    const auto t_start = std::chrono::steady_clock::now();
    AdvanceParamChange();
    MotionOutput out;
    // 0. request, 1. sense
    CheckRequest(walk_request, &out.debug);
    const engine::CheckedSensors sensors = CheckFrame(frame);
    const Sensed sensed = Sense(sensors, &out.debug);
    if (!initialized) StartFromMeasuredPosture(sensed.sensors.q);
    TakeRequest();
    // 2. observe, 3. correct
    const bool push_hold = PushGateHolds();
    const bool brace_holds = BraceHolds(sensed);
    AdvancePhase(sensed, push_hold);
    const Observation obs = Observe(sensed, push_hold, &out.debug);
    if (obs.correct) {
      const ComEstimate est = EstimateCom(obs.innovation, obs.expected, &out.debug);
      if (!brace_holds || params.capture.hold_keeps_correction) Correct(est);
    }
    FastLoop(sensed.measurement_ok, out.debug);
    // 4. plan, 5. control, 6. act
    PlanWhenDue();
    CaptureStep(sensed.measurement_ok);
    const Command command = Control(frame.joint_temperature, &out.debug);
    Act(sensed.sensors, push_hold, command, &out);
    // the output and its last check
    WriteOdometry(&out);
    WriteStatus(sensed, obs.u, push_hold, &out);
    Guard(t_start, &out);
    return out;
  }

  // The covariances and the upcoming odometry of this cycle (MotionOutput).
  void WriteOdometryModel(MotionOutput* out) const {
    for (int i = 0; i < 9; ++i) out->odometry_covariance[i] = cov_WQ(i / 3, i % 3);
    out->odometry_step_end = odometry;
    out->odometry_next_step_end = odometry;
    if (queue.count == 0) return;
    const engine::PhaseSlot& s0 = queue.slot[0];
    const pendulum::PendulumPhase& p0 = s0.pendulum;
    out->step_end_in_s = std::max(0.0, p0.t_e - p0.t);
    // the in-sync step's covariance, the share of it this cycle walked
    const double duration = p0.t_e - p0.t_b;
    if (s0.feet.swing && duration > 0.0) {
      const double T = duration;
      const double rotation_var =
          params.observer.gyro_odometry
              ? gyro_yaw.bias_var * ((gyro_yaw.bias_walk_time + T) * (gyro_yaw.bias_walk_time + T) -
                                     gyro_yaw.bias_walk_time * gyro_yaw.bias_walk_time) +
                    gyro_yaw.rate_var * params.cycle_time * T
              : odometry::kSlipYawStd * odometry::kSlipYawStd;
      const Eigen::Matrix3d c = odometry::StepCovariance(s0.feet.next_step, rotation_var) *
                                std::min(1.0, params.cycle_time / T);
      for (int i = 0; i < 9; ++i) out->odometry_delta_covariance[i] = c(i / 3, i % 3);
    }
    const Pose2 X_WQ1 = Compose(X_WQ, s0.feet.next_step);  // the next phase's end frame
    out->odometry_step_end = Compose(X_WQ, engine::CalcRobotFrameInEndFrame(s0.feet, 1.0));
    if (p0.type == PhaseType::kStop || queue.count < 2) {
      out->odometry_next_step_end = out->odometry_step_end;
      return;
    }
    const engine::PhaseSlot& s1 = queue.slot[1];
    engine::PhaseFeet feet1 = s1.feet;
    if (s1.pendulum.type == PhaseType::kStop) {
      feet1.next_step = Pose2{};
    } else if (queue.count < 3) {
      // not planned yet: the planner's step for the request as it stands (PlanAhead's first
      // iteration, on copies)
      planner::PlannerState state = planner;
      planner::StepInput in;
      in.next_support = engine::OtherLeg(s1.pendulum.support);
      in.X_WQ = X_WQ1;
      in.first_step = p0.type == PhaseType::kStart;
      in.heading_lead = engine::MeanTorsoLead(NominalTurnWindow());
      in.duration = in.duration_x = NominalDuration();
      const planner::StepPlan plan =
          planner::PlanStep(params.planner, engine::GovernRequest(governor, request), in, &state);
      feet1.next_step = plan.stop ? Pose2{} : plan.step;
    }
    out->odometry_next_step_end = Compose(X_WQ1, engine::CalcRobotFrameInEndFrame(feet1, 1.0));
  }

  // A non-finite output: the last good joint targets go out (or this cycle's, if they are the
  // finite part), the rest of the output is its default (zeros, the stand) but for the odometry and
  // the counters, and the walk restarts from the measured posture into the stand (the odometry kept
  // where it was).
  void GuardNonFinite(MotionOutput* out) {
    ++non_finite_outputs;
    const std::uint32_t faults = out->debug.faults | kFaultNonFinite;
    const std::uint32_t failures = out->debug.planning_failures;
    const std::uint32_t limited = out->debug.rate_limited_joints;
    const LolaJointArray q = Finite(out->joint_target) ? out->joint_target : last_output;
    *out = MotionOutput{};
    out->joint_target = q;
    out->stiffness = stiffness;
    out->odometry = last_odometry;
    out->odometry_step_end = out->odometry_next_step_end = last_odometry;
    out->debug.faults = faults;
    out->debug.planning_failures = failures;
    out->debug.rate_limited_joints = limited;
    ResetWalk();
    X_WQ = last_odometry;
    odometry = last_odometry;
  }

  // parameters (changed only by SetParams, AdvanceParamChange) and model (immutable)
  Params params;
  Params params_forward;   // params with the forward walk's pivot cap (Correct)
  Params params_backward;  // and the backward walk's
  const body::BodyModel model;
  LolaJointArray stiffness;
  JointArray max_joint_step{};  // no-load speed x cycle: the fastest a target may move [rad]
  JointArray stand_q{};

  // state
  bool initialized = false;
  WalkState walk_state = WalkState::kStanding;
  engine::PhaseQueue queue;
  Pose2 X_WQ;      // end frame of the in-sync phase (or the stand frame) in W
  Pose2 odometry;  // the robot's walking frame in W
  Eigen::Vector2d stand_com = Eigen::Vector2d::Zero();  // resting CoM in the stand frame [m]
  planner::RequestState request;
  planner::PlannerState planner;
  std::array<observer::AxisFilter, 2> filter;
  observer::OrientationState orientation;
  observer::GyroYawState gyro_yaw;
  odometry::HeadingHoldState heading_hold;           // the speed mode's heading hold
  Eigen::Matrix3d cov_WQ = Eigen::Matrix3d::Zero();  // covariance of X_WQ [m², m rad, rad²]
  JointArray initial_q{};
  JointArray last_q{};
  double blend = 0.0;
  double last_frame_time = 0.0;
  double commanded_roll = 0.0;
  double commanded_pitch = 0.0;
  Eigen::Vector3d p_FT = Eigen::Vector3d::Zero();             // torso in the commanded frame [m]
  Eigen::Vector2d innovation_bias = Eigen::Vector2d::Zero();  // constant part of x_m - x_e [m]
  engine::PushReactionState reaction;                         // the fast loop (push_reaction.h)
  engine::CaptureStepState capture;          // the capture step forward/backward (capture_step.h)
  engine::PushGateState push_gate;           // a push is not an offset: the slow estimates hold
  engine::BraceState brace;                  // the braces on the spot (capture_step.h)
  observer::ComOffsetState com_offset;       // the slow loop's persistent CoM offset (slow_loop.h)
  observer::HeatReliefState heat_relief;     // the slow loop's stance raise for hot knees
  engine::WalkGovernorState governor;        // the walk governor's speed scale (walk_governor.h)
  observer::RatioEstimate duration_ratio;    // executed / planned single support duration
  observer::RatioEstimate step_ratio_x;      // measured / commanded forward step
  observer::RatioEstimate duration_ratio_y;  // executed / planned time of a sideways step
  observer::LateralSums lateral_sums;        // the in-sync phase's expected and measured CoM y
  observer::RhythmState rhythm;              // the lateral rhythm's phase duration factor
  observer::SoleTiltState sole_tilt;         // each leg's support-sole tilt (slow_loop.h)
  double planned_x_next = 0.0, planned_x_landing = 0.0;
  double sideways_T_next = 0.0;     // T the planner sized the step landing after slot 1 with [s]
  double sideways_T_landing = 0.0;  // the same for the step landing at the end of slot 0 [s]
  double last_executed = 0.0;       // the previous walk phase's executed duration [s]
  double planned_duration = 0.0;    // the in-sync phase's t_e − t_b when it became slot 0 [s]
  bool p_FT_valid = false;
  int phase_id = 0;            // increments at each support change of the in-sync phase
  int commanded_phase_id = 0;  // phase the last commanded posture was in
  std::uint32_t fault_count = 0;
  // the boundary checks and the last guard
  WalkRequest request_in_force;            // the last valid request (ValidateRequest)
  engine::FrameRepeatState frame_repeats;  // the frozen-frame check
  LolaJointArray last_output{};            // the last finite joint targets sent
  Pose2 last_odometry;                     // the odometry that went with them
  double target_motion = 0.0;  // largest change of a joint target from the cycle before [rad]
  std::uint32_t rejected_requests = 0;
  std::uint32_t frozen_frames = 0;
  std::uint32_t non_finite_outputs = 0;
  // the head and arms (UpdateUpperBody)
  JointArray upper_q{};           // this cycle's head and arm targets [rad]
  bool upper_follows_own = true;  // no request and back on the engine's own angles
  // a run-time parameter change (AdvanceParamChange)
  Params param_from;               // the blend's start ...
  Params param_to;                 // ... and end
  Params param_next;               // asked for, waiting for the next step boundary
  bool param_pending = false;      // param_next waits
  int param_phase_at_request = 0;  // phase_id when it was asked for
  double param_progress = 1.0;     // of the blend, 0..1 (1: none running)
  JointArray pending_stand_q{};    // the stand posture of param_to
};

// The engine's output at rest, without a measured posture to blend from (StandPosture).
JointArray WalkingEngine::CalcStandPosture(const Params& params) noexcept {
  WalkingEngine::Impl probe(params);
  SensorFrame frame;
  probe.initialized = true;
  probe.blend = 1.0;
  probe.max_joint_step.fill(1e9);  // the posture itself, not the way there
  probe.last_frame_time = -1.0;
  probe.last_q.fill(0.0);
  probe.last_q[Index(Joint::kLKneePitch)] = probe.last_q[Index(Joint::kRKneePitch)] = 0.5;
  const MotionOutput out = probe.Update(frame, WalkRequest{});
  return FromLola(out.joint_target);
}

WalkingEngine::WalkingEngine(const Params& params) {
  const ParamError error = ValidateParams(params);
  if (error.key != nullptr) {
    throw std::invalid_argument(std::string("invalid parameter '") + error.key +
                                "': " + error.reason);
  }
  impl_ = std::make_unique<Impl>(params);
  impl_->stand_q = CalcStandPosture(params);
}

ParamError WalkingEngine::SetParams(const Params& params) noexcept {
  const ParamError error = ValidateParams(params);
  if (error.key != nullptr) return error;
  Impl& impl = *impl_;
  if (params.robot_version != impl.params.robot_version) {
    return {"robot_version", "cannot change at run time (the body model)"};
  }
  if (params.cycle_time != impl.params.cycle_time) {
    return {"cycle_time", "cannot change at run time"};
  }
  impl.param_next = params;
  impl.pending_stand_q = CalcStandPosture(params);
  impl.param_pending = true;
  impl.param_phase_at_request = impl.phase_id;
  return {};
}

LolaJointArray WalkingEngine::WithCalibration(LolaJointArray q) const noexcept {
  for (int j = 0; j < kNumLolaJoints; ++j) q[j] += impl_->params.calibration.joint_offset[j];
  return q;
}

WalkingEngine::~WalkingEngine() = default;
WalkingEngine::WalkingEngine(WalkingEngine&&) noexcept = default;
WalkingEngine& WalkingEngine::operator=(WalkingEngine&&) noexcept = default;

MotionOutput WalkingEngine::Update(const SensorFrame& frame, const WalkRequest& request) noexcept {
  // the calibration: the engine works in true angles (params.h CalibrationParams)
  const LolaJointArray& offset = impl_->params.calibration.joint_offset;
  SensorFrame corrected = frame;
  for (int j = 0; j < kNumLolaJoints; ++j) corrected.joint_position[j] -= offset[j];
  MotionOutput out = impl_->Update(corrected, request);
  for (int j = 0; j < kNumLolaJoints; ++j) out.joint_target[j] += offset[j];
  return out;
}

void WalkingEngine::Reset() noexcept { impl_->Reset(); }

LolaJointArray WalkingEngine::StandPosture() const noexcept {
  return WithCalibration(ToLola(impl_->stand_q));
}

LolaJointArray WalkingEngine::JointLowerLimits() const noexcept {
  JointArray q{};
  for (int i = 0; i < kNumJoints; ++i) q[i] = impl_->model.joints[i].q_min;
  return WithCalibration(ToLola(q));
}

LolaJointArray WalkingEngine::JointUpperLimits() const noexcept {
  JointArray q{};
  for (int i = 0; i < kNumJoints; ++i) q[i] = impl_->model.joints[i].q_max;
  return WithCalibration(ToLola(q));
}

const Params& WalkingEngine::params() const noexcept { return impl_->params; }

}  // namespace lipmwalk
