// "A simulated constant CoM offset is absorbed within a few steps" (issue 6), in the kinematic
// echo: each frame carries the previous targets plus a constant offset (both hip rolls, or the
// torso roll), so the measured CoM sits a few mm off the commanded one.
//
// What absorbs it. The paper's observer (eqs. 10-20) has no state for a constant offset: it moves
// the pendulum towards the measurement, the command follows the pendulum and the measurement
// follows the command, so the measured-minus-expected CoM stays the offset (checked below: it
// persists). The engine's bias estimate (observer.bias_time_constant, beyond the paper) learns the
// constant part; the innovation the filters actually use (WalkDebug::com_innovation) then shrinks
// to the model's own residual within a few steps, and the walk goes on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "echo_torso.h"
#include "lipmwalk/walking_engine.h"

namespace lipmwalk {
namespace {

// The echo: each frame carries the previous targets plus a constant offset, and the torso angles
// of those targets on the support sole (EchoTorsoAngles) plus the given roll.
struct OffsetEcho {
  OffsetEcho(const Params& params, double hip_roll_offset, double torso_roll)
      : engine(params), model(body::MakeBodyModel()), dt(params.cycle_time) {
    frame.joint_position = engine.StandPosture();
    torso = engine::EchoTorsoAngles(model, frame.joint_position, SupportLeg::kBoth);
    hip_roll = hip_roll_offset;
    roll = torso_roll;
  }
  const MotionOutput& Step(const WalkRequest& request, bool perturbed) {
    frame.torso_angles = {torso[0] + (perturbed ? roll : 0.0), torso[1]};
    out = engine.Update(frame, request);
    frame.joint_position = out.joint_target;
    torso = engine::EchoTorsoAngles(model, out.joint_target, out.support_leg);
    if (perturbed) {
      frame.joint_position[Index(Joint::kLHipRoll)] += hip_roll;
      frame.joint_position[Index(Joint::kRHipRoll)] += hip_roll;
    }
    frame.time += dt;
    return out;
  }
  WalkingEngine engine;
  body::BodyModel model;
  double dt;
  SensorFrame frame;
  std::array<double, 2> torso{};  // the echo's torso [roll, pitch] for the next frame
  MotionOutput out;
  double hip_roll = 0.0;
  double roll = 0.0;
};

struct Result {
  double initial_error = 0.0;  // largest |innovation y| in the first step after the offset [m]
  double final_error = 0.0;    // largest |innovation y| after `settle` steps [m]
  bool kept_walking = true;
};

// Walks at 0.2 m/s, applies the offset, and measures the lateral innovation per step.
Result WalkWithOffset(bool observer, double hip_roll_offset, double torso_roll,
                      double bias_time_constant = 0.0) {
  Params params;
  params.observer.enabled = observer;
  params.observer.bias_time_constant = bias_time_constant;
  // the bias estimate alone: the slow loop (observer.offset_time_constant, the ratios, the
  // accelerating pivot cap; slow_loop.h) off, which would absorb the offset itself
  params.observer.offset_time_constant = 0.0;
  params.observer.duration_ratio_time_constant = 0.0;
  params.observer.step_ratio_time_constant = 0.0;
  params.observer.accelerating_pivot_cap = 0.015;
  // the echo is one cycle late: with that delay the unperturbed innovation is zero (to the CoM
  // placement tolerance), so all that is left is the offset
  params.observer.delay = params.cycle_time;
  OffsetEcho echo(params, hip_roll_offset, torso_roll);
  WalkRequest walk;
  walk.mode = WalkRequest::Mode::kSpeed;
  walk.speed = {0.2, 0.0, 0.0};
  for (int k = 0; k < 100; ++k) echo.Step(WalkRequest{}, false);
  for (int k = 0; k < 250; ++k) echo.Step(walk, false);
  Result result;
  const int cycles_per_step =
      static_cast<int>(params.pendulum.single_support_duration / params.cycle_time);
  constexpr int kSettleSteps = 4;  // "a few steps"
  for (int k = 0; k < 12 * cycles_per_step; ++k) {
    const MotionOutput& out = echo.Step(walk, true);
    if (out.state != WalkState::kWalking) result.kept_walking = false;
    const double e = std::abs(out.debug.com_innovation[1]);
    if (k < cycles_per_step) result.initial_error = std::max(result.initial_error, e);
    if (k >= kSettleSteps * cycles_per_step) result.final_error = std::max(result.final_error, e);
  }
  return result;
}

// Offsetting both hip rolls by 0.02 rad puts the measured CoM ~3.6 mm off the commanded one in y.
// Absorbed: after four steps the innovation stays below a quarter of its initial size, and the
// walk goes on; without the observer it stays as it was.
GTEST_TEST(ObserverAbsorptionTest, ConstantHipRollOffsetIsAbsorbedWithinAFewSteps) {
  const Result open = WalkWithOffset(false, 0.02, 0.0);
  ASSERT_GT(open.initial_error, 0.002);                    // the offset is a few mm
  EXPECT_GT(open.final_error, 0.75 * open.initial_error);  // open loop: it persists
  const Result paper = WalkWithOffset(true, 0.02, 0.0, 0.0);
  EXPECT_TRUE(paper.kept_walking);
  EXPECT_GT(paper.final_error, 0.75 * paper.initial_error);  // the paper's observer chases it
  const Result closed = WalkWithOffset(true, 0.02, 0.0, 0.5);
  EXPECT_TRUE(closed.kept_walking);
  EXPECT_LT(closed.final_error, 0.25 * closed.initial_error) << "not absorbed";
}

// The same with a constant torso roll of 0.01 rad (the CoM ~2.6 mm off in y).
GTEST_TEST(ObserverAbsorptionTest, ConstantTorsoRollIsAbsorbedWithinAFewSteps) {
  const Result open = WalkWithOffset(false, 0.0, 0.01);
  ASSERT_GT(open.initial_error, 0.002);
  EXPECT_GT(open.final_error, 0.75 * open.initial_error);
  const Result closed = WalkWithOffset(true, 0.0, 0.01, 0.5);
  EXPECT_TRUE(closed.kept_walking);
  EXPECT_LT(closed.final_error, 0.25 * closed.initial_error) << "not absorbed";
}

}  // namespace
}  // namespace lipmwalk
