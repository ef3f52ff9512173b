// Where the feet are during a phase, and how the walking frames of successive phases connect.
//
// Each phase N has a walking frame Q_N on the ground (paper section 2.1). Its *end* orientation
// is the one the step s_N (a Pose2 from the planner: x, y, θ) gives relative to the previous
// phase's end frame: X_{Q_{N-1} Q_N} = s_N. The support sole sits at c_N = (−pivot_x, ±foot_y) in
// Q_N, so that the optimal pendulum pivot is Q_N's x origin (r_x = 0 is optimal, as the paper
// plans it).
//
// Turning. The pendulum equations transfer the CoM between phases by a translation only (the paper
// ignores rotation). To keep that exact without a jump, the walking frame *rotates during the
// phase* (the authors' engine rotated it over the stance foot): at progress u the frame Q_N(u) is
// Q_N(end) rotated by −α(u) about its origin, with
//   α(u) = θ_N (1 − u),  u the phase's progress (t − t_b) / (t_e − t_b) in [0, 1]
// (linear in u; the swing foot's own turn follows its TurnProfile, not α).
// So Q_N(start) has the orientation of Q_{N-1}(end), and the handover N -> N+1 is the pure
// translation s_eff = position of Q_{N+1}(start) in Q_N(end) = s.xy (EffectiveStep). The centre is
// the frame's origin, not the support sole: about the sole, a turn in place would ask the
// pendulum for a translation of (R(θ) − I) c per step (1.3 cm at 0.25 rad, |c| = 52 mm by default),
// more than the r_x cap lets it do; about the origin the pivot instead drifts along the support
// foot by |c| α (within the sole). The support sole has the yaw α(u) in Q_N(u) and sits at R(α(u))
// c_N.
//
// Everything of a phase (the pendulum, the CoM, the feet, the torso) is expressed in Q_N(u).
#pragma once

#include <Eigen/Core>

#include "core/engine/swing_trajectory.h"
#include "lipmwalk/params.h"
#include "lipmwalk/types.h"

namespace lipmwalk::engine {

/// +1 for the left leg, −1 for the right.
inline double SideSign(SupportLeg leg) { return leg == SupportLeg::kRight ? -1.0 : 1.0; }
inline SupportLeg OtherLeg(SupportLeg leg) {
  return leg == SupportLeg::kLeft ? SupportLeg::kRight : SupportLeg::kLeft;
}

/// The support sole origin c of a phase with that support leg, in its walking frame [m].
Eigen::Vector2d SupportSolePoint(const Params& params, SupportLeg support);

/// The support sole's ground pose (x, y, yaw) when a phase ends, in its end frame: (c, 0).
Pose2 SupportSolePose(const Params& params, SupportLeg support);

/// The step s_{N+1} (Q_{N+1}(end) in Q_N(end)) that puts the soles where they were measured: the
/// inverse of the foot placement, s = P_old X_old,new P_new^-1 with P the SupportSolePose.
/// @param old_support the support leg of phase N (the new support is the other leg)
/// @param X_LR        the right sole in the left sole's ground frame (MeasuredCom::X_LR)
Pose2 CalcMeasuredStep(const Params& params, SupportLeg old_support, const Pose2& X_LR);

/// The step the odometry takes at a support change (observer.measured_odometry): the measured
/// translation (servo lag makes the real steps longer than the commanded ones) with the commanded
/// rotation (a sole's yaw slip is not in the joint angles, and the measured relative yaw made the
/// heading worse: doc/parameters.md). The commanded step where the measured one is implausible:
/// more than 3 cm or 0.2 rad from it (a foot not down, a stumble).
Pose2 CalcOdometryStep(const Params& params, SupportLeg old_support, const Pose2& commanded,
                       const Pose2& X_LR);

/// The pendulum's step s̄ (Q_{N+1}(start)'s origin in Q_N(end)) for the planner's step s_{N+1}
/// (Q_{N+1}(end) in Q_N(end)): the step's translation (x, y) as it is [m]. Nothing is converted:
/// the walking frames rotate about their origins, so the step's rotation moves Q_{N+1}(start)'s
/// origin nowhere (gait_geometry_test checks it). The function names that fact where a planner
/// step becomes a pendulum step.
inline Eigen::Vector2d EffectiveStep(const Pose2& step) { return {step.x, step.y}; }

/// The inverse of EffectiveStep: the planner's step with the pendulum translation s_eff [m] and
/// the rotation theta [rad].
inline Pose2 StepFromEffective(const Eigen::Vector2d& s_eff, double theta) {
  return {s_eff.x(), s_eff.y(), theta};
}

/// Rotation of the walking frame still to come at progress u: α(u) = θ (1 − u), u clamped to
/// [0, 1] [rad].
double FrameRotation(double step_theta, double u);

/// Maps a ground pose from Q(end) coordinates to Q(u) coordinates: Q(u) is Q(end) rotated by
/// −α about its origin.
Pose2 EndToPhaseFrame(const Pose2& X_QendA, double alpha);

/// The pose of Q(u) in Q(end): (0, 0, −α).
Pose2 PhaseFrameInEndFrame(double alpha);

/// What a phase needs to place its feet.
struct PhaseFeet {
  SupportLeg support = SupportLeg::kLeft;  ///< the foot on the ground (the pivot's foot)
  bool swing = true;         ///< a foot moves (walk phases); start and stop phases keep both down
  Pose2 step;                ///< s_N: this phase's end frame in the previous one
  Pose2 next_step;           ///< s_{N+1}: where the swing foot lands (in this end frame)
  double step_height = 0.0;  ///< lift [m]
  double sole_pitch = 0.0;   ///< swing sole pitch at mid-lift [rad]
  /// Added to the swing foot's lift-off pose, so that a landing target changed during the swing
  /// (RetargetSwing) leaves the foot's current pose unchanged (end frame) [m, m, rad].
  Pose2 lift_off_shift;
  TurnWindow turn;  ///< the share of the phase over which the swing foot turns
  /// A change of the swing path during the swing (push_reaction.h), end frame; inactive normally.
  SwingCorrection correction;
};

/// Changes the landing step of a swing phase at progress u while keeping the swing foot's current
/// pose: with b = MoveProfile(u), the lift-off pose is shifted by −b/(1 − b) times the change of
/// the landing position (and likewise with TurnProfile for its rotation). Refused (returns false,
/// nothing changed) when b > max_progress, or when the rotation changes and its own blend is past
/// max_progress: late in the swing the foot cannot be redirected without a jump.
bool RetargetSwing(const Params& params, const Pose2& new_next_step, double u, double max_progress,
                   PhaseFeet* feet);

/// The swing sole at progress u in Q(end) (the frame of next_step), its correction included; the
/// lift-off pose where the foot does not swing.
SolePose CalcSwingSoleInEndFrame(const Params& params, const PhaseFeet& feet, double u);

/// Both soles at progress u in Q(u): the support flat at R(α) c with yaw α(u); the swing foot from
/// its lift-off pose (where it supported the previous phase) to its landing pose, along
/// CalcSwingPose, mapped into Q(u).
struct FeetPoses {
  SolePose left;
  SolePose right;
};
FeetPoses CalcFeetPoses(const Params& params, const PhaseFeet& feet, double u);

/// The torso's mean heading over the walking frame while turning, as a share of the turning step θ
/// [-]. The torso heads between the feet (the shared HipYawPitch yaws both legs alike), Q only
/// turns while the outer foot supports, so the torso leads: with b the mean of the feet's turn
/// profile over a phase (MeanTurnProgress), by θ b / 2 on average in the outer foot's swing phase
/// (the torso turns to half the opening, Q does not turn) and, with Q turning linearly in u, by
/// θ − θ (1 − b) / 2 − θ / 2 = θ b / 2 in the phase after it. 1/4 for a turn over the whole phase.
double MeanTorsoLead(const TurnWindow& window);

/// The robot's walking frame for odometry at progress u, in Q(end) coordinates: Q(u) moved
/// linearly in u along the effective step, so that it runs continuously from Q_N(start) to
/// Q_{N+1}(start).
Pose2 CalcRobotFrameInEndFrame(const PhaseFeet& feet, double u);

}  // namespace lipmwalk::engine
