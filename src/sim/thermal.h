// Motor heat: a two-node thermal model per joint motor (winding and housing) and the Nao motor
// board's temperature limits. Values, sources and ranges: data/nao/actuators.md section 4,
// doc/simulator.md "Motor heat".
//
// Nodes (temperatures in degrees C, SI otherwise):
//
//   C_w dT_w/dt = P - (T_w - T_h) / R_wh                       winding
//   C_h dT_h/dt = (T_w - T_h) / R_wh - (T_h - T_a) / R_ha      housing (motor, gear, shell)
//   P = i^2 R_0 (1 + alpha (T_w - T_ref))                      copper loss, i the winding current
//
// No datasheet gives the Nao motors' resistance, torque constant or thermal constants. They follow
// from the published no-load speed w0, stall torque tau_s and continuous torque tau_c (joint side,
// ideal gear) and four *estimated* numbers:
//   - the supply voltage V (ServoOptions::motor_voltage): k_t = V / w0, i_s = tau_s / k_t,
//     R_0 = V / i_s. The copper loss at a torque, (tau / k_t)^2 R_0 = tau^2 w0 / tau_s, does not
//     depend on V, so the temperatures do not either; only the current in A does;
//   - the winding limit T_max: the continuous torque is the one whose steady-state winding
//     temperature, at the rating's ambient T_ref, is T_max. That fixes the total thermal
//     resistance R_wh + R_ha = (T_max - T_ref) / (i_c^2 R_0 (1 + alpha (T_max - T_ref)));
//   - the winding's share of it (R_wh / (R_wh + R_ha)) and the two time constants tau_w = R_wh C_w,
//     tau_h = R_ha C_h (typical of coreless motors of the part's diameter).
// alpha = 0.00393 /K is copper's temperature coefficient of resistance (a material constant).
//
// The board's limits (Aldebaran's documented temperature status; the thresholds are HULKs'
// observations, see data/nao/actuators.md): status 0 regular; 1 from 76 C (stiffness starts being
// reduced); 2 from 80 C (stiffness reduced by more than 30 %); 3 from 90 C (stiffness 0). The
// status falls back to 0 only below 70 C (HULKs' observation). Within the levels the derating curve
// is not published; the model's (StiffnessFactor): 1 below 76 C, linear to 0.7 at 80 C, linear to 0
// at 90 C, and 0 while the status is 3 (the joint stays off until it cools below 70 C).
#pragma once

#include <array>
#include <limits>

#include "core/body/nao_data.h"
#include "lipmwalk/joints.h"
#include "sim/servo.h"

namespace lipmwalk::sim {

/// Thermal choices (*estimated*; ranges in data/nao/actuators.md).
struct ThermalOptions {
  double ambient_c = 25.0;  ///< air around the motors [C]: an indoor hall
  /// Start temperature of both nodes [C]; NaN: the ambient (a robot that was switched off).
  double initial_c = std::numeric_limits<double>::quiet_NaN();
  double winding_limit_c = 100.0;  ///< T_max: the winding's limit of the continuous rating [C]
  double rating_ambient_c = 25.0;  ///< T_ref: ambient of the datasheet ratings, R_0's reference [C]
  double winding_share = 0.2;      ///< R_wh / (R_wh + R_ha) [-]
  double tau_winding_large_s = 10.0;    ///< R_wh C_w, 22 mm motors (legs) [s]
  double tau_housing_large_s = 600.0;   ///< R_ha C_h, 22 mm motors [s]
  double tau_winding_small_s = 6.0;     ///< 16-17 mm motors (arms, head) [s]
  double tau_housing_small_s = 400.0;   ///< [s]
  double copper_alpha_per_k = 0.00393;  ///< copper's temperature coefficient [1/K]
};

/// The thermal model of one motor.
struct ThermalParams {
  double r0_ohm = 0.0;        ///< winding resistance at rating_ambient_c [Ohm]
  double r_wh_k_per_w = 0.0;  ///< winding to housing [K/W]
  double r_ha_k_per_w = 0.0;  ///< housing to ambient [K/W]
  double c_w_j_per_k = 0.0;   ///< winding heat capacity [J/K]
  double c_h_j_per_k = 0.0;   ///< housing heat capacity [J/K]
  double alpha_per_k = 0.0;   ///< [1/K]
  double t_ref_c = 25.0;      ///< R_0's reference temperature [C]
};

/// The thermal model of every LoLA joint's motor (all zero for a joint without motor data).
std::array<ThermalParams, kNumLolaJoints> ComputeThermalParams(const body::RobotData& data,
                                                               const ServoOptions& servo,
                                                               const ThermalOptions& options);

/// The temperature status after reading winding temperature t_c, from the previous status.
int NextTemperatureStatus(int status, double t_c);

/// The factor on the commanded stiffness (the current limit) at status and temperature t_c [-].
double StiffnessFactor(int status, double t_c);

/// The motors of a robot: temperatures, status and the copper loss's integration.
class ThermalModel {
 public:
  ThermalModel(const std::array<ThermalParams, kNumLolaJoints>& params,
               const ThermalOptions& options);
  /// Both nodes of every motor at options.initial_c (or the ambient); status 0.
  void Reset();
  /// Advances by dt with the mean squared winding current of each motor over dt [A^2], then
  /// updates the status.
  void Step(const LolaJointArray& current_sq_mean_a2, double dt);
  const LolaJointArray& winding_c() const { return winding_c_; }
  const LolaJointArray& housing_c() const { return housing_c_; }
  const std::array<int, kNumLolaJoints>& status() const { return status_; }
  /// StiffnessFactor of each joint now.
  double stiffness_factor(int joint) const { return factor_[joint]; }
  const std::array<ThermalParams, kNumLolaJoints>& params() const { return params_; }

 private:
  std::array<ThermalParams, kNumLolaJoints> params_;
  ThermalOptions options_;
  LolaJointArray winding_c_{}, housing_c_{}, factor_{};
  std::array<int, kNumLolaJoints> status_{};
};

}  // namespace lipmwalk::sim
