// Joint target speeds over the whole range of walk requests, in the kinematic echo (each frame
// carries the previous cycle's targets): no target ever moves faster than its motor's no-load
// speed. The engine guarantees it with a final rate limit (walking_engine.cc); without it, walking
// sideways with the observer correcting stretched the trailing knee by 2.9-3.4 times that speed in
// one cycle, and the planner's fastest forward swing exceeded it by 1.1-1.4 times.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/body/nao_data.h"
#include "lipmwalk/walking_engine.h"

namespace lipmwalk {
namespace {

struct Worst {
  double ratio = 0.0;  // largest |Δq| per cycle over the no-load speed × cycle
  std::string where;
};

// Stand, walk with `speed` for 7.2 s, stand again; the worst joint speed ratio over it all.
Worst WalkAndStop(bool observer, const Pose2& speed) {
  Params params;
  params.observer.enabled = observer;
  WalkingEngine engine(params);
  SensorFrame frame;
  frame.joint_position = engine.StandPosture();
  LolaJointArray previous = frame.joint_position;
  WalkRequest request;
  Worst worst;
  for (int k = 0; k < 1000; ++k) {
    request.mode = k >= 100 && k < 700 ? WalkRequest::Mode::kSpeed : WalkRequest::Mode::kStand;
    request.speed = speed;
    const MotionOutput out = engine.Update(frame, request);
    for (int j = 0; j < kNumLolaJoints; ++j) {
      const body::JointData& jd = body::NaoData().joints[j];
      // the no-load speed: no servo follows a target that moves faster (nao_data.h)
      const double ratio = std::abs(out.joint_target[j] - previous[j]) /
                           (jd.motor.no_load_speed * params.cycle_time);
      if (ratio > worst.ratio) {
        worst.ratio = ratio;
        worst.where = std::string(jd.name) + " at cycle " + std::to_string(k);
      }
    }
    previous = out.joint_target;
    frame.joint_position = out.joint_target;
    frame.time += params.cycle_time;
  }
  return worst;
}

GTEST_TEST(WalkingEngineSpeedLimitsTest, NoJointTargetOutrunsItsMotorAtAnyRequestedSpeed) {
  const PlannerParams limits;
  const Pose2 requests[] = {{limits.max_speed_forward, 0.0, 0.0},
                            {-limits.max_speed_backward, 0.0, 0.0},
                            {0.0, 0.1, 0.0},
                            {0.0, -0.1, 0.0},
                            {0.1, 0.1, 0.0},
                            {0.0, 0.0, limits.max_turn_rate},
                            {0.15, 0.0, 1.0},
                            {0.25, 0.05, 0.8}};
  for (const bool observer : {false, true}) {
    for (const Pose2& v : requests) {
      const Worst worst = WalkAndStop(observer, v);
      EXPECT_LE(worst.ratio, 1.0 + 1e-9) << "speed (" << v.x << ", " << v.y << ", " << v.theta
                                  << ") observer " << observer << ": " << worst.where;
    }
  }
}

}  // namespace
}  // namespace lipmwalk
