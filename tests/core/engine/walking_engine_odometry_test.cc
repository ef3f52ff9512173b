// The engine's odometry outputs of issue 13 (motion_output.h): the upcoming odometry against the
// executed steps, the covariances, and the target mode with a target updated every cycle. In the
// kinematic echo (echo_loop.h) with the sensor delay set to its one-cycle lag the measured steps
// are the executed ones; its gyro stays 0, so gyro_odometry is off (the gyro's integration:
// gyro_odometry_test; in the simulator: tests/sim/odometry_sim_test.cc).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <vector>

#include "core/odometry/odometry_model.h"
#include "echo_loop.h"
#include "lipmwalk/walking_engine.h"
#include "walk_requests.h"

namespace lipmwalk {
namespace {

using testing::Speed;
using testing::Stand;
using testing::Target;

Params EchoParams() {
  Params params;
  params.observer.gyro_odometry = false;
  params.observer.delay = params.cycle_time;
  return params;
}

double Distance(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// A walk with a curve: each step's upcoming odometry, read in the middle of the step, is where the
// odometry is when the step has ended (read in the step's last cycle, moved on by the cycle
// left: the first cycle of the next step less its delta would be the same), and the prediction
// of the step after it (the planner's step for the request, not yet planned then) is where the
// odometry is when that one has ended.
GTEST_TEST(WalkingEngineOdometryTest, UpcomingOdometryIsWhereTheExecutedStepsEnd) {
  const Params params = EchoParams();
  EchoLoop loop(params);
  for (int k = 0; k < 100; ++k) loop.Step(Stand());
  struct StepRecord {
    Pose2 predicted_end, predicted_next_end, actual_end;
  };
  std::vector<StepRecord> steps;
  StepRecord current;
  bool have_mid = false;
  double last_phase = 0.0;
  Pose2 last_odometry;
  WalkState last_state = WalkState::kStanding;
  const int n = static_cast<int>(8.0 / params.cycle_time);
  for (int k = 0; k < n; ++k) {
    const MotionOutput& out = loop.Step(Speed(0.15, 0.0, 0.4));
    const bool walking = out.state == WalkState::kWalking && last_state == WalkState::kWalking;
    if (walking && out.phase < last_phase) {  // a support change: the last cycle ended the step
      if (have_mid) {
        // the step ended between the last cycle and this one: the mean of the two
        current.actual_end = {
            0.5 * (last_odometry.x + out.odometry.x), 0.5 * (last_odometry.y + out.odometry.y),
            last_odometry.theta + 0.5 * WrapAngle(out.odometry.theta - last_odometry.theta)};
        steps.push_back(current);
      }
      have_mid = false;
    }
    if (out.state == WalkState::kWalking && !have_mid && out.phase >= 0.5) {
      current.predicted_end = out.odometry_step_end;
      current.predicted_next_end = out.odometry_next_step_end;
      EXPECT_GT(out.step_end_in_s, 0.0);
      EXPECT_LT(out.step_end_in_s, 0.6 * (params.pendulum.single_support_duration + 0.1));
      have_mid = true;
    }
    last_phase = out.phase;
    last_odometry = out.odometry;
    last_state = out.state;
  }
  ASSERT_GT(steps.size(), 20u);
  // half a cycle's motion at 0.15 m/s and 0.4 rad/s (the steps' ends lie between two cycles),
  // plus the measured steps' residual (1 mm)
  const double tol_xy = 0.5 * 0.2 * params.cycle_time + 1e-3;
  const double tol_theta = 0.5 * 0.9 * params.cycle_time + 1e-3;
  for (std::size_t i = 2; i + 1 < steps.size(); ++i) {
    EXPECT_LT(Distance(steps[i].predicted_end, steps[i].actual_end), tol_xy) << "step " << i;
    EXPECT_NEAR(WrapAngle(steps[i].predicted_end.theta - steps[i].actual_end.theta), 0.0, tol_theta)
        << "step " << i;
    // the step after the next is the planner's prediction with the nominal duration (PlanAhead's
    // duration iterations change it by a few mm)
    EXPECT_LT(Distance(steps[i].predicted_next_end, steps[i + 1].actual_end), 0.006)
        << "step " << i;
    EXPECT_NEAR(WrapAngle(steps[i].predicted_next_end.theta - steps[i + 1].actual_end.theta), 0.0,
                tol_theta)
        << "step " << i;
  }
  // standing, both are the odometry
  for (int k = 0; k < 300; ++k) loop.Step(Stand());
  ASSERT_EQ(loop.out().state, WalkState::kStanding);
  EXPECT_EQ(Distance(loop.out().odometry_step_end, loop.out().odometry), 0.0);
  EXPECT_EQ(Distance(loop.out().odometry_next_step_end, loop.out().odometry), 0.0);
  EXPECT_EQ(loop.out().step_end_in_s, 0.0);
}

// Walking straight the accumulated covariance grows by each step's model (odometry_model.h): the
// along-track variance is the sum of the steps' (σ_floor + k |s_x|)² (the rotation's variance
// adds across the track, not along it), and the per-cycle delta covariances of a walk add up to
// about the same; both matrices are symmetric and positive semi-definite.
GTEST_TEST(WalkingEngineOdometryTest, CovarianceAccumulatesTheStepModel) {
  const Params params = EchoParams();
  EchoLoop loop(params);
  for (int k = 0; k < 100; ++k) loop.Step(Stand());
  Eigen::Matrix3d delta_sum = Eigen::Matrix3d::Zero();
  double along = 0.0;
  Pose2 last_step;
  double last_phase = 0.0;
  const int n = static_cast<int>(6.0 / params.cycle_time);
  for (int k = 0; k < n; ++k) {
    const MotionOutput& out = loop.Step(Speed(0.2, 0.0, 0.0));
    for (int i = 0; i < 9; ++i) delta_sum(i / 3, i % 3) += out.odometry_delta_covariance[i];
    if (out.phase < last_phase || (out.state != WalkState::kStanding && k == 0)) {
      const double s = odometry::kTranslationStdFloor +
                       odometry::kTranslationStdPerStep * std::abs(out.debug.step.x);
      along += s * s;
    }
    last_phase = out.phase;
    last_step = out.debug.step;
  }
  Eigen::Matrix3d cov;
  for (int i = 0; i < 9; ++i) cov(i / 3, i % 3) = loop.out().odometry_covariance[i];
  EXPECT_NEAR(cov(0, 0), along, 0.25 * along);
  EXPECT_GT(cov(1, 1), 0.0);
  EXPECT_GT(cov(2, 2), 0.0);
  EXPECT_NEAR(delta_sum(0, 0), cov(0, 0), 0.25 * cov(0, 0));
  EXPECT_TRUE(cov.isApprox(cov.transpose(), 1e-12));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-15);
}

// A ball tracker's output: the target (1.2, 0.4, 0.8) in the odometry frame, sent every cycle
// relative to where the robot is (its odometry) with 1 cm / 0.01 rad of noise. The walk gets
// there and stops within the tolerances; the speed changes step by step no faster than the
// acceleration limits (no jerk from re-latching the target every cycle); and the end is within
// the noise of the end with the target latched once.
GTEST_TEST(WalkingEngineOdometryTest, TargetUpdatedEveryCycleWalksThereWithoutJerks) {
  const Params params = EchoParams();
  const Pose2 goal{1.2, 0.4, 0.8};
  auto walk = [&](bool every_cycle, std::vector<Pose2>* steps) {
    EchoLoop loop(params);
    for (int k = 0; k < 100; ++k) loop.Step(Stand());
    std::mt19937 rng(7);
    std::normal_distribution<double> n01(0.0, 1.0);
    const WalkRequest once = Target(goal.x, goal.y, goal.theta);
    double last_phase = 0.0;
    for (int k = 0; k < static_cast<int>(40.0 / params.cycle_time); ++k) {
      WalkRequest r = once;
      if (every_cycle) {
        const Pose2 X_RG = Compose(Inverse(loop.out().odometry), goal);
        r = Target(X_RG.x + 0.01 * n01(rng), X_RG.y + 0.01 * n01(rng),
                   X_RG.theta + 0.01 * n01(rng));
      }
      const MotionOutput& out = loop.Step(r);
      if (out.phase < last_phase && steps != nullptr) steps->push_back(out.debug.next_step);
      last_phase = out.phase;
    }
    return loop.out();
  };
  std::vector<Pose2> steps;
  const MotionOutput tracked = walk(true, &steps);
  const MotionOutput latched = walk(false, nullptr);
  ASSERT_EQ(tracked.state, WalkState::kStanding);
  const Pose2 X_RG = Compose(Inverse(tracked.odometry), goal);
  // the tolerance's restart band (twice the tolerances) plus the tracker's noise
  EXPECT_LT(std::hypot(X_RG.x, X_RG.y), 2 * params.planner.target_tolerance_xy + 0.03);
  EXPECT_LT(std::abs(X_RG.theta), params.planner.target_tolerance_theta + 0.03);
  EXPECT_LT(Distance(tracked.odometry, latched.odometry), 0.04);
  // a foot's forward steps change by at most max_accel_forward x 2 durations from one to its next
  // (plus the r_x cap's and the durations' play: 1 cm; with a sideways step the feet's forward
  // steps alternate in length, step_planner.h)
  const double T = params.pendulum.single_support_duration;
  ASSERT_GT(steps.size(), 10u);
  for (std::size_t i = 2; i < steps.size(); ++i) {
    EXPECT_LT(std::abs(steps[i].x - steps[i - 2].x),
              params.planner.max_accel_forward * 2 * (T + 0.1) + 0.01)
        << "step " << i;
  }
}

// The target mode ends on the target, not at the edge of its tolerance: in the echo the executed
// steps are the planned ones, so the end pose is the goal up to the last step's rounding; before
// issue 13 each turning step took half (times the speed ratio) of the remaining rotation and the
// walk stopped as soon as it was within 0.05 rad.
GTEST_TEST(WalkingEngineOdometryTest, TargetModeEndsOnTheTarget) {
  const Params params = EchoParams();
  for (const Pose2& goal : {Pose2{1.0, 0.3, 0.6}, Pose2{0.5, -0.6, -1.4}, Pose2{-0.3, 0.2, 2.5}}) {
    EchoLoop loop(params);
    for (int k = 0; k < 100; ++k) loop.Step(Stand());
    const WalkRequest r = Target(goal.x, goal.y, goal.theta);
    for (int k = 0; k < static_cast<int>(40.0 / params.cycle_time); ++k) loop.Step(r);
    ASSERT_EQ(loop.out().state, WalkState::kStanding);
    const Pose2 X_RG = Compose(Inverse(loop.out().odometry), goal);
    EXPECT_LT(std::hypot(X_RG.x, X_RG.y), params.planner.target_tolerance_xy)
        << goal.x << " " << goal.y << " " << goal.theta;
    EXPECT_LT(std::abs(X_RG.theta), 0.4 * params.planner.target_tolerance_theta)
        << goal.x << " " << goal.y << " " << goal.theta;
  }
}

}  // namespace
}  // namespace lipmwalk
