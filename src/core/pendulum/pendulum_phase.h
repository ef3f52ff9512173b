// One single support phase of the walk as a value: its two pendulums (x, y), its time, and the
// step that led into it (Graf & Röfer 2011, sections 2.1-2.3); the CoM it implies (eq. (10)), the
// hand-over to the next phase, and the CoM predicted a given time ahead (eq. (21)).
//
// Frames (doc/frames.md). Each phase has its own walking frame Q: on the ground, x forward, y
// left, its origin the optimal x pivot (r_x = 0) and laterally foot_y from the support sole. The
// pivot r is the point P in Q (p_QP); x0, xd0 are the CoM C relative to P at the phase time t = 0
// (p_PC, v_PC). The next phase's values are in its frame Q̄, whose origin is at s̄ = next.s in Q.
// Rotation is ignored in the transfer (as in the paper): a CoM position p in Q is p − s̄ in Q̄, and
// velocities carry over unchanged.
#pragma once

#include <Eigen/Core>

#include "core/pendulum/support_change_timing.h"
#include "lipmwalk/types.h"

namespace lipmwalk::pendulum {

/// How a phase begins or ends.
enum class PhaseType : int {
  /// The first phase, from standing: the CoM is at rest at t_b = 0, its lateral inflection point
  /// (MakeStartPhase: by default at Q's origin, (x0)_y = −r_y), and is pushed away from the pivot
  /// towards the next support foot.
  kStart = 0,
  kWalk = 1,  ///< an ordinary single support phase, t_b < 0 < t_e
  /// The last phase: the CoM comes to rest at Q's origin at t_e = 0 ((x0)_y = −r_y). It never hands
  /// over; Seek stops at t_e.
  kStop = 2,
};

const char* PhaseTypeName(PhaseType type) noexcept;

/// One support phase. Per-axis vectors are (x, y). Lateral inflection form: xd0.y() = 0.
struct PendulumPhase {
  SupportLeg support = SupportLeg::kLeft;  ///< the foot carrying the pendulum (kLeft/kRight)
  PhaseType type = PhaseType::kWalk;
  double t = 0.0;    ///< current phase time [s]; t = 0 at the lateral inflection point
  double t_b = 0.0;  ///< begin of the phase, phase time [s] (<= 0)
  double t_e = 0.0;  ///< end of the phase: the support change, phase time [s] (>= 0)
  Eigen::Vector2d k = Eigen::Vector2d::Zero();    ///< pendulum constants (k_x, k_y) [1/s], > 0
  Eigen::Vector2d r = Eigen::Vector2d::Zero();    ///< pivot r = p_QP, in Q [m]
  Eigen::Vector2d x0 = Eigen::Vector2d::Zero();   ///< CoM from P at t = 0, p_PC(0) [m]
  Eigen::Vector2d xd0 = Eigen::Vector2d::Zero();  ///< CoM velocity at t = 0, v_PC(0) [m/s]
  /// The step into this phase: this phase's Q origin in the previous phase's Q [m]. The s̄ of the
  /// paper's equations for a current phase is next.s.
  Eigen::Vector2d s = Eigen::Vector2d::Zero();
};

/// The CoM of a phase in its walking frame Q.
struct ComState {
  Eigen::Vector2d p_QC = Eigen::Vector2d::Zero();  ///< CoM position in Q [m]
  Eigen::Vector2d v_QC = Eigen::Vector2d::Zero();  ///< CoM velocity in Q [m/s]
};

/// \brief The CoM of a phase at phase time t, in its frame Q.
///
/// @f[ p_{QC} = r + x(t), \quad v_{QC} = \dot x(t) @f]  per axis, with x(t), ẋ(t) of eqs. (1), (2).
///
/// @param phase  the phase (its own t is not used)
/// @param t      phase time [s]
/// @retval CoM position [m] and velocity [m/s] in Q.
///
/// Graf & Röfer 2011, eq. (10) (the expected CoM x_e = r + x(t)) and eqs. (1), (2).
ComState CalcComState(const PendulumPhase& phase, double t) noexcept;

/// The CoM of a phase at its current time phase.t, in Q (eq. (10)).
ComState CalcComState(const PendulumPhase& phase) noexcept;

/// \brief Advances a phase by dt and, on reaching t_e, hands over to the next phase.
///
/// current->t += dt. If then current->t >= t_e (and the phase is not a kStop), *current becomes
/// `next` at the time t̄_b + (t − t_e) and the function returns true; the caller then plans a new
/// next phase. At most one hand-over per call: if the remaining time also passes the new phase's
/// t_e, call Seek(0, ...) again once its next phase is planned. A kStop phase stops at t_e (the
/// CoM is at rest) and never hands over. A negative, NaN or infinite dt changes nothing.
///
/// @param dt       time to advance [s], >= 0
/// @param next     the phase that follows *current
/// @param current  the phase to advance (in/out)
/// @retval true when *current is now `next`.
bool Seek(double dt, const PendulumPhase& next, PendulumPhase* current) noexcept;

/// \brief The CoM predicted `lookahead` ahead of the current phase time, in the current Q.
///
///   x_p = r + x(t + Δ)                        if t + Δ < t_e
///   x_p = s̄ + r̄ + x̄(t̄_b + t + Δ − t_e)         otherwise
/// The second case evaluates the next phase in Q̄ and converts its position into Q by adding s̄
/// (= next.s); the velocity carries over unchanged. The next pendulum is used however far the
/// look-ahead reaches. For a kStop current phase the prediction stops at t_e, as Seek does.
///
/// @param current    the current phase at its time current.t (t_i′ after a refit)
/// @param next       the next phase (t̄_b′ = next.t_b)
/// @param lookahead  Δ [s], e.g. 0.040 (the Nao's joint delay in the paper)
/// @retval predicted CoM position [m] and velocity [m/s], in the current Q.
///
/// Graf & Röfer 2011, eq. (21).
ComState PredictCom(const PendulumPhase& current, const PendulumPhase& next,
                    double lookahead) noexcept;

/// The lateral pendulums of `current` and `next` as Algorithm 1's input (k, (x0)_y, r_y of each);
/// the step s̄_y and the guess of t_e are left 0 for the caller, who either sets them
/// (CalcSupportChangeTiming) or asks for the step that ends the phase at a given t_e
/// (CalcStepForSupportChange).
SupportChangeTimingInput LateralTimingInput(const PendulumPhase& current,
                                            const PendulumPhase& next) noexcept;

}  // namespace lipmwalk::pendulum
