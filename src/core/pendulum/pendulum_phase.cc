#include "core/pendulum/pendulum_phase.h"

#include <cmath>

#include "core/pendulum/lipm.h"

namespace lipmwalk::pendulum {

const char* PhaseTypeName(PhaseType type) noexcept {
  switch (type) {
    case PhaseType::kStart:
      return "start";
    case PhaseType::kWalk:
      return "walk";
    case PhaseType::kStop:
      return "stop";
  }
  return "unknown";
}

SupportChangeTimingInput LateralTimingInput(const PendulumPhase& current,
                                            const PendulumPhase& next) noexcept {
  SupportChangeTimingInput in;
  in.k = current.k.y();
  in.x0 = current.x0.y();
  in.r = current.r.y();
  in.k_next = next.k.y();
  in.x0_next = next.x0.y();
  in.r_next = next.r.y();
  return in;
}

ComState CalcComState(const PendulumPhase& phase, double t) noexcept {
  ComState com;
  for (int axis = 0; axis < 2; ++axis) {
    const LipmState x = CalcLipmState(phase.k[axis], phase.x0[axis], phase.xd0[axis], t);
    com.p_QC[axis] = phase.r[axis] + x.x;  // eq. (10): x_e = r + x(t)
    com.v_QC[axis] = x.xd;
  }
  return com;
}

ComState CalcComState(const PendulumPhase& phase) noexcept { return CalcComState(phase, phase.t); }

bool Seek(double dt, const PendulumPhase& next, PendulumPhase* current) noexcept {
  if (!(dt >= 0.0 && std::isfinite(dt))) return false;
  const double t = current->t + dt;
  if (current->type == PhaseType::kStop) {
    // the CoM rests at t_e
    current->t = std::fmin(t, current->t_e);
    return false;
  }
  if (t < current->t_e) {
    current->t = t;
    return false;
  }
  // support change: continue on the next pendulum with the time left over
  const double overshoot = t - current->t_e;
  *current = next;
  current->t = next.t_b + overshoot;
  return true;
}

ComState PredictCom(const PendulumPhase& current, const PendulumPhase& next,
                    double lookahead) noexcept {
  const double t = current.t + lookahead;
  if (current.type == PhaseType::kStop) return CalcComState(current, std::fmin(t, current.t_e));
  if (t < current.t_e) return CalcComState(current, t);  // eq. (21), first case
  // eq. (21), second case: the next pendulum, converted from Q̄ into Q by adding s̄
  ComState com = CalcComState(next, next.t_b + t - current.t_e);
  com.p_QC += next.s;
  return com;
}

}  // namespace lipmwalk::pendulum
