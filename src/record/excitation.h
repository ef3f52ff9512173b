// Joint excitation for system identification: the targets a robot held in the air follows so that
// its log shows the servo's step and frequency responses (lipmwalk-sysid, doc/sysid.md).
//
// Around a base posture q0 (the stand posture), each excited joint j follows
//   hold    t in [0, hold_s): q0 (the servos settle);
//   steps   t in [hold_s, hold_s + steps_s): q0_j + A_j sign(sin(2 pi (t - hold_s) / P_j + phi_j)),
//           square waves whose periods P_j spread over [step_period_min_s, step_period_max_s]
//           (prime-like ratios, so that no two joints switch together for long): the rise, the
//           overshoot and the settling of every joint, under gravity loads that change with the
//           other joints' angles, and its dead band and breakaway at every reversal;
//   chirp   t in [.., .. + chirp_s): q0_j + A_j chirp_scale sin(phase), a linear sweep from
//           chirp_f0_hz to chirp_f1_hz (the delay and the inertia show as phase lag);
//   hold    afterwards: q0.
// Amplitudes: leg_amplitude_rad for the pitch joints of the legs, half of it for the roll joints
// and kLHipYawPitch (which moves both hips; the legs must not collide), the targets
// clipped to the joint's official limits less a margin. Arms and head stay at q0. Core only (no
// simulator): the simulator's "excite" controller and a robot program use the same signal.
#pragma once

#include "lipmwalk/joints.h"

namespace lipmwalk::record {

struct ExcitationSpec {
  double hold_s = 1.0;              ///< [s] at q0 before and after
  double steps_s = 8.0;             ///< [s] of square waves
  double chirp_s = 6.0;             ///< [s] of sweep
  double leg_amplitude_rad = 0.15;  ///< A_j of the leg joints [rad]
  double chirp_scale = 0.5;         ///< chirp amplitude / A_j
  double step_period_min_s = 0.9;   ///< [s]
  double step_period_max_s = 2.1;   ///< [s]
  double chirp_f0_hz = 0.3;         ///< [Hz]
  double chirp_f1_hz = 3.0;         ///< [Hz]
  double limit_margin_rad = 0.05;   ///< distance kept from the official joint limits [rad]
  /// Total duration: hold, steps, chirp, hold [s].
  double duration_s() const { return 2.0 * hold_s + steps_s + chirp_s; }
};

/// The targets at time t [s] (LoLA order) for base posture q0 [rad].
LolaJointArray ExcitationTargets(const ExcitationSpec& spec, const LolaJointArray& q0, double t);

}  // namespace lipmwalk::record
