// When to change the support leg: Algorithm 1 of Graf & Röfer 2011 (section 2.2, eqs. (4)-(6)).
//
// In y the pendulum is kept in inflection form, x_y(t) = (x0)_y cosh(k t) (eq. (3)), so a phase is
// described by (k, (x0)_y, r_y) and its duration t_b < 0 < t_e. Given the current pendulum, the
// next one and the step s̄_y, the support changes at the current phase's time t_e and the next phase
// begins at its own time t̄_b such that the CoM is continuous in y:
//
//   (x(t_e))_y − (x̄(t̄_b))_y = r̄_y + s̄_y − r_y      (eq. (4), position)
//   (ẋ(t_e))_y = (x̄̇(t̄_b))_y                         (eq. (5), velocity)
//
// Frames: r_y and (x0)_y in the current walking frame Q; r̄_y and (x̄0)_y in the next one, Q̄; s̄_y
// is the position of Q̄'s origin in Q (paper section 2.1). Rotation is ignored, as in the paper.
//
// Existence. With v the common velocity, |x(t_e)| = sqrt((x0)² + v²/k²) and the same for x̄, so
// eq. (4) has a solution with t_e > 0 > t̄_b exactly when (x0)_y and (x̄0)_y lie on opposite sides
// of their pivots and the requested foot distance d = r̄_y + s̄_y − r_y points the way (x0)_y does
// with |d| > |(x0)_y| + |(x̄0)_y| (the CoM's closest approach). The solution is then unique.
// CalcSupportChangeTiming checks this before it iterates.
#pragma once

namespace lipmwalk::pendulum {

/// Outcome of Algorithm 1.
enum class SupportChangeTimingStatus : int {
  kConverged = 0,  ///< |Δt_e| <= time_tolerance at exit (the paper's criterion)
  /// The requested foot distance |r̄_y + s̄_y − r_y| is not larger than |(x0)_y| + |(x̄0)_y|, or
  /// it points the other way than (x0)_y: no t_e satisfies eqs. (4), (5).
  kNoSolution = 1,
  /// A value is NaN or infinite, k or k̄ <= 0, an amplitude is 0, the amplitudes lie on the same
  /// side of their pivots, the guess is negative or beyond k t_e = 40, or the options are invalid.
  kInvalidInput = 2,
  kZeroVelocityAtGuess = 3,  ///< |ẋ(t_e guess)| <= 1e-12 m/s: line 6 would divide by zero
  /// |Δt_e| > time_tolerance after max_iterations, or an iterate left 0 < k t_e <= 40.
  kNotConverged = 4,
};

/// A short English name of the status, for logs and test messages.
const char* StatusName(SupportChangeTimingStatus status) noexcept;

/// The two lateral pendulums and the step between them.
struct SupportChangeTimingInput {
  double k = 0.0;          ///< current pendulum constant k_y [1/s], > 0
  double x0 = 0.0;         ///< current (x0)_y: CoM from the pivot at t = 0, in Q [m], != 0
  double r = 0.0;          ///< current pivot r_y = (p_QP)_y, in Q [m]
  double k_next = 0.0;     ///< next pendulum constant k̄_y [1/s], > 0
  double x0_next = 0.0;    ///< next (x̄0)_y, in Q̄ [m]; sign opposite to x0
  double r_next = 0.0;     ///< next pivot r̄_y, in Q̄ [m]
  double s_next = 0.0;     ///< step s̄_y: Q̄'s origin in Q [m]
  double t_e_guess = 0.0;  ///< initial guess of t_e [s], > 0 (see GuessSupportChangeTime)
};

/// Stopping rule of the iteration.
struct SupportChangeTimingOptions {
  /// The paper's precision: Algorithm 1 stops when |Δt_e| <= this [s]. > 0.
  double time_tolerance = 1e-4;
  /// Beyond the paper: keep iterating (within max_iterations) until the eq. (4) residual is below
  /// this [m]. The step of line 6 is exact Newton only for mirrored pendulums; otherwise it
  /// converges linearly, and stopping at 0.1 ms can leave µm residuals. > 0.
  double position_tolerance = 1e-9;
  int max_iterations = 10;  ///< >= 1
  /// Beyond the paper: replace the factor 2 of line 6 by the exact Newton slope 1 + ρ (see
  /// CalcSupportChangeTiming). It equals 2 for mirrored pendulums and converges quadratically
  /// for all; false keeps Algorithm 1 as printed.
  bool newton_slope = false;
};

/// Result of Algorithm 1. All values are finite whatever the status; t_e and t_b_next are the
/// support change only when status == kConverged (otherwise the last iterate, or 0 when the
/// iteration did not start).
struct SupportChangeTiming {
  SupportChangeTimingStatus status = SupportChangeTimingStatus::kInvalidInput;
  double t_e = 0.0;        ///< end of the current phase, current phase time [s] (> 0)
  double t_b_next = 0.0;   ///< begin of the next phase t̄_b, next phase time [s] (< 0)
  int iterations = 0;      ///< number of updates of t_e (line 7)
  double last_step = 0.0;  ///< Δt_e of the last update [s]
  /// Eq. (4) at (t_e, t̄_b): (r̄_y + s̄_y − r_y) − ((x(t_e))_y − (x̄(t̄_b))_y) [m]. Moving the next
  /// foot by −residual_position in y (s̄_y − residual) makes eq. (4) hold exactly.
  double residual_position = 0.0;
  double residual_velocity = 0.0;  ///< eq. (5): (ẋ(t_e))_y − (x̄̇(t̄_b))_y [m/s]
};

/// \brief The begin of the next phase whose velocity matches the current one at t_e (eq. (6)).
///
/// @f[ \bar t_b = \frac{1}{\bar k} \operatorname{arsinh}\left(
///     \frac{(x_0)_y\, k \sinh(k t_e)}{(\bar x_0)_y\, \bar k}\right) @f]
///
/// Both k in the denominator are the next pendulum's k̄ (doc/paper_notes.md item 1; the text of
/// Algorithm 1 prints k).
///
/// @param k        current k_y [1/s], > 0
/// @param x0       current (x0)_y, in Q [m]
/// @param t_e      end of the current phase [s]
/// @param k_next   next k̄_y [1/s], > 0
/// @param x0_next  next (x̄0)_y, in Q̄ [m], != 0
/// @retval t̄_b [s]; 0 when k_next <= 0 or x0_next == 0 (never NaN for finite input).
///
/// Graf & Röfer 2011, eq. (6) and Algorithm 1, lines 3 and 9.
double CalcNextBeginTime(double k, double x0, double t_e, double k_next, double x0_next) noexcept;

/// \brief The inverse of Algorithm 1: the step s̄_y for which a given t_e is the support change.
///
/// With t̄_b from eq. (6) (velocities matched at t_e), eq. (4) gives the step directly:
/// @f[ \bar s_y = r_y + (x_0)_y \cosh(k t_e) - \bar r_y - (\bar x_0)_y \cosh(\bar k \bar t_b) @f]
/// Beyond the paper: the engine uses it to adjust the landing point instead of (or besides) the
/// timing after a correction (ObserverParams::step_adjust_ratio). input.s_next and t_e_guess are
/// ignored.
/// @param input  the two pendulums (k, (x0)_y, r_y and k̄, (x̄0)_y, r̄_y)
/// @param t_e    the wanted support change, current phase time [s]
/// @param t_b_next out: the next phase's begin t̄_b [s]; may be null
/// @retval s̄_y [m]; 0 for invalid input (k or k̄ <= 0, (x̄0)_y = 0, NaN).
///
/// Graf & Röfer 2011, eqs. (4), (6).
double CalcStepForSupportChange(const SupportChangeTimingInput& input, double t_e,
                                double* t_b_next) noexcept;

/// \brief An initial guess of t_e: the exact t_e when the next pendulum mirrors the current one
/// (k̄ = k, (x̄0)_y = −(x0)_y), from eqs. (3), (4) with x(t_e) = −x̄(t̄_b):
///
/// @f[ t_e \approx \frac{1}{k}\operatorname{arcosh}\left(
///     \frac{|\bar r_y + \bar s_y - r_y|}{|(x_0)_y| + |(\bar x_0)_y|}\right) @f]
///
/// Not a formula of the paper, which leaves the guess open ("t_e ← initial guess").
/// @param input  the pendulums; input.t_e_guess is ignored
/// @retval the guess [s]; 0 when the input has no solution (the arcosh argument <= 1) or is
/// invalid.
double GuessSupportChangeTime(const SupportChangeTimingInput& input) noexcept;

/// \brief Algorithm 1: the support change t_e and the next phase's begin t̄_b satisfying eqs. (4)
/// and (5).
///
/// As printed, with the slips of doc/paper_notes.md items 1-2 corrected:
///   1: t_e ← guess
///   3: t̄_b ← (1/k̄) arsinh((x0)_y k sinh(k t_e) / ((x̄0)_y k̄))          (eq. (6))
///   4: y ← (x0)_y cosh(k t_e) − (x̄0)_y cosh(k̄ t̄_b)                     (eq. (3))
///   5: ẋ_te ← k (x0)_y sinh(k t_e)
///   6: Δt_e ← (r̄_y + s̄_y − r_y − y) / (2 ẋ_te)
///   7: t_e ← t_e + Δt_e
///   8: until |Δt_e| <= time_tolerance (and, added here, |eq. (4) residual| <= position_tolerance,
///      while iterations remain)
///   9: t̄_b from t_e as in line 3.
/// Eq. (5) holds by construction of line 3. The factor 2 in line 6 approximates the Newton slope
/// d y / d t_e = ẋ_te (1 + ρ), ρ = −k² x(t_e) / (k̄² x̄(t̄_b)) > 0, and is exact when the pendulums
/// are mirrored (ρ = 1). Otherwise the iteration converges linearly, the error shrinking by
/// (1 − ρ) / 2 per iteration: 0.2-0.3 for walking pendulums of different heights, up to about 0.6
/// for a start phase at h = 0.22 m into a 30 mm walking pendulum at h = 0.30 m, where 10
/// iterations leave up to a few µm in eq. (4). options.newton_slope uses 1 + ρ instead.
///
/// The "no solution" and input checks run before the first iteration; the function never returns
/// NaN, never allocates and never throws.
///
/// @param input    the two pendulums, the step s̄_y and the guess (see the struct)
/// @param options  tolerances and the iteration budget
/// @retval the timing, the iterations used and the residuals of eqs. (4), (5).
///
/// Graf & Röfer 2011, Algorithm 1, eqs. (4), (5), (6).
SupportChangeTiming CalcSupportChangeTiming(
    const SupportChangeTimingInput& input, const SupportChangeTimingOptions& options = {}) noexcept;

}  // namespace lipmwalk::pendulum
