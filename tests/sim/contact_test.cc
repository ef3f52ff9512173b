// The foot-floor contact (mjcf.h, ModelOptions::cone): a loaded sole does not creep in yaw.
//
// MuJoCo's default pyramidal friction cone with a soft contact lets a sole carrying the robot
// turn slowly under the small yaw moments of walking (measured at 0.30 m/s forward: mean |yaw
// rate| of the loaded sole 9.6 deg/s before the elliptic cone; doc/simulator.md). The check
// walks scenarios/walk_forward_max.yaml (0.30 m/s, open loop) and measures, at every cycle in
// which one sole carries more than 80 % of the total normal force, that sole's world yaw rate.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sim/runner.h"
#include "sim/scenario.h"

namespace lipmwalk::sim {
namespace {

std::string SourceDir() {
  const char* v = std::getenv("LIPMWALK_SOURCE_DIR");
  return v != nullptr ? v : ".";
}

struct Creep {
  double mean_abs_yaw_rate_deg_s = 0.0;  ///< mean |w_z| of the loaded sole
  /// Sum over the loaded intervals of |net yaw change|, divided by their total duration: the creep
  /// that stays, without the vibration that averages out [deg/s].
  double net_yaw_rate_deg_s = 0.0;
  int samples = 0;
  int intervals = 0;
  RunResult run;
};

// Mean |yaw rate| of the loaded sole (> 80 % of the normal force) after `from_s` [deg/s].
Creep MeasureCreep(const std::string& file, double from_s) {
  Scenario s = LoadScenario(SourceDir() + "/scenarios/" + file);
  const Simulator* sim = nullptr;
  RunOptions o;
  o.write_files = false;
  o.write_timing = false;
  o.make_controller = [&sim](const Scenario& sc, const Simulator& simulator) {
    sim = &simulator;
    return MakeController(sc, simulator);
  };
  Creep c;
  double sum = 0.0, net_sum = 0.0, loaded_time = 0.0;
  std::array<bool, 2> loaded{false, false};
  std::array<double, 2> yaw_start{}, t_start{}, yaw_last{}, t_last{};
  o.on_cycle = [&](const CycleRecord& rec) {
    if (rec.t < from_s) return;
    const GroundTruth& gt = sim->ground_truth();
    const double total = gt.foot_force[0] + gt.foot_force[1];
    for (int side = 0; side < 2; ++side) {
      const int b = sim->index().foot_body[side];
      const mjtNum* R = sim->data()->xmat + 9 * b;
      const double yaw = std::atan2(R[3], R[0]);
      const bool now = total > 0.0 && gt.foot_force[side] >= 0.8 * total;
      if (now && !loaded[side]) {
        yaw_start[side] = yaw;
        t_start[side] = rec.t;
      }
      if (!now && loaded[side] && t_last[side] > t_start[side]) {
        const double d = std::remainder(yaw_last[side] - yaw_start[side], 2.0 * M_PI);
        net_sum += std::abs(d);
        loaded_time += t_last[side] - t_start[side];
        ++c.intervals;
      }
      loaded[side] = now;
      yaw_last[side] = yaw;
      t_last[side] = rec.t;
      if (!now) continue;
      mjtNum v[6];
      mj_objectVelocity(sim->model(), sim->data(), mjOBJ_BODY, b, v, 0);
      sum += std::abs(v[2]);  // world angular velocity, z
      ++c.samples;
    }
  };
  c.run = RunScenario(s, o);
  if (c.samples > 0) c.mean_abs_yaw_rate_deg_s = sum / c.samples * 180.0 / M_PI;
  if (loaded_time > 0.0) c.net_yaw_rate_deg_s = net_sum / loaded_time * 180.0 / M_PI;
  return c;
}

GTEST_TEST(ContactTest, TheLoadedSoleDoesNotCreepInYaw) {
  const Creep c = MeasureCreep("walk_forward_max.yaml", 4.0);
  ASSERT_FALSE(c.run.fell) << "fell at " << c.run.fall_time_s;
  ASSERT_GT(c.samples, 300);
  std::printf(
      "loaded sole: mean |yaw rate| %.3f deg/s over %d samples, net %.3f deg/s over %d "
      "intervals; forward %.4f m/s\n",
      c.mean_abs_yaw_rate_deg_s, c.samples, c.net_yaw_rate_deg_s, c.intervals,
      c.run.gt_mean_velocity.x);
  // an elliptic cone with impratio 10 measured 0.5 deg/s (doc/simulator.md); 1 deg/s is a tenth of
  // the pyramidal cone's creep
  EXPECT_LT(c.mean_abs_yaw_rate_deg_s, 1.0);
}

}  // namespace
}  // namespace lipmwalk::sim
