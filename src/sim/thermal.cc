#include "sim/thermal.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace lipmwalk::sim {
namespace {

// The documented temperature levels [C] (thermal.h)
constexpr double kStatus1 = 76.0;
constexpr double kStatus2 = 80.0;
constexpr double kStatus3 = 90.0;
constexpr double kRegular = 70.0;
constexpr double kFactorAtStatus2 = 0.7;  // "reduced by more than 30 %" from status 2 on

bool IsLargeMotor(const char* model) {
  return model != nullptr && std::strncmp(model, "22NT", 4) == 0;
}

}  // namespace

std::array<ThermalParams, kNumLolaJoints> ComputeThermalParams(const body::RobotData& data,
                                                               const ServoOptions& servo,
                                                               const ThermalOptions& o) {
  std::array<ThermalParams, kNumLolaJoints> params{};
  for (int j = 0; j < kNumLolaJoints; ++j) {
    const body::MotorData& m = data.joints[j].motor;
    ThermalParams& p = params[j];
    p.alpha_per_k = o.copper_alpha_per_k;
    p.t_ref_c = o.rating_ambient_c;
    if (!(m.stall_torque > 0.0) || !(m.no_load_speed > 0.0) || !(m.continuous_torque > 0.0)) {
      continue;
    }
    // joint-side torque constant of the ideal gear, k_t = V / w0; stall current and resistance
    const double k_t = servo.motor_voltage / m.no_load_speed;
    const double i_stall = m.stall_torque / k_t;
    p.r0_ohm = servo.motor_voltage / i_stall;
    // the continuous current heats the winding to its limit at the rating's ambient
    const double i_cont = m.continuous_torque / k_t;
    const double rise = o.winding_limit_c - o.rating_ambient_c;
    const double p_cont = i_cont * i_cont * p.r0_ohm * (1.0 + o.copper_alpha_per_k * rise);
    const double r_total = rise / p_cont;
    p.r_wh_k_per_w = o.winding_share * r_total;
    p.r_ha_k_per_w = (1.0 - o.winding_share) * r_total;
    const bool large = IsLargeMotor(m.model);
    p.c_w_j_per_k = (large ? o.tau_winding_large_s : o.tau_winding_small_s) / p.r_wh_k_per_w;
    p.c_h_j_per_k = (large ? o.tau_housing_large_s : o.tau_housing_small_s) / p.r_ha_k_per_w;
  }
  return params;
}

int NextTemperatureStatus(int status, double t_c) {
  int level = 0;
  if (t_c >= kStatus3) {
    level = 3;
  } else if (t_c >= kStatus2) {
    level = 2;
  } else if (t_c >= kStatus1) {
    level = 1;
  }
  // rises at once; falls back to regular only below 70 C
  if (level >= status) return level;
  return t_c < kRegular ? 0 : status;
}

double StiffnessFactor(int status, double t_c) {
  if (status >= 3) return 0.0;
  if (t_c <= kStatus1) return 1.0;
  if (t_c <= kStatus2) {
    return 1.0 - (1.0 - kFactorAtStatus2) * (t_c - kStatus1) / (kStatus2 - kStatus1);
  }
  if (t_c < kStatus3) return kFactorAtStatus2 * (kStatus3 - t_c) / (kStatus3 - kStatus2);
  return 0.0;
}

ThermalModel::ThermalModel(const std::array<ThermalParams, kNumLolaJoints>& params,
                           const ThermalOptions& options)
    : params_(params), options_(options) {
  Reset();
}

void ThermalModel::Reset() {
  const double t0 = std::isnan(options_.initial_c) ? options_.ambient_c : options_.initial_c;
  winding_c_.fill(t0);
  housing_c_.fill(t0);
  for (int j = 0; j < kNumLolaJoints; ++j) {
    status_[j] = NextTemperatureStatus(0, t0);
    factor_[j] = StiffnessFactor(status_[j], t0);
  }
}

void ThermalModel::Step(const LolaJointArray& current_sq_mean_a2, double dt) {
  for (int j = 0; j < kNumLolaJoints; ++j) {
    const ThermalParams& p = params_[j];
    if (p.c_w_j_per_k > 0.0 && p.c_h_j_per_k > 0.0) {
      // explicit Euler in sub-steps of at most 1/20 of the winding's time constant
      const double tau_w = p.r_wh_k_per_w * p.c_w_j_per_k;
      const int n = std::max(1, static_cast<int>(std::ceil(dt / (0.05 * tau_w))));
      const double h = dt / n;
      double tw = winding_c_[j], th = housing_c_[j];
      for (int k = 0; k < n; ++k) {
        const double power =
            current_sq_mean_a2[j] * p.r0_ohm * (1.0 + p.alpha_per_k * (tw - p.t_ref_c));
        const double q_wh = (tw - th) / p.r_wh_k_per_w;
        const double q_ha = (th - options_.ambient_c) / p.r_ha_k_per_w;
        tw += h * (power - q_wh) / p.c_w_j_per_k;
        th += h * (q_wh - q_ha) / p.c_h_j_per_k;
      }
      winding_c_[j] = tw;
      housing_c_[j] = th;
    }
    status_[j] = NextTemperatureStatus(status_[j], winding_c_[j]);
    factor_[j] = StiffnessFactor(status_[j], winding_c_[j]);
  }
}

}  // namespace lipmwalk::sim
