#include "eval/scenarios.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "config/params_yaml.h"

namespace lipmwalk::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kStopS = 3.0;  // after the final stand request, to come to rest [s]

std::string Header(const std::string& what, std::uint64_t seed, double duration, bool closed_loop,
                   const std::string& params_yaml) {
  return "# lipmwalk-eval: " + what + "\nduration_s: " + YamlNumber(duration) +
         "\nseed: " + std::to_string(seed) +
         "\nnoise: default\nclosed_loop: " + (closed_loop ? "true" : "false") +
         "\nparams: " + params_yaml + "\ncommands:\n" + "  - {t: 0, mode: stand}\n";
}

std::string SpeedCommand(double t, const Pose2& v) {
  return "  - {t: " + YamlNumber(t) + ", mode: speed, vx: " + YamlNumber(v.x) +
         ", vy: " + YamlNumber(v.y) + ", vtheta: " + YamlNumber(v.theta) + "}\n";
}

std::string TargetCommand(double t, const Pose2& target, double ratio) {
  return "  - {t: " + YamlNumber(t) + ", mode: target, x: " + YamlNumber(target.x) +
         ", y: " + YamlNumber(target.y) + ", theta: " + YamlNumber(target.theta) +
         ", speed_ratio: " + YamlNumber(ratio) + "}\n";
}

// The speed a target is walked at, and the ratio that asks for it.
struct TargetPace {
  double ratio;      // speed_ratio in (0, 1]
  double speed;      // forward [m/s]
  double turn_rate;  // [rad/s]
};

TargetPace Pace(double speed, const SpeedLimits& limits) {
  const double fwd = limits.configured[static_cast<int>(Direction::kForward)];
  const double turn = limits.configured[static_cast<int>(Direction::kTurning)];
  const double ratio = fwd > 0.0 ? std::clamp(speed / fwd, 1e-3, 1.0) : 1.0;
  return {ratio, ratio * fwd, ratio * turn};
}

// 1.5 times the nominal duration plus 3 s: time for accelerating, decelerating and phases
// longer than nominal before the next target is sent.
double Allowance(double nominal) { return 1.5 * nominal + 3.0; }

// Rewrites every number of a YAML tree in its shortest text that reads back as the same double
// (0.262 rather than 0.26200000000000001).
void ShortestNumbers(YAML::Node node) {
  if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) ShortestNumbers(it->second);
    return;
  }
  if (!node.IsScalar()) return;
  const std::string& text = node.Scalar();
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) return;  // not a number: keep
  for (int digits = 1; digits <= 17; ++digits) {
    char buf[40];
    std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) {
      node = std::string(buf);
      return;
    }
  }
}

}  // namespace

const char* LimitKey(Direction direction) {
  switch (direction) {
    case Direction::kForward:
      return "planner.max_speed_forward";
    case Direction::kBackward:
      return "planner.max_speed_backward";
    case Direction::kSideways:
      return "planner.max_speed_sideways";
    case Direction::kTurning:
      return "planner.max_turn_rate";
  }
  return "?";
}

const char* StepLimitKey(Direction direction) {
  switch (direction) {
    case Direction::kForward:
      return "planner.max_step_forward";
    case Direction::kBackward:
      return "planner.max_step_backward";
    case Direction::kSideways:
      return "planner.max_step_sideways";
    case Direction::kTurning:
      return "planner.max_step_turn";
  }
  return "?";
}

Params RampParams(const Params& params, Direction direction) {
  Params raised = params;
  bool found = false;
  VisitParams(raised, [&](const char* key, auto& value, ParamRange range, const char*) {
    if (std::string(key) != StepLimitKey(direction)) return;
    using T = std::decay_t<decltype(value)>;
    value = static_cast<T>(std::min(2.0 * static_cast<double>(value), range.max));
    found = true;
  });
  if (!found) {
    throw std::runtime_error(std::string("lipmwalk-eval: the engine has no parameter ") +
                             StepLimitKey(direction));
  }
  return raised;
}

SpeedLimits ReadSpeedLimits(const Params& params) {
  SpeedLimits limits;
  std::array<bool, kNumDirections> found{};
  Params copy = params;  // VisitParams visits mutable references
  VisitParams(copy, [&](const char* key, auto& value, ParamRange range, const char*) {
    for (int d = 0; d < kNumDirections; ++d) {
      if (std::string(key) == LimitKey(static_cast<Direction>(d))) {
        limits.configured[d] = static_cast<double>(value);
        limits.range_max[d] = range.max;
        found[d] = true;
      }
    }
  });
  for (int d = 0; d < kNumDirections; ++d) {
    if (!found[d]) {
      throw std::runtime_error(std::string("lipmwalk-eval: the engine has no parameter ") +
                               LimitKey(static_cast<Direction>(d)));
    }
  }
  return limits;
}

double RampLimit(const SpeedLimits& limits, Direction direction) {
  const int d = static_cast<int>(direction);
  return std::min(2.0 * limits.configured[d], limits.range_max[d]);
}

Pose2 DirectionSpeed(Direction direction, double v) {
  switch (direction) {
    case Direction::kForward:
      return {v, 0.0, 0.0};
    case Direction::kBackward:
      return {-v, 0.0, 0.0};
    case Direction::kSideways:
      return {0.0, v, 0.0};
    case Direction::kTurning:
      return {0.0, 0.0, v};
  }
  return {};
}

std::string ParamsYaml(const Params& params, const std::string& key, double value) {
  YAML::Node root = YAML::Load(config::ParamsToYaml(params));
  ShortestNumbers(root);
  if (!key.empty()) {
    // walk down the dotted key; every part must exist
    std::vector<YAML::Node> path = {root};
    std::size_t begin = 0;
    while (true) {
      const std::size_t dot = key.find('.', begin);
      const std::string part = key.substr(begin, dot == std::string::npos ? dot : dot - begin);
      const YAML::Node child = path.back()[part];
      if (!child) throw std::runtime_error("ParamsYaml: " + key + " is not a parameter");
      if (dot == std::string::npos) {
        path.back()[part] = YamlNumber(value);
        break;
      }
      path.push_back(child);
      begin = dot + 1;
    }
  }
  YAML::Emitter out;
  out.SetMapFormat(YAML::Flow);
  out.SetSeqFormat(YAML::Flow);
  out << root;
  return out.c_str();
}

std::string YamlNumber(double v) {
  if (std::abs(v) < 1e-12) v = 0.0;  // never "-0"
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.12g", v);
  return buf;
}

RunSpec WalkRun(const std::string& name, const std::string& group, const Pose2& speed,
                const std::string& params_yaml, std::uint64_t seed) {
  RunSpec spec;
  spec.name = name;
  spec.group = group;
  const double end = kStandS + kAccelS + kMeasureS;
  spec.yaml = Header(name, seed, end, true, params_yaml) + SpeedCommand(kStandS, speed);
  spec.window_from_s = end - kMeasureS;
  spec.window_to_s = end;
  return spec;
}

const char* PushAxisName(PushAxis axis) {
  switch (axis) {
    case PushAxis::kLateral:
      return "lateral";
    case PushAxis::kForward:
      return "forward";
    case PushAxis::kBackward:
      return "backward";
  }
  return "?";
}

double PushTime() { return kStandS + kPushAfterS; }

RunSpec PushRun(const std::string& name, PushAxis axis, double impulse_Ns, double walk_speed,
                bool closed_loop, const std::string& params_yaml, std::uint64_t seed) {
  RunSpec spec;
  spec.name = name;
  spec.group = "push";
  const double t_push = PushTime();
  // the push waits for its gait phase (at most one step cycle): the run leaves room for that
  const double end = t_push + kPushTriggerWindowS + kPushDurationS + kAfterPushS;
  std::array<double, 3> J{};
  switch (axis) {
    case PushAxis::kLateral:
      J[1] = impulse_Ns;
      break;
    case PushAxis::kForward:
      J[0] = impulse_Ns;
      break;
    case PushAxis::kBackward:
      J[0] = -impulse_Ns;
      break;
  }
  spec.yaml = Header(name, seed, end, closed_loop, params_yaml) +
              SpeedCommand(kStandS, {walk_speed, 0.0, 0.0}) +
              "pushes:\n  - {t: " + YamlNumber(t_push) + ", impulse_Ns: [" + YamlNumber(J[0]) +
              ", " + YamlNumber(J[1]) + ", " + YamlNumber(J[2]) +
              "], duration_s: " + YamlNumber(kPushDurationS) + ", at_support: " + kPushAtSupport +
              ", at_phase: " + YamlNumber(kPushAtPhase) + "}\n";
  spec.sample_time_s = t_push;
  return spec;
}

RunSpec StraightCourse(const std::string& name, double length, double speed,
                       const std::string& params_yaml, std::uint64_t seed) {
  RunSpec spec;
  spec.name = name;
  spec.group = "odometry";
  const double t_stop = kStandS + length / speed;
  spec.yaml = Header(name, seed, t_stop + kStopS, true, params_yaml) +
              SpeedCommand(kStandS, {speed, 0.0, 0.0}) + "  - {t: " + YamlNumber(t_stop) +
              ", mode: stand}\n";
  return spec;
}

std::array<double, 2> LCourseTimes(double length, double speed, const SpeedLimits& limits) {
  const TargetPace pace = Pace(speed, limits);
  const double t_turn = kStandS + Allowance(0.6 * length / pace.speed);
  // a robot configured not to turn gets 10 s for the turn it will not make
  const double turn_s = pace.turn_rate > 0.0 ? 0.5 * kPi / pace.turn_rate : 10.0;
  const double t_last = t_turn + Allowance(turn_s);
  return {t_turn, t_last};
}

RunSpec LCourse(const std::string& name, double length, double speed, const SpeedLimits& limits,
                const std::string& params_yaml, std::uint64_t seed) {
  RunSpec spec;
  spec.name = name;
  spec.group = "odometry";
  const TargetPace pace = Pace(speed, limits);
  const std::array<double, 2> t = LCourseTimes(length, speed, limits);
  const double t_stop = t[1] + Allowance(0.4 * length / pace.speed);
  spec.yaml = Header(name, seed, t_stop + kStopS, true, params_yaml) +
              TargetCommand(kStandS, {0.6 * length, 0.0, 0.0}, pace.ratio) +
              TargetCommand(t[0], {0.0, 0.0, 0.5 * kPi}, pace.ratio) +
              TargetCommand(t[1], {0.4 * length, 0.0, 0.0}, pace.ratio) +
              "  - {t: " + YamlNumber(t_stop) + ", mode: stand}\n";
  return spec;
}

}  // namespace lipmwalk::eval
