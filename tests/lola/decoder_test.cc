#include "lola/decoder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "common/alloc_counter.h"
#include "lola/emulator.h"
#include "lola_test_util.h"

namespace lipmwalk::lola {
namespace {

using testing::Entry;
using testing::F32;
using testing::Numbers;
using testing::PackMap;
using testing::TestValue;

// The packet every test starts from: all thirteen keys, each array filled with TestValue(key, i),
// Status as positive fixints 0..3, RobotConfig strings as on a V6. Built with msgpack-cxx.
std::vector<std::pair<std::string, Entry>> FullMap() {
  std::vector<std::pair<std::string, Entry>> m;
  for (int k = 0; k < kNumSensorKeys; ++k) {
    const KeySpec& spec = kSensorKeys[k];
    Entry e = Numbers(k, spec.length);
    if (static_cast<SensorKey>(k) == SensorKey::kStatus) {
      for (int i = 0; i < spec.length; ++i) e.numbers[i] = i % 4;
      e.ints = true;
    }
    if (static_cast<SensorKey>(k) == SensorKey::kRobotConfig) {
      e = Entry{};
      e.is_strings = true;
      e.strings = {"P0000073A07S94700012", "6.0.0", "P0000074A05S93M00061", "6.0.0"};
    }
    m.emplace_back(spec.name, e);
  }
  return m;
}

void Replace(std::vector<std::pair<std::string, Entry>>* m, const std::string& key,
             const Entry& e) {
  for (auto& kv : *m) {
    if (kv.first == key) kv.second = e;
  }
}

void Erase(std::vector<std::pair<std::string, Entry>>* m, const std::string& key) {
  for (auto it = m->begin(); it != m->end(); ++it) {
    if (it->first == key) {
      m->erase(it);
      return;
    }
  }
}

DecodeResult DecodeBytes(const std::vector<std::uint8_t>& b, SensorFrame* f, LolaSensors* s,
                         const Conventions& c = {}) {
  Decoder d(c);
  return d.Decode(b.data(), b.size(), 1.5, f, s);
}

template <std::size_t N>
bool AllNaN(const std::array<double, N>& a) {
  for (double v : a) {
    if (!std::isnan(v)) return false;
  }
  return true;
}

// The keys the real robot sends, in the same thirteen-entry table, with the lengths from the
// sources (peers.md section 3.2). Pins the table against accidental edits.
GTEST_TEST(DecoderTest, KeyTableMatchesLola) {
  const char* names[] = {"Position",      "Stiffness", "Temperature", "Current", "Status",
                         "Accelerometer", "Gyroscope", "Angles",      "FSR",     "Touch",
                         "Battery",       "Sonar",     "RobotConfig"};
  const int lengths[] = {25, 25, 25, 25, 25, 3, 3, 2, 8, 14, 4, 2, 4};
  for (int k = 0; k < kNumSensorKeys; ++k) {
    EXPECT_STREQ(kSensorKeys[k].name, names[k]);
    EXPECT_EQ(kSensorKeys[k].length, lengths[k]);
  }
}

// Every key of a full packet lands in its field, entry by entry (values are float32-exact, so
// equality is exact).
GTEST_TEST(DecoderTest, DecodesEveryKeyOfAFullPacket) {
  const std::vector<std::uint8_t> b = PackMap(FullMap());
  SensorFrame f;
  LolaSensors s;
  const DecodeResult r = DecodeBytes(b, &f, &s);
  EXPECT_TRUE(r.ok()) << r.flags;
  EXPECT_EQ(r.flags, kDecodeOk);
  EXPECT_EQ(r.bytes_used, b.size());
  EXPECT_EQ(f.time, 1.5);
  auto k = [](SensorKey key) { return static_cast<int>(key); };
  for (int i = 0; i < kNumLolaJoints; ++i) {
    EXPECT_EQ(f.joint_position[i], TestValue(k(SensorKey::kPosition), i));
    EXPECT_EQ(s.stiffness[i], TestValue(k(SensorKey::kStiffness), i));
    EXPECT_EQ(s.temperature[i], TestValue(k(SensorKey::kTemperature), i));
    EXPECT_EQ(f.joint_temperature[i], s.temperature[i]);  // the engine's heat relief reads it
    EXPECT_EQ(s.current[i], TestValue(k(SensorKey::kCurrent), i));
    EXPECT_EQ(s.status[i], i % 4);
  }
  for (int i = 0; i < 3; ++i) {
    // the default convention negates LoLA's accelerometer and keeps the gyroscope
    EXPECT_EQ(f.accelerometer[i], -TestValue(k(SensorKey::kAccelerometer), i));
    EXPECT_EQ(f.gyroscope[i], TestValue(k(SensorKey::kGyroscope), i));
  }
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(f.torso_angles[i], TestValue(k(SensorKey::kAngles), i));
    EXPECT_EQ(s.sonar[i], TestValue(k(SensorKey::kSonar), i));
  }
  for (int i = 0; i < 8; ++i) EXPECT_EQ(f.fsr[i], TestValue(k(SensorKey::kFsr), i));
  for (int i = 0; i < 14; ++i) EXPECT_EQ(s.touch[i], TestValue(k(SensorKey::kTouch), i));
  const int kb = k(SensorKey::kBattery);
  EXPECT_EQ(s.battery.charge, TestValue(kb, 0));
  EXPECT_EQ(s.battery.status, TestValue(kb, 1));
  EXPECT_EQ(s.battery.current, TestValue(kb, 2));
  EXPECT_EQ(s.battery.temperature, TestValue(kb, 3));
  EXPECT_STREQ(s.robot_config.body_id.data(), "P0000073A07S94700012");
  EXPECT_STREQ(s.robot_config.body_version.data(), "6.0.0");
  EXPECT_STREQ(s.robot_config.head_id.data(), "P0000074A05S93M00061");
  EXPECT_STREQ(s.robot_config.head_version.data(), "6.0.0");
}

// The packet of a real robot is exactly 896 bytes with Status as positive fixints (B-Human's
// remark) and 20-character ids: the hand-built packet reproduces that size, which cross-checks
// the key table, the lengths and the value types against the 896-byte read size all teams use.
GTEST_TEST(DecoderTest, FullPacketIs896BytesWithIntegerStatus) {
  EXPECT_EQ(PackMap(FullMap()).size(), kSensorPacketSize);
  auto floats = FullMap();
  Replace(&floats, "Status", Numbers(4, kNumLolaJoints));
  // 25 statuses as float32 (5 bytes) instead of fixint (1 byte)
  EXPECT_EQ(PackMap(floats).size(), kSensorPacketSize + 25 * 4);
}

// Status as float (nao_lola's reading) decodes to the same numbers as Status as fixint.
GTEST_TEST(DecoderTest, StatusAsIntOrFloat) {
  auto as_int = FullMap();
  auto as_float = FullMap();
  for (auto& kv : as_float) {
    if (kv.first == "Status") kv.second.ints = false;
  }
  SensorFrame f;
  LolaSensors si, sf;
  ASSERT_TRUE(DecodeBytes(PackMap(as_int), &f, &si).ok());
  ASSERT_TRUE(DecodeBytes(PackMap(as_float), &f, &sf).ok());
  for (int i = 0; i < kNumLolaJoints; ++i) {
    EXPECT_EQ(si.status[i], sf.status[i]);
    EXPECT_EQ(si.status[i], i % 4);
  }
}

// Both Battery orders: the majority order (charge, status, current, temperature) and nao_lola's
// (charge, current, status, temperature) give the same BatteryState from their own packets.
GTEST_TEST(DecoderTest, BothBatteryOrders) {
  const BatteryState truth{0.75, -32708.0, -1.25, 41.0};
  for (BatteryOrder order : {BatteryOrder::kChargeStatusCurrentTemperature,
                             BatteryOrder::kChargeCurrentStatusTemperature}) {
    const std::array<double, 4> wire = BatteryToLola(truth, order);
    auto m = FullMap();
    Entry e;
    e.numbers.assign(wire.begin(), wire.end());
    Replace(&m, "Battery", e);
    Conventions c;
    c.battery_order = order;
    SensorFrame f;
    LolaSensors s;
    ASSERT_TRUE(DecodeBytes(PackMap(m), &f, &s, c).ok());
    EXPECT_EQ(s.battery.charge, truth.charge);
    EXPECT_EQ(s.battery.status, truth.status);
    EXPECT_EQ(s.battery.current, truth.current);
    EXPECT_EQ(s.battery.temperature, truth.temperature);
  }
  // the orders differ only in the middle: index 1 is status in one, current in the other
  const auto a = BatteryToLola(truth, BatteryOrder::kChargeStatusCurrentTemperature);
  const auto b = BatteryToLola(truth, BatteryOrder::kChargeCurrentStatusTemperature);
  EXPECT_EQ(a[1], b[2]);
  EXPECT_EQ(a[2], b[1]);
}

// Accelerometer convention: LoLA's raw values of an upright robot at rest, (0, 0, -g) by
// B-Human's negation, become the specific force (0, 0, +g) that SensorFrame documents; a torso
// pitched forward by theta has specific force g (-sin theta, 0, cos theta) in T, so LoLA reports
// g (sin theta, 0, -cos theta). The default convention reproduces both, and the configurable
// sign (Webots emulator: only x flipped) is applied per axis.
GTEST_TEST(DecoderTest, AccelerometerConvention) {
  const double g = 9.81, theta = 0.3;
  struct Case {
    std::array<double, 3> raw;
    std::array<double, 2> angles;
    std::array<double, 3> expected;
  };
  const Case cases[] = {
      {{0.0, 0.0, -g}, {0.0, 0.0}, {0.0, 0.0, g}},
      {{g * std::sin(theta), 0.0, -g * std::cos(theta)},
       {0.0, theta},
       {-g * std::sin(theta), 0.0, g * std::cos(theta)}},
  };
  for (const Case& c : cases) {
    auto m = FullMap();
    Entry acc, ang;
    acc.numbers.assign(c.raw.begin(), c.raw.end());
    ang.numbers.assign(c.angles.begin(), c.angles.end());
    Replace(&m, "Accelerometer", acc);
    Replace(&m, "Angles", ang);
    SensorFrame f;
    LolaSensors s;
    const DecodeResult r = DecodeBytes(PackMap(m), &f, &s);
    EXPECT_TRUE(r.ok());
    EXPECT_FALSE(r.flags & kDecodeAccelerometerSuspect);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(f.accelerometer[i], F32(c.expected[i]));
  }
  Conventions webots;
  webots.accelerometer_sign = {-1.0, 1.0, 1.0};
  auto m = FullMap();
  Entry acc;
  acc.numbers = {1.0, 2.0, 9.5};
  Replace(&m, "Accelerometer", acc);
  SensorFrame f;
  LolaSensors s;
  DecodeBytes(PackMap(m), &f, &s, webots);
  EXPECT_EQ(f.accelerometer[0], -1.0);
  EXPECT_EQ(f.accelerometer[1], 2.0);
  EXPECT_EQ(f.accelerometer[2], 9.5);
}

// The wrong sign for an upright robot, (0, 0, +g) raw with the default convention, is flagged:
// the converted force points down while Angles say upright. Not an error of the frame.
GTEST_TEST(DecoderTest, WrongAccelerometerSignIsFlagged) {
  auto m = FullMap();
  Entry acc, ang;
  acc.numbers = {0.1, -0.2, 9.81};
  ang.numbers = {0.02, -0.05};
  Replace(&m, "Accelerometer", acc);
  Replace(&m, "Angles", ang);
  Decoder d;
  SensorFrame f;
  const std::vector<std::uint8_t> b = PackMap(m);
  const DecodeResult r = d.Decode(b.data(), b.size(), 0.0, &f, nullptr);
  EXPECT_TRUE(r.flags & kDecodeAccelerometerSuspect);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(d.counters().accelerometer_suspect, 1u);
  // upside down (Angles near pi), the same raw value is plausible: no flag
  EXPECT_FALSE(AccelerometerContradictsAngles({0.0, 0.0, -9.81}, {3.1, 0.0}));
  EXPECT_TRUE(AccelerometerContradictsAngles({0.0, 0.0, -9.81}, {0.0, 0.0}));
  EXPECT_FALSE(AccelerometerContradictsAngles({0.0, 0.0, 9.81}, {0.0, 0.0}));
}

// Missing keys leave NaN in their fields, name themselves in missing_keys and set the flag; the
// other keys still decode.
GTEST_TEST(DecoderTest, MissingKeysGiveNaN) {
  auto m = FullMap();
  Erase(&m, "Position");
  Erase(&m, "Accelerometer");
  Erase(&m, "Battery");
  Erase(&m, "RobotConfig");
  SensorFrame f;
  LolaSensors s;
  const DecodeResult r = DecodeBytes(PackMap(m), &f, &s);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(r.flags & kDecodeMissingKey);
  EXPECT_EQ(r.missing_keys, Bit(SensorKey::kPosition) | Bit(SensorKey::kAccelerometer) |
                                Bit(SensorKey::kBattery) | Bit(SensorKey::kRobotConfig));
  EXPECT_EQ(r.bad_keys, 0u);
  EXPECT_TRUE(AllNaN(f.joint_position));
  EXPECT_TRUE(AllNaN(f.accelerometer));
  EXPECT_TRUE(std::isnan(s.battery.charge) && std::isnan(s.battery.temperature));
  EXPECT_STREQ(s.robot_config.body_id.data(), "");
  EXPECT_EQ(f.gyroscope[0], TestValue(static_cast<int>(SensorKey::kGyroscope), 0));
}

// An empty map: every key missing, every field NaN.
GTEST_TEST(DecoderTest, EmptyMapIsAllMissing) {
  const std::vector<std::uint8_t> b = PackMap({});
  SensorFrame f;
  LolaSensors s;
  const DecodeResult r = DecodeBytes(b, &f, &s);
  EXPECT_EQ(r.missing_keys, (1u << kNumSensorKeys) - 1);
  EXPECT_TRUE(AllNaN(f.joint_position) && AllNaN(f.fsr) && AllNaN(f.gyroscope) &&
              AllNaN(f.torso_angles) && AllNaN(s.touch) && AllNaN(s.sonar) && AllNaN(s.status));
}

// Wrong lengths and wrong types make the value NaN and set bad_keys; the keys around them decode.
GTEST_TEST(DecoderTest, WrongLengthsAndTypesGiveNaNAndFlags) {
  auto m = FullMap();
  Replace(&m, "Position", Numbers(0, 24));  // one short
  Replace(&m, "Gyroscope", Numbers(6, 4));  // one long
  Entry strings;
  strings.is_strings = true;
  strings.strings = {"a", "b", "c"};
  Replace(&m, "FSR", strings);  // strings instead of numbers
  Entry config;
  config.is_strings = false;
  config.numbers = {1, 2, 3, 4};
  Replace(&m, "RobotConfig", config);  // numbers instead of strings
  SensorFrame f;
  LolaSensors s;
  const DecodeResult r = DecodeBytes(PackMap(m), &f, &s);
  EXPECT_TRUE(r.flags & kDecodeBadValue);
  EXPECT_FALSE(r.flags & kDecodeMalformed);
  EXPECT_EQ(r.bad_keys, Bit(SensorKey::kPosition) | Bit(SensorKey::kGyroscope) |
                            Bit(SensorKey::kFsr) | Bit(SensorKey::kRobotConfig));
  EXPECT_EQ(r.missing_keys, 0u);
  EXPECT_TRUE(AllNaN(f.joint_position));
  EXPECT_TRUE(AllNaN(f.gyroscope));
  EXPECT_TRUE(AllNaN(f.fsr));
  EXPECT_STREQ(s.robot_config.body_id.data(), "");
  EXPECT_EQ(f.torso_angles[1], TestValue(static_cast<int>(SensorKey::kAngles), 1));
  EXPECT_EQ(s.sonar[0], TestValue(static_cast<int>(SensorKey::kSonar), 0));
}

// Hand-written oddities: a scalar instead of an array, a nested map as a value, a nil element, a
// non-string key, an unknown key and a duplicate key.
GTEST_TEST(DecoderTest, OddValuesAndKeys) {
  msgpack::sbuffer buf;
  msgpack::packer<msgpack::sbuffer> pk(&buf);
  pk.pack_map(7);
  pk.pack(std::string("Angles"));
  pk.pack_float(0.5f);  // scalar
  pk.pack(std::string("Sonar"));
  pk.pack(std::map<std::string, int>{{"left", 1}, {"right", 2}});  // map
  pk.pack(std::string("Gyroscope"));
  pk.pack_array(3);
  pk.pack_float(1.f);
  pk.pack_nil();  // nil element
  pk.pack_float(3.f);
  pk.pack(17);  // integer key
  pk.pack(std::vector<int>{1, 2});
  pk.pack(std::string("InertialSensor"));  // V5 name: unknown on LoLA
  pk.pack(std::vector<float>{1.f, 2.f});
  pk.pack(std::string("FSR"));
  pk.pack(std::vector<float>(8, 1.f));
  pk.pack(std::string("FSR"));  // duplicate: the last one counts
  pk.pack(std::vector<float>(8, 2.f));
  const std::vector<std::uint8_t> b(buf.data(), buf.data() + buf.size());
  Decoder d;
  SensorFrame f;
  LolaSensors s;
  const DecodeResult r = d.Decode(b.data(), b.size(), 0.0, &f, &s);
  EXPECT_FALSE(r.flags & kDecodeMalformed);
  EXPECT_TRUE(r.flags & kDecodeBadKeyType);
  EXPECT_TRUE(r.flags & kDecodeDuplicateKey);
  EXPECT_TRUE(r.flags & kDecodeUnknownKey);
  EXPECT_EQ(r.unknown_keys, 1);
  EXPECT_EQ(d.counters().unknown_keys, 1u);
  EXPECT_EQ(r.bad_keys,
            Bit(SensorKey::kAngles) | Bit(SensorKey::kSonar) | Bit(SensorKey::kGyroscope));
  EXPECT_TRUE(AllNaN(f.torso_angles));
  EXPECT_TRUE(AllNaN(s.sonar));
  EXPECT_TRUE(AllNaN(f.gyroscope));
  for (double v : f.fsr) EXPECT_EQ(v, 2.0);
  EXPECT_EQ(r.bytes_used, b.size());
}

// Not a map at all: a number, a string, an empty buffer, a null pointer.
GTEST_TEST(DecoderTest, NotAMap) {
  const std::uint8_t number[] = {0x05};
  const std::uint8_t text[] = {0xa2, 'h', 'i'};
  Decoder d;
  SensorFrame f;
  for (const auto& [data, size] : {std::pair<const std::uint8_t*, std::size_t>{number, 1},
                                   {text, 3},
                                   {number, 0},
                                   {nullptr, 10}}) {
    const DecodeResult r = d.Decode(data, size, 0.0, &f, nullptr);
    EXPECT_TRUE(r.flags & kDecodeNotAMap);
    EXPECT_FALSE(r.ok());
    EXPECT_TRUE(AllNaN(f.joint_position));
  }
  EXPECT_EQ(d.counters().packets, 4u);
  EXPECT_EQ(d.counters().packets_with_errors, 4u);
}

// A packet cut off inside the Temperature array: the keys before it decode, the cut key and
// everything after it are NaN, and the packet is flagged malformed.
GTEST_TEST(DecoderTest, TruncatedPacketKeepsCompleteKeys) {
  const std::vector<std::uint8_t> full = PackMap(FullMap());
  const char* key = "Temperature";
  const auto at = std::search(full.begin(), full.end(), key, key + std::strlen(key));
  ASSERT_NE(at, full.end());
  const std::vector<std::uint8_t> cut(full.begin(), at + 30);
  SensorFrame f;
  LolaSensors s;
  const DecodeResult r = DecodeBytes(cut, &f, &s);
  EXPECT_TRUE(r.flags & kDecodeMalformed);
  EXPECT_TRUE(r.bad_keys & Bit(SensorKey::kTemperature));
  EXPECT_EQ(f.joint_position[3], TestValue(0, 3));
  EXPECT_EQ(s.stiffness[3], TestValue(1, 3));
  EXPECT_TRUE(AllNaN(s.temperature));
  EXPECT_TRUE(AllNaN(f.joint_temperature));
  EXPECT_TRUE(AllNaN(f.accelerometer));
}

// Zero padding after the map (LoLA-sized reads of a shorter packet) is ignored.
GTEST_TEST(DecoderTest, PaddingIsIgnored) {
  auto m = FullMap();
  Erase(&m, "Sonar");
  const std::vector<std::uint8_t> unpadded = PackMap(m);
  const std::vector<std::uint8_t> padded = PackMap(m, kSensorPacketSize);
  ASSERT_GT(padded.size(), unpadded.size());
  SensorFrame f;
  LolaSensors s;
  const DecodeResult r = DecodeBytes(padded, &f, &s);
  EXPECT_EQ(r.missing_keys, Bit(SensorKey::kSonar));
  EXPECT_EQ(r.bytes_used, unpadded.size());
}

// The emulator's packer (msgpack-cxx) and the decoder are inverse: SensorFrame and LolaSensors
// survive the trip to float32 precision, for both Status encodings and both Battery orders.
GTEST_TEST(DecoderTest, InverseOfTheEmulatorsPacker) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  SensorFrame in;
  LolaSensors sin;
  StandingSensors({}, 9.81, 5.3, &in, &sin);
  for (double& v : in.joint_position) v = u(rng);
  for (double& v : in.accelerometer) v = 5 * u(rng);
  for (double& v : in.gyroscope) v = u(rng);
  for (double& v : sin.current) v = u(rng);
  sin.status[3] = 2;
  sin.battery = {0.5, 128.0, -0.75, 35.0};
  for (bool as_float : {false, true}) {
    for (BatteryOrder order : {BatteryOrder::kChargeStatusCurrentTemperature,
                               BatteryOrder::kChargeCurrentStatusTemperature}) {
      SensorPacketOptions options;
      options.status_as_float = as_float;
      options.conventions.battery_order = order;
      options.pad_to = 0;
      const std::vector<std::uint8_t> b = PackSensorPacket(in, sin, options);
      SensorFrame out;
      LolaSensors sout;
      Decoder d(options.conventions);
      const DecodeResult r = d.Decode(b.data(), b.size(), 2.0, &out, &sout);
      ASSERT_TRUE(r.ok()) << r.flags;
      for (int j = 0; j < kNumLolaJoints; ++j) {
        EXPECT_EQ(out.joint_position[j], F32(in.joint_position[j]));
        EXPECT_EQ(sout.current[j], F32(sin.current[j]));
        EXPECT_EQ(sout.status[j], sin.status[j]);
      }
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(out.accelerometer[i], F32(in.accelerometer[i]));
        EXPECT_EQ(out.gyroscope[i], F32(in.gyroscope[i]));
      }
      EXPECT_EQ(sout.battery.status, sin.battery.status);
      EXPECT_EQ(sout.battery.current, sin.battery.current);
      EXPECT_STREQ(sout.robot_config.head_id.data(), sin.robot_config.head_id.data());
    }
  }
}

// Decode does not allocate: 1000 decodes of a full packet add no heap allocation.
GTEST_TEST(DecoderTest, NoAllocation) {
  const std::vector<std::uint8_t> b = PackMap(FullMap());
  Decoder d;
  SensorFrame f;
  LolaSensors s;
  const long before = lipmwalk::testing::AllocationCount();
  for (int k = 0; k < 1000; ++k) d.Decode(b.data(), b.size(), k * 0.012, &f, &s);
  EXPECT_EQ(lipmwalk::testing::AllocationCount() - before, 0);
  EXPECT_EQ(d.counters().packets, 1000u);
}

// Invariants of any result: a key is never both missing and bad, the summary flags match the
// key sets, every missing or bad key's fields are NaN, and the cursor stayed in the buffer.
void CheckInvariants(const DecodeResult& r, const SensorFrame& f, const LolaSensors& s,
                     std::size_t size) {
  ASSERT_EQ(r.missing_keys & r.bad_keys, 0u);
  ASSERT_EQ((r.flags & kDecodeMissingKey) != 0, r.missing_keys != 0);
  ASSERT_EQ((r.flags & kDecodeBadValue) != 0, r.bad_keys != 0);
  ASSERT_LE(r.bytes_used, size);
  const std::uint32_t invalid = r.missing_keys | r.bad_keys;
  if (invalid & Bit(SensorKey::kPosition)) {
    ASSERT_TRUE(AllNaN(f.joint_position));
  }
  if (invalid & Bit(SensorKey::kAccelerometer)) {
    ASSERT_TRUE(AllNaN(f.accelerometer));
  }
  if (invalid & Bit(SensorKey::kGyroscope)) {
    ASSERT_TRUE(AllNaN(f.gyroscope));
  }
  if (invalid & Bit(SensorKey::kAngles)) {
    ASSERT_TRUE(AllNaN(f.torso_angles));
  }
  if (invalid & Bit(SensorKey::kFsr)) {
    ASSERT_TRUE(AllNaN(f.fsr));
  }
  if (invalid & Bit(SensorKey::kStatus)) {
    ASSERT_TRUE(AllNaN(s.status));
  }
  if (invalid & Bit(SensorKey::kTouch)) {
    ASSERT_TRUE(AllNaN(s.touch));
  }
  if (invalid & Bit(SensorKey::kRobotConfig)) {
    ASSERT_EQ(s.robot_config.body_id[0], '\0');
  }
}

// Fuzz: random byte strings and random mutations (byte flips, insertions, deletions, cuts) of a
// valid packet never crash the decoder and always give a result that keeps the invariants. Each
// input sits in an exactly-sized vector so that an overread would be caught by ASan.
GTEST_TEST(DecoderTest, FuzzRandomBytesAndMutations) {
  std::mt19937 rng(1234567);
  std::uniform_int_distribution<int> byte(0, 255);
  Decoder d;
  SensorFrame f;
  LolaSensors s;
  for (int trial = 0; trial < 5000; ++trial) {
    std::vector<std::uint8_t> b(std::uniform_int_distribution<int>(0, 1200)(rng));
    for (auto& x : b) x = static_cast<std::uint8_t>(byte(rng));
    if (trial % 3 == 0 && !b.empty()) b[0] = static_cast<std::uint8_t>(0x80 | (b[0] & 0x0f));
    const DecodeResult r = d.Decode(b.data(), b.size(), 0.0, &f, &s);
    CheckInvariants(r, f, s, b.size());
  }
  const std::vector<std::uint8_t> valid = PackMap(FullMap());
  int still_ok = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<std::uint8_t> b = valid;
    const int mutations = std::uniform_int_distribution<int>(1, 8)(rng);
    for (int k = 0; k < mutations && !b.empty(); ++k) {
      const std::size_t at = std::uniform_int_distribution<std::size_t>(0, b.size() - 1)(rng);
      switch (std::uniform_int_distribution<int>(0, 3)(rng)) {
        case 0:
          b[at] = static_cast<std::uint8_t>(byte(rng));
          break;
        case 1:
          b.insert(b.begin() + at, static_cast<std::uint8_t>(byte(rng)));
          break;
        case 2:
          b.erase(b.begin() + at);
          break;
        case 3:
          b.resize(at);
          break;
      }
    }
    const DecodeResult r = d.Decode(b.data(), b.size(), 0.0, &f, &s);
    CheckInvariants(r, f, s, b.size());
    if (r.ok()) ++still_ok;
  }
  // some mutations only change float bits, so some packets stay valid: the fuzzer exercised both
  EXPECT_GT(still_ok, 0);
  EXPECT_GT(d.counters().packets_with_errors, 0u);
}

}  // namespace
}  // namespace lipmwalk::lola
