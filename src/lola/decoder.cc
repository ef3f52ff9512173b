#include "lola/decoder.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "lola/msgpack_reader.h"

namespace lipmwalk::lola {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::uint32_t kAllKeys = (1u << kNumSensorKeys) - 1;
// AccelerometerContradictsAngles: "upright" by Angles, and "pointing down" for the specific force
constexpr double kUprightAngle = 0.5;            // [rad]
constexpr double kDownwardSpecificForce = -4.9;  // [m/s^2], half of gravity

template <std::size_t N>
void FillNaN(std::array<double, N>* a) {
  a->fill(kNaN);
}

// Index of a sensor key given as msgpack string bytes, or -1.
int FindKey(const std::uint8_t* s, std::uint32_t length) {
  for (int k = 0; k < kNumSensorKeys; ++k) {
    const char* name = kSensorKeys[k].name;
    if (std::strlen(name) == length && std::memcmp(name, s, length) == 0) return k;
  }
  return -1;
}

// After `item` was read as a header, skips what belongs to it (a container's elements).
void SkipContents(const MsgpackItem& item, MsgpackReader* reader) {
  if (item.type == MsgpackItem::Type::kArray) reader->Skip(item.length);
  if (item.type == MsgpackItem::Type::kMap) reader->Skip(2ull * item.length);
}

// Reads an array of exactly `length` numbers into values[0..length). Returns false when the value
// is not such an array (the cursor is after the value unless the input is malformed).
bool ReadNumbers(MsgpackReader* reader, int length, bool accept_bool, double* values) {
  MsgpackItem item;
  if (!reader->Next(&item)) return false;
  if (item.type != MsgpackItem::Type::kArray) {
    SkipContents(item, reader);
    return false;
  }
  if (item.length != static_cast<std::uint32_t>(length)) {
    reader->Skip(item.length);
    return false;
  }
  bool good = true;
  for (int k = 0; k < length; ++k) {
    if (!reader->ReadNumber(&values[k], accept_bool)) {
      if (!reader->ok()) return false;
      good = false;  // keep reading so that the cursor ends after the array
    }
  }
  return good;
}

// Copies a msgpack string into a NUL-terminated fixed array, truncating.
void CopyText(const MsgpackItem& item, RobotConfig::Text* text) {
  const std::size_t n = std::min<std::size_t>(item.length, kRobotConfigChars);
  if (n > 0) std::memcpy(text->data(), item.data, n);
  (*text)[n] = '\0';
}

// Reads RobotConfig: an array of four strings. Anything else (a non-string entry, another
// length, a cut-off packet) leaves *config empty and returns false.
bool ReadRobotConfig(MsgpackReader* reader, RobotConfig* config) {
  *config = RobotConfig{};
  MsgpackItem item;
  if (!reader->Next(&item)) return false;
  if (item.type != MsgpackItem::Type::kArray) {
    SkipContents(item, reader);
    return false;
  }
  if (item.length != static_cast<std::uint32_t>(Spec(SensorKey::kRobotConfig).length)) {
    reader->Skip(item.length);
    return false;
  }
  RobotConfig parsed;
  RobotConfig::Text* texts[4] = {&parsed.body_id, &parsed.body_version, &parsed.head_id,
                                 &parsed.head_version};
  bool good = true;
  for (RobotConfig::Text* text : texts) {
    MsgpackItem s;
    if (!reader->Next(&s)) return false;
    if (s.type == MsgpackItem::Type::kStr) {
      CopyText(s, text);
    } else {
      SkipContents(s, reader);
      good = false;
    }
  }
  if (good && reader->ok()) *config = parsed;
  return good && reader->ok();
}

template <std::size_t N>
void Assign(const double* values, bool good, std::array<double, N>* out) {
  for (std::size_t k = 0; k < N; ++k) (*out)[k] = good ? values[k] : kNaN;
}

}  // namespace

BatteryState BatteryFromLola(const std::array<double, 4>& v, BatteryOrder order) {
  if (order == BatteryOrder::kChargeCurrentStatusTemperature) return {v[0], v[2], v[1], v[3]};
  return {v[0], v[1], v[2], v[3]};
}

std::array<double, 4> BatteryToLola(const BatteryState& b, BatteryOrder order) {
  if (order == BatteryOrder::kChargeCurrentStatusTemperature) {
    return {b.charge, b.current, b.status, b.temperature};
  }
  return {b.charge, b.status, b.current, b.temperature};
}

bool AccelerometerContradictsAngles(const std::array<double, 3>& accelerometer,
                                    const std::array<double, 2>& torso_angles) {
  // NaN compares false everywhere, so invalid values never raise the flag
  const bool upright =
      std::abs(torso_angles[0]) < kUprightAngle && std::abs(torso_angles[1]) < kUprightAngle;
  return upright && accelerometer[2] < kDownwardSpecificForce;
}

DecodeResult Decoder::Decode(const std::uint8_t* data, std::size_t size, double time,
                             SensorFrame* frame, LolaSensors* sensors) noexcept {
  DecodeResult r;
  SensorFrame f;
  f.time = time;
  FillNaN(&f.joint_position);
  FillNaN(&f.accelerometer);
  FillNaN(&f.gyroscope);
  FillNaN(&f.torso_angles);
  FillNaN(&f.fsr);
  LolaSensors s;
  FillNaN(&s.stiffness);
  FillNaN(&s.temperature);
  FillNaN(&s.current);
  FillNaN(&s.status);
  s.battery = {kNaN, kNaN, kNaN, kNaN};
  FillNaN(&s.touch);
  FillNaN(&s.sonar);

  MsgpackReader reader(data == nullptr ? reinterpret_cast<const std::uint8_t*>("") : data,
                       data == nullptr ? 0 : size);
  std::uint32_t seen = 0;
  MsgpackItem map;
  if (!reader.Next(&map) || map.type != MsgpackItem::Type::kMap) {
    r.flags |= kDecodeNotAMap;
  } else {
    for (std::uint32_t pair = 0; pair < map.length; ++pair) {
      MsgpackItem key;
      if (!reader.Next(&key)) break;
      if (key.type != MsgpackItem::Type::kStr) {
        r.flags |= kDecodeBadKeyType;
        SkipContents(key, &reader);
        reader.Skip();
        if (!reader.ok()) break;
        continue;
      }
      const int index = FindKey(key.data, key.length);
      if (index < 0) {
        ++r.unknown_keys;
        reader.Skip();
        if (!reader.ok()) break;
        continue;
      }
      const SensorKey k = static_cast<SensorKey>(index);
      if (seen & Bit(k)) r.flags |= kDecodeDuplicateKey;
      seen |= Bit(k);

      double v[kNumLolaJoints];
      bool good = false;
      switch (k) {
        case SensorKey::kRobotConfig:
          good = ReadRobotConfig(&reader, &s.robot_config);
          break;
        default:
          good = ReadNumbers(&reader, Spec(k).length, k == SensorKey::kTouch, v);
          break;
      }
      if (!reader.ok()) good = false;
      // a duplicate key overwrites the earlier value, good or bad
      r.bad_keys = good ? (r.bad_keys & ~Bit(k)) : (r.bad_keys | Bit(k));
      switch (k) {
        case SensorKey::kPosition:
          Assign(v, good, &f.joint_position);
          break;
        case SensorKey::kStiffness:
          Assign(v, good, &s.stiffness);
          break;
        case SensorKey::kTemperature:
          Assign(v, good, &s.temperature);
          break;
        case SensorKey::kCurrent:
          Assign(v, good, &s.current);
          break;
        case SensorKey::kStatus:
          Assign(v, good, &s.status);
          break;
        case SensorKey::kAccelerometer: {
          std::array<double, 3> raw;
          Assign(v, good, &raw);
          f.accelerometer = ApplySigns(conventions_.accelerometer_sign, raw);
          break;
        }
        case SensorKey::kGyroscope: {
          std::array<double, 3> raw;
          Assign(v, good, &raw);
          f.gyroscope = ApplySigns(conventions_.gyroscope_sign, raw);
          break;
        }
        case SensorKey::kAngles:
          Assign(v, good, &f.torso_angles);
          break;
        case SensorKey::kFsr:
          Assign(v, good, &f.fsr);
          break;
        case SensorKey::kTouch:
          Assign(v, good, &s.touch);
          break;
        case SensorKey::kBattery: {
          std::array<double, 4> raw;
          Assign(v, good, &raw);
          s.battery = BatteryFromLola(raw, conventions_.battery_order);
          break;
        }
        case SensorKey::kSonar:
          Assign(v, good, &s.sonar);
          break;
        case SensorKey::kRobotConfig:
          break;
      }
      if (!reader.ok()) break;
    }
    if (!reader.ok()) r.flags |= kDecodeMalformed;
    r.bytes_used = reader.offset();
  }

  r.missing_keys = kAllKeys & ~seen;
  if (r.missing_keys != 0) r.flags |= kDecodeMissingKey;
  if (r.bad_keys != 0) r.flags |= kDecodeBadValue;
  if (r.unknown_keys > 0) r.flags |= kDecodeUnknownKey;
  if (AccelerometerContradictsAngles(f.accelerometer, f.torso_angles)) {
    r.flags |= kDecodeAccelerometerSuspect;
  }

  ++counters_.packets;
  if (!r.ok()) ++counters_.packets_with_errors;
  counters_.unknown_keys += static_cast<std::uint64_t>(r.unknown_keys);
  if (r.flags & kDecodeAccelerometerSuspect) ++counters_.accelerometer_suspect;
  f.joint_temperature = s.temperature;  // the engine's heat relief reads them (sensor_frame.h)
  if (frame != nullptr) *frame = f;
  if (sensors != nullptr) *sensors = s;
  return r;
}

}  // namespace lipmwalk::lola
