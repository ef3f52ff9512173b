#include "core/engine/gait_geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace lipmwalk::engine {
namespace {

Pose2 ToPose2(const SolePose& s) { return {s.x, s.y, s.yaw}; }

// Position and heading differences; 1e-12 is rounding through a few rotations.
void ExpectPoseNear(const Pose2& a, const Pose2& b, double tol, const char* what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(WrapAngle(a.theta - b.theta), 0.0, tol) << what;
}

// A phase's coordinates at progress u mapped back to its end frame.
Pose2 PhaseToEnd(const PhaseFeet& f, double u, const Pose2& in_phase) {
  const Pose2 X = PhaseFrameInEndFrame(FrameRotation(f.step.theta, u));
  return Compose(X, in_phase);
}

struct Walk {
  Params params;
  std::mt19937_64 rng{5};
  Pose2 RandomStep() {
    std::uniform_real_distribution<double> x(-0.05, 0.07), y(-0.06, 0.06), th(-0.5, 0.5);
    return {x(rng), y(rng), th(rng)};
  }
};

// The feet never jump: at the handover the end of one phase (shifted by the effective step, a
// pure translation) is the start of the next, and the support sole stays where it is in the world.
GTEST_TEST(GaitGeometryTest, FeetAreContinuousAcrossSupportChangesWithTurning) {
  Walk w;
  SupportLeg support = SupportLeg::kLeft;
  Pose2 step = w.RandomStep();
  for (int n = 0; n < 200; ++n) {
    const Pose2 next_step = w.RandomStep();
    PhaseFeet f{support, true,    step,         next_step,        0.02,
                0.0,     Pose2{}, TurnWindow{}, SwingCorrection{}};
    PhaseFeet g{OtherLeg(support), true,         next_step,        w.RandomStep(), 0.02, 0.0,
                Pose2{},           TurnWindow{}, SwingCorrection{}};
    const FeetPoses end = CalcFeetPoses(w.params, f, 1.0);
    const FeetPoses start = CalcFeetPoses(w.params, g, 0.0);
    const Eigen::Vector2d s = EffectiveStep(next_step);
    auto shifted = [&](const SolePose& p) { return Pose2{p.x - s.x(), p.y - s.y(), p.yaw}; };
    ExpectPoseNear(shifted(end.left), ToPose2(start.left), 1e-12, "left");
    ExpectPoseNear(shifted(end.right), ToPose2(start.right), 1e-12, "right");
    EXPECT_EQ(end.left.z, 0.0);
    EXPECT_EQ(end.right.z, 0.0);

    // the support sole is fixed in the world: constant in the end frame, at c with yaw 0
    for (double u : {0.0, 0.3, 0.7, 1.0}) {
      const FeetPoses p = CalcFeetPoses(w.params, f, u);
      const SolePose& sup = support == SupportLeg::kLeft ? p.left : p.right;
      ExpectPoseNear(PhaseToEnd(f, u, ToPose2(sup)), SupportSolePose(w.params, support), 1e-12,
                     "support");
      EXPECT_NEAR(sup.yaw, FrameRotation(step.theta, u), 1e-15);
    }
    // the swing foot lifts off where it supported the previous phase, lands where it will support
    const FeetPoses p0 = CalcFeetPoses(w.params, f, 0.0);
    const SolePose& swing0 = support == SupportLeg::kLeft ? p0.right : p0.left;
    ExpectPoseNear(PhaseToEnd(f, 0.0, ToPose2(swing0)),
                   Compose(Inverse(step), SupportSolePose(w.params, OtherLeg(support))), 1e-12,
                   "lift-off");
    const SolePose& swing1 = support == SupportLeg::kLeft ? end.right : end.left;
    ExpectPoseNear(ToPose2(swing1),
                   Compose(next_step, SupportSolePose(w.params, OtherLeg(support))), 1e-12,
                   "landing");
    support = OtherLeg(support);
    step = next_step;
  }
}

// The measured step inverts the foot placement: the soles where a phase ends give back its step.
GTEST_TEST(GaitGeometryTest, MeasuredStepInvertsTheFootPlacement) {
  Walk w;
  for (SupportLeg support : {SupportLeg::kLeft, SupportLeg::kRight}) {
    for (int n = 0; n < 100; ++n) {
      const Pose2 next_step = w.RandomStep();
      const PhaseFeet f{support, true,    w.RandomStep(), next_step,        0.02,
                        0.0,     Pose2{}, TurnWindow{},   SwingCorrection{}};
      const FeetPoses end = CalcFeetPoses(w.params, f, 1.0);
      const Pose2 X_LR = Compose(Inverse(ToPose2(end.left)), ToPose2(end.right));
      ExpectPoseNear(CalcMeasuredStep(w.params, support, X_LR), next_step, 1e-12, "step");
    }
  }
  // standing side by side at the nominal width is a zero step
  const Params params;
  const Pose2 X_LR = Compose(Inverse(SupportSolePose(params, SupportLeg::kLeft)),
                             SupportSolePose(params, SupportLeg::kRight));
  ExpectPoseNear(CalcMeasuredStep(params, SupportLeg::kLeft, X_LR), Pose2{}, 1e-15, "zero");
  ExpectPoseNear(CalcMeasuredStep(params, SupportLeg::kRight, X_LR), Pose2{}, 1e-15, "zero");
}

// The odometry takes the measured translation with the commanded rotation, and the commanded step
// where the measurement is implausible.
GTEST_TEST(GaitGeometryTest, OdometryStepTakesTheMeasuredTranslation) {
  const Params params;
  const SupportLeg support = SupportLeg::kLeft;
  const Pose2 commanded{0.05, 0.01, 0.2};
  // the soles where a step of `s` puts them (the right lands, the left supported)
  const auto soles = [&](const Pose2& s) {
    return Compose(Inverse(SupportSolePose(params, support)),
                   Compose(s, SupportSolePose(params, OtherLeg(support))));
  };
  const Pose2 longer{0.056, 0.008, 0.17};  // servo lag: longer, and the sole turned less
  ExpectPoseNear(CalcOdometryStep(params, support, commanded, soles(longer)),
                 {longer.x, longer.y, commanded.theta}, 1e-12, "measured");
  ExpectPoseNear(CalcOdometryStep(params, support, commanded, soles(commanded)), commanded, 1e-12,
                 "as commanded");
  for (const Pose2& off :
       {Pose2{0.031, 0.0, 0.0}, Pose2{0.0, -0.031, 0.0}, Pose2{0.0, 0.0, 0.21}}) {
    const Pose2 wrong{commanded.x + off.x, commanded.y + off.y, commanded.theta + off.theta};
    ExpectPoseNear(CalcOdometryStep(params, support, commanded, soles(wrong)), commanded, 0.0,
                   "implausible");
  }
}

// Q(start) has the orientation of the previous end frame, and its origin is where the effective
// step says: the frames of successive phases connect by a translation.
GTEST_TEST(GaitGeometryTest, EffectiveStepConnectsEndAndStartFrames) {
  Walk w;
  for (int n = 0; n < 100; ++n) {
    const Pose2 step = w.RandomStep();
    // Q_{N+1}(start) in Q_N(end): the step, then back from Q_{N+1}(end) to its start
    const Pose2 start_in_end = Compose(step, PhaseFrameInEndFrame(FrameRotation(step.theta, 0.0)));
    const Eigen::Vector2d s = EffectiveStep(step);
    EXPECT_NEAR(start_in_end.x, s.x(), 1e-12);
    EXPECT_NEAR(start_in_end.y, s.y(), 1e-12);
    EXPECT_NEAR(start_in_end.theta, 0.0, 1e-12);
    const Pose2 back = StepFromEffective(s, step.theta);
    EXPECT_NEAR(back.x, step.x, 1e-15);
    EXPECT_NEAR(back.y, step.y, 1e-15);
    EXPECT_EQ(back.theta, step.theta);
  }
}

// The odometry frame runs from Q_N(start) to Q_{N+1}(start) without a jump.
GTEST_TEST(GaitGeometryTest, RobotFrameIsContinuous) {
  Walk w;
  const Pose2 step = w.RandomStep(), next = w.RandomStep(), after = w.RandomStep();
  const PhaseFeet f{SupportLeg::kRight, true, step, next, 0.02, 0.0, Pose2{}, TurnWindow{},
                    SwingCorrection{}};
  const PhaseFeet g{SupportLeg::kLeft, true, next, after, 0.02, 0.0, Pose2{}, TurnWindow{},
                    SwingCorrection{}};
  const Pose2 end = CalcRobotFrameInEndFrame(f, 1.0);
  // g's start, in f's end frame: Q_{N+1}(end) = f.end ∘ next
  const Pose2 start = Compose(next, CalcRobotFrameInEndFrame(g, 0.0));
  ExpectPoseNear(end, start, 1e-12, "handover");
  const Pose2 a = CalcRobotFrameInEndFrame(f, 0.5);
  const Pose2 b = CalcRobotFrameInEndFrame(f, 0.5 + 1e-6);
  EXPECT_LT(std::hypot(a.x - b.x, a.y - b.y), 1e-6);  // no jump inside a phase either
}

GTEST_TEST(GaitGeometryTest, StartAndStopPhasesKeepBothFeetDown) {
  Params p;
  const PhaseFeet f{SupportLeg::kLeft, false,        Pose2{},          Pose2{}, 0.02, 0.0,
                    Pose2{},           TurnWindow{}, SwingCorrection{}};
  for (double u : {0.0, 0.5, 1.0}) {
    const FeetPoses feet = CalcFeetPoses(p, f, u);
    EXPECT_EQ(feet.left.z, 0.0);
    EXPECT_EQ(feet.right.z, 0.0);
    EXPECT_NEAR(feet.left.y - feet.right.y, 2 * p.stance.foot_y, 1e-15);
    EXPECT_NEAR(feet.left.x, -p.pendulum.pivot_x, 1e-15);
  }
}

}  // namespace
}  // namespace lipmwalk::engine

namespace lipmwalk::engine {
namespace {

// Turning left on the spot: the left (outer) foot opens by θ while the right one supports, then
// closes while Q turns by θ over the left one. The torso heads between the feet; its mean heading
// over Q(u) across the two phases is MeanTorsoLead θ, for any turn window.
GTEST_TEST(GaitGeometryTest, TorsoLeadsTheWalkingFrameByTheMeanTorsoLead) {
  const Params p;
  const double theta = 0.4;
  for (const TurnWindow w : {TurnWindow{0.0, 1.0}, TurnWindow{0.1, 0.6}, TurnWindow{0.2, 0.9}}) {
    const PhaseFeet open{
        SupportLeg::kRight, true, Pose2{}, Pose2{0.0, 0.0, theta}, 0.02, 0.0, Pose2{}, w};
    const PhaseFeet close{SupportLeg::kLeft, true, Pose2{0.0, 0.0, theta}, Pose2{}, 0.02, 0.0,
                          Pose2{},           w};
    // midpoint rule over both phases; the integrands are smooth: error O(1/n^2), below 1e-8
    const int n = 20000;
    double sum = 0.0;
    for (const PhaseFeet* f : {&open, &close}) {
      for (int i = 0; i < n; ++i) {
        const FeetPoses feet = CalcFeetPoses(p, *f, (i + 0.5) / n);
        sum += 0.5 * (feet.left.yaw + feet.right.yaw);  // the torso's yaw in Q(u)
      }
    }
    EXPECT_NEAR(sum / (2 * n), MeanTorsoLead(w) * theta, 1e-8) << w.begin << " " << w.end;
  }
  EXPECT_DOUBLE_EQ(MeanTorsoLead(TurnWindow{0.0, 1.0}), 0.25);
}

// Redirecting the swing foot mid-swing keeps its current pose and still lands on the new target.
GTEST_TEST(GaitGeometryTest, RetargetSwingKeepsTheFootWhereItIs) {
  Params p;
  PhaseFeet f{
      SupportLeg::kLeft,   true, Pose2{0.03, 0.0, 0.1}, Pose2{0.04, 0.0, 0.0}, 0.02, 0.0, Pose2{},
      TurnWindow{0.1, 0.6}};
  const double u = 0.4;
  const FeetPoses before = CalcFeetPoses(p, f, u);
  ASSERT_TRUE(RetargetSwing(p, Pose2{-0.02, -0.01, 0.2}, u, 0.8, &f));
  const FeetPoses after = CalcFeetPoses(p, f, u);
  EXPECT_NEAR(after.right.x, before.right.x, 1e-12);
  EXPECT_NEAR(after.right.y, before.right.y, 1e-12);
  EXPECT_NEAR(after.right.yaw, before.right.yaw, 1e-12);
  const FeetPoses landed = CalcFeetPoses(p, f, 1.0);
  const Pose2 want = Compose(Pose2{-0.02, -0.01, 0.2}, SupportSolePose(p, SupportLeg::kRight));
  EXPECT_NEAR(landed.right.x, want.x, 1e-12);
  EXPECT_NEAR(landed.right.y, want.y, 1e-12);
  EXPECT_NEAR(landed.right.yaw, want.theta, 1e-12);
  // too late in the swing: refused, nothing changes
  PhaseFeet late = f;
  EXPECT_FALSE(RetargetSwing(p, Pose2{}, 0.95, 0.8, &late));
  EXPECT_EQ(late.next_step.x, f.next_step.x);
  EXPECT_EQ(late.lift_off_shift.x, f.lift_off_shift.x);
  // past the turn window (u = 0.7: turned, still moving): a new position is taken, a new rotation
  // is not
  PhaseFeet turned = f;
  const Pose2 moved{f.next_step.x + 0.01, f.next_step.y, f.next_step.theta};
  EXPECT_FALSE(RetargetSwing(p, Pose2{moved.x, moved.y, moved.theta + 0.1}, 0.7, 0.8, &turned));
  EXPECT_EQ(turned.next_step.theta, f.next_step.theta);
  const FeetPoses at = CalcFeetPoses(p, turned, 0.7);
  ASSERT_TRUE(RetargetSwing(p, moved, 0.7, 0.8, &turned));
  const FeetPoses kept = CalcFeetPoses(p, turned, 0.7);
  EXPECT_NEAR(kept.right.x, at.right.x, 1e-12);
  EXPECT_NEAR(kept.right.yaw, at.right.yaw, 1e-12);
  EXPECT_NEAR(CalcFeetPoses(p, turned, 1.0).right.x,
              Compose(moved, SupportSolePose(p, SupportLeg::kRight)).x, 1e-12);
}

}  // namespace
}  // namespace lipmwalk::engine
