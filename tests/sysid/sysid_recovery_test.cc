// The fit's recovery, simulator to simulator (doc/sysid.md): logs recorded from a simulated robot
// with hidden non-default parameters, the fit of them, the fitted simulator's prediction of a
// held-out log. Full-length logs (16 s in the air, 68.5 s of floor excitation, 8 s of walking,
// 8 s held out): label eval.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>

#include "sim/runner.h"
#include "sim/scenario.h"
#include "sysid/sysid.h"

namespace lipmwalk::sysid {
namespace {

namespace fs = std::filesystem;

std::string SourceDir() {
  const char* s = std::getenv("LIPMWALK_SOURCE_DIR");
  return s != nullptr ? s : ".";
}

// The hidden robot.
sim::RobotVariation Hidden() {
  sim::RobotVariation h;
  h.extra_latency_s = 0.006;  // 3 physics steps
  h.joint_offset_rad[Index(Joint::kLHipRoll)] = 0.026;
  h.joint_offset_rad[Index(Joint::kLAnklePitch)] = -0.020;
  h.joint_offset_rad[Index(Joint::kRKneePitch)] = 0.012;
  h.imu_angle_bias_rad = {0.010, -0.006};
  for (int j : LegJoints()) {
    h.armature_scale[j] = 1.6;
    h.joint_friction_scale[j] = 2.0;
    h.backlash_rad[j] = 0.006;
    h.servo_strength_scale[j] = 0.8;
  }
  h.name = "hidden";
  return h;
}

// A log of scenarios/sysid/NAME.yaml on the hidden robot. The sensor noise is the default's,
// except the IMU angle bias drawn per run (angle_bias_std): over one log it cannot be told from
// the IMU's mount tilt, which is what the fit looks for (doc/sysid.md).
Log Record(const std::string& name, const sim::RobotVariation& v, const fs::path& dir) {
  sim::Scenario s = sim::LoadScenario(SourceDir() + "/scenarios/sysid/" + name + ".yaml");
  s.variation = v;
  s.noise.angle_bias_std = 0.0;
  sim::RunOptions o;
  o.write_files = false;
  o.record_path = (dir / (name + ".csv")).string();
  const sim::RunResult r = sim::RunScenario(s, o);
  EXPECT_FALSE(r.fell) << name;
  Log log;
  log.name = name;
  log.rec = record::ReadRecord(o.record_path);
  log.fixed_base = IsFixedBase(log.rec, name, "");
  return log;
}

TEST(SysidRecoveryTest, FitRecoversTheHiddenRobotAndPredictsAHeldOutWalk) {
  const fs::path dir =
      fs::temp_directory_path() / ("lipmwalk_sysid_recovery_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const sim::RobotVariation hidden = Hidden();
  const Log air = Record("air_excite", hidden, dir);
  const Log excite = Record("floor_excite", hidden, dir);
  const Log floor = Record("stand_walk", hidden, dir);
  const Log heldout = Record("heldout_walk", hidden, dir);
  fs::remove_all(dir);
  ASSERT_TRUE(air.fixed_base);
  ASSERT_FALSE(floor.fixed_base);
  ASSERT_FALSE(excite.fixed_base);

  FitOptions o;
  o.log = [](const std::string& s) { std::printf("%s\n", s.c_str()); };
  const std::clock_t cpu0 = std::clock();
  const FitResult fit = Fit({air, excite, floor}, o);
  std::printf("fit: %.1f CPU seconds, %d replays\n",
              static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC,
              fit.stages.empty() ? 0 : fit.stages.back().evaluations);
  const sim::RobotVariation& v = fit.variation;
  std::printf("%s", FitMarkdown(fit, {}, {}).c_str());

  // the delay: exact (whole physics steps; one step off shifts every response by 2 ms, several
  // times the encoder's quantisation at the excitation's joint speeds)
  EXPECT_NEAR(v.extra_latency_s, hidden.extra_latency_s, 1e-9);
  // the servo, one value for the leg joints. Tolerances: what changes the air log's joint angles
  // by about one encoder step (1.53 mrad) RMS, judged from the fit's own finite differences, and
  // what matters for the gait: strength 5 % (the torque limit and the sag), armature and friction
  // 25 % (the rise of a step; the stop short of the target), backlash 1.5 mrad (one encoder step)
  const int knee = Index(Joint::kLKneePitch);
  EXPECT_NEAR(v.servo_strength_scale[knee], 0.8, 0.05 * 0.8);
  EXPECT_NEAR(v.armature_scale[knee], 1.6, 0.25 * 1.6);
  EXPECT_NEAR(v.joint_friction_scale[knee], 2.0, 0.25 * 2.0);
  EXPECT_NEAR(v.backlash_rad[knee], 0.006, 1.5e-3);
  // Every encoder offset and the IMU tilt. Tolerances (stated before the run, doc/sysid.md
  // "Identifiability"): the floor excitation's holds determine some directions of the 13
  // parameters to 2 mrad or better (singular value of the weighted Jacobian >= 500/rad: the
  // model's floor, 1.1 mrad on the IMU, 0.25 mm on the CoP, moves them less than 2 mrad) and
  // leave the others to the prior (the legs' common length, hip pitch : knee : ankle pitch about
  // -1 : 2 : -1, which moves the CoM only up and down; the roll chains against the IMU roll).
  // Each parameter: 2 mrad plus the true robot's part in the undetermined directions, what a fit
  // that learns nothing there gets wrong, |(V_w V_w^T x_true)_i|, computed from the fit's own
  // Jacobian; and the determined part itself, V_s^T (x - x_true), within 2 mrad per direction.
  ASSERT_TRUE(fit.has_static);
  const std::vector<Parameter> params = FloorParameters();
  const Eigen::Index n = static_cast<Eigen::Index>(params.size());
  Eigen::VectorXd x_true(n), x_fit(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    x_true[i] = Value(params[static_cast<std::size_t>(i)], hidden);
    x_fit[i] = Value(params[static_cast<std::size_t>(i)], v);
  }
  const StaticFitResult& st = fit.static_fit;
  Eigen::VectorXd weak_part = Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = 0; k < st.singular_values.size(); ++k) {
    const Eigen::VectorXd u = st.singular_vectors.col(k);
    const double along = u.dot(x_fit - x_true);
    if (st.singular_values[k] >= o.static_fit.min_singular_value) {
      EXPECT_LT(std::abs(along), 0.002) << "determined direction " << k;
    } else {
      weak_part += u * u.dot(x_true);
    }
    std::printf("direction %ld: singular value %.4g /rad, error along it %.2f mrad\n",
                static_cast<long>(k), st.singular_values[k], 1e3 * along);
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const double tolerance = 0.002 + std::abs(weak_part[i]);
    std::printf("%s: true %.2f, fitted %.2f, tolerance %.2f mrad\n",
                params[static_cast<std::size_t>(i)].name.c_str(), 1e3 * x_true[i], 1e3 * x_fit[i],
                1e3 * tolerance);
    EXPECT_NEAR(x_fit[i], x_true[i], tolerance) << params[static_cast<std::size_t>(i)].name;
  }
  // the held-out walk, which the fit never saw: predicted clearly better by the fitted simulator,
  // at most half the default simulator's error in every group. As an expectation over the
  // replay's initial posture, which the record gives only to the encoder's step (PredictMean, 16
  // replays): with backlash, one replay's contacts switch a cycle earlier or later for an initial
  // difference of a fraction of a milliradian, and the true robot's own single replays scatter
  // from 0.21 to 0.40 kg in the FSRs (doc/sysid.md, run 5); the target is unchanged
  constexpr int kReplays = 16;
  const Residual nominal = PredictMean(heldout, sim::RobotVariation{}, o, kReplays);
  const Residual fitted = PredictMean(heldout, v, o, kReplays);
  const Residual own = PredictMean(heldout, hidden, o, kReplays);
  const Residual nominal1 = Predict(heldout, sim::RobotVariation{}, o);
  const Residual fitted1 = Predict(heldout, v, o);
  const auto line = [](const char* what, const Residual& n, const Residual& f) {
    std::printf(
        "held-out walk, %s: legs %.3f -> %.3f mrad (%.2fx), torso angles %.3f -> %.3f mrad "
        "(%.2fx), FSRs %.3f -> %.3f kg (%.2fx)\n",
        what, 1e3 * n.legs_rad, 1e3 * f.legs_rad, f.legs_rad / n.legs_rad, 1e3 * n.torso_angles_rad,
        1e3 * f.torso_angles_rad, f.torso_angles_rad / n.torso_angles_rad, n.fsr_kg, f.fsr_kg,
        f.fsr_kg / n.fsr_kg);
  };
  line("one replay", nominal1, fitted1);
  line("mean of 16 replays", nominal, fitted);
  line("the hidden robot's own, mean of 16", nominal, own);
  EXPECT_LT(fitted.legs_rad, 0.5 * nominal.legs_rad);
  EXPECT_LT(fitted.torso_angles_rad, 0.5 * nominal.torso_angles_rad);
  EXPECT_LT(fitted.fsr_kg, 0.5 * nominal.fsr_kg);
}

}  // namespace
}  // namespace lipmwalk::sysid
