#include "core/engine/phase_queue.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace lipmwalk::engine {
namespace {

using pendulum::PendulumPhase;
using pendulum::PhaseType;
using pendulum::StepPlan;
using pendulum::StepPlanRequest;
using pendulum::StepPlanStatus;

// In start and stop phases both feet are on the ground, so the x pivot may lie anywhere under
// them; this is the range used there (the soles span about -0.065..+0.085 m in Q) [m].
constexpr double kDoubleSupportPivotMin = -0.05;
constexpr double kDoubleSupportPivotMax = 0.07;

// A stop phase counts as bringing the CoM to rest over the feet when it ends within this distance
// of Q's origin [m] (the soles reach 6.5 cm behind it, above; the stand recentres it at 2 cm/s,
// within half a second) and slower than kStopRestSpeed [m/s] (where the stop pivot's range cannot
// brake the CoM, the stop phase ends with it moving, which the stand never does: doc/soak.md, a
// fall 0.7 s after standing).
constexpr double kStopRestTolerance = 0.01;
constexpr double kStopRestSpeed = 1e-6;

// A stop phase whose CoM still moves at its begin: the pivot (anywhere under both feet) and the
// amplitude that bring it to rest at t_e = 0 (state rows of system (9) with ẋ(0) = 0).
void BringStopPhaseToRest(PendulumPhase* stop) {
  const pendulum::ComState begin = pendulum::CalcComState(*stop, stop->t_b);
  const double k = stop->k.x();
  const double sh = std::sinh(k * stop->t_b);
  if (std::abs(sh) < 1e-9) return;  // a stop phase of no duration cannot brake
  const double x0 = begin.v_QC.x() / (k * sh);
  const double r = begin.p_QC.x() - x0 * std::cosh(k * stop->t_b);
  stop->r.x() = std::clamp(r, kDoubleSupportPivotMin, kDoubleSupportPivotMax);
  // with the pivot clamped the state rows alone fix the pendulum
  const double c = std::cosh(k * stop->t_b);
  const double dx = begin.p_QC.x() - stop->r.x();
  stop->x0.x() = dx * c - begin.v_QC.x() * sh / k;
  stop->xd0.x() = -dx * k * sh + begin.v_QC.x() * c;
}

// The stop phase a successful stop plan leads into: the feet end side by side, so the step is 0
// and the stop pivot lies under the CoM instead (eq. (7) holds unchanged: only r̄ + s̄ enters it);
// where the cap left the CoM moving at the support change, the stop pivot brakes it.
PendulumPhase StopPhaseOf(const StepPlan& plan) {
  PendulumPhase next = plan.next;
  next.r.x() += next.s.x();
  next.s.x() = 0.0;
  if (plan.sagittal.capped) BringStopPhaseToRest(&next);
  return next;
}

// Whether a stop phase leaves the CoM at rest over the feet: within kStopRestTolerance of Q's
// origin (the feet's centre, where the stand holds the CoM) and not moving.
bool StopRestsOverFeet(const PendulumPhase& stop) {
  const pendulum::ComState end = pendulum::CalcComState(stop, stop.t_e);
  return std::abs(end.p_QC.x()) <= kStopRestTolerance && std::abs(end.v_QC.x()) <= kStopRestSpeed;
}

// Writes a successful plan of slot i's successor into the queue.
void ApplyPlan(const Params& params, int i, const StepPlan& plan, double theta, PhaseQueue* q) {
  q->slot[i].pendulum = plan.current;
  PendulumPhase next = plan.next.type == PhaseType::kStop ? StopPhaseOf(plan) : plan.next;
  // the leg's reach bounds the step (kStepReachRatio); what lies beyond moves the next pivot
  // instead, so the CoM stays continuous (eq. (7): r̄ + s̄)
  const double reach_min = -kStepReachRatio * params.planner.max_step_backward;
  const double reach_max = kStepReachRatio * params.planner.max_step_forward;
  const double clamped = std::clamp(next.s.x(), reach_min, reach_max);
  next.r.x() += next.s.x() - clamped;
  next.s.x() = clamped;
  q->slot[i + 1].pendulum = next;
  const Pose2 step = StepFromEffective(next.s, theta);
  q->slot[i].feet.next_step = step;
  q->slot[i + 1].feet.step = step;
}

StepPlan PlanWithWidening(const pendulum::StepPlanParams& pp, const PendulumPhase& current,
                          double p_x, double v_x, StepPlanRequest request, double max_widening) {
  StepPlan plan = pendulum::PlanStep(pp, current, p_x, v_x, request);
  // beyond the paper: when the lateral timing has no solution (the CoM swings wider than the
  // requested foot distance), place the landing foot further out, 1 cm at a time
  const double outward = SideSign(request.next_support);
  for (double w = 0.01; plan.status == StepPlanStatus::kTimingFailed && w <= max_widening + 1e-9;
       w += 0.01) {
    StepPlanRequest wider = request;
    wider.s.y() += outward * w;
    plan = pendulum::PlanStep(pp, current, p_x, v_x, wider);
  }
  return plan;
}

// Beyond the paper: a stop whose phase would not leave the CoM at rest over the feet (it still
// moves at the support change, faster than the stop phase's pivot range can brake, or it comes to
// rest off the feet's centre) becomes a catch step instead: a walk phase whose step puts the next
// pivot at the capture point x(t_e) + ẋ(t_e) / k_x of the stop plan's current pendulum (where a
// pivot brings the CoM to rest over itself), and the next planning tries the stop again. At most
// kMaxStopCatchSteps in a row, so that a CoM the model never brings to rest cannot keep the robot
// stepping: then the stop stands where it is. Returns true if *plan was replaced.
bool CatchInsteadOfStop(const pendulum::StepPlanParams& pp, const PendulumPhase& current,
                        double p_x, double v_x, const StepPlanRequest& request, double max_widening,
                        PhaseQueue* queue, StepPlan* plan) {
  if (request.next_type != PhaseType::kStop || plan->status != StepPlanStatus::kOk) return false;
  if (queue->stop_catch_steps >= kMaxStopCatchSteps || StopRestsOverFeet(StopPhaseOf(*plan))) {
    return false;
  }
  const pendulum::ComState end = pendulum::CalcComState(plan->current, plan->current.t_e);
  StepPlanRequest catch_step = request;
  catch_step.next_type = PhaseType::kWalk;
  catch_step.s.x() = end.p_QC.x() + end.v_QC.x() / plan->current.k.x();
  const StepPlan caught = PlanWithWidening(pp, current, p_x, v_x, catch_step, max_widening);
  if (caught.status != StepPlanStatus::kOk) return false;
  *plan = caught;
  ++queue->stop_catch_steps;
  return true;
}

// The floor on a corrected phase's span (ReplanSuccessor): where the re-timed span of the walk
// phase `slot` is below ratio times its planned span, the successor's lateral step for a support
// change at the floor (the inverse of Algorithm 1), within max_widening of the requested step;
// *plan is replaced if that plan is longer.
void KeepDurationFloor(const pendulum::StepPlanParams& pp, const PhaseSlot& slot, double p_x,
                       double v_x, const StepPlanRequest& request, double ratio,
                       double max_widening, StepPlan* plan) {
  if (!(ratio > 0.0) || !(slot.planned_span > 0.0) || max_widening <= 0.0) return;
  if (request.next_type != PhaseType::kWalk || plan->current.type != PhaseType::kWalk) return;
  const PendulumPhase& cur = plan->current;
  const double span = cur.t_e - cur.t_b;
  const double floor = ratio * slot.planned_span;
  if (!(span < floor)) return;
  const double t_e = cur.t_b + floor;
  if (!(t_e > cur.t)) return;
  const pendulum::SupportChangeTimingInput in = pendulum::LateralTimingInput(cur, plan->next);
  const double s_y = pendulum::CalcStepForSupportChange(in, t_e, nullptr);
  if (!std::isfinite(s_y) || s_y == 0.0) return;
  StepPlanRequest longer = request;
  longer.s.y() = std::clamp(s_y, request.s.y() - max_widening, request.s.y() + max_widening);
  const StepPlan p = pendulum::PlanStep(pp, slot.pendulum, p_x, v_x, longer);
  if (p.status == StepPlanStatus::kOk && p.current.t_e - p.current.t_b > span) *plan = p;
}

}  // namespace

pendulum::StepPlanParams MakeStepPlanParams(const Params& params, double duration, bool balance) {
  pendulum::StepPlanParams pp;
  pp.gravity = params.pendulum.gravity;
  pp.height_x = params.pendulum.height_x;
  pp.height_y = params.pendulum.height_y;
  pp.pivot_y = params.pendulum.pivot_y;
  pp.min_phase_span = params.pendulum.min_phase_span;
  pp.single_support_duration = duration;
  pp.r_x_min = balance ? params.pendulum.balance_pivot_x_min : params.pendulum.pivot_x_min;
  pp.r_x_max = balance ? params.pendulum.balance_pivot_x_max : params.pendulum.pivot_x_max;
  return pp;
}

pendulum::ComState EvalCom(const PendulumPhase& phase, double t) {
  if (phase.type == PhaseType::kStart) t = std::max(t, phase.t_b);
  if (phase.type == PhaseType::kStop) t = std::min(t, phase.t_e);
  return pendulum::CalcComState(phase, t);
}

double PhaseProgress(const PendulumPhase& phase, double t) {
  const double span = phase.t_e - phase.t_b;
  if (!(span > 1e-9)) return t >= phase.t_e ? 1.0 : 0.0;
  return std::clamp((t - phase.t_b) / span, 0.0, 1.0);
}

bool StartWalk(const Params& params, SupportLeg pivot_leg, const Eigen::Vector2d& p_QC_rest,
               double duration, PhaseQueue* queue) {
  pendulum::StepPlanParams pp = MakeStepPlanParams(params, duration, false);
  const PendulumPhase start = pendulum::MakeStartPhase(pp, pivot_leg, p_QC_rest);
  // both feet are down in the start phase: nothing moves in x, the step into phase 1 is 0
  pp.r_x_min = kDoubleSupportPivotMin;
  pp.r_x_max = kDoubleSupportPivotMax;
  StepPlanRequest request;
  request.next_support = OtherLeg(pivot_leg);
  const StepPlan plan = pendulum::PlanStep(pp, start, request);
  if (plan.status != StepPlanStatus::kOk) {
    queue->count = 0;
    ++queue->planning_failures;
    return false;
  }
  PhaseSlot& s0 = queue->slot[0];
  s0.pendulum = plan.current;
  s0.pendulum.t = -params.observer.delay;  // so that the commanded time starts at t_b = 0
  s0.feet = PhaseFeet{pivot_leg, false,   Pose2{},      Pose2{},          0.0,
                      0.0,       Pose2{}, TurnWindow{}, SwingCorrection{}};
  s0.duration = duration;
  s0.planned_span = 0.0;
  PhaseSlot& s1 = queue->slot[1];
  s1.pendulum = plan.next;
  s1.feet = PhaseFeet{OtherLeg(pivot_leg), true, Pose2{}, Pose2{}, 0.0, 0.0, Pose2{}, TurnWindow{},
                      SwingCorrection{}};
  s1.duration = duration;
  s1.planned_span = 0.0;
  queue->count = 2;
  queue->stop_catch_steps = 0;
  return true;
}

Pose2 PlanThirdPhase(const Params& params, const Pose2& step, double duration, bool stop,
                     PhaseQueue* queue) {
  PhaseSlot& s1 = queue->slot[1];
  const SupportLeg support2 = OtherLeg(s1.pendulum.support);
  StepPlanRequest request;
  request.s = EffectiveStep(step);
  request.next_support = support2;
  request.next_type = stop ? PhaseType::kStop : PhaseType::kWalk;
  const pendulum::StepPlanParams pp = MakeStepPlanParams(params, duration, false);
  const pendulum::ComState com = pendulum::CalcComState(s1.pendulum);
  StepPlan plan = PlanWithWidening(pp, s1.pendulum, com.p_QC.x(), com.v_QC.x(), request, 0.04);
  if (!stop) queue->stop_catch_steps = 0;
  const bool caught =
      CatchInsteadOfStop(pp, s1.pendulum, com.p_QC.x(), com.v_QC.x(), request, 0.04, queue, &plan);
  if (caught) stop = false;
  if (plan.status != StepPlanStatus::kOk && !stop) {
    // fall back to a step in place
    ++queue->planning_failures;
    request.s = EffectiveStep(Pose2{});
    plan = PlanWithWidening(pp, s1.pendulum, com.p_QC.x(), com.v_QC.x(), request, 0.04);
  }
  PhaseSlot& s2 = queue->slot[2];
  s2.feet =
      PhaseFeet{support2, !stop, step, Pose2{}, 0.0, 0.0, Pose2{}, TurnWindow{}, SwingCorrection{}};
  s2.duration = duration;
  s2.planned_span = 0.0;
  queue->count = 3;
  if (plan.status != StepPlanStatus::kOk) {
    // keep a consistent (if unplanned) successor: the mirrored phase
    ++queue->planning_failures;
    s2.pendulum = s1.pendulum;
    s2.pendulum.support = support2;
    s2.pendulum.r.y() = -s1.pendulum.r.y();
    s2.pendulum.x0.y() = -s1.pendulum.x0.y();
    s2.pendulum.t = s2.pendulum.t_b = -s1.pendulum.t_e;
    s2.pendulum.s = Eigen::Vector2d::Zero();
    s1.feet.next_step = s2.feet.step = Pose2{};
    return Pose2{};
  }
  ApplyPlan(params, 1, plan, stop ? 0.0 : step.theta, queue);
  queue->slot[1].planned_span = queue->slot[1].pendulum.t_e - queue->slot[1].pendulum.t_b;
  return queue->slot[1].feet.next_step;
}

bool ReplanSuccessor(const Params& params, int i, double p_x, double v_x, bool balance,
                     double max_widening, PhaseQueue* queue) {
  if (i + 1 >= queue->count) return false;
  const PhaseSlot& next = queue->slot[i + 1];
  StepPlanRequest request;
  request.s = next.pendulum.s;
  request.next_support = next.pendulum.support;
  request.next_type = next.pendulum.type == PhaseType::kStop ? PhaseType::kStop : PhaseType::kWalk;
  const pendulum::StepPlanParams pp = MakeStepPlanParams(params, next.duration, balance);
  StepPlan plan = PlanWithWidening(pp, queue->slot[i].pendulum, p_x, v_x, request, max_widening);
  if (CatchInsteadOfStop(pp, queue->slot[i].pendulum, p_x, v_x, request, max_widening, queue,
                         &plan)) {
    queue->slot[i + 1].feet.swing = true;  // the stop's feet become a walk phase's
  }
  if (plan.status != StepPlanStatus::kOk) return false;
  if (balance) {
    KeepDurationFloor(pp, queue->slot[i], p_x, v_x, request,
                      params.planner.min_phase_duration_ratio, max_widening, &plan);
  }
  ApplyPlan(params, i, plan, queue->slot[i].feet.next_step.theta, queue);
  if (i + 2 < queue->count) {
    // the successor was rebuilt at its begin: plan its own support change again
    const pendulum::ComState com = pendulum::CalcComState(queue->slot[i + 1].pendulum);
    ReplanSuccessor(params, i + 1, com.p_QC.x(), com.v_QC.x(), false, 0.04, queue);
  }
  return true;
}

void KeepStep(int i, const Pose2& step, PhaseQueue* queue) {
  if (i + 1 >= queue->count) return;
  PendulumPhase& next = queue->slot[i + 1].pendulum;
  const Eigen::Vector2d s = EffectiveStep(step);
  next.r += next.s - s;
  next.s = s;
  queue->slot[i].feet.next_step = step;
  queue->slot[i + 1].feet.step = step;
}

void ShiftQueue(PhaseQueue* queue) {
  if (queue->count <= 0) return;
  for (int i = 0; i + 1 < queue->count; ++i) queue->slot[i] = queue->slot[i + 1];
  --queue->count;
}

}  // namespace lipmwalk::engine
