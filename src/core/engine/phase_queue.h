// The phases the engine keeps: the one in sync with the measurements and the planned ones after it.
//
// The observer runs a pendulum in sync with the measurements (paper section 3.1); the joints are
// commanded from the same pendulum sought `delay` ahead (eq. 21). So the engine needs the current
// phase, its successor, and — once the commanded time has passed the support change — the phase
// after that, whose step is the landing point of the next swing foot. Slot 0 is the in-sync
// ("observed") phase; slots 1 and 2 are planned. Each slot holds the pendulum
// (pendulum::PendulumPhase: Q-frame CoM motion) and what places the feet (PhaseFeet), plus the
// nominal duration its lateral amplitude was made for.
//
// Planning a phase (the paper's section 2 per step): the pendulum takes the translation of the
// planner's step s̄ (EffectiveStep; its rotation is in the feet), then Algorithm 1 times the
// support change and system (9) with the r_x cap solves x (pendulum::PlanStep). When the cap
// binds, the achieved step is written back into the feet.
#pragma once

#include <array>

#include "core/engine/gait_geometry.h"
#include "core/pendulum/pendulum_params.h"
#include "core/pendulum/pendulum_phase.h"
#include "core/pendulum/step_planning.h"
#include "lipmwalk/params.h"

namespace lipmwalk::engine {

/// The leg's reach as a multiple of the planner's step limits (planner.max_step_forward /
/// max_step_backward): room for balance steps beyond the planned ones; ApplyPlan and the capture
/// step bound a step x to [−ratio max_step_backward, ratio max_step_forward] [-].
inline constexpr double kStepReachRatio = 1.5;

struct PhaseSlot {
  pendulum::PendulumPhase pendulum;
  PhaseFeet feet;
  double duration = 0.25;  ///< nominal single support duration: sets (x0)_y [s]
  /// The phase's duration t_e − t_b as planned (PlanThirdPhase), before any correction; 0 where
  /// unknown (start phases) [s]. The floor of planner.min_phase_duration_ratio refers to it.
  double planned_span = 0.0;
};

struct PhaseQueue {
  std::array<PhaseSlot, 3> slot;  ///< [0] in sync with the measurements, [1], [2] planned
  int count = 0;                  ///< valid slots (0 while standing)
  /// Everything that went wrong in planning since the last reset (for the debug record).
  int planning_failures = 0;
  /// Catch steps taken in a row instead of a stop (PlanThirdPhase, ReplanSuccessor): reset by a
  /// walk step the planner asks for and by StartWalk.
  int stop_catch_steps = 0;
};

/// At most this many catch steps in a row replace a stop (see PlanThirdPhase).
inline constexpr int kMaxStopCatchSteps = 4;

/// Pendulum parameters for planning a phase of the given nominal duration:
/// (x0)_y = pivot_y / cosh(k_y duration / 2); the r_x cap is the planning cap (balance = false)
/// or the wider one used while correcting (balance = true), both around r_x = 0.
pendulum::StepPlanParams MakeStepPlanParams(const Params& params, double duration, bool balance);

/// The CoM of a phase at time t, with start and stop phases held at rest outside [t_b, t_e].
pendulum::ComState EvalCom(const pendulum::PendulumPhase& phase, double t);

/// Progress u of a phase at time t: (t − t_b) / (t_e − t_b), clamped to [0, 1].
double PhaseProgress(const pendulum::PendulumPhase& phase, double t);

/// Begins a walk from standing: slot 0 becomes a start phase whose pivot is under `pivot_leg`
/// (it pushes the CoM towards the other foot; the pivot foot swings first), with the CoM at rest
/// at p_QC_rest; slot 1 the first single support phase (on the other leg). The start phase time is
/// set to −delay so that the commanded time begins at its t_b = 0. Returns false if planning
/// failed (the queue is then empty).
bool StartWalk(const Params& params, SupportLeg pivot_leg, const Eigen::Vector2d& p_QC_rest,
               double duration, PhaseQueue* queue);

/// Plans slot 2 after slot 1 with the planner's step (the landing pose of slot 1's swing foot) and
/// nominal duration; `stop` makes slot 2 the stop phase (step 0, the CoM comes to rest). Slot 1's
/// support change time and x pendulum are (re)solved from its begin state. Returns the achieved
/// step (with the planner's rotation); queue->count becomes 3.
///
/// Beyond the paper: a stop whose phase would not leave the CoM at rest within 1 cm of the feet's
/// centre (Q's origin) becomes a *catch step*, a walk phase (swinging, step x at the capture point
/// of slot 1's pendulum at its support change, y as for the stop, no rotation); the next planning
/// tries the stop again. Up to kMaxStopCatchSteps in a row (queue->stop_catch_steps), then the
/// stop is taken as it comes. The same holds for ReplanSuccessor with a stop successor, where the
/// closed loop's estimate (a CoM running away faster than planned) makes the stop unreachable.
Pose2 PlanThirdPhase(const Params& params, const Pose2& step, double duration, bool stop,
                     PhaseQueue* queue);

/// Re-plans slot i's support change and x pendulum for its successor (slot i + 1) from the CoM
/// state (p_x, v_x) at slot i's time, rebuilding slot i + 1 at its begin, with the r_x cap of
/// `balance`. If the lateral timing has no solution, the successor's step is widened outwards
/// (a lateral step adjustment, beyond the paper) up to `max_widening`. Returns false (and changes
/// nothing) if no plan was found.
///
/// Beyond the paper (issue 11, doc/soak.md): with `balance` (a correction), a walk phase whose
/// re-timed span t_e − t_b falls below planner.min_phase_duration_ratio times its planned_span
/// keeps that floor where it can: the successor's lateral step becomes the one for which the floor
/// is the support change (pendulum::CalcStepForSupportChange), within `max_widening` of the
/// planned step; the plan is taken if it is longer than the re-timed one. The constant CoM offset
/// of an imperfect robot otherwise re-times every phase shorter (0.21 s for 0.25), and the robot
/// walks faster than its steps are planned for.
bool ReplanSuccessor(const Params& params, int i, double p_x, double v_x, bool balance,
                     double max_widening, PhaseQueue* queue);

/// Puts slot i's landing step back to `step` after a re-plan moved it (when the swing foot can no
/// longer be redirected): the difference goes into the successor's pivot (eq. (7) depends on
/// r̄ + s̄ only), so the CoM stays continuous and the successor's own planning absorbs it.
void KeepStep(int i, const Pose2& step, PhaseQueue* queue);

/// Moves the queue on by one phase at the support change (slot 0 leaves).
void ShiftQueue(PhaseQueue* queue);

}  // namespace lipmwalk::engine
