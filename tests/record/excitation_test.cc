#include "record/excitation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/body/nao_data.h"

namespace lipmwalk::record {
namespace {

LolaJointArray Base() {
  LolaJointArray q{};
  q[Index(Joint::kLHipPitch)] = q[Index(Joint::kRHipPitch)] = -0.4;
  q[Index(Joint::kLKneePitch)] = q[Index(Joint::kRKneePitch)] = 0.8;
  q[Index(Joint::kLAnklePitch)] = q[Index(Joint::kRAnklePitch)] = -0.4;
  return q;
}

TEST(ExcitationTest, HoldsTheBasePostureBeforeAndAfter) {
  const ExcitationSpec spec;
  const LolaJointArray q0 = Base();
  EXPECT_EQ(ExcitationTargets(spec, q0, 0.0), q0);
  EXPECT_EQ(ExcitationTargets(spec, q0, spec.hold_s - 1e-6), q0);
  EXPECT_EQ(ExcitationTargets(spec, q0, spec.duration_s() - 0.5 * spec.hold_s), q0);
  EXPECT_DOUBLE_EQ(spec.duration_s(), 16.0);
}

TEST(ExcitationTest, StepsAreSquareWavesOfTheAmplitudeOnTheLegsOnly) {
  const ExcitationSpec spec;
  const LolaJointArray q0 = Base();
  int switches = 0;
  LolaJointArray prev = ExcitationTargets(spec, q0, spec.hold_s);
  for (double t = spec.hold_s; t < spec.hold_s + spec.steps_s; t += 0.012) {
    const LolaJointArray q = ExcitationTargets(spec, q0, t);
    // pitch joints at +-A, rolls at +-A/2 (no limit is near in this posture)
    for (Joint j : {Joint::kLHipPitch, Joint::kLKneePitch, Joint::kRAnklePitch}) {
      EXPECT_NEAR(std::abs(q[Index(j)] - q0[Index(j)]), spec.leg_amplitude_rad, 1e-12);
    }
    EXPECT_NEAR(std::abs(q[Index(Joint::kLHipRoll)]), 0.5 * spec.leg_amplitude_rad, 1e-12);
    // arms and head do not move
    EXPECT_EQ(q[Index(Joint::kHeadYaw)], q0[Index(Joint::kHeadYaw)]);
    EXPECT_EQ(q[Index(Joint::kLShoulderPitch)], q0[Index(Joint::kLShoulderPitch)]);
    if (q[Index(Joint::kLKneePitch)] != prev[Index(Joint::kLKneePitch)]) ++switches;
    prev = q;
  }
  // a square wave with a period in [0.9, 2.1] s switches 2 * 8 / P times in 8 s: 7 to 18
  EXPECT_GE(switches, 7);
  EXPECT_LE(switches, 18);
}

TEST(ExcitationTest, StaysInsideTheJointLimits) {
  ExcitationSpec spec;
  spec.leg_amplitude_rad = 3.0;  // far beyond every range
  const LolaJointArray q0 = Base();
  const body::RobotData& data = body::NaoData();
  for (double t = 0.0; t < spec.duration_s(); t += 0.012) {
    const LolaJointArray q = ExcitationTargets(spec, q0, t);
    for (int j = 7; j <= 17; ++j) {
      EXPECT_GE(q[j], data.joints[j].q_min + spec.limit_margin_rad - 1e-12);
      EXPECT_LE(q[j], data.joints[j].q_max - spec.limit_margin_rad + 1e-12);
    }
  }
}

TEST(ExcitationTest, ChirpSweepsUpInFrequency) {
  const ExcitationSpec spec;
  const LolaJointArray q0 = Base();
  const double t0 = spec.hold_s + spec.steps_s;
  // zero crossings of the knee in the first and the last second of the sweep
  const auto crossings = [&](double from, double to) {
    int n = 0;
    double prev = ExcitationTargets(spec, q0, from)[Index(Joint::kLKneePitch)] - q0[10];
    for (double t = from; t < to; t += 0.001) {
      const double u = ExcitationTargets(spec, q0, t)[Index(Joint::kLKneePitch)] - q0[10];
      if ((u > 0) != (prev > 0)) ++n;
      prev = u;
    }
    return n;
  };
  // instantaneous frequency f0 + (f1 - f0) t / T: ~0.52 Hz in the first second, ~2.8 Hz in the
  // last: about 1 and 5.6 crossings
  EXPECT_LE(crossings(t0 + 0.001, t0 + 1.0), 2);
  EXPECT_GE(crossings(t0 + spec.chirp_s - 1.0, t0 + spec.chirp_s - 0.001), 5);
}

}  // namespace
}  // namespace lipmwalk::record
