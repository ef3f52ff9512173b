// The HipYawPitch turn limit (src/core/engine/turn_limit.h): the largest turn rate whose swing
// turn stays within the turn window's widest span at turn_speed_share of the motor's speed, and
// the clip of the request to a share of it.
#include "core/engine/turn_limit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/engine/swing_trajectory.h"

namespace lipmwalk::engine {
namespace {

constexpr double kPi = 3.14159265358979323846;

GTEST_TEST(TurnLimitTest, HipTurnRateIsTheWidestWindowAtTheMotorShare) {
  SwingParams s;  // defaults: turn_delay 0.05, move_delay 0, turn_speed_share 0.9
  const double hip = 4.5, ypa = 2.0 * std::cos(kPi / 4.0);
  // (1 - 0 - 0.05) 0.9 4.5 sqrt2 / pi
  EXPECT_NEAR(HipTurnRate(s, hip, ypa), 0.95 * 0.9 * 4.5 * std::sqrt(2.0) / kPi, 1e-12);
  s.move_delay = 0.2;  // the window ends where the horizontal motion ends
  EXPECT_NEAR(HipTurnRate(s, hip, ypa), 0.75 * 0.9 * 4.5 * std::sqrt(2.0) / kPi, 1e-12);
  EXPECT_EQ(HipTurnRate(s, 0.0, ypa), 0.0);
  EXPECT_EQ(HipTurnRate(s, hip, -1.0), 0.0);
  EXPECT_EQ(HipTurnRate(s, std::numeric_limits<double>::quiet_NaN(), ypa), 0.0);
}

// At the rate HipTurnRate gives, a phase of any duration turns the swing foot by exactly what
// CalcTurnWindow fits into its widest window at turn_speed_share of the motor's speed: the
// window reaches its end (1 - move_delay), and its peak speed is the share.
GTEST_TEST(TurnLimitTest, AtTheRateTheTurnWindowJustFitsTheMotor) {
  const SwingParams s;
  const double hip = 4.5, ypa = 2.0 * std::cos(kPi / 4.0);
  const double rate = HipTurnRate(s, hip, ypa);
  for (double T : {0.15, 0.2, 0.25, 0.3}) {
    const double rotation = 2.0 * T * rate;  // the outer foot's step turns the feet by θ per phase
    const TurnWindow w = CalcTurnWindow(s, rotation, T, hip, ypa);
    EXPECT_NEAR(w.end, 1.0 - s.move_delay, 1e-9) << T;
    const double peak = 0.5 * kPi * (rotation / ypa) / ((w.end - w.begin) * T);
    EXPECT_NEAR(peak, s.turn_speed_share * hip, 1e-9) << T;
    // a little less turns within a window that ends before the foot lands
    EXPECT_LT(CalcTurnWindow(s, 0.9 * rotation, T, hip, ypa).end, 1.0 - s.move_delay) << T;
  }
}

GTEST_TEST(TurnLimitTest, ClipTurnRateClipsBothWaysAndIsOffAtShareZero) {
  EXPECT_DOUBLE_EQ(ClipTurnRate(2.0, 0.85, 1.7), 0.85 * 1.7);
  EXPECT_DOUBLE_EQ(ClipTurnRate(-2.0, 0.85, 1.7), -0.85 * 1.7);
  EXPECT_DOUBLE_EQ(ClipTurnRate(1.0, 0.85, 1.7), 1.0);  // within: unchanged
  EXPECT_DOUBLE_EQ(ClipTurnRate(3.0, 0.0, 1.7), 3.0);   // off
  EXPECT_DOUBLE_EQ(ClipTurnRate(3.0, 0.85, 0.0), 3.0);  // no rate known: unchanged
}

// The same with the trapezoidal turn (swing.turn_ramp_share < 0.5): the rate scales with the
// profile's lower peak-to-mean ratio (one formula, TurnPeakToMean), and at it the shortest ramps
// just fit the widest window at the motor share.
GTEST_TEST(TurnLimitTest, TheTrapezoidalTurnRaisesTheRateByItsLowerPeak) {
  SwingParams s;
  const double hip = 4.5, ypa = 2.0 * std::cos(kPi / 4.0);
  const double cosine = HipTurnRate(s, hip, ypa);
  for (double r : {0.1, 0.2, 0.3}) {
    s.turn_ramp_share = r;
    const double rate = HipTurnRate(s, hip, ypa);
    EXPECT_NEAR(rate / cosine, 0.5 * kPi / TurnPeakToMean(r), 1e-12) << r;
    EXPECT_NEAR(rate, 0.95 * 0.9 * 4.5 * std::sqrt(2.0) / (2.0 * TurnPeakToMean(r)), 1e-12) << r;
    for (double T : {0.15, 0.25}) {
      const double rotation = 2.0 * T * rate;
      const TurnWindow w = CalcTurnWindow(s, rotation, T, hip, ypa);
      EXPECT_NEAR(w.end, 1.0, 1e-9) << r << " " << T;
      EXPECT_NEAR(w.ramp, r, 1e-9) << r << " " << T;
      const double peak = TurnPeakToMean(w.ramp) * (rotation / ypa) / ((w.end - w.begin) * T);
      EXPECT_NEAR(peak, s.turn_speed_share * hip, 1e-9) << r << " " << T;
    }
  }
  s.turn_ramp_share = 0.2;  // 133 deg/s on the V6 (turn_limit.h)
  EXPECT_NEAR(HipTurnRate(s, hip, ypa) * 180.0 / kPi, 133.2, 0.05);
}

}  // namespace
}  // namespace lipmwalk::engine
