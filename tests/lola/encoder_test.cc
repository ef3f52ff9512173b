#include "lola/encoder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <msgpack.hpp>
#include <string>
#include <vector>

#include "common/alloc_counter.h"
#include "lola/emulator.h"
#include "lola_test_util.h"

namespace lipmwalk::lola {
namespace {

using testing::F32;

LolaJointArray Ramp(double offset, double step) {
  LolaJointArray a;
  for (int j = 0; j < kNumLolaJoints; ++j) a[j] = offset + step * j;
  return a;
}

Leds AllLeds() {
  Leds leds;
  for (int g = 0; g < kNumLedGroups; ++g) {
    leds.enabled[g] = true;
    for (int k = 0; k < kMaxLedGroupLength; ++k) leds.values[g][k] = 0.03125 * ((g + k) % 32);
  }
  return leds;
}

std::map<std::string, msgpack::object> Unpack(const ActuatorPacket& p, msgpack::object_handle* oh) {
  *oh = msgpack::unpack(reinterpret_cast<const char*>(p.data), p.size);
  return oh->get().as<std::map<std::string, msgpack::object>>();
}

// Encode -> msgpack-cxx: the keys LoLA expects with their lengths (Position 25, Stiffness 25,
// Chest 3, LEar 10, REar 10, LEye 24, REye 24, LFoot 3, RFoot 3, Skull 12, Sonar 2) and the values
// to float32 precision.
GTEST_TEST(EncoderTest, RoundTripThroughMsgpackCxx) {
  EncoderOptions options;
  options.send_sonar = true;
  options.sonar_enabled = {true, false};
  Encoder encoder(options);
  const LolaJointArray q = Ramp(-1.0, 0.0625), s = Ramp(0.0, 0.03125);
  const Leds leds = AllLeds();
  const ActuatorPacket p = encoder.Encode(q, s, &leds);
  ASSERT_GT(p.size, 0u);
  EXPECT_EQ(p.replaced_values, 0);
  msgpack::object_handle oh;
  const auto m = Unpack(p, &oh);
  const std::map<std::string, std::size_t> lengths = {
      {"Position", 25}, {"Stiffness", 25}, {"Chest", 3}, {"LEar", 10},  {"REar", 10}, {"LEye", 24},
      {"REye", 24},     {"LFoot", 3},      {"RFoot", 3}, {"Skull", 12}, {"Sonar", 2}};
  ASSERT_EQ(m.size(), lengths.size());
  for (const auto& [key, n] : lengths) {
    ASSERT_EQ(m.count(key), 1u) << key;
    ASSERT_EQ(m.at(key).type, msgpack::type::ARRAY) << key;
    EXPECT_EQ(m.at(key).via.array.size, n) << key;
  }
  const auto position = m.at("Position").as<std::vector<float>>();
  const auto stiffness = m.at("Stiffness").as<std::vector<float>>();
  for (int j = 0; j < kNumLolaJoints; ++j) {
    EXPECT_EQ(position[j], F32(q[j]));
    EXPECT_EQ(stiffness[j], F32(s[j]));
  }
  for (int g = 0; g < kNumLedGroups; ++g) {
    const auto v = m.at(kLedKeys[g].name).as<std::vector<float>>();
    for (int k = 0; k < kLedKeys[g].length; ++k) EXPECT_EQ(v[k], F32(leds.values[g][k]));
  }
  const msgpack::object& sonar = m.at("Sonar");
  EXPECT_EQ(sonar.via.array.ptr[0].type, msgpack::type::BOOLEAN);
  EXPECT_TRUE(sonar.via.array.ptr[0].via.boolean);
  EXPECT_FALSE(sonar.via.array.ptr[1].via.boolean);
  // every value is a float32 on the wire, as LoLA's clients write it
  EXPECT_EQ(m.at("Position").via.array.ptr[0].type, msgpack::type::FLOAT32);
}

// Sizes: the full packet (all LED groups and Sonar) is 786 bytes, the actuator packet size the
// Webots LoLA emulator reads and HULKs allocate; Position and Stiffness alone are 276 bytes
// (1 map header + 2 x (key + array16 header + 25 x 5 bytes)).
GTEST_TEST(EncoderTest, PacketSizes) {
  EncoderOptions options;
  options.send_sonar = true;
  Encoder full(options);
  const Leds leds = AllLeds();
  EXPECT_EQ(full.Encode(Ramp(0, 0), Ramp(0, 0), &leds).size, 786u);
  Encoder bare;
  EXPECT_EQ(bare.Encode(Ramp(0, 0), Ramp(0, 0)).size, 276u);
  EXPECT_LE(786u, Encoder::kCapacity);
}

// The emulator's parser (msgpack-cxx) accepts the packet and reads the same values.
GTEST_TEST(EncoderTest, EmulatorParsesThePacket) {
  Encoder encoder;
  Leds leds;
  leds.SetColour(LedGroup::kChest, 1.0, 0.5, 0.0);
  leds.SetColour(LedGroup::kREye, 0.25, 0.5, 0.75);
  MotionOutput out;
  out.joint_target = Ramp(0.5, -0.01);
  out.stiffness = Ramp(1.0, -0.02);
  const ActuatorPacket p = encoder.Encode(out, &leds);
  ActuatorCommand c;
  ASSERT_TRUE(UnpackActuatorPacket(p.data, p.size, &c)) << c.error;
  EXPECT_TRUE(c.has_position && c.has_stiffness && !c.has_sonar);
  EXPECT_EQ(c.keys, (std::vector<std::string>{"Position", "Stiffness", "Chest", "REye"}));
  for (int j = 0; j < kNumLolaJoints; ++j) {
    EXPECT_EQ(c.position[j], F32(out.joint_target[j]));
    EXPECT_EQ(c.stiffness[j], F32(out.stiffness[j]));
  }
  EXPECT_EQ(c.leds.values[static_cast<int>(LedGroup::kChest)][1], 0.5);
  // eyes: 8 red, then 8 green, then 8 blue
  const auto& eye = c.leds.values[static_cast<int>(LedGroup::kREye)];
  EXPECT_EQ(eye[0], 0.25);
  EXPECT_EQ(eye[7], 0.25);
  EXPECT_EQ(eye[8], 0.5);
  EXPECT_EQ(eye[23], 0.75);
}

// Non-finite values never reach a motor: a NaN target holds the joint's last target, a NaN
// before any finite one sends 0 with stiffness 0; stiffness is clamped to [0, 1]; NaN LEDs are 0.
GTEST_TEST(EncoderTest, NonFiniteValuesAreReplaced) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Encoder encoder;
  LolaJointArray q = Ramp(0.1, 0.01), s = Ramp(0.5, 0.0);
  q[0] = kNaN;  // never finite before
  s[2] = 1.7;   // clamped to 1
  s[3] = -0.2;  // clamped to 0
  ActuatorPacket p = encoder.Encode(q, s);
  EXPECT_EQ(p.replaced_values, 1);
  ActuatorCommand c;
  ASSERT_TRUE(UnpackActuatorPacket(p.data, p.size, &c));
  EXPECT_EQ(c.position[0], 0.0);
  EXPECT_EQ(c.stiffness[0], 0.0);
  EXPECT_EQ(c.stiffness[2], 1.0);
  EXPECT_EQ(c.stiffness[3], 0.0);

  const double held = q[5];
  q[5] = std::numeric_limits<double>::infinity();
  s[5] = kNaN;
  Leds leds;
  leds.SetColour(LedGroup::kLFoot, kNaN, 0.5, 2.0);
  p = encoder.Encode(q, s, &leds);
  EXPECT_EQ(p.replaced_values, 4);  // q[0] (still NaN), q[5], s[5] and one LED
  ASSERT_TRUE(UnpackActuatorPacket(p.data, p.size, &c));
  EXPECT_EQ(c.position[5], F32(held));
  EXPECT_EQ(c.stiffness[5], F32(0.5));
  const auto& foot = c.leds.values[static_cast<int>(LedGroup::kLFoot)];
  EXPECT_EQ(foot[0], 0.0);
  EXPECT_EQ(foot[2], 1.0);
  for (int j = 0; j < kNumLolaJoints; ++j) {
    EXPECT_TRUE(std::isfinite(c.position[j]) && std::isfinite(c.stiffness[j]));
  }
}

// Encode does not allocate: 1000 full packets, no operator new.
GTEST_TEST(EncoderTest, NoAllocationPerCycle) {
  EncoderOptions options;
  options.send_sonar = true;
  Encoder encoder(options);
  const Leds leds = AllLeds();
  LolaJointArray q = Ramp(0.0, 0.01), s = Ramp(0.9, 0.0);
  std::size_t total = 0;
  const long before = lipmwalk::testing::AllocationCount();
  for (int k = 0; k < 1000; ++k) {
    q[k % kNumLolaJoints] += 1e-3;
    total += encoder.Encode(q, s, &leds).size;
  }
  EXPECT_EQ(lipmwalk::testing::AllocationCount() - before, 0);
  EXPECT_EQ(total, 1000u * 786u);
}

}  // namespace
}  // namespace lipmwalk::lola
