// The walking engine's parameters: immutable after loading and validation.
//
// Every parameter is listed once, with its key, unit and valid range, in VisitParams() below. The
// YAML loader (lipmwalk_config), the validation and the documentation test all walk that one list,
// so a parameter cannot exist in the struct without a key, a range and a line in
// config/default/walk.yaml. Units are SI (m, s, rad, kg) unless the key says otherwise.
#pragma once

#include <array>
#include <cstddef>

#include "lipmwalk/joints.h"

namespace lipmwalk {

/// Paper section 2: the two alternating inverted pendulums (keys `pendulum.*`). The engine derives
/// from these, for each phase it plans, an internal pendulum::StepPlanParams (its r_x_min / r_x_max
/// are filled from pivot_x_min / _max or from balance_pivot_x_min / _max).
struct PendulumParams {
  double gravity = 9.81;  ///< [m/s^2]
  /// Assumed pendulum heights h (k = sqrt(g/h)) per axis. Chosen independently of the real CoM
  /// height to fit the model to the robot's dynamics (paper section 4).
  double height_x = 0.262;  ///< [m]
  double height_y = 0.262;  ///< [m]
  /// Lateral pivot |r_y|: distance of the pendulum origin from the walking frame's x axis [m].
  double pivot_y = 0.050;
  /// Optimal pivot x, measured forward from the support sole origin (the point below the ankle)
  /// [m].
  double pivot_x = 0.015;
  /// Cap on r_x, the pivot's offset from its optimum pivot_x (r_x is measured in Q, whose x origin
  /// lies there), while planning a step (paper 2.3: "a few millimetres") [m].
  double pivot_x_min = -0.004;
  double pivot_x_max = 0.004;
  /// Cap on r_x (as above) while the observer corrects the pendulum [m].
  double balance_pivot_x_min = -0.015;
  double balance_pivot_x_max = 0.015;
  /// Nominal single support duration when walking in place; sets the lateral amplitude
  /// (x0)_y = r_y / cosh(k_y * duration / 2) [s].
  double single_support_duration = 0.25;
  /// Beyond the paper (issue 12, the sideways maximum): the shortest span t_e − t_b of a walk
  /// phase that Algorithm 1 may plan; where the timing comes out shorter, the landing foot is
  /// placed further out (the inverse of Algorithm 1) so that the support change falls at the
  /// floor and the swing foot has that long to travel [s]. 0 = off (the paper).
  double min_phase_span = 0.0;
};

/// The posture the gait walks and stands in.
struct StanceParams {
  double com_height = 0.262;         ///< CoM above the ground [m] (paper section 4)
  double foot_y = 0.050;             ///< lateral distance of each sole origin from Q's x axis [m]
  double torso_pitch = 0.0;          ///< forward tilt of the torso [rad]
  double arm_shoulder_pitch = 1.57;  ///< [rad] arms hanging (Aldebaran convention)
  double arm_shoulder_roll = 0.15;   ///< [rad] away from the body (left; mirrored for the right)
  double arm_elbow_yaw = -1.57;      ///< [rad] left (mirrored)
  double arm_elbow_roll = -0.10;     ///< [rad] left (mirrored)
};

/// Swing foot trajectory.
struct SwingParams {
  double step_height = 0.017;             ///< lift of the swing sole at mid-phase [m]
  double step_height_full_speed = 0.020;  ///< lift at full forward or sideways speed [m]
  double lift_outward = 0.005;  ///< outward (away from the support foot) shift at mid-lift [m]
  /// Fraction of the phase spent lifting before the foot starts to move, and after it has
  /// arrived before it touches down: 0 moves and lifts together.
  double move_delay = 0.0;
  double sole_pitch_per_step = 0.0;  ///< swing sole pitch at mid-lift per metre of step x [rad/m]
  /// Beyond the paper: the swing foot turns over its own share of the phase, from turn_delay
  /// (once it is off the ground) to turn_end, so that it has turned before it touches down; the
  /// window stretches towards 1 − move_delay where the HipYawPitch would have to move faster than
  /// turn_speed_share of its motor's no-load speed [-].
  double turn_delay = 0.05;
  double turn_end = 0.55;
  double turn_speed_share = 0.9;
  /// Beyond the paper (issue 12, turning): the shortest share of the turn window each of the
  /// turn's two speed ramps may take (swing_trajectory.h TurnBlend, CalcTurnWindow): where the
  /// raised cosine (0.5, peak speed π/2 of the mean) does not fit the widest window at
  /// turn_speed_share, the ramps shorten to a trapezoid with sine ramps (peak 1 / (1 − 0.727 r)
  /// of the mean), whose lower peak lets the HipYawPitch turn the foot further within a phase;
  /// the turn limit scales with it (turn_limit.h). 0.5: the raised cosine always (off) [-].
  double turn_ramp_share = 0.5;
};

/// Torso and arm motion tied to the gait.
struct BodyMotionParams {
  /// Torso roll per metre of lateral CoM offset from the middle between the feet, making the
  /// lateral CoM shift easier (paper section 4) [rad/m]. Positive rolls towards the support leg.
  double torso_roll_per_com_offset = 6.0;
  /// Largest |torso roll| [rad]: the roll joints lag their targets by 36-60 ms, and a larger roll
  /// swing (sideways steps widen the soles' middle, up to 0.2 rad at 6 rad/m) returns so fast
  /// before the support change that the swing sole is still 1-5 cm up when the phase ends
  /// (doc/engine.md, "On the realistic simulator"). 0.08 rad is what the forward walk uses.
  double max_torso_roll = 0.08;
  double arm_swing_per_step = 5.0;  ///< shoulder pitch swing per metre of step x [rad/m]
  double com_lift = 0.0;            ///< CoM raised at mid-phase relative to the support change [m]
  /// The head and arm targets move at most this fast towards a requested angle (WalkRequest::
  /// upper_body) and back to the engine's own when a part is released [rad/s]. A request that jumps
  /// becomes a ramp; the gait's arm swing (at most about 1 rad/s) is never limited by it.
  /// *Estimated* choice: about half the slowest head or arm joint's no-load speed (6.47 rad/s,
  /// data/nao/nao_model.json), so the ramp is one every one of those motors can follow.
  double upper_body_speed = 3.0;
  /// Beyond the paper (issue 12, the sideways maximum; doc/balance.md "What limits the maxima"):
  /// the torso roll fades linearly to 0 as the soles' lateral distance grows from
  /// 2 stance.foot_y + torso_roll_fade_start to that + this. At wide sideways steps the soles'
  /// middle jumps with the swing foot and the roll swings between its clips every phase, rocking
  /// the robot over [m]. 0 = off (the roll at every width; the default: with it on, the open-loop
  /// walk at the (−0.155, −0.085) m/s limit request falls, as it does on main with the roll's clip
  /// ±12 % or its gain −17 %: that walk has no margin in the roll; doc/balance.md "The torso roll's
  /// speed").
  double torso_roll_fade_spread = 0.0;
  /// Where that fade begins: the soles' lateral distance beyond 2 stance.foot_y up to which the
  /// roll stays whole [m], >= 0.
  double torso_roll_fade_start = 0.0;
  /// Beyond the paper (issue 12; doc/balance.md "The torso roll's speed"): the commanded torso
  /// roll moves at most this fast [rad/s] (0 = off, the paper's roll). The roll tied to the CoM
  /// offset sits on its ±max_torso_roll clips for most of a phase and crosses between them within
  /// about 0.1 s of every support change (about 2 rad/s); the torso's roll acceleration then rocks
  /// the whole robot about its soles' edges (true torso roll ±0.15 rad for ±0.08 commanded, open
  /// loop at a (−0.155, −0.085) m/s request), the rocking drifts out of step with the plan and a
  /// weight transfer is missed. Measured best 1.0 rad/s (with the fade: the forward walk up to
  /// 0.30 m/s and the walk on the spot move the roll at most about that fast; 0.5 rad/s lags the
  /// forward walk's roll, its maximum 0.357 -> 0.177 m/s). Off by default: at 1.0 rad/s two of
  /// walk_scenarios_test's open-loop requests at the limits fail (doc/balance.md).
  double max_torso_roll_rate = 0.0;
  /// Beyond the paper (issue 12; doc/balance.md "(roll14)"): while walking, the torso roll is
  /// planned once per phase instead of following the CoM offset cycle by cycle (posture.h
  /// PlannedTorsoRoll): A·sin(½π min(1, min(u, 1 − u) / torso_roll_ramp_share)), u the commanded
  /// phase's progress (0 at its begin, 1 at its support change), A the paper's roll (gain, clip,
  /// fade) of the posture the phase plans for its middle (the pendulum's CoM and the feet at
  /// u = 0.5); 0 in the start phase. Zero at every support change and continuous across it by
  /// construction, it leans onto the support foot for the whole phase (the paper's roll swings to
  /// the other side in the phase's last third at sideways steps, as the soles' middle moves with
  /// the swing foot). Off by default: measured worse in the closed loop (doc/balance.md). false =
  /// the paper's roll (engine::CalcTorsoRoll); the stand keeps it either way.
  bool torso_roll_planned = false;
  /// Each ramp of the planned roll (torso_roll_planned): the quarter sine from 0 at the phase's
  /// begin up to the amplitude, and down to 0 at its support change, takes this share of the
  /// phase [-]; 0.5 = sin(π u), no flat top (the default). The open loop's limit requests hold
  /// best at 0.10-0.13 (a switch of about 4 rad/s at the support change), which the closed loop
  /// does not (doc/balance.md "(roll14)").
  double torso_roll_ramp_share = 0.5;
};

/// Walk request -> steps.
struct PlannerParams {
  double max_speed_forward = 0.30;   ///< [m/s]
  double max_speed_backward = 0.22;  ///< [m/s]
  double max_speed_sideways = 0.12;  ///< [m/s]
  double max_turn_rate = 1.6;        ///< [rad/s]
  /// Beyond the paper: the largest |v_xy| |v_θ|. Walking a curve needs the centripetal
  /// acceleration |v| |ω| from the lateral pendulum, which no phase plans (the pendulums only
  /// translate from phase to phase); beyond it the request is scaled down [m/s^2].
  double max_centripetal_accel = 0.12;
  /// Beyond the paper (issue 11, doc/soak.md): the exponent p of the speed region
  /// |vx / vx_max|^p + |vy / vy_max|^p + |vθ / vθ_max|^p <= 1 (planner::ClipToSpeedRegion):
  /// 2 = the ellipsoid, smaller values clip combined requests more, 1 = their shares add up [-].
  double speed_region_exponent = 2.0;
  /// Step size limits (leg reach): forward and backward s̄_x, sideways |s̄_y| and turning |s̄_θ|
  /// per step of the outer foot [m], [rad].
  double max_step_forward = 0.08;
  double max_step_backward = 0.06;
  double max_step_sideways = 0.11;
  double max_step_turn = 0.9;
  double max_accel_forward = 0.05;   ///< change of forward speed per step [m/s]
  double max_accel_sideways = 0.05;  ///< change of sideways speed per step [m/s]
  double max_accel_turn = 0.5;       ///< change of turn rate per step [rad/s]
  /// Single support duration added per metre of |step x| and per metre of |step y| [s/m].
  double duration_per_step_x = 0.0;
  double duration_per_step_y = -1.85;
  double duration_per_step_turn = -0.15;  ///< ... per radian of |step θ| [s/rad]
  /// Target mode walks at most this fraction of the speed limits (combined motions near the
  /// limits are the least stable; the request's own ratio multiplies it) [-].
  double target_speed_ratio = 0.7;
  /// Target mode: stop when within these distances of the target [m], [rad].
  double target_tolerance_xy = 0.01;
  double target_tolerance_theta = 0.05;
  /// Steps shorter than this (x) may end the walk directly [m].
  double stop_step_max_x = 0.04;
  /// Beyond the paper (issue 11, doc/soak.md): the corrections (observer, section 3.2) may shorten
  /// a walk phase to no less than this share of its planned duration; where the re-timed support
  /// change would come earlier, the landing foot moves instead (the inverse of Algorithm 1,
  /// within observer.max_step_adjustment; engine::ReplanSuccessor). 0 = off (the paper) [-].
  double min_phase_duration_ratio = 0.0;
  /// Beyond the paper (issue 11, the walk governor, src/core/engine/walk_governor.h): when the
  /// torso tilts away from the gait's posture by more than governor_tilt_start, the requested
  /// speed (and a target's speed ratio) is scaled down, to governor_min_scale at
  /// governor_tilt_full; held governor_hold after the tilt is back, then it rises back to 1 over
  /// governor_recovery. governor_min_scale 1 = off [rad, rad, -, s, s].
  double governor_tilt_start = 0.10;
  double governor_tilt_full = 0.20;
  double governor_min_scale = 1.0;
  double governor_hold = 0.5;
  double governor_recovery = 2.0;
  /// Beyond the paper (issue 11, doc/soak.md): 1 = a step list's steps are clipped, as speeds,
  /// into the speed region too (planner::ClipStepToSpeedRegion), not only into the step limits;
  /// 0 = the step limits alone (as before).
  bool step_list_speed_limit = false;
  /// Beyond the paper (issue 11, the walk governor, doc/soak.md sixth round): while the push gate
  /// holds (a push detected, engine::UpdatePushGate), the governor's speed scale is at most this;
  /// then governor_hold and governor_recovery as for the tilt. 1 = off [-].
  double governor_push_scale = 1.0;
};

/// Paper section 3: the centre of mass observer and the pendulum correction.
struct ObserverParams {
  bool enabled = true;   ///< false: the model alone (open loop), the measurement is only logged
  double delay = 0.060;  ///< sensor delay: how old the measurement is relative to the command [s]
  double process_std_position = 0.0001;  ///< process noise of the CoM position per cycle [m]
  double process_std_velocity = 0.003;   ///< process noise of the CoM velocity per cycle [m/s]
  double measurement_std_x = 0.020;      ///< deviation of the measured CoM, x [m]
  double measurement_std_y = 0.020;      ///< deviation of the measured CoM, y [m]
  double max_error = 0.010;              ///< measured-minus-expected CoM clipped to this [m]
  /// Beyond the paper: time constant of a low-pass estimate of the measured-minus-expected CoM's
  /// constant part (a calibration offset, servo sag), removed from the innovation so that only
  /// deviations correct the pendulum (0 = off, the paper's observer, whose chasing of a constant
  /// error made imperfect robots run away: doc/soak.md) [s].
  double bias_time_constant = 2.0;
  /// Beyond the paper (issue 12, the slow loop): walking forward (backward), the balance cap on
  /// r_x on the side that accelerates the CoM along the walk (r_x below (above) pivot_x) is
  /// narrowed to this; the braking side keeps pendulum.balance_pivot_x_*. At or above their
  /// 0.015 m it is no change [m].
  double accelerating_pivot_cap = 0.005;
  /// Beyond the paper (issue 12, the slow loop): the most a correction may shorten the in-sync
  /// phase below the duration it had when it began (the refit's time jump and Algorithm 1's new
  /// support change together); a correction beyond is not taken. The range's top, 0.25 s, is no
  /// bound in practice [s].
  double max_phase_shortening = 0.25;
  /// Beyond the paper (issue 12, the slow loop, core/observer/slow_loop.h): time constant of the
  /// integrator on measured minus expected CoM whose value the commanded CoM absorbs (the target
  /// moves by −offset, so that the measured CoM sits where the pendulum wants it); 0 = off [s].
  double offset_time_constant = 2.0;
  /// Saturation of that offset per axis (a constant bias cannot drive the commanded CoM away) [m].
  double max_offset = 0.015;
  /// Beyond the paper: time constant (in seconds of walking) of the executed / planned single
  /// support duration, with which the planner sizes its steps (the refit's re-timing shortens the
  /// phases; steps sized for the planned duration walk faster than asked); 0 = off [s].
  double duration_ratio_time_constant = 1.0;
  /// Bound on |that ratio − 1| (and on each phase's sample) [-].
  double max_duration_change = 0.15;
  /// Beyond the paper: time constant (in seconds of walking) of the measured / commanded forward
  /// step (measured from the joint angles at each support change: the servos lag, the real steps
  /// are longer); the planner's forward step is divided by it; 0 = off [s].
  double step_ratio_time_constant = 1.0;
  /// Bound on |that ratio − 1| (and on each step's sample) [-].
  double max_step_ratio_change = 0.2;
  /// Beyond the paper: how a correction absorbs a lateral deviation. 0 = by the support change
  /// time only (Algorithm 1 re-run, the paper); 1 = by the landing point only (the time to the
  /// support change kept, the step s̄_y moved, inverse of Algorithm 1); in between, a mix [-].
  double step_adjust_ratio = 0.0;
  /// Largest change of the next step a correction may make, per axis [m].
  double max_step_adjustment = 0.06;
  /// Torso orientation source: 0 = the Nao's own angles (LoLA "Angles"), 1 = lipmwalk's
  /// gyro/accelerometer filter.
  int orientation_source = 0;
  double orientation_filter_gain = 0.02;  ///< complementary filter accelerometer weight per cycle
  /// Beyond the paper: torso pitch/roll rate feedback into the ankles (0 = off) [rad per rad/s].
  double gyro_ankle_pitch_gain = 0.0;
  double gyro_ankle_roll_gain = 0.0;
  /// Beyond the paper: at each support change the odometry (and the target mode's frame) takes
  /// the step between the soles measured from the joint angles instead of the commanded step, so
  /// that it follows what the legs did (servo lag lengthens the steps); the commanded step stays
  /// where the measurement is invalid or implausible (observer.enabled = false: commanded only).
  bool measured_odometry = true;
  /// Beyond the paper: each step's rotation in the odometry (and the target mode's frame) is the
  /// gyro's rotation about the world's vertical over the step (the gyro rotated by the estimated
  /// torso tilt, its bias estimated while standing) instead of the commanded one: a loaded sole
  /// turns on the floor, which the joint angles do not see. A step with an invalid IMU frame or a
  /// rotation 0.2 rad off the commanded one keeps the commanded rotation. Independent of
  /// observer.enabled: it moves no joint, only the odometry (and so the target mode's walk).
  bool gyro_odometry = true;
  /// Beyond the paper (issue 13): walking straight in the speed mode (no turn asked for), the
  /// gait holds the heading it began with, by the odometry's heading: the turn rate is this gain
  /// times the heading's deviation (core/odometry/heading_hold.h; 0 = off; closed loop only:
  /// observer.enabled false is the model alone) [1/s].
  double heading_hold_gain = 0.5;
  /// Beyond the paper (issue 11, the slow loop's heat relief, core/observer/slow_loop.h): the
  /// commanded CoM rises by up to this much as the hotter knee motor's measured temperature
  /// (SensorFrame::joint_temperature) goes from heat_relief_start_c to heat_relief_full_c: less
  /// bent knees need less torque, so a hot knee heats less and stays below the board's derating
  /// (76 C); 0 = off [m].
  double heat_relief_height = 0.0;
  double heat_relief_start_c = 60.0;  ///< no raise below this knee temperature [deg C]
  double heat_relief_full_c = 74.0;   ///< the full raise from this knee temperature [deg C]
  /// Beyond the paper (issue 12, the slow loop's lateral rhythm, core/observer/slow_loop.h): time
  /// constant (in seconds of walking) of the factor on the nominal phase duration that grows while
  /// the measured CoM y follows the expected swing by a regression slope below
  /// min_lateral_tracking; 0 = off [s].
  double rhythm_time_constant = 4.0;
  /// The slope below which the rhythm slows (and 2 minus it, above which it speeds up again) [-].
  double min_lateral_tracking = 0.7;
  /// The factor's largest change: the phase duration at most (1 + this) times nominal [-].
  double max_rhythm_change = 0.2;
  /// Beyond the paper (issue 12, the slow loop's step ratio): the step ratio's sample is the
  /// measured step over the step the planner planned (before the corrections: system 9 shortens
  /// the steps of a robot whose CoM lags the pendulum, every step), so that the planner compensates
  /// both; false = over the commanded step (the servos' lag alone) [-].
  bool step_ratio_planned = true;
  /// Beyond the paper (issue 12, the slow loop's sole tilt, core/observer/slow_loop.h): time
  /// constant (in seconds of mid single support) of each leg's support-sole tilt (roll, pitch),
  /// measured from the joint angles and the torso's tilt, which is 0 on a flat floor; the leg's
  /// ankle targets take the estimate, so that an encoder offset on the leg's roll or pitch joints
  /// (their sum) no longer tilts the body in that leg's support; 0 = off (tilt14's variant with
  /// 0.5 s: config/ablations/sole_tilt_tilt14.yaml; doc/balance.md "(tilt14)") [s].
  double sole_tilt_time_constant = 0.0;
  /// Saturation of each leg's sole tilt estimate per axis [rad].
  double max_sole_tilt = 0.07;
  /// The sole tilt's FSR veto: an update that would roll the support foot further onto the edge
  /// (or toe, heel) carrying more than 1 − this share of its load is not taken; 0 = no veto (the
  /// FSRs not read) [-].
  double sole_tilt_edge_share = 0.0;
  /// The sole tilt's pitch: false = the roll alone (the pitch estimate stays 0) [-].
  bool sole_tilt_pitch = false;
  /// The sole tilt's common part that the correction leaves out (tilt14, doc/balance.md
  /// "(tilt14)"): the torso angle's bias (the IMU's mount, its filter) shows in both legs' measured
  /// sole tilt alike and is no leg's calibration; the correction takes each leg's half of the legs'
  /// difference and, of their mean, only what exceeds this deadband per axis; 0 = each leg's
  /// estimate as measured (fwd13) [rad].
  double sole_tilt_common_deadband = 0.02;
  /// The sole tilt learnt standing too (tilt14): while the engine stands with both feet loaded,
  /// each leg's sole tilt is measured and low-passed as in mid single support (no FSR veto);
  /// false = walking alone (fwd13) [-].
  bool sole_tilt_standing = true;
  /// The sole tilt's flat-sole gate (tilt14): a walking sample is taken only while the support
  /// foot's FSRs put at least this share of its load on each of its two edges (left, right), the
  /// sole flat on the floor; 0 = no gate [-].
  double sole_tilt_flat_share = 0.1;
};

/// Joint stiffness, 0..1 (the Nao's stiffness scale).
/// Beyond the paper: the fast loop against pushes (src/core/engine/push_reaction.h,
/// doc/engine.md "The fast loop"). Part of the closed loop: observer.enabled = false switches it
/// off too. It acts only when the capture point of the measured CoM (not the Kalman estimate, no
/// observer delay) leaves the expected one by more than a threshold.
struct ReactionParams {
  /// The capture step: the running swing's landing point moves with the capture point's
  /// deviation, and the support change is re-timed by Algorithm 1 for the moved step. Off by
  /// default: it holds slightly larger pushes on the nominal robot, but the weak_knees profile
  /// walking backward-left falls with it (thresholds 25-45 mm; doc/balance.md).
  bool step = false;
  /// The capture step forward/backward too (off: measured no gain on pushes, and at 0.30 m/s
  /// the walk's own x deviation starts it: 0.196 instead of 0.355 m/s, doc/balance.md).
  bool step_x = false;
  double threshold_y = 0.035;    ///< lateral capture point deviation that starts it [m]
  double threshold_x = 0.060;    ///< forward/backward capture point deviation that starts it [m]
  double step_gain = 1.0;        ///< landing shift per metre of capture point deviation [-]
  double max_widening = 0.06;    ///< largest outward shift of the landing point (reach) [m]
  double max_shift_x = 0.04;     ///< largest forward/backward shift of the landing point [m]
  double extra_lift = 0.005;     ///< added lift of a moved swing foot at mid-way [m]
  double max_progress = 0.95;    ///< no change of the landing point beyond this commanded progress
  double velocity_filter = 0.5;  ///< low-pass weight per cycle of the deviation's rate [-]
  /// The hip strategy: while the capture point leaves towards the support foot's outside (no
  /// step can catch it), both hip rolls get this times the torso roll rate [rad s/rad] (0 = off).
  double hip_roll_gain = 0.0;
  double max_hip_roll = 0.15;  ///< largest hip roll offset of the hip strategy [rad]
  /// The push gate (push_reaction.h UpdatePushGate): while the measured CoM's deviation from the
  /// expected one (minus the innovation bias) exceeds this on either axis, and for gate_hold
  /// after, the slow loop's estimates and the innovation bias hold (a push is not an offset) [m]
  /// (0 = off). 40 mm: no normal walk of the population robots checked reaches it but two
  /// sideways-backward walks (doc/balance.md "The push gate"); 20-30 mm made one of them fall.
  double gate_threshold = 0.04;
  double gate_hold = 1.0;  ///< how long they hold after the deviation is back [s]
  /// The push gate's threshold forward/backward [m] (gate_threshold: sideways). 25 mm: a forward
  /// push of 2 N s on the spot keeps the x deviation at 35-48 mm for 0.3 s, below the 40 mm that
  /// the sideways walk of the worn robot needs, and the offset integrator then commands the
  /// rebound into a backward fall; of the plain walks checked only the worn robot's
  /// backward-left reaches 25 mm (doc/balance.md "The push gate forward and backward").
  double gate_threshold_x = 0.025;
  /// The push damping (push_reaction.h PushDampingOffset): while the push gate holds (a push
  /// detected, and gate_hold after it), the support ankle's pitch gets this times the torso's
  /// pitch rate [rad s/rad] (0 = off) and its roll damping_roll_gain times the roll rate, at most
  /// damping_max per joint. Only after a push: in a plain walk the gate does not start, so the
  /// walk, its speeds and its odometry are the feedback-free ones (doc/balance.md "The push
  /// damping").
  double damping_pitch_gain = 0.0;
  double damping_roll_gain = 0.0;  ///< [rad s/rad], see damping_pitch_gain
  double damping_max = 0.15;       ///< largest ankle offset of the push damping [rad]
  /// The HipYawPitch turn limit (engine/turn_limit.h): the request's turn rate is clipped to
  /// this share of the largest rate the HipYawPitch motor turns within the swing's turn window
  /// (0 = off; doc/balance.md "Why turning is not monotonic").
  double turn_rate_share = 0.85;
};

/// The capture step forward and backward on the spot (engine/capture_step.h; issue 12,
/// doc/balance.md "The capture step that is not a pendulum re-plan"): the swing foot being
/// commanded lands behind (ahead) by the measured deviation, the commanded CoM kept where the plan
/// had it. Closed loop only; off by default (measured: +0.1 N s backward on the nominal robot,
/// short of issue 12's 1.3 x the open loop).
struct CaptureParams {
  bool step = false;     ///< on for backward pushes
  bool forward = false;  ///< forward pushes too
  /// The measured CoM deviation (measured minus expected minus bias, x) and its capture point
  /// deviation must both pass this, in the same direction, to start a capture step [m].
  double threshold_x = 0.02;
  /// Landing shift per metre of the deviation [-] (1 at the full capture point made the robot
  /// fall: doc/balance.md "The capture step that is not a pendulum re-plan").
  double step_gain = 0.4;
  double max_shift = 0.08;    ///< largest shift of the landing point from the planned step [m]
  double max_progress = 0.6;  ///< no change of the landing point beyond this commanded progress
  double extra_lift = 0.02;   ///< added lift of the moved swing foot [m]
  /// The old support foot stays down in the phase after the capture step (a double support while
  /// the capture foot props), instead of stepping in place.
  bool prop_down = true;
  /// The share of the rate term ė / k in the capture point deviation the step follows, ξ = e +
  /// rate_weight ė / k (1: the LIPM's capture point; the measured rate jumps at each support
  /// change) [-].
  double rate_weight = 0.0;
  /// The faster swing: the moved foot reaches its landing point's x, y within this share of the
  /// swing that is left, then comes down (1: at the swing's end, as the plan's path) [-].
  double move_share = 0.5;
  /// No capture step starts while the requested or the planned walking speed (x or y) exceeds
  /// this [m/s]: at half speed it cost more than it gained (doc/balance.md "The capture step").
  double max_speed = 0.03;
  /// The backward brace (engine/capture_step.h UpdateBrace; doc/balance.md "The backward
  /// brace (push13)"): while the measured CoM deviation e_x (as threshold_x: measured minus
  /// expected minus bias) is more than this behind on the spot (max_speed), and for hold_time
  /// after it is back, the swing foot comes down (its lift times hold_lift_scale) so that both
  /// ankles take the push [m]; 0 = off. Independent of `step`. Why: the paper's correction makes
  /// the imperfect robots really lift their feet where the open loop shuffles on both, and a
  /// backward push then tips them over one heel (doc/balance.md).
  double hold_threshold = 0.015;
  /// How long the brace holds after the deviation is back [s]. 0.5 s since the forward brace is
  /// on (with 1 s random:1's lateral rocking grew after a small forward push; the population's
  /// backward figures are the same at 0.5 and 1 s, doc/balance.md "(brace14)").
  double hold_time = 0.5;
  /// The swing foot's lift while the brace holds, a share of the planned lift (0: down, both
  /// feet on the ground; 1: the lift unchanged, only the correction held) [-]; the share fades
  /// there and back within kBraceFadeTime (capture_step.h).
  double hold_lift_scale = 0.0;
  /// The paper's correction keeps running while the brace holds (false: it holds too; measured:
  /// then the lateral rocking after a push grows unchecked on two robots, doc/balance.md).
  bool hold_keeps_correction = true;
  /// Neither the capture step nor the backward brace starts while the requested or the planned
  /// turn rate exceeds this [rad/s] (turning on the spot, the turn's own x deviation started them;
  /// braced, the robot did not turn: doc/balance.md "The backward brace").
  double max_turn_rate = 0.1;
  /// The forward brace (brace14; capture_step.h BraceWanted): the backward brace mirrored, while
  /// e_x is more than this ahead on the spot the swing foot comes down (hold_time,
  /// hold_lift_scale as the backward brace) [m]; 0 = off. On by default (population forward push
  /// on the spot 2.00 -> 2.375 N s; doc/balance.md "The forward brace over the population").
  double hold_forward_threshold = 0.01;
  /// The early start (brace14; capture_step.h BraceWanted): a brace (backward, or forward where
  /// hold_forward_threshold is on) starts too when the gyro's torso pitch rate passes this in its
  /// direction (negative: tipping backward) while e_x is at least hold_rate_deviation on the same
  /// side [rad/s]; 0 = off. The torso pitch rate leads the CoM deviation by 40-60 ms after a
  /// push; plain on-the-spot walks reach 0.84 rad/s on random:4 (doc/balance.md "(brace14)").
  double hold_rate_threshold = 0.0;
  /// The deviation e_x the rate start needs on the same side too [m] (0: e_x of that sign).
  double hold_rate_deviation = 0.0;
};

struct StiffnessParams {
  double legs = 0.9;
  double ankles = 0.9;
  double arms = 0.6;
  double head = 0.5;
};

/// Per-robot joint calibration (a file per robot, applied over the defaults): each joint's encoder
/// reading minus its true angle, LoLA order [rad]. The engine subtracts it from every measured
/// angle and adds it to every joint target (WalkingEngine::Update), so that inside it works in
/// true angles; StandPosture and the joint limits are reported with it added (command space).
struct CalibrationParams {
  LolaJointArray joint_offset{};
};

/// The calibration's parameter keys, LoLA order ("calibration.<JointName>").
inline constexpr const char* kCalibrationKeys[kNumLolaJoints] = {
    "calibration.HeadYaw",        "calibration.HeadPitch",     "calibration.LShoulderPitch",
    "calibration.LShoulderRoll",  "calibration.LElbowYaw",     "calibration.LElbowRoll",
    "calibration.LWristYaw",      "calibration.LHipYawPitch",  "calibration.LHipRoll",
    "calibration.LHipPitch",      "calibration.LKneePitch",    "calibration.LAnklePitch",
    "calibration.LAnkleRoll",     "calibration.RHipRoll",      "calibration.RHipPitch",
    "calibration.RKneePitch",     "calibration.RAnklePitch",   "calibration.RAnkleRoll",
    "calibration.RShoulderPitch", "calibration.RShoulderRoll", "calibration.RElbowYaw",
    "calibration.RElbowRoll",     "calibration.RWristYaw",     "calibration.LHand",
    "calibration.RHand",
};

struct Params {
  int robot_version = 6;      ///< 5 or 6 (V5 differs in the head mass and the 10 ms cycle)
  double cycle_time = 0.012;  ///< engine cycle [s]: 0.012 on LoLA (V6), 0.010 on the V5 DCM
  PendulumParams pendulum;
  StanceParams stance;
  SwingParams swing;
  BodyMotionParams body_motion;
  PlannerParams planner;
  ObserverParams observer;
  ReactionParams reaction;
  StiffnessParams stiffness;
  CalibrationParams calibration;
  CaptureParams capture;
};

/// Valid range of a parameter (inclusive).
struct ParamRange {
  double min;
  double max;
};

/// Calls `visit(key, value_ref, range, unit)` for every parameter, in file order. `value_ref`
/// is a (const) double&, int& or bool&. Works on const and non-const Params.
template <class P, class Visitor>
void VisitParams(P& p, Visitor&& visit) {
  visit("robot_version", p.robot_version, ParamRange{5, 6}, "-");
  visit("cycle_time", p.cycle_time, ParamRange{0.005, 0.02}, "s");

  auto& pe = p.pendulum;
  visit("pendulum.gravity", pe.gravity, ParamRange{9.0, 10.5}, "m/s^2");
  visit("pendulum.height_x", pe.height_x, ParamRange{0.1, 1.0}, "m");
  visit("pendulum.height_y", pe.height_y, ParamRange{0.1, 1.0}, "m");
  visit("pendulum.pivot_y", pe.pivot_y, ParamRange{0.0, 0.1}, "m");
  visit("pendulum.pivot_x", pe.pivot_x, ParamRange{-0.05, 0.08}, "m");
  visit("pendulum.pivot_x_min", pe.pivot_x_min, ParamRange{-0.05, 0.0}, "m");
  visit("pendulum.pivot_x_max", pe.pivot_x_max, ParamRange{0.0, 0.05}, "m");
  visit("pendulum.balance_pivot_x_min", pe.balance_pivot_x_min, ParamRange{-0.08, 0.0}, "m");
  visit("pendulum.balance_pivot_x_max", pe.balance_pivot_x_max, ParamRange{0.0, 0.08}, "m");
  visit("pendulum.single_support_duration", pe.single_support_duration, ParamRange{0.1, 1.0}, "s");
  visit("pendulum.min_phase_span", pe.min_phase_span, ParamRange{0.0, 0.5}, "s");

  auto& st = p.stance;
  visit("stance.com_height", st.com_height, ParamRange{0.18, 0.31}, "m");
  visit("stance.foot_y", st.foot_y, ParamRange{0.04, 0.08}, "m");
  visit("stance.torso_pitch", st.torso_pitch, ParamRange{-0.3, 0.5}, "rad");
  visit("stance.arm_shoulder_pitch", st.arm_shoulder_pitch, ParamRange{-2.08, 2.08}, "rad");
  visit("stance.arm_shoulder_roll", st.arm_shoulder_roll, ParamRange{-0.31, 1.32}, "rad");
  visit("stance.arm_elbow_yaw", st.arm_elbow_yaw, ParamRange{-2.08, 2.08}, "rad");
  visit("stance.arm_elbow_roll", st.arm_elbow_roll, ParamRange{-1.54, -0.035}, "rad");

  auto& sw = p.swing;
  visit("swing.step_height", sw.step_height, ParamRange{0.0, 0.05}, "m");
  visit("swing.step_height_full_speed", sw.step_height_full_speed, ParamRange{0.0, 0.06}, "m");
  visit("swing.lift_outward", sw.lift_outward, ParamRange{-0.02, 0.03}, "m");
  visit("swing.move_delay", sw.move_delay, ParamRange{0.0, 0.4}, "-");
  visit("swing.sole_pitch_per_step", sw.sole_pitch_per_step, ParamRange{-5.0, 5.0}, "rad/m");
  visit("swing.turn_delay", sw.turn_delay, ParamRange{0.0, 0.5}, "-");
  visit("swing.turn_end", sw.turn_end, ParamRange{0.1, 1.0}, "-");
  visit("swing.turn_speed_share", sw.turn_speed_share, ParamRange{0.1, 1.0}, "-");
  visit("swing.turn_ramp_share", sw.turn_ramp_share, ParamRange{0.05, 0.5}, "-");

  auto& bm = p.body_motion;
  visit("body_motion.torso_roll_per_com_offset", bm.torso_roll_per_com_offset,
        ParamRange{-10.0, 10.0}, "rad/m");
  visit("body_motion.max_torso_roll", bm.max_torso_roll, ParamRange{0.0, 0.5}, "rad");
  visit("body_motion.arm_swing_per_step", bm.arm_swing_per_step, ParamRange{-10.0, 10.0}, "rad/m");
  visit("body_motion.com_lift", bm.com_lift, ParamRange{-0.01, 0.01}, "m");
  visit("body_motion.upper_body_speed", bm.upper_body_speed, ParamRange{0.1, 10.0}, "rad/s");
  visit("body_motion.torso_roll_fade_spread", bm.torso_roll_fade_spread, ParamRange{0.0, 0.3}, "m");
  visit("body_motion.torso_roll_fade_start", bm.torso_roll_fade_start, ParamRange{0.0, 0.3}, "m");
  visit("body_motion.max_torso_roll_rate", bm.max_torso_roll_rate, ParamRange{0.0, 20.0}, "rad/s");
  visit("body_motion.torso_roll_planned", bm.torso_roll_planned, ParamRange{0, 1}, "-");
  visit("body_motion.torso_roll_ramp_share", bm.torso_roll_ramp_share, ParamRange{0.01, 0.5}, "-");

  auto& pl = p.planner;
  visit("planner.max_speed_forward", pl.max_speed_forward, ParamRange{0.0, 0.6}, "m/s");
  visit("planner.max_speed_backward", pl.max_speed_backward, ParamRange{0.0, 0.5}, "m/s");
  visit("planner.max_speed_sideways", pl.max_speed_sideways, ParamRange{0.0, 0.4}, "m/s");
  visit("planner.max_turn_rate", pl.max_turn_rate, ParamRange{0.0, 4.0}, "rad/s");
  visit("planner.max_centripetal_accel", pl.max_centripetal_accel, ParamRange{0.01, 2.0}, "m/s^2");
  visit("planner.speed_region_exponent", pl.speed_region_exponent, ParamRange{1.0, 2.0}, "-");
  visit("planner.max_step_forward", pl.max_step_forward, ParamRange{0.0, 0.15}, "m");
  visit("planner.max_step_backward", pl.max_step_backward, ParamRange{0.0, 0.15}, "m");
  visit("planner.max_step_sideways", pl.max_step_sideways, ParamRange{0.0, 0.15}, "m");
  visit("planner.max_step_turn", pl.max_step_turn, ParamRange{0.0, 1.2}, "rad");
  visit("planner.max_accel_forward", pl.max_accel_forward, ParamRange{0.001, 0.5}, "m/s");
  visit("planner.max_accel_sideways", pl.max_accel_sideways, ParamRange{0.001, 0.5}, "m/s");
  visit("planner.max_accel_turn", pl.max_accel_turn, ParamRange{0.01, 4.0}, "rad/s");
  visit("planner.duration_per_step_x", pl.duration_per_step_x, ParamRange{-2.0, 5.0}, "s/m");
  visit("planner.duration_per_step_y", pl.duration_per_step_y, ParamRange{-2.0, 5.0}, "s/m");
  visit("planner.duration_per_step_turn", pl.duration_per_step_turn, ParamRange{-0.3, 0.3},
        "s/rad");
  visit("planner.target_speed_ratio", pl.target_speed_ratio, ParamRange{0.05, 1.0}, "-");
  visit("planner.target_tolerance_xy", pl.target_tolerance_xy, ParamRange{0.001, 0.2}, "m");
  visit("planner.target_tolerance_theta", pl.target_tolerance_theta, ParamRange{0.001, 0.5}, "rad");
  visit("planner.stop_step_max_x", pl.stop_step_max_x, ParamRange{0.0, 0.1}, "m");
  visit("planner.min_phase_duration_ratio", pl.min_phase_duration_ratio, ParamRange{0.0, 1.0}, "-");
  visit("planner.governor_tilt_start", pl.governor_tilt_start, ParamRange{0.0, 0.8}, "rad");
  visit("planner.governor_tilt_full", pl.governor_tilt_full, ParamRange{0.0, 0.8}, "rad");
  visit("planner.governor_min_scale", pl.governor_min_scale, ParamRange{0.0, 1.0}, "-");
  visit("planner.governor_hold", pl.governor_hold, ParamRange{0.0, 10.0}, "s");
  visit("planner.governor_recovery", pl.governor_recovery, ParamRange{0.0, 20.0}, "s");
  visit("planner.step_list_speed_limit", pl.step_list_speed_limit, ParamRange{0.0, 1.0}, "-");
  visit("planner.governor_push_scale", pl.governor_push_scale, ParamRange{0.0, 1.0}, "-");

  auto& ob = p.observer;
  visit("observer.enabled", ob.enabled, ParamRange{0, 1}, "-");
  visit("observer.delay", ob.delay, ParamRange{0.0, 0.2}, "s");
  visit("observer.process_std_position", ob.process_std_position, ParamRange{0.0, 0.1}, "m");
  visit("observer.process_std_velocity", ob.process_std_velocity, ParamRange{0.0, 1.0}, "m/s");
  visit("observer.measurement_std_x", ob.measurement_std_x, ParamRange{1e-5, 1.0}, "m");
  visit("observer.measurement_std_y", ob.measurement_std_y, ParamRange{1e-5, 1.0}, "m");
  visit("observer.max_error", ob.max_error, ParamRange{0.0, 0.1}, "m");
  visit("observer.bias_time_constant", ob.bias_time_constant, ParamRange{0.0, 100.0}, "s");
  visit("observer.accelerating_pivot_cap", ob.accelerating_pivot_cap, ParamRange{0.0, 0.1}, "m");
  visit("observer.max_phase_shortening", ob.max_phase_shortening, ParamRange{0.0, 0.25}, "s");
  visit("observer.offset_time_constant", ob.offset_time_constant, ParamRange{0.0, 100.0}, "s");
  visit("observer.max_offset", ob.max_offset, ParamRange{0.0, 0.05}, "m");
  visit("observer.duration_ratio_time_constant", ob.duration_ratio_time_constant,
        ParamRange{0.0, 100.0}, "s");
  visit("observer.max_duration_change", ob.max_duration_change, ParamRange{0.0, 0.5}, "-");
  visit("observer.step_ratio_time_constant", ob.step_ratio_time_constant, ParamRange{0.0, 100.0},
        "s");
  visit("observer.max_step_ratio_change", ob.max_step_ratio_change, ParamRange{0.0, 0.5}, "-");
  visit("observer.step_adjust_ratio", ob.step_adjust_ratio, ParamRange{0.0, 1.0}, "-");
  visit("observer.max_step_adjustment", ob.max_step_adjustment, ParamRange{0.0, 0.1}, "m");
  visit("observer.orientation_source", ob.orientation_source, ParamRange{0, 1}, "-");
  visit("observer.orientation_filter_gain", ob.orientation_filter_gain, ParamRange{0.0, 1.0}, "-");
  visit("observer.gyro_ankle_pitch_gain", ob.gyro_ankle_pitch_gain, ParamRange{-1.0, 1.0},
        "rad s/rad");
  visit("observer.gyro_ankle_roll_gain", ob.gyro_ankle_roll_gain, ParamRange{-1.0, 1.0},
        "rad s/rad");
  visit("observer.measured_odometry", ob.measured_odometry, ParamRange{0, 1}, "-");
  visit("observer.gyro_odometry", ob.gyro_odometry, ParamRange{0, 1}, "-");
  visit("observer.heading_hold_gain", ob.heading_hold_gain, ParamRange{0.0, 5.0}, "1/s");
  visit("observer.heat_relief_height", ob.heat_relief_height, ParamRange{0.0, 0.02}, "m");
  visit("observer.heat_relief_start_c", ob.heat_relief_start_c, ParamRange{20.0, 100.0}, "C");
  visit("observer.heat_relief_full_c", ob.heat_relief_full_c, ParamRange{20.0, 100.0}, "C");
  visit("observer.rhythm_time_constant", ob.rhythm_time_constant, ParamRange{0.0, 100.0}, "s");
  visit("observer.min_lateral_tracking", ob.min_lateral_tracking, ParamRange{0.0, 1.0}, "-");
  visit("observer.max_rhythm_change", ob.max_rhythm_change, ParamRange{0.0, 0.5}, "-");
  visit("observer.step_ratio_planned", ob.step_ratio_planned, ParamRange{0, 1}, "-");
  visit("observer.sole_tilt_time_constant", ob.sole_tilt_time_constant, ParamRange{0.0, 100.0},
        "s");
  visit("observer.max_sole_tilt", ob.max_sole_tilt, ParamRange{0.0, 0.15}, "rad");
  visit("observer.sole_tilt_edge_share", ob.sole_tilt_edge_share, ParamRange{0.0, 0.45}, "-");
  visit("observer.sole_tilt_pitch", ob.sole_tilt_pitch, ParamRange{0, 1}, "-");
  visit("observer.sole_tilt_common_deadband", ob.sole_tilt_common_deadband, ParamRange{0.0, 0.1},
        "rad");
  visit("observer.sole_tilt_standing", ob.sole_tilt_standing, ParamRange{0, 1}, "-");
  visit("observer.sole_tilt_flat_share", ob.sole_tilt_flat_share, ParamRange{0.0, 0.45}, "-");

  auto& re = p.reaction;
  visit("reaction.step", re.step, ParamRange{0, 1}, "-");
  visit("reaction.step_x", re.step_x, ParamRange{0, 1}, "-");
  visit("reaction.threshold_y", re.threshold_y, ParamRange{0.0, 0.2}, "m");
  visit("reaction.threshold_x", re.threshold_x, ParamRange{0.0, 0.3}, "m");
  visit("reaction.step_gain", re.step_gain, ParamRange{0.0, 3.0}, "-");
  visit("reaction.max_widening", re.max_widening, ParamRange{0.0, 0.1}, "m");
  visit("reaction.max_shift_x", re.max_shift_x, ParamRange{0.0, 0.1}, "m");
  visit("reaction.extra_lift", re.extra_lift, ParamRange{0.0, 0.03}, "m");
  visit("reaction.max_progress", re.max_progress, ParamRange{0.0, 0.99}, "-");
  visit("reaction.velocity_filter", re.velocity_filter, ParamRange{0.01, 1.0}, "-");
  visit("reaction.hip_roll_gain", re.hip_roll_gain, ParamRange{-1.0, 1.0}, "rad s/rad");
  visit("reaction.max_hip_roll", re.max_hip_roll, ParamRange{0.0, 0.4}, "rad");
  visit("reaction.gate_threshold", re.gate_threshold, ParamRange{0.0, 0.2}, "m");
  visit("reaction.gate_hold", re.gate_hold, ParamRange{0.0, 5.0}, "s");
  visit("reaction.gate_threshold_x", re.gate_threshold_x, ParamRange{0.0, 0.2}, "m");
  visit("reaction.damping_pitch_gain", re.damping_pitch_gain, ParamRange{-1.0, 1.0}, "rad s/rad");
  visit("reaction.damping_roll_gain", re.damping_roll_gain, ParamRange{-1.0, 1.0}, "rad s/rad");
  visit("reaction.damping_max", re.damping_max, ParamRange{0.0, 0.5}, "rad");
  visit("reaction.turn_rate_share", re.turn_rate_share, ParamRange{0.0, 1.5}, "-");

  auto& sf = p.stiffness;
  visit("stiffness.legs", sf.legs, ParamRange{0.0, 1.0}, "-");
  visit("stiffness.ankles", sf.ankles, ParamRange{0.0, 1.0}, "-");
  visit("stiffness.arms", sf.arms, ParamRange{0.0, 1.0}, "-");
  visit("stiffness.head", sf.head, ParamRange{0.0, 1.0}, "-");

  for (int j = 0; j < kNumLolaJoints; ++j) {
    visit(kCalibrationKeys[j], p.calibration.joint_offset[static_cast<std::size_t>(j)],
          ParamRange{-0.2, 0.2}, "rad");
  }

  auto& ca = p.capture;
  visit("capture.step", ca.step, ParamRange{0, 1}, "-");
  visit("capture.forward", ca.forward, ParamRange{0, 1}, "-");
  visit("capture.threshold_x", ca.threshold_x, ParamRange{0.0, 0.3}, "m");
  visit("capture.step_gain", ca.step_gain, ParamRange{0.0, 3.0}, "-");
  visit("capture.max_shift", ca.max_shift, ParamRange{0.0, 0.15}, "m");
  visit("capture.max_progress", ca.max_progress, ParamRange{0.0, 0.99}, "-");
  visit("capture.extra_lift", ca.extra_lift, ParamRange{0.0, 0.03}, "m");
  visit("capture.prop_down", ca.prop_down, ParamRange{0, 1}, "-");
  visit("capture.rate_weight", ca.rate_weight, ParamRange{0.0, 2.0}, "-");
  visit("capture.move_share", ca.move_share, ParamRange{0.05, 1.0}, "-");
  visit("capture.max_speed", ca.max_speed, ParamRange{0.0, 1.0}, "m/s");
  visit("capture.hold_threshold", ca.hold_threshold, ParamRange{0.0, 0.2}, "m");
  visit("capture.hold_time", ca.hold_time, ParamRange{0.0, 5.0}, "s");
  visit("capture.hold_lift_scale", ca.hold_lift_scale, ParamRange{0.0, 1.0}, "-");
  visit("capture.hold_keeps_correction", ca.hold_keeps_correction, ParamRange{0, 1}, "-");
  visit("capture.max_turn_rate", ca.max_turn_rate, ParamRange{0.0, 5.0}, "rad/s");
  visit("capture.hold_forward_threshold", ca.hold_forward_threshold, ParamRange{0.0, 0.2}, "m");
  visit("capture.hold_rate_threshold", ca.hold_rate_threshold, ParamRange{0.0, 10.0}, "rad/s");
  visit("capture.hold_rate_deviation", ca.hold_rate_deviation, ParamRange{0.0, 0.2}, "m");
}

/// The first problem found in a parameter set.
struct ParamError {
  const char* key = nullptr;  ///< null when the parameters are valid
  const char* reason = "";    ///< what is wrong ("out of range", "min > max", ...)
};

/// Checks ranges and relations between parameters. No allocation, no exceptions.
ParamError ValidateParams(const Params& params);

/// The parameters a share `s` of the way from `from` to `to`: every double parameter of
/// VisitParams linearly, from + s (to - from); every int and bool parameter, and anything not in
/// VisitParams, `to`'s. s = 0 gives `from`'s doubles, s = 1 exactly `to`. (WalkingEngine::SetParams
/// blends a run-time change with it.) `out` must not be `from`. No allocation, no exceptions.
void InterpolateParams(const Params& from, const Params& to, double s, Params* out);

}  // namespace lipmwalk
