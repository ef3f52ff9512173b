# lipmwalk default parameters. Every key the engine knows is here, with its unit and what it does.
# Overlays (config/robots/<robot>/walk.yaml, a scenario's `params:`) name only what they change.
# Units are SI: m, s, rad, kg. A wrong key, type or range is an error naming the file and line.

robot_version: 6        # Nao version, 5 or 6 (V5: other head mass, 10 ms DCM cycle)
cycle_time: 0.012       # [s] engine cycle: 0.012 on the V6 (LoLA), 0.010 on the V5

pendulum:               # paper section 2: two alternating 3D linear inverted pendulums
  gravity: 9.81         # [m/s^2]
  height_x: 0.262       # [m] assumed pendulum height for x (k_x = sqrt(g/h)); need not equal the CoM height
  height_y: 0.262       # [m] assumed pendulum height for y; larger = slower lateral swing
  pivot_y: 0.050        # [m] |r_y|: lateral distance of the pivot from the walking frame's x axis
  pivot_x: 0.015        # [m] optimal pivot x, forward of the support sole origin (below the ankle)
  pivot_x_min: -0.004   # [m] planning cap on r_x, the pivot's offset from pivot_x (paper 2.3: "a few millimetres");
  pivot_x_max: 0.004    # [m]   tighter caps limit the acceleration per step
  balance_pivot_x_min: -0.015  # [m] cap on r_x (the pivot's offset from pivot_x) while the observer corrects the pendulum
  balance_pivot_x_max: 0.015   # [m]
  single_support_duration: 0.25  # [s] nominal phase duration in place; sets (x0)_y = r_y / cosh(k_y T / 2)
  min_phase_span: 0.0   # [s] beyond the paper (issue 12, sideways maximum): the shortest walk phase Algorithm 1 may plan; a shorter timing places the landing foot further out instead (doc/balance.md "What limits the maxima"; 0 = off)

stance:
  com_height: 0.262     # [m] CoM above the ground (paper section 4: knees bent at an obtuse angle)
  foot_y: 0.050         # [m] lateral distance of each sole origin from the walking frame's x axis
  torso_pitch: 0.0      # [rad] forward tilt of the torso
  arm_shoulder_pitch: 1.57  # [rad] arms hanging down
  arm_shoulder_roll: 0.15   # [rad] left arm away from the body (the right arm is mirrored)
  arm_elbow_yaw: -1.57      # [rad] left (mirrored)
  arm_elbow_roll: -0.10     # [rad] left (mirrored)

swing:
  step_height: 0.017            # [m] swing sole lift at mid-phase
  step_height_full_speed: 0.020 # [m] lift at full forward or sideways speed (interpolated)
  lift_outward: 0.005           # [m] outward shift of the swing foot at mid-lift
  move_delay: 0.0               # [-] fraction of the phase lifting before moving (and after, before touch-down)
  sole_pitch_per_step: 0.0      # [rad/m] swing sole pitch at mid-lift per metre of step x
  turn_delay: 0.05              # [-] beyond the paper: the swing foot starts to turn at this share of the phase (off the ground)
  turn_end: 0.55                # [-] ... and has turned by this share (before touch-down), unless the HipYawPitch is too slow:
  turn_speed_share: 0.9         # [-]   then the window stretches so that its peak speed is this share of the motor's no-load speed
  turn_ramp_share: 0.5          # [-] beyond the paper: the shortest share of the turn window a speed ramp of the turn may take where the raised cosine does not fit (a trapezoid, lower peak speed; swing_trajectory.h TurnBlend); 0.5 = raised cosine always (off; doc/balance.md "The trapezoidal turn (turn13)")

body_motion:
  torso_roll_per_com_offset: 6.0  # [rad/m] torso roll per metre of lateral CoM offset from the feet's middle
  max_torso_roll: 0.08            # [rad] ... clipped to this: the lagging roll joints leave the swing sole up at the support change beyond it (doc/engine.md)
  arm_swing_per_step: 5.0         # [rad/m] shoulder pitch swing per metre of step x
  com_lift: 0.0                   # [m] CoM raised at mid-phase relative to the support change
  upper_body_speed: 3.0           # [rad/s] requested head and arm angles are approached at most this fast
  torso_roll_fade_spread: 0.0     # [m] beyond the paper (issue 12, sideways maximum): the torso roll fades to 0 as the soles' lateral distance grows by this beyond the stance's 2 foot_y (doc/balance.md "What limits the maxima"; 0 = off)
  torso_roll_fade_start: 0.0      # [m] the fade begins this far beyond the stance's width (the roll whole up to it)
  max_torso_roll_rate: 0.0        # [rad/s] beyond the paper (issue 12): the commanded torso roll moves at most this fast (doc/balance.md "The torso roll's speed"; 0 = off; measured best 1.0 with the fade)
  torso_roll_planned: false       # [-] beyond the paper (issue 12): while walking the roll is planned once per phase, A sin(pi/2 min(1, min(u, 1-u)/ramp_share)), A the paper's roll of the phase's middle (doc/balance.md "(roll14)"; off: measured worse in the closed loop; false = the paper's roll every cycle)
  torso_roll_ramp_share: 0.5      # [-] each quarter-sine ramp of the planned roll (0 at the phase's ends) takes this share of the phase (0.5 = sin(pi u), no flat top)

planner:                         # walk request -> steps
  max_speed_forward: 0.30        # [m/s]
  max_speed_backward: 0.22       # [m/s]
  max_speed_sideways: 0.12       # [m/s]
  max_turn_rate: 1.6             # [rad/s]
  max_centripetal_accel: 0.12    # [m/s^2] beyond the paper: largest |v_xy| |v_theta| (a curve's centripetal acceleration, which no phase plans); larger requests are scaled down
  speed_region_exponent: 2.0     # [-] beyond the paper: the speed region |vx/vx_max|^p + |vy/vy_max|^p + |vtheta/vtheta_max|^p <= 1 (and step lists in the step limits likewise); 2 = the ellipsoid, smaller clips combined requests more, 1 = their shares add up (doc/soak.md)
  max_step_forward: 0.08         # [m] largest forward step s̄_x (leg reach)
  max_step_backward: 0.06        # [m] largest backward step
  max_step_sideways: 0.11        # [m] largest sideways step of the outer foot
  max_step_turn: 0.9             # [rad] largest turning step of the outer foot
  max_accel_forward: 0.05        # [m/s] change of forward speed per step
  max_accel_sideways: 0.05       # [m/s] change of sideways speed per step
  max_accel_turn: 0.5            # [rad/s] change of turn rate per step
  duration_per_step_x: 0.0       # [s/m] nominal single support duration added per metre of |step x| (may be < 0)
  duration_per_step_y: -1.85     # [s/m] ... per metre of |step y|
  duration_per_step_turn: -0.15  # [s/rad] ... per radian of |step θ|
  target_speed_ratio: 0.7        # [-] target mode walks at most this fraction of the speed limits
  target_tolerance_xy: 0.01      # [m] target mode: close enough to stop
  target_tolerance_theta: 0.05   # [rad]
  stop_step_max_x: 0.04          # [m] the walk may end directly after a step shorter than this
  min_phase_duration_ratio: 0.0  # [-] beyond the paper: the corrections may shorten a walk phase to no less than this share of its planned duration (the landing foot moves instead); 0 = off (doc/soak.md)
  governor_tilt_start: 0.10      # [rad] beyond the paper (walk governor, src/core/engine/walk_governor.h): the torso's tilt from the gait's posture above which the requested speed is scaled down
  governor_tilt_full: 0.20       # [rad] ... down to governor_min_scale at this tilt
  governor_min_scale: 1.0        # [-] the smallest speed scale (0 = walk in place); 1 = off
  governor_hold: 0.5             # [s] the scale is held this long after the tilt is back below governor_tilt_start
  governor_recovery: 2.0         # [s] then it rises from governor_min_scale back to 1 over this time
  step_list_speed_limit: false  # beyond the paper: true = a step list's steps are clipped, as speeds, into the speed region too (not only into the step limits); false = as before (doc/soak.md)
  governor_push_scale: 1.0       # [-] beyond the paper (walk governor): while the push gate holds (a push detected), the speed scale is at most this; 1 = off (doc/soak.md)

observer:                        # paper section 3: CoM observer and pendulum correction
  enabled: true                  # false = open loop: the model alone (no correction, no gyro feedback); the measurement is only logged (observer.gyro_odometry stays on)
  delay: 0.060                   # [s] sensor delay: the measurement belongs to the command this old
  process_std_position: 0.0001   # [m] process noise of the CoM position per cycle (small = trust the model)
  process_std_velocity: 0.003    # [m/s] process noise of the CoM velocity per cycle
  measurement_std_x: 0.020       # [m] deviation of the measured CoM (large = little correction)
  measurement_std_y: 0.020       # [m]
  max_error: 0.010               # [m] measured-minus-expected CoM is clipped to this
  bias_time_constant: 2.0        # [s] beyond the paper: low-pass of the constant measured-minus-expected part, removed from the innovation (0 = off: the paper's observer, whose chasing of a constant error made the soak's imperfect robots run away, doc/soak.md)
  accelerating_pivot_cap: 0.005  # [m] beyond the paper (issue 12, slow loop): walking forward (backward) the balance cap on r_x is narrowed to this on the side that accelerates the CoM along the walk (0.015 = the full cap: off)
  max_phase_shortening: 0.25     # [s] beyond the paper (issue 12, slow loop): a correction that would shorten the phase by more than this below its duration at its start is not taken (0.25, the range's top: no bound)
  offset_time_constant: 2.0      # [s] beyond the paper (issue 12, slow loop): integrator on measured-minus-expected CoM that the commanded CoM absorbs (0 = off)
  max_offset: 0.015              # [m] saturation of that offset per axis
  duration_ratio_time_constant: 1.0  # [s] beyond the paper: low-pass of executed / planned phase duration; the planner sizes steps with planned x ratio (0 = off)
  max_duration_change: 0.15      # [-] bound on |duration ratio - 1| (and on each phase's sample)
  step_ratio_time_constant: 1.0  # [s] beyond the paper: low-pass of measured / commanded forward step (servo lag); the planner's forward step is divided by it (0 = off)
  max_step_ratio_change: 0.2     # [-] bound on |step ratio - 1| (and on each step's sample)
  step_adjust_ratio: 0.0         # [-] beyond the paper: 0 = a lateral deviation re-times the support change (the paper), 1 = it moves the landing foot instead
  max_step_adjustment: 0.06      # [m] largest change of the next step per correction and axis
  orientation_source: 0          # 0 = the Nao's own torso angles, 1 = lipmwalk's gyro/accelerometer filter
  orientation_filter_gain: 0.02  # [-] accelerometer weight per cycle of that filter
  gyro_ankle_pitch_gain: 0.0     # [rad s/rad] beyond the paper: torso pitch rate fed into the ankle pitch
  gyro_ankle_roll_gain: 0.0      # [rad s/rad] torso roll rate fed into the ankle roll
  measured_odometry: true        # beyond the paper: odometry takes the step between the soles measured at each support change (false = the commanded steps)
  gyro_odometry: true            # beyond the paper: each step's rotation is the gyro's about the vertical (bias estimated standing; also in open loop; false = the commanded rotation)
  heading_hold_gain: 0.5         # [1/s] beyond the paper (issue 13): walking straight in the speed mode, the turn rate is this gain times the odometry heading's deviation from the heading the straight walk began with (core/odometry/heading_hold.h; 0 = off; closed loop only)
  heat_relief_height: 0.0        # [m] beyond the paper (issue 11, doc/soak.md): the commanded CoM rises by up to this as the hotter knee motor goes from heat_relief_start_c to heat_relief_full_c (less bent knees, less torque and heat; 0 = off)
  heat_relief_start_c: 60.0      # [C] no raise below this knee temperature (SensorFrame::joint_temperature, LoLA "Temperature")
  heat_relief_full_c: 74.0       # [C] the full raise from here (the Nao's motor board derates the current from 76 C)
  rhythm_time_constant: 4.0      # [s] beyond the paper (issue 12, slow loop): the nominal phase duration grows by this time constant while the measured CoM y follows the expected swing by a regression slope below min_lateral_tracking (a robot that rocks in double support instead of swinging; doc/balance.md "The lateral rhythm"; 0 = off)
  min_lateral_tracking: 0.7      # [-] that slope (above 2 minus it the duration shrinks back)
  max_rhythm_change: 0.2         # [-] the phase duration at most (1 + this) times pendulum.single_support_duration
  step_ratio_planned: true       # beyond the paper (issue 12, slow loop): the step ratio's sample is the measured step over the planner's planned one (the corrections' persistent shortening compensated with the servo lag; false = over the commanded step)
  sole_tilt_time_constant: 0.0   # [s] beyond the paper (issue 12, slow loop; off): each leg's support-sole tilt (0 on a flat floor), measured in mid single support (a flat sole only, no turning step) and standing from the joint angles and the torso's tilt, low-passed with this time constant and added to that leg's ankle targets (encoder offsets on the leg's roll joints; doc/balance.md "The sole tilt (fwd13)" and "(tilt14)"; config/ablations/sole_tilt_tilt14.yaml turns it on with 0.5 s; 0 = off)
  max_sole_tilt: 0.07            # [rad] saturation of each leg's sole tilt estimate per axis
  sole_tilt_edge_share: 0.0      # [-] the FSR veto: no update that rolls the support foot further onto the edge (toe, heel) carrying more than 1 - this of its load (0 = no veto, the default since tilt14: the flat-sole gate instead)
  sole_tilt_pitch: false         # [-] the pitch axis too (false = the roll alone; measured worse, doc/balance.md)
  sole_tilt_common_deadband: 0.02 # [rad] the correction leaves out the legs' common sole tilt up to this (the torso angle's bias, which enters both legs' measurement alike): each leg takes half the legs' difference and their mean beyond this (tilt14; 0 = each leg's estimate whole)
  sole_tilt_standing: true       # [-] the sole tilt learnt standing too, both feet loaded, no veto (tilt14; false = walking alone)
  sole_tilt_flat_share: 0.1      # [-] a walking sample only while each edge (left, right) of the support foot carries at least this share of its FSR load (tilt14; 0 = no gate)

reaction:                        # beyond the paper: the fast loop against pushes (doc/engine.md "The fast loop"); part of the closed loop (off with observer.enabled false)
  step: false                    # off by default (the weak_knees profile falls walking backward-left with it, doc/balance.md); the capture step: the running swing's landing point follows the measured capture point's deviation, the support change re-timed for it
  step_x: false                  # the capture step forward/backward too (off: no gain measured on pushes, and the walk's own x deviation at 0.30 m/s starts it, slowing the walk)
  threshold_y: 0.035             # [m] lateral capture point deviation (measured minus expected) that starts it
  threshold_x: 0.060             # [m] forward/backward deviation that starts it
  step_gain: 1.0                 # [-] landing shift per metre of capture point deviation
  max_widening: 0.06             # [m] largest outward shift of the landing point (the leg's reach)
  max_shift_x: 0.04              # [m] largest forward/backward shift of the landing point
  extra_lift: 0.005              # [m] added lift of a moved swing foot
  max_progress: 0.95             # [-] no change of the landing point beyond this commanded swing progress
  velocity_filter: 0.5           # [-] low-pass weight per cycle of the deviation's rate
  hip_roll_gain: 0.0             # [rad s/rad] hip strategy: both hip rolls get this times the torso roll rate while the capture point leaves over the support foot's outside (0 = off)
  max_hip_roll: 0.15             # [rad] largest hip roll offset of the hip strategy
  gate_threshold: 0.04           # [m] the push gate: while the measured CoM deviation (measured minus expected minus bias) exceeds this on either axis, and for gate_hold after, the slow loop's estimates and the innovation bias hold (a push is not an offset; 0 = off; doc/balance.md "The push gate")
  gate_hold: 1.0                 # [s] how long they hold after the deviation is back
  gate_threshold_x: 0.025        # [m] the push gate's threshold forward/backward (gate_threshold: sideways); 25 mm catches a forward push the 40 mm misses (doc/balance.md)
  damping_pitch_gain: 0.0        # [rad s/rad] the push damping: while the push gate holds, the support ankle pitch gets this times the torso pitch rate (0 = off; doc/balance.md "The push damping")
  damping_roll_gain: 0.0         # [rad s/rad] the same for the support ankle roll and the torso roll rate
  damping_max: 0.15              # [rad] largest ankle offset of the push damping
  turn_rate_share: 0.85          # [-] the HipYawPitch turn limit: the request's turn rate is clipped to this share of the largest rate the HipYawPitch turns within the swing's turn window (0 = off; engine/turn_limit.h, doc/balance.md "Why turning is not monotonic")

stiffness:                       # the Nao's joint stiffness scale, 0..1
  legs: 0.9
  ankles: 0.9
  arms: 0.6
  head: 0.5

calibration:                     # [rad] per-robot joint calibration: encoder reading minus true angle (a robot's own file overrides these)
  HeadYaw: 0.0
  HeadPitch: 0.0
  LShoulderPitch: 0.0
  LShoulderRoll: 0.0
  LElbowYaw: 0.0
  LElbowRoll: 0.0
  LWristYaw: 0.0
  LHipYawPitch: 0.0
  LHipRoll: 0.0
  LHipPitch: 0.0
  LKneePitch: 0.0
  LAnklePitch: 0.0
  LAnkleRoll: 0.0
  RHipRoll: 0.0
  RHipPitch: 0.0
  RKneePitch: 0.0
  RAnklePitch: 0.0
  RAnkleRoll: 0.0
  RShoulderPitch: 0.0
  RShoulderRoll: 0.0
  RElbowYaw: 0.0
  RElbowRoll: 0.0
  RWristYaw: 0.0
  LHand: 0.0
  RHand: 0.0

capture:                         # beyond the paper (issue 12): the capture step backward (forward) on the spot (engine/capture_step.h, doc/balance.md "The capture step that is not a pendulum re-plan"); closed loop only; off (+0.1 N s backward, not the 1.3 x the open loop)
  step: false                    # backward pushes: the swing foot being commanded lands at the measured capture point's deviation, the commanded CoM kept until it lands
  forward: false                 # forward pushes too
  threshold_x: 0.02              # [m] the measured CoM deviation (minus the bias) and its capture point deviation both beyond this, in the same direction, start it
  step_gain: 0.4                 # [-] landing shift per metre of capture point deviation (1 at the full capture point made the robot fall: doc/balance.md "The capture step")
  max_shift: 0.08                # [m] largest shift of the landing point from the planned step (and within 1.5 times the planner's step limits)
  max_progress: 0.6              # [-] no change of the landing point beyond this commanded swing progress
  extra_lift: 0.02               # [m] added lift of the moved swing foot
  prop_down: true                # the old support foot stays down in the phase after the capture step (a double support while the capture foot props) instead of stepping in place
  rate_weight: 0.0               # [-] the capture point deviation the step follows is e + rate_weight ė/k (1: the LIPM's capture point; ė jumps at each support change)
  move_share: 0.5                # [-] the faster swing: the moved foot reaches its landing point's x, y within this share of the swing left, then comes down (1: at the swing's end)
  max_speed: 0.03                # [m/s] no capture step starts while the requested or the planned walking speed (x or y) exceeds this (at half speed it cost more than it gained)
  hold_threshold: 0.015          # [m] the backward brace (capture_step.h UpdateBrace; doc/balance.md "The backward brace"): while the measured CoM deviation is this far behind on the spot (max_speed), and hold_time after, the swing foot comes down (hold_lift_scale) so that both ankles take the push; 0 = off
  hold_time: 0.5                 # [s] how long the brace holds after the deviation is back (0.5 since the forward brace is on; 1 s let random:1's rocking grow after a small forward push)
  hold_lift_scale: 0.0           # [-] the swing lift while the brace holds, a share of the planned lift (0: the swing foot down, both ankles take the push; 1: the lift unchanged); fades within 0.06 s
  hold_keeps_correction: true    # the paper's correction keeps running while the brace holds (false: it holds too; then the lateral rocking after a push grew unchecked on worn and random:1)
  max_turn_rate: 0.1             # [rad/s] neither the capture step nor the brace starts while the requested or the planned turn rate exceeds this (a turn's own x deviation started them; braced, the robot did not turn)
  hold_forward_threshold: 0.01   # [m] the forward brace (brace14; on): the backward brace mirrored, while the measured CoM deviation is this far ahead on the spot the swing foot comes down; 0 = off
  hold_rate_threshold: 0.0       # [rad/s] the early start (brace14): a brace that is on starts too when the gyro's torso pitch rate passes this towards its side while the deviation is at least hold_rate_deviation on that side; 0 = off
  hold_rate_deviation: 0.0       # [m] the deviation the early start needs on the same side (0: of that sign)
