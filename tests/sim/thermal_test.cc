#include "sim/thermal.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/body/nao_data.h"
#include "sim/servo.h"
#include "sim/simulator.h"

namespace lipmwalk::sim {
namespace {

constexpr int kKnee = Index(Joint::kLKneePitch);

// The two-node model with a constant loss P and alpha = 0 is linear: x = (T_w - T_a, T_h - T_a),
// dx/dt = A x + (P / C_w, 0). From rest x(t) = x_inf + V exp(L t) V^-1 (-x_inf), with the
// eigen-decomposition of the 2x2 A. Returns T_w - T_a at t.
double AnalyticWindingRise(const ThermalParams& p, double power, double t) {
  const double a = -1.0 / (p.r_wh_k_per_w * p.c_w_j_per_k),
               b = 1.0 / (p.r_wh_k_per_w * p.c_w_j_per_k);
  const double c = 1.0 / (p.r_wh_k_per_w * p.c_h_j_per_k);
  const double d = -c - 1.0 / (p.r_ha_k_per_w * p.c_h_j_per_k);
  // steady state: T_h = P R_ha, T_w = P (R_wh + R_ha)
  const double xw_inf = power * (p.r_wh_k_per_w + p.r_ha_k_per_w), xh_inf = power * p.r_ha_k_per_w;
  const double tr = a + d, det = a * d - b * c;
  const double l1 = 0.5 * tr + std::sqrt(0.25 * tr * tr - det);
  const double l2 = 0.5 * tr - std::sqrt(0.25 * tr * tr - det);
  // eigenvectors (b, l - a)
  const double v11 = b, v21 = l1 - a, v12 = b, v22 = l2 - a;
  // coefficients k with V k = -x_inf
  const double det_v = v11 * v22 - v12 * v21;
  const double k1 = (-xw_inf * v22 + xh_inf * v12) / det_v;
  const double k2 = (-v11 * xh_inf + v21 * xw_inf) / det_v;
  return xw_inf + k1 * v11 * std::exp(l1 * t) + k2 * v12 * std::exp(l2 * t);
}

ThermalParams KneeParams(const ThermalOptions& o) {
  return ComputeThermalParams(body::NaoData(), ServoOptions{}, o)[kKnee];
}

// The time constants the options name: tau_w = R_wh C_w, tau_h = R_ha C_h, and the calibration:
// the continuous current heats the winding to its limit at the rating's ambient.
GTEST_TEST(ThermalTest, TheContinuousCurrentHeatsTheWindingToItsLimit) {
  ThermalOptions o;
  o.ambient_c = o.rating_ambient_c;
  const ThermalParams p = KneeParams(o);
  EXPECT_NEAR(p.r_wh_k_per_w * p.c_w_j_per_k, o.tau_winding_large_s, 1e-9);
  EXPECT_NEAR(p.r_ha_k_per_w * p.c_h_j_per_k, o.tau_housing_large_s, 1e-9);
  const body::MotorData& m = body::NaoData().joints[kKnee].motor;
  // i_c = tau_c / k_t, k_t = V / w0
  const double i_c = m.continuous_torque * m.no_load_speed / ServoOptions{}.motor_voltage;
  std::array<ThermalParams, kNumLolaJoints> all{};
  all[kKnee] = p;
  ThermalModel model(all, o);
  LolaJointArray i2{};
  i2[kKnee] = i_c * i_c;
  for (int k = 0; k < 20 * 600 * 100; ++k) model.Step(i2, 0.01);  // 20 housing time constants
  std::printf("knee: R_0 %.3f Ohm, R_wh %.2f, R_ha %.2f K/W; continuous %.3f A -> %.2f C\n",
              p.r0_ohm, p.r_wh_k_per_w, p.r_ha_k_per_w, i_c, model.winding_c()[kKnee]);
  EXPECT_NEAR(model.winding_c()[kKnee], o.winding_limit_c, 0.05);
  // the loss at a torque does not depend on the supply voltage: tau^2 w0 / tau_s
  EXPECT_NEAR(i_c * i_c * p.r0_ohm,
              m.continuous_torque * m.continuous_torque * m.no_load_speed / m.stall_torque, 1e-9);
}

// The step response: winding temperature against the analytic two-node solution (alpha = 0),
// over the fast (winding) and the slow (housing) time constant, and the steady state.
GTEST_TEST(ThermalTest, TheStepResponseIsTheTwoNodeSolution) {
  ThermalOptions o;
  o.copper_alpha_per_k = 0.0;
  o.ambient_c = 25.0;
  const ThermalParams p = KneeParams(o);
  std::array<ThermalParams, kNumLolaJoints> all{};
  all[kKnee] = p;
  ThermalModel model(all, o);
  const double current = 1.5;  // [A]
  const double power = current * current * p.r0_ohm;
  LolaJointArray i2{};
  i2[kKnee] = current * current;
  const double dt = 0.012;
  double t = 0.0, max_err = 0.0;
  for (double check : {5.0, 10.0, 30.0, 300.0, 600.0, 1800.0, 6000.0}) {
    while (t < check - 1e-9) {
      model.Step(i2, dt);
      t += dt;
    }
    const double rise = model.winding_c()[kKnee] - o.ambient_c;
    const double expected = AnalyticWindingRise(p, power, t);
    max_err = std::max(max_err, std::abs(rise - expected) / expected);
    EXPECT_NEAR(rise, expected, 0.005 * expected) << "t " << t;
  }
  std::printf("winding rise after %.0f s: %.2f K (steady %.2f K); max relative error %.2e\n", t,
              model.winding_c()[kKnee] - o.ambient_c, power * (p.r_wh_k_per_w + p.r_ha_k_per_w),
              max_err);
  // steady state P (R_wh + R_ha), the housing P R_ha
  EXPECT_NEAR(model.winding_c()[kKnee] - o.ambient_c, power * (p.r_wh_k_per_w + p.r_ha_k_per_w),
              0.01);
  EXPECT_NEAR(model.housing_c()[kKnee] - o.ambient_c, power * p.r_ha_k_per_w, 0.01);
}

// Copper's resistance grows with temperature: the steady state solves
// x = i^2 R_0 (1 + alpha (T_a + x - T_ref)) R_total for x.
GTEST_TEST(ThermalTest, TheHotWindingDissipatesMore) {
  ThermalOptions o;
  o.ambient_c = 30.0;
  const ThermalParams p = KneeParams(o);
  std::array<ThermalParams, kNumLolaJoints> all{};
  all[kKnee] = p;
  ThermalModel model(all, o);
  LolaJointArray i2{};
  i2[kKnee] = 1.0;
  for (int k = 0; k < 20 * 600 * 10; ++k) model.Step(i2, 0.1);
  const double r = p.r_wh_k_per_w + p.r_ha_k_per_w, g = p.r0_ohm * r;
  const double x =
      g * (1.0 + p.alpha_per_k * (o.ambient_c - p.t_ref_c)) / (1.0 - g * p.alpha_per_k);
  EXPECT_NEAR(model.winding_c()[kKnee] - o.ambient_c, x, 0.01);
}

// The documented levels: 76 / 80 / 90 C, back to regular only below 70 C.
GTEST_TEST(ThermalTest, TheStatusRisesAtTheLevelsAndFallsOnlyBelowSeventy) {
  int s = 0;
  s = NextTemperatureStatus(s, 75.9);
  EXPECT_EQ(s, 0);
  s = NextTemperatureStatus(s, 76.0);
  EXPECT_EQ(s, 1);
  s = NextTemperatureStatus(s, 80.0);
  EXPECT_EQ(s, 2);
  s = NextTemperatureStatus(s, 90.0);
  EXPECT_EQ(s, 3);
  // cooling: the status holds down to 70 C
  for (double t : {89.0, 80.0, 75.0, 70.0}) {
    s = NextTemperatureStatus(s, t);
    EXPECT_EQ(s, 3) << t;
  }
  s = NextTemperatureStatus(s, 69.9);
  EXPECT_EQ(s, 0);
  // from status 1 too
  EXPECT_EQ(NextTemperatureStatus(1, 72.0), 1);
  EXPECT_EQ(NextTemperatureStatus(1, 69.0), 0);
}

// The derating: full stiffness below 76 C, more than 30 % off from 80 C, none from 90 C and while
// the status stays 3.
GTEST_TEST(ThermalTest, TheStiffnessIsDeratedWithTheStatus) {
  EXPECT_EQ(StiffnessFactor(0, 60.0), 1.0);
  EXPECT_EQ(StiffnessFactor(1, 76.0), 1.0);
  EXPECT_LT(StiffnessFactor(1, 78.0), 1.0);
  EXPECT_NEAR(StiffnessFactor(2, 80.0), 0.7, 1e-12);
  EXPECT_LT(StiffnessFactor(2, 85.0), 0.7);
  EXPECT_EQ(StiffnessFactor(3, 90.0), 0.0);
  EXPECT_EQ(StiffnessFactor(3, 72.0), 0.0);  // still off until below 70 C
}

// In the simulator: a hot motor's board caps its current by the derated stiffness.
GTEST_TEST(ThermalTest, AnOverheatedJointHasNoTorque) {
  SimOptions o;
  o.model.fixed_base = true;
  o.thermal.initial_c = 95.0;  // every motor beyond 90 C: status 3
  Simulator sim(o);
  LolaJointArray stiffness{};
  stiffness.fill(1.0);
  JointArray q{};
  q[kKnee] = 1.0;
  sim.Reset(q, stiffness);
  EXPECT_EQ(sim.joint_temperature_status()[kKnee], 3);
  sim.Step(ToLola(q), stiffness);
  // the controller's frame reports the windings, as LoLA's Temperature (the heat relief reads it;
  // the frame may be a cycle or two old: the winding cools by less than 0.1 C per cycle here)
  EXPECT_NEAR(sim.frame().joint_temperature[kKnee], sim.joint_temperature_c()[kKnee], 0.5);
  EXPECT_EQ(sim.data()->ctrl[sim.index().actuator_id[kKnee]], 0.0);
  EXPECT_EQ(sim.joint_current_a()[kKnee], 0.0);
  // and it cools towards the 25 C ambient through the housing (12 s, winding time constant 10 s)
  for (int k = 0; k < 1000; ++k) sim.Step(ToLola(q), stiffness);
  EXPECT_LT(sim.joint_temperature_c()[kKnee], 95.0);
  EXPECT_LT(sim.thermal().housing_c()[kKnee], sim.joint_temperature_c()[kKnee]);
}

}  // namespace
}  // namespace lipmwalk::sim
