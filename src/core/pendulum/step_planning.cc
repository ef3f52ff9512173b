#include "core/pendulum/step_planning.h"

#include <cmath>

#include "core/pendulum/lipm.h"

namespace lipmwalk::pendulum {
namespace {

// +1 for the left leg (y left), −1 for the right; 0 for kBoth.
double SideOf(SupportLeg leg) {
  switch (leg) {
    case SupportLeg::kLeft:
      return 1.0;
    case SupportLeg::kRight:
      return -1.0;
    case SupportLeg::kBoth:
      return 0.0;
  }
  return 0.0;
}

Eigen::Vector2d PendulumConstants(const StepPlanParams& params) {
  return {CalcPendulumConstant(params.gravity, params.height_x),
          CalcPendulumConstant(params.gravity, params.height_y)};
}

bool PhaseValid(const PendulumPhase& p) {
  const bool finite = std::isfinite(p.t) && std::isfinite(p.t_b) && std::isfinite(p.t_e) &&
                      p.k.allFinite() && p.r.allFinite() && p.x0.allFinite() && p.xd0.allFinite() &&
                      p.s.allFinite();
  return finite && (p.k.array() > 0.0).all() && SideOf(p.support) != 0.0;
}

bool RequestValid(const PendulumPhase& current, const StepPlanRequest& request) {
  return request.s.allFinite() && SideOf(request.next_support) != 0.0 &&
         request.next_support != current.support &&
         (request.next_type == PhaseType::kWalk || request.next_type == PhaseType::kStop);
}

}  // namespace

double ApplyPhaseSpanFloor(double min_span, double t_b, const SupportChangeTimingInput& input,
                           const SupportChangeTimingOptions& options,
                           SupportChangeTiming* timing) noexcept {
  if (!(min_span > 0.0) || timing->status != SupportChangeTimingStatus::kConverged ||
      !(timing->t_e - t_b < min_span)) {
    return input.s_next;
  }
  const double t_floor = t_b + min_span;
  if (!(t_floor > 0.0)) return input.s_next;  // the floor lies before the inflection point
  // the inverse of Algorithm 1: the step whose support change is at t_floor
  const double s_floor = CalcStepForSupportChange(input, t_floor, nullptr);
  // t_e grows with |d| on the side (x0)_y points to: the floor only ever moves the foot outward
  const double outward = input.x0 > 0.0 ? 1.0 : -1.0;
  if (!std::isfinite(s_floor) || !((s_floor - input.s_next) * outward > 0.0)) return input.s_next;
  SupportChangeTimingInput floored = input;
  floored.s_next = s_floor;
  floored.t_e_guess = t_floor;
  const SupportChangeTiming retimed = CalcSupportChangeTiming(floored, options);
  if (retimed.status != SupportChangeTimingStatus::kConverged) return input.s_next;
  *timing = retimed;
  return s_floor;
}

const char* StatusName(StepPlanStatus status) noexcept {
  switch (status) {
    case StepPlanStatus::kOk:
      return "ok";
    case StepPlanStatus::kInvalidParams:
      return "invalid parameters";
    case StepPlanStatus::kInvalidPhase:
      return "invalid current phase";
    case StepPlanStatus::kInvalidRequest:
      return "invalid request";
    case StepPlanStatus::kTimingFailed:
      return "support change timing failed";
    case StepPlanStatus::kSupportChangePassed:
      return "support change passed";
    case StepPlanStatus::kSagittalFailed:
      return "sagittal pivot failed";
  }
  return "unknown";
}

StepPlan PlanStep(const StepPlanParams& params, const PendulumPhase& current, double p_QC_x,
                  double v_QC_x, const StepPlanRequest& request,
                  const SupportChangeTimingOptions& timing) noexcept {
  StepPlan plan;
  plan.current = current;
  // check the inputs
  if (FindInvalidStepPlanParam(params) != nullptr) {
    plan.status = StepPlanStatus::kInvalidParams;
    return plan;
  }
  if (!PhaseValid(current)) {
    plan.status = StepPlanStatus::kInvalidPhase;
    return plan;
  }
  if (!RequestValid(current, request) || !std::isfinite(p_QC_x) || !std::isfinite(v_QC_x)) {
    plan.status = StepPlanStatus::kInvalidRequest;
    return plan;
  }

  // the next phase's pendulums: optimal pivots, CoM over the x pivot at t̄ = 0
  const bool stop = request.next_type == PhaseType::kStop;
  PendulumPhase next;
  next.support = request.next_support;
  next.type = request.next_type;
  next.k = PendulumConstants(params);
  next.r = {0.0, SideOf(next.support) * params.pivot_y};
  next.x0 = {0.0, stop ? -next.r.y() : -SideOf(next.support) * CalcAmplitudeY(params)};

  // y: Algorithm 1 for t_e and t̄_b
  SupportChangeTimingInput timing_in = LateralTimingInput(current, next);
  timing_in.s_next = request.s.y();
  timing_in.t_e_guess = GuessSupportChangeTime(timing_in);
  plan.timing = CalcSupportChangeTiming(timing_in, timing);
  if (plan.timing.status != SupportChangeTimingStatus::kConverged) {
    plan.status = StepPlanStatus::kTimingFailed;
    return plan;
  }
  // beyond the paper: the floor on a walk phase's span (the landing foot moves outward)
  double s_y = request.s.y();
  if (!stop && current.type == PhaseType::kWalk) {
    s_y = ApplyPhaseSpanFloor(params.min_phase_span, current.t_b, timing_in, timing, &plan.timing);
  }
  if (!(plan.timing.t_e > current.t)) {
    plan.status = StepPlanStatus::kSupportChangePassed;
    return plan;
  }

  // x: system (9) with the cap (to rest before a stop)
  SagittalPivotInput x_in;
  x_in.k = current.k.x();
  x_in.k_next = next.k.x();
  x_in.t = current.t;
  x_in.p_x = p_QC_x;
  x_in.v_x = v_QC_x;
  x_in.t_e = plan.timing.t_e;
  x_in.t_b_next = plan.timing.t_b_next;
  x_in.s_next = request.s.x();
  x_in.r_next = next.r.x();
  x_in.r_min = params.r_x_min;
  x_in.r_max = params.r_x_max;
  plan.sagittal = stop ? SolveSagittalPivotToRest(x_in) : SolveSagittalPivot(x_in);
  if (plan.sagittal.status != SagittalPivotStatus::kOk) {
    plan.status = StepPlanStatus::kSagittalFailed;
    return plan;
  }

  // write the re-planned current phase and the next one
  plan.current.t_e = plan.timing.t_e;
  plan.current.r.x() = plan.sagittal.r;
  plan.current.x0.x() = plan.sagittal.x0;
  plan.current.xd0.x() = plan.sagittal.xd0;
  if (plan.current.type == PhaseType::kStop) plan.current.type = PhaseType::kWalk;
  next.xd0 = {plan.sagittal.xd0_next, 0.0};
  next.t_b = plan.timing.t_b_next;
  next.t = next.t_b;
  next.t_e = stop ? 0.0 : -next.t_b;
  // the achieved step; in y the eq. (4) residual moves the foot, so the CoM stays continuous
  next.s = {plan.sagittal.s_next, s_y - plan.timing.residual_position};
  plan.next = next;
  plan.s = next.s;
  plan.status = StepPlanStatus::kOk;
  return plan;
}

StepPlan PlanStep(const StepPlanParams& params, const PendulumPhase& current,
                  const StepPlanRequest& request,
                  const SupportChangeTimingOptions& timing) noexcept {
  const ComState com = CalcComState(current);
  return PlanStep(params, current, com.p_QC.x(), com.v_QC.x(), request, timing);
}

PendulumPhase MakeStartPhase(const StepPlanParams& params, SupportLeg support,
                             const Eigen::Vector2d& p_QC_rest) noexcept {
  PendulumPhase phase;
  phase.support = support;
  phase.type = PhaseType::kStart;
  phase.k = PendulumConstants(params);
  phase.r = {p_QC_rest.x(), SideOf(support) * params.pivot_y};
  phase.x0 = {0.0, p_QC_rest.y() - phase.r.y()};  // at rest: the inflection point
  return phase;
}

}  // namespace lipmwalk::pendulum
