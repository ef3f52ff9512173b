// Refitting the lateral pendulum to an estimated CoM state (Graf & Röfer 2011, section 3.2,
// eqs. (17)-(20)): the observer's pieces that need no filter.
#pragma once

namespace lipmwalk::pendulum {

enum class PendulumRefitStatus : int {
  kOk = 0,
  /// |x − r_y| <= |ẋ| / k: the CoM has enough velocity to pass over the pivot, so no pendulum in
  /// inflection form ((ẋ0)_y = 0) goes through the state. Nothing is returned.
  kNoInflectionPoint = 1,
  kInvalidInput = 2,  ///< NaN or infinity, or k <= 0
};

const char* StatusName(PendulumRefitStatus status) noexcept;

/// A lateral pendulum in inflection form through an estimated state.
struct PendulumYRefit {
  PendulumRefitStatus status = PendulumRefitStatus::kInvalidInput;
  double x0 = 0.0;  ///< (x0)_y′: CoM from the pivot at t′ = 0 [m] (0 unless kOk)
  double t = 0.0;   ///< t_i′: the phase time at which the pendulum passes through the state [s]
};

/// \brief The lateral pendulum (x0)_y′ and phase time t_i′ that pass through an estimated CoM
/// position and velocity, with the pivot r_y′ and constant k′ kept.
///
/// Eqs. (17), (18) ask (x_f)_y − r_y′ = (x0)_y′ cosh(k′ t_i′) and (ẋ_f)_y = (x0)_y′ k′ sinh(k′
/// t_i′); they give
/// @f[ (x_0)_y' = \operatorname{sign}\left((x_f)_y - r_y'\right)
///     \sqrt{\left((x_f)_y - r_y'\right)^2 - (\dot x_f)_y^2 / k'^2}, \qquad
///     t_i' = \frac{1}{k'} \operatorname{arsinh}\left(\frac{(\dot x_f)_y}{k' (x_0)_y'}\right) @f]
/// Eq. (19) prints |(x0)_y′|; the sign is the side of the pivot the CoM is on
/// (doc/paper_notes.md item 5).
///
/// Near the boundary |x − r| = |ẋ| / k the fit is ill-conditioned: (x0)_y′ -> 0 and |t_i′| -> ∞
/// (a pendulum that turned long ago, close to its pivot); the caller judges whether t_i′ is
/// plausible for the phase.
///
/// @param k    pendulum constant k′_y [1/s], > 0
/// @param r    pivot r_y′ = (p_QP)_y, in Q [m]
/// @param p_y  estimated CoM position (x_f)_y = (p_QC)_y, in Q [m]
/// @param v_y  estimated CoM velocity (ẋ_f)_y = (v_QC)_y [m/s]
/// @retval (x0)_y′ [m] and t_i′ [s]; kNoInflectionPoint when |p_y − r| <= |v_y| / k. Never NaN.
///
/// Graf & Röfer 2011, eqs. (17), (18), (19), (20).
PendulumYRefit RefitPendulumY(double k, double r, double p_y, double v_y) noexcept;

}  // namespace lipmwalk::pendulum
