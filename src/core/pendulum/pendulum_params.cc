#include "core/pendulum/pendulum_params.h"

#include <cmath>

#include "core/pendulum/lipm.h"

namespace lipmwalk::pendulum {
namespace {

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

const char* FindInvalidStepPlanParam(const StepPlanParams& p) noexcept {
  if (!Positive(p.gravity)) return "gravity must be finite and > 0";
  if (!Positive(p.height_x)) return "height_x must be finite and > 0";
  if (!Positive(p.height_y)) return "height_y must be finite and > 0";
  if (!Positive(p.pivot_y)) return "pivot_y must be finite and > 0";
  if (!Positive(p.single_support_duration)) {
    return "single_support_duration must be finite and > 0";
  }
  if (!(std::isfinite(p.r_x_min) && p.r_x_min <= 0.0)) return "r_x_min must be finite and <= 0";
  if (!(std::isfinite(p.r_x_max) && p.r_x_max >= 0.0)) return "r_x_max must be finite and >= 0";
  if (!(std::isfinite(p.min_phase_span) && p.min_phase_span >= 0.0)) {
    return "min_phase_span must be finite and >= 0";
  }
  return nullptr;
}

double CalcAmplitudeY(const StepPlanParams& params) noexcept {
  if (FindInvalidStepPlanParam(params) != nullptr) return 0.0;
  const double k_y = CalcPendulumConstant(params.gravity, params.height_y);
  // eq. (3) at t_e = T / 2 reaching the middle between the pivots
  return params.pivot_y / std::cosh(k_y * params.single_support_duration / 2.0);
}

}  // namespace lipmwalk::pendulum
