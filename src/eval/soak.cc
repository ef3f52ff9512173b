#include "eval/soak.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "core/body/nao_data.h"
#include "eval/run_pool.h"
#include "lipmwalk/joints.h"
#include "lipmwalk/motion_output.h"
#include "sim/json.h"
#include "sim/runner.h"
#include "sim/scenario.h"

namespace lipmwalk::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// SplitMix64: a small, portable generator (std::uniform_real_distribution is not specified
// bit for bit across standard libraries; the timeline must be reproducible from the seed).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed ^ 0x6a09e667f3bcc909ULL) {}
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  int Int(int lo, int hi) { return lo + static_cast<int>(Uniform() * (hi - lo + 1)); }  // [lo, hi]

 private:
  std::uint64_t state_;
};

// Uniform in the unit ball, by rejection.
std::array<double, 3> InBall(Rng* rng) {
  while (true) {
    const std::array<double, 3> u = {rng->Uniform(-1, 1), rng->Uniform(-1, 1), rng->Uniform(-1, 1)};
    if (u[0] * u[0] + u[1] * u[1] + u[2] * u[2] <= 1.0) return u;
  }
}

double Limit(const SpeedLimits& l, Direction d) { return l.configured[static_cast<int>(d)]; }

double Ratio(double v, double limit) { return limit > 0.0 ? v / limit : (v != 0.0 ? 1e9 : 0.0); }

std::string Num(double v) { return YamlNumber(v); }

std::string CommandYaml(double t, const WalkRequest& r) {
  std::string s = "  - {t: " + Num(t) + ", mode: ";
  switch (r.mode) {
    case WalkRequest::Mode::kStand:
      return s + "stand}\n";
    case WalkRequest::Mode::kSpeed:
      return s + "speed, vx: " + Num(r.speed.x) + ", vy: " + Num(r.speed.y) +
             ", vtheta: " + Num(r.speed.theta) + "}\n";
    case WalkRequest::Mode::kTarget:
      return s + "target, x: " + Num(r.target.x) + ", y: " + Num(r.target.y) +
             ", theta: " + Num(r.target.theta) + ", speed_ratio: " + Num(r.target_speed_ratio) +
             "}\n";
    case WalkRequest::Mode::kSteps: {
      s += "steps, steps: [";
      for (int i = 0; i < r.num_steps; ++i) {
        const Pose2& p = r.steps[i].step;
        s += std::string(i ? ", " : "") + "[" + Num(p.x) + ", " + Num(p.y) + ", " + Num(p.theta) +
             "]";
      }
      return s + "]}\n";
    }
  }
  return s + "stand}\n";
}

// Relative pose b in a's frame.
Pose2 Relative(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  const double dx = b.x - a.x, dy = b.y - a.y;
  return {c * dx + s * dy, -s * dx + c * dy, std::remainder(b.theta - a.theta, 2.0 * kPi)};
}

struct Sample {
  double t;
  Pose2 X_0T;
  int support_leg;
  double phase;
  int walk_state;
  std::array<double, 2> com_error;
  std::array<double, 2> torso;
};

const char* ModeName(WalkRequest::Mode m) {
  switch (m) {
    case WalkRequest::Mode::kStand:
      return "stand";
    case WalkRequest::Mode::kSpeed:
      return "speed";
    case WalkRequest::Mode::kTarget:
      return "target";
    case WalkRequest::Mode::kSteps:
      return "steps";
  }
  return "?";
}

std::string JsonNum(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

std::string RequestJson(const SoakCommand& c) {
  const WalkRequest& r = c.request;
  std::string s = "{\"t\": " + JsonNum(c.t) + ", \"mode\": \"" + ModeName(r.mode) + "\"";
  switch (r.mode) {
    case WalkRequest::Mode::kSpeed:
      s += ", \"speed\": [" + JsonNum(r.speed.x) + ", " + JsonNum(r.speed.y) + ", " +
           JsonNum(r.speed.theta) + "]";
      break;
    case WalkRequest::Mode::kTarget:
      s += ", \"target\": [" + JsonNum(r.target.x) + ", " + JsonNum(r.target.y) + ", " +
           JsonNum(r.target.theta) + "], \"speed_ratio\": " + JsonNum(r.target_speed_ratio);
      break;
    case WalkRequest::Mode::kSteps:
      s += ", \"steps\": [";
      for (int i = 0; i < r.num_steps; ++i) {
        const Pose2& p = r.steps[i].step;
        s += std::string(i ? ", " : "") + "[" + JsonNum(p.x) + ", " + JsonNum(p.y) + ", " +
             JsonNum(p.theta) + "]";
      }
      s += "]";
      break;
    case WalkRequest::Mode::kStand:
      break;
  }
  return s + "}";
}

std::string RequestWords(const SoakCommand& c) {
  const WalkRequest& r = c.request;
  char buf[160];
  switch (r.mode) {
    case WalkRequest::Mode::kSpeed:
      std::snprintf(buf, sizeof(buf), "speed (%.3f, %.3f, %.2f)", r.speed.x, r.speed.y,
                    r.speed.theta);
      return buf;
    case WalkRequest::Mode::kTarget:
      std::snprintf(buf, sizeof(buf), "target (%.2f, %.2f, %.2f) x%.2f", r.target.x, r.target.y,
                    r.target.theta, r.target_speed_ratio);
      return buf;
    case WalkRequest::Mode::kSteps:
      std::snprintf(buf, sizeof(buf), "steps (%d)", r.num_steps);
      return buf;
    case WalkRequest::Mode::kStand:
      break;
  }
  return "stand";
}

double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace

StepLimits ReadStepLimits(const Params& params) {
  StepLimits s;
  s.forward = params.planner.max_step_forward;
  s.backward = params.planner.max_step_backward;
  s.sideways = params.planner.max_step_sideways;
  s.turn = params.planner.max_step_turn;
  return s;
}

double SpeedRegionNorm(const SpeedLimits& l, const Pose2& v) {
  const double vx_max = v.x >= 0.0 ? Limit(l, Direction::kForward) : Limit(l, Direction::kBackward);
  return std::sqrt(std::pow(Ratio(v.x, vx_max), 2) +
                   std::pow(Ratio(v.y, Limit(l, Direction::kSideways)), 2) +
                   std::pow(Ratio(v.theta, Limit(l, Direction::kTurning)), 2));
}

SoakTimeline DrawTimeline(const SpeedLimits& limits, const StepLimits& steps, double duration_s,
                          bool pushes, std::uint64_t seed) {
  if (!(duration_s > 0.0)) throw std::invalid_argument("DrawTimeline: duration_s must be > 0");
  Rng rng(seed);
  SoakTimeline tl;
  tl.duration_s = duration_s;
  tl.commands.push_back(SoakCommand{});  // stand at 0
  Pose2 last_speed;
  bool have_speed = false;
  std::uint32_t id = 1;
  for (double t = rng.Uniform(kSoakCommandMinS, kSoakCommandMaxS); t < duration_s;
       t += rng.Uniform(kSoakCommandMinS, kSoakCommandMaxS)) {
    SoakCommand c;
    c.t = t;
    c.request.id = ++id;
    const double u = rng.Uniform();
    if (u < 0.60) {
      c.request.mode = WalkRequest::Mode::kSpeed;
      Pose2 v;
      if (have_speed && rng.Uniform() < kSoakReversalShare) {
        v = {-last_speed.x, -last_speed.y, -last_speed.theta};
        const double n = SpeedRegionNorm(limits, v);
        if (n > 1.0) v = {v.x / n, v.y / n, v.theta / n};
        c.reversal = true;
      } else {
        const std::array<double, 3> b = InBall(&rng);
        v.x = b[0] * (b[0] >= 0.0 ? Limit(limits, Direction::kForward)
                                  : Limit(limits, Direction::kBackward));
        v.y = b[1] * Limit(limits, Direction::kSideways);
        v.theta = b[2] * Limit(limits, Direction::kTurning);
      }
      c.request.speed = v;
      last_speed = v;
      have_speed = true;
    } else if (u < 0.85) {
      c.request.mode = WalkRequest::Mode::kTarget;
      const double r = kSoakTargetRadiusM * std::sqrt(rng.Uniform());
      const double a = rng.Uniform(-kPi, kPi);
      c.request.target = {r * std::cos(a), r * std::sin(a), rng.Uniform(-kPi, kPi)};
      c.request.target_speed_ratio = rng.Uniform(0.3, 1.0);
    } else if (u < 0.95) {
      c.request.mode = WalkRequest::Mode::kStand;
    } else {
      c.request.mode = WalkRequest::Mode::kSteps;
      c.request.num_steps = rng.Int(2, 6);
      for (int i = 0; i < c.request.num_steps; ++i) {
        const std::array<double, 3> b = InBall(&rng);
        c.request.steps[i].step = {b[0] * (b[0] >= 0.0 ? steps.forward : steps.backward),
                                   b[1] * steps.sideways, b[2] * steps.turn};
      }
    }
    tl.commands.push_back(c);
  }
  if (pushes) {
    for (double t = rng.Uniform(kSoakPushMinS, kSoakPushMaxS); t < duration_s;
         t += rng.Uniform(kSoakPushMinS, kSoakPushMaxS)) {
      const double J = rng.Uniform(kSoakPushMinNs, kSoakPushMaxNs);
      const double a = rng.Uniform(-kPi, kPi);
      const SoakCommand& c = tl.commands[CommandIndexAt(tl, t)];
      if (c.request.mode == WalkRequest::Mode::kStand) continue;  // pushes only while walking
      if (t + kSoakPushDurationS >= duration_s) continue;
      sim::Push p;
      p.t = t;
      p.impulse = {J * std::cos(a), J * std::sin(a), 0.0};
      p.duration = kSoakPushDurationS;
      tl.pushes.push_back(p);
    }
  }
  return tl;
}

std::vector<Pose2> RegionGridPoints(const SpeedLimits& limits) {
  std::vector<Pose2> points;
  for (int a = -1; a <= 1; ++a) {
    for (int b = -1; b <= 1; ++b) {
      for (int c = -1; c <= 1; ++c) {
        if (a == 0 && b == 0 && c == 0) continue;
        const double n = std::sqrt(static_cast<double>(a * a + b * b + c * c));
        for (const double r : kGridRadii) {
          const double vx_max =
              a >= 0 ? Limit(limits, Direction::kForward) : Limit(limits, Direction::kBackward);
          points.push_back({r * a / n * vx_max, r * b / n * Limit(limits, Direction::kSideways),
                            r * c / n * Limit(limits, Direction::kTurning)});
        }
      }
    }
  }
  return points;
}

SoakTimeline GridTimeline(const SpeedLimits& limits, const Pose2& v) {
  SoakTimeline tl;
  tl.duration_s = 2.0 * kGridHoldS;
  SoakCommand hold;
  hold.t = 0.0;
  hold.request.mode = WalkRequest::Mode::kSpeed;
  hold.request.id = 2;
  hold.request.speed = v;
  SoakCommand back = hold;
  back.t = kGridHoldS;
  back.request.id = 3;
  back.reversal = true;
  Pose2 r{-v.x, -v.y, -v.theta};
  const double n = SpeedRegionNorm(limits, r);
  if (n > SpeedRegionNorm(limits, v) && n > 0.0) {
    const double s = SpeedRegionNorm(limits, v) / n;  // the same norm as v
    r = {r.x * s, r.y * s, r.theta * s};
  }
  back.request.speed = r;
  tl.commands = {hold, back};
  return tl;
}

std::string CommandClass(const SpeedLimits& l, const WalkRequest& r) {
  if (r.mode != WalkRequest::Mode::kSpeed) return ModeName(r.mode);
  std::string parts;
  auto add = [&](const char* p) { parts += (parts.empty() ? "" : "+") + std::string(p); };
  const Pose2& v = r.speed;
  if (std::abs(Ratio(v.x, Limit(l, v.x >= 0 ? Direction::kForward : Direction::kBackward))) >=
      kSoakSignificantShare) {
    add(v.x >= 0.0 ? "fwd" : "back");
  }
  if (std::abs(Ratio(v.y, Limit(l, Direction::kSideways))) >= kSoakSignificantShare) {
    add(v.y >= 0.0 ? "left" : "right");
  }
  if (std::abs(Ratio(v.theta, Limit(l, Direction::kTurning))) >= kSoakSignificantShare) {
    add("turn");
  }
  return "speed " + (parts.empty() ? std::string("~0") : parts);
}

bool IsReversal(const SpeedLimits& l, const WalkRequest& a, const WalkRequest& b) {
  if (a.mode != WalkRequest::Mode::kSpeed || b.mode != WalkRequest::Mode::kSpeed) return false;
  const double lim[3] = {std::max(Limit(l, Direction::kForward), Limit(l, Direction::kBackward)),
                         Limit(l, Direction::kSideways), Limit(l, Direction::kTurning)};
  const double va[3] = {a.speed.x, a.speed.y, a.speed.theta};
  const double vb[3] = {b.speed.x, b.speed.y, b.speed.theta};
  for (int i = 0; i < 3; ++i) {
    const double s = kSoakSignificantShare * lim[i];
    if ((va[i] >= s && vb[i] <= -s) || (va[i] <= -s && vb[i] >= s)) return true;
  }
  return false;
}

int CommandIndexAt(const SoakTimeline& tl, double t) {
  int i = 0;
  for (int k = 0; k < static_cast<int>(tl.commands.size()); ++k) {
    if (tl.commands[k].t <= t) i = k;
  }
  return i;
}

std::string SegmentScenarioYaml(const SoakTimeline& tl, double from_s,
                                const std::string& variation_yaml, const std::string& params_yaml,
                                std::uint64_t noise_seed) {
  const double shift = kSoakSettleS - from_s;
  std::string s = "# lipmwalk-soak segment from game time " + Num(from_s) +
                  " s\nduration_s: " + Num(tl.duration_s + shift) +
                  "\nseed: " + std::to_string(noise_seed) + "\nnoise: default\n";
  if (!variation_yaml.empty()) s += "robot_variation: " + variation_yaml + "\n";
  s += "params: " + params_yaml + "\ncommands:\n  - {t: 0, mode: stand}\n";
  for (const SoakCommand& c : tl.commands) {
    if (c.t >= from_s && c.t + shift > 0.0) s += CommandYaml(c.t + shift, c.request);
  }
  bool any = false;
  for (const sim::Push& p : tl.pushes) {
    if (p.t < from_s) continue;
    if (!any) s += "pushes:\n";
    any = true;
    s += "  - {t: " + Num(p.t + shift) + ", impulse_Ns: [" + Num(p.impulse[0]) + ", " +
         Num(p.impulse[1]) + ", " + Num(p.impulse[2]) + "], duration_s: " + Num(p.duration) + "}\n";
  }
  return s;
}

std::string VariationYaml(const PopulationRobot& robot) {
  if (robot.kind == "profile") return "{profile: " + robot.name + "}";
  if (robot.kind == "random") {
    return "{random: {seed: " + std::to_string(robot.draw_seed) + ", spread: 1.0}}";
  }
  return "";
}

double SoakGameResult::falls_per_hour() const {
  return simulated_s > 0.0 ? static_cast<double>(falls.size()) * 3600.0 / simulated_s : 0.0;
}

SoakGameResult RunSoakGame(const PopulationRobot& robot, std::uint64_t game_seed,
                           const SoakOptions& options) {
  if (options.grid) {
    const SpeedLimits limits = ReadSpeedLimits(options.draw_params);
    const std::vector<Pose2> points = RegionGridPoints(limits);
    if (game_seed < 1 || game_seed > points.size()) {
      throw std::invalid_argument("RunSoakGame: no grid point " + std::to_string(game_seed));
    }
    return RunSoakTimeline(robot, GridTimeline(limits, points[game_seed - 1]), game_seed, options);
  }
  const SoakTimeline tl =
      DrawTimeline(ReadSpeedLimits(options.draw_params), ReadStepLimits(options.draw_params),
                   options.minutes * 60.0, options.pushes, game_seed);
  return RunSoakTimeline(robot, tl, game_seed, options);
}

SoakGameResult RunSoakTimeline(const PopulationRobot& robot, const SoakTimeline& tl,
                               std::uint64_t game_seed, const SoakOptions& options) {
  const SpeedLimits limits = ReadSpeedLimits(options.draw_params);
  const std::string params_yaml = ParamsYaml(options.params);
  const std::string variation = VariationYaml(robot);
  const body::RobotData& data = body::NaoData(body::RobotVersion::kV6);
  SoakGameResult g;
  g.robot = robot.name;
  g.robot_kind = robot.kind;
  g.seed = game_seed;
  double from = 0.0;
  for (int seg = 0; from < tl.duration_s - 1e-9; ++seg) {
    const std::string yaml =
        SegmentScenarioYaml(tl, from, variation, params_yaml, game_seed * 1000 + seg);
    const sim::Scenario scenario =
        sim::ParseScenario(yaml, "soak_" + RobotSlug(robot.name) + "_" + std::to_string(game_seed) +
                                     "_" + std::to_string(seg) + ".yaml");
    sim::RunOptions ro;
    ro.write_files = false;
    std::deque<Sample> ring;
    std::uint32_t planning_failures = 0;
    // the state 0.5 s before the fall and the speed over 0.5 s before that; a push up to 2 s
    // before the fall
    const std::size_t ring_max = static_cast<std::size_t>(2.6 / scenario.cycle_s) + 2;
    ro.on_cycle = [&](const sim::CycleRecord& c) {
      const MotionOutput& o = *c.output;
      bool finite = true, outside = false;
      for (int i = 0; i < kNumLolaJoints; ++i) {
        const double q = o.joint_target[i];
        if (!std::isfinite(q) || !std::isfinite(o.stiffness[i])) {
          finite = false;
          continue;
        }
        const body::JointData& j = data.joints[i];
        const double excess = std::max(j.q_min - q, q - j.q_max);
        if (excess > 1e-9) {
          outside = true;
          g.max_limit_excess_rad = std::max(g.max_limit_excess_rad, excess);
        }
      }
      if (!finite) ++g.nonfinite_outputs;
      if (outside) ++g.limit_violations;
      planning_failures = o.debug.planning_failures;
      Sample s{c.t,
               c.X_0T,
               static_cast<int>(o.support_leg),
               o.phase,
               static_cast<int>(o.state),
               {o.debug.com_measured[0] - o.debug.com_expected[0],
                o.debug.com_measured[1] - o.debug.com_expected[1]},
               {c.frame->torso_angles[0], c.frame->torso_angles[1]}};
      ring.push_back(s);
      if (ring.size() > ring_max) ring.pop_front();
    };
    const sim::RunResult r = sim::RunScenario(scenario, ro);
    ++g.segments;
    g.simulated_s += r.duration_s;
    g.cycles += r.cycles;
    g.planning_failures += planning_failures;
    if (r.max_joint_temperature_c > g.max_joint_temperature_c) {
      g.max_joint_temperature_c = r.max_joint_temperature_c;
      g.hottest_joint = r.hottest_joint;
    }
    if (!r.fell) break;
    SoakFall f;
    f.robot = robot.name;
    f.seed = game_seed;
    f.segment = seg;
    f.scenario_yaml = yaml;
    f.segment_fall_time_s = r.fall_time_s;
    f.hottest_joint = r.hottest_joint;
    f.max_joint_temperature_c = r.max_joint_temperature_c;
    const double game_t = from + std::max(0.0, r.fall_time_s - kSoakSettleS);
    f.game_time_s = game_t;
    const int idx = r.fall_time_s < kSoakSettleS ? -1 : CommandIndexAt(tl, game_t);
    if (idx >= 0) {
      f.command = tl.commands[idx];
      if (idx > 0) f.previous = tl.commands[idx - 1];
      f.since_command_s = game_t - f.command.t;
    } else {  // fell while settling: the segment's own stand
      f.command.t = from;
      f.since_command_s = r.fall_time_s;
    }
    f.command_class = CommandClass(limits, f.command.request);
    f.previous_class = CommandClass(limits, f.previous.request);
    f.reversal = IsReversal(limits, f.previous.request, f.command.request);
    const sim::Push* last_push = nullptr;
    for (const sim::Push& p : tl.pushes) {
      if (p.t >= from && p.t <= game_t && game_t - p.t <= 2.0) {
        f.pushed_before = true;
        last_push = &p;
      }
    }
    if (last_push != nullptr) {
      const double t_push = last_push->t - from + kSoakSettleS;  // segment time
      const Sample* at_push = nullptr;
      for (const Sample& s : ring) {
        if (s.t <= t_push + 1e-9) at_push = &s;
      }
      f.push_impulse_ns = std::hypot(last_push->impulse[0], last_push->impulse[1]);
      f.push_before_s = game_t - last_push->t;
      if (at_push != nullptr) {
        f.push_direction_rad = WrapAngle(std::atan2(last_push->impulse[1], last_push->impulse[0]) -
                                         at_push->X_0T.theta);
        f.push_support_leg = at_push->support_leg;
        f.push_phase = at_push->phase;
      }
    }
    // the state kSoakStateLeadS before the fall, the speed over the 0.5 s before that
    const double t_state = r.fall_time_s - kSoakStateLeadS;
    const Sample* at = nullptr;
    const Sample* earlier = nullptr;
    for (const Sample& s : ring) {
      if (s.t <= t_state + 1e-9) at = &s;
      if (s.t <= t_state - 0.5 + 1e-9) earlier = &s;
    }
    if (at != nullptr) {
      f.before.t = at->t;
      f.before.support_leg = at->support_leg;
      f.before.phase = at->phase;
      f.before.walk_state = at->walk_state;
      f.before.com_error_m = at->com_error;
      f.before.torso_angles = at->torso;
      if (earlier != nullptr && at->t > earlier->t) {
        const Pose2 d = Relative(earlier->X_0T, at->X_0T);
        const double dt = at->t - earlier->t;
        f.before.measured_speed = {d.x / dt, d.y / dt, d.theta / dt};
      }
    }
    g.falls.push_back(f);
    // the next segment starts at the next command after the fall
    int next = idx + 1;
    if (idx < 0) next = CommandIndexAt(tl, from) + 1;
    while (next < static_cast<int>(tl.commands.size()) && tl.commands[next].t <= from) ++next;
    from = next < static_cast<int>(tl.commands.size()) ? tl.commands[next].t : tl.duration_s;
  }
  return g;
}

std::string PushSector(double direction_rad) {
  const double a = WrapAngle(direction_rad);
  if (std::abs(a) <= 0.25 * kPi) return "forward";
  if (std::abs(a) >= 0.75 * kPi) return "backward";
  return a > 0.0 ? "left" : "right";
}

double SoakResult::simulated_s() const {
  double s = 0.0;
  for (const SoakGameResult& g : games) s += g.simulated_s;
  return s;
}

int SoakResult::falls() const {
  int n = 0;
  for (const SoakGameResult& g : games) n += static_cast<int>(g.falls.size());
  return n;
}

SoakResult RunSoak(const std::vector<PopulationRobot>& robots, const SoakOptions& options,
                   const std::function<void(const std::string&)>& log) {
  if (options.seeds < 1) throw std::invalid_argument("RunSoak: seeds must be >= 1");
  if (options.first_seed < 1) throw std::invalid_argument("RunSoak: first_seed must be >= 1");
  if (!(options.minutes > 0.0)) throw std::invalid_argument("RunSoak: minutes must be > 0");
  SoakResult result;
  result.options = options;
  if (options.grid) {
    result.options.seeds =
        static_cast<int>(RegionGridPoints(ReadSpeedLimits(options.draw_params)).size());
  }
  const int seeds = result.options.seeds;
  result.robots = robots;
  const int n = static_cast<int>(robots.size()) * seeds;
  result.games.resize(n);
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = CpuSeconds();
  std::mutex log_mutex;
  ForEachInParallel(n, std::max(1, options.jobs), [&](int i) {
    const PopulationRobot& robot = robots[i / seeds];
    const std::uint64_t seed =
        static_cast<std::uint64_t>(i % seeds) + (options.grid ? 1 : options.first_seed);
    const auto g0 = std::chrono::steady_clock::now();
    result.games[i] = RunSoakGame(robot, seed, options);
    if (log) {
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - g0).count();
      char buf[200];
      std::snprintf(buf, sizeof(buf), "%s seed %llu: %.1f simulated min, %zu falls, %.0f s wall",
                    robot.name.c_str(), static_cast<unsigned long long>(seed),
                    result.games[i].simulated_s / 60.0, result.games[i].falls.size(), wall);
      const std::lock_guard<std::mutex> lock(log_mutex);
      log(buf);
    }
  });
  // videos one after the other in this thread (EGL is per process): each fall's segment again
  if (options.video && !options.video_dir.empty()) {
    for (SoakGameResult& g : result.games) {
      for (std::size_t k = 0; k < g.falls.size(); ++k) {
        SoakFall& f = g.falls[k];
        f.video = "fall_" + RobotSlug(f.robot) + "_s" + std::to_string(f.seed) + "_" +
                  std::to_string(k + 1) + ".mp4";
        sim::RunOptions vo;
        vo.write_files = false;
        vo.video_path = options.video_dir + "/" + f.video;
        vo.video_from_s = std::max(0.0, f.segment_fall_time_s - 4.0);
        sim::RunScenario(sim::ParseScenario(f.scenario_yaml, f.video + ".yaml"), vo);
        if (log) log("video " + f.video);
      }
    }
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.cpu_s = CpuSeconds() - cpu0;
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  result.peak_rss_kb = u.ru_maxrss;
  return result;
}

SoakRates ComputeRates(const SoakResult& result) {
  SoakRates rates;
  const double hours = result.simulated_s() / 3600.0;
  rates.total_per_hour = hours > 0.0 ? result.falls() / hours : 0.0;
  std::vector<double> per_robot;
  for (const PopulationRobot& robot : result.robots) {
    double s = 0.0;
    int falls = 0;
    for (const SoakGameResult& g : result.games) {
      if (g.robot != robot.name) continue;
      s += g.simulated_s;
      falls += static_cast<int>(g.falls.size());
    }
    const double rate = s > 0.0 ? falls * 3600.0 / s : 0.0;
    per_robot.push_back(rate);
    if (per_robot.size() == 1 || rate > rates.worst) {
      rates.worst = rate;
      rates.worst_robot = robot.name;
    }
  }
  rates.median = Quantile(per_robot, 0.5);
  rates.p10 = Quantile(per_robot, 0.1);
  rates.p90 = Quantile(per_robot, 0.9);
  if (per_robot.empty()) rates.median = rates.p10 = rates.p90 = 0.0;
  return rates;
}

namespace {

// Counts of falls by a key, in descending order.
std::vector<std::pair<std::string, int>> CountBy(
    const SoakResult& r,
    const std::function<std::string(const SoakGameResult&, const SoakFall&)>& key) {
  std::map<std::string, int> m;
  for (const SoakGameResult& g : r.games) {
    for (const SoakFall& f : g.falls) ++m[key(g, f)];
  }
  std::vector<std::pair<std::string, int>> v(m.begin(), m.end());
  std::stable_sort(v.begin(), v.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  return v;
}

std::string SupportName(int s) { return s == 1 ? "left" : (s == 2 ? "right" : "both"); }

// The report's push column: "-" without a push within 2 s before the fall.
std::string PushWords(const SoakFall& f) {
  if (!f.pushed_before || !std::isfinite(f.push_impulse_ns)) return "-";
  char buf[120];
  std::snprintf(buf, sizeof(buf), "%.2f, %.0f, %s %.2f, %.2f", f.push_impulse_ns,
                f.push_direction_rad * 180.0 / kPi, SupportName(f.push_support_leg).c_str(),
                f.push_phase, f.push_before_s);
  return buf;
}

}  // namespace

std::string FormatSoakJson(const SoakResult& r) {
  const SoakRates rates = ComputeRates(r);
  std::ostringstream o;
  const double sim_s = r.simulated_s();
  long nonfinite = 0, violations = 0;
  double excess = 0.0;
  for (const SoakGameResult& g : r.games) {
    nonfinite += g.nonfinite_outputs;
    violations += g.limit_violations;
    excess = std::max(excess, g.max_limit_excess_rad);
  }
  o << "{\n  \"tool\": \"lipmwalk-soak\",\n  \"git_commit\": " << sim::JsonQuote(r.git_commit)
    << ",\n  \"options\": {\"minutes\": " << JsonNum(r.options.minutes)
    << ", \"seeds\": " << r.options.seeds << ", \"first_seed\": " << r.options.first_seed
    << ", \"pushes\": " << (r.options.pushes ? "true" : "false") << ", \"jobs\": " << r.options.jobs
    << ", \"robots\": " << r.robots.size() << "},\n";
  o << "  \"simulated_h\": " << JsonNum(sim_s / 3600.0) << ",\n  \"falls\": " << r.falls()
    << ",\n  \"falls_per_hour\": {\"total\": " << JsonNum(rates.total_per_hour)
    << ", \"median\": " << JsonNum(rates.median) << ", \"p10\": " << JsonNum(rates.p10)
    << ", \"p90\": " << JsonNum(rates.p90) << ", \"worst\": " << JsonNum(rates.worst)
    << ", \"worst_robot\": " << sim::JsonQuote(rates.worst_robot) << "},\n";
  o << "  \"checks\": {\"nonfinite_output_cycles\": " << nonfinite
    << ", \"joint_limit_violation_cycles\": " << violations
    << ", \"max_limit_excess_rad\": " << JsonNum(excess) << "},\n";
  o << "  \"cost\": {\"wall_s\": " << JsonNum(r.wall_s) << ", \"cpu_s\": " << JsonNum(r.cpu_s)
    << ", \"cpu_per_simulated_s\": " << JsonNum(sim_s > 0 ? r.cpu_s / sim_s : kNaN)
    << ", \"realtime_factor_per_core\": " << JsonNum(r.cpu_s > 0 ? sim_s / r.cpu_s : kNaN)
    << ", \"peak_rss_kb\": " << r.peak_rss_kb << "},\n";
  o << "  \"games\": [\n";
  for (std::size_t i = 0; i < r.games.size(); ++i) {
    const SoakGameResult& g = r.games[i];
    o << "    {\"robot\": " << sim::JsonQuote(g.robot)
      << ", \"kind\": " << sim::JsonQuote(g.robot_kind) << ", \"seed\": " << g.seed
      << ", \"simulated_s\": " << JsonNum(g.simulated_s) << ", \"segments\": " << g.segments
      << ", \"cycles\": " << g.cycles << ", \"falls\": " << g.falls.size()
      << ", \"falls_per_hour\": " << JsonNum(g.falls_per_hour())
      << ", \"nonfinite_output_cycles\": " << g.nonfinite_outputs
      << ", \"joint_limit_violation_cycles\": " << g.limit_violations
      << ", \"planning_failures\": " << g.planning_failures
      << ", \"hottest_joint\": " << sim::JsonQuote(g.hottest_joint)
      << ", \"max_joint_temperature_c\": " << JsonNum(g.max_joint_temperature_c) << "}"
      << (i + 1 < r.games.size() ? "," : "") << "\n";
  }
  o << "  ],\n  \"fall_list\": [\n";
  bool first = true;
  for (const SoakGameResult& g : r.games) {
    for (const SoakFall& f : g.falls) {
      o << (first ? "" : ",\n") << "    {\"robot\": " << sim::JsonQuote(f.robot)
        << ", \"seed\": " << f.seed << ", \"segment\": " << f.segment
        << ", \"game_time_s\": " << JsonNum(f.game_time_s)
        << ", \"segment_fall_time_s\": " << JsonNum(f.segment_fall_time_s)
        << ", \"since_command_s\": " << JsonNum(f.since_command_s)
        << ", \"command\": " << RequestJson(f.command)
        << ", \"previous\": " << RequestJson(f.previous)
        << ", \"class\": " << sim::JsonQuote(f.command_class)
        << ", \"previous_class\": " << sim::JsonQuote(f.previous_class)
        << ", \"reversal\": " << (f.reversal ? "true" : "false")
        << ", \"pushed_before\": " << (f.pushed_before ? "true" : "false")
        << ", \"before\": {\"t\": " << JsonNum(f.before.t) << ", \"measured_speed\": ["
        << JsonNum(f.before.measured_speed.x) << ", " << JsonNum(f.before.measured_speed.y) << ", "
        << JsonNum(f.before.measured_speed.theta) << "], \"support_leg\": \""
        << SupportName(f.before.support_leg) << "\", \"phase\": " << JsonNum(f.before.phase)
        << ", \"walk_state\": " << f.before.walk_state << ", \"com_error_m\": ["
        << JsonNum(f.before.com_error_m[0]) << ", " << JsonNum(f.before.com_error_m[1])
        << "], \"torso_angles_rad\": [" << JsonNum(f.before.torso_angles[0]) << ", "
        << JsonNum(f.before.torso_angles[1])
        << "]}, \"hottest_joint\": " << sim::JsonQuote(f.hottest_joint)
        << ", \"max_joint_temperature_c\": " << JsonNum(f.max_joint_temperature_c)
        << ", \"push\": {\"impulse_ns\": " << JsonNum(f.push_impulse_ns)
        << ", \"direction_rad\": " << JsonNum(f.push_direction_rad)
        << ", \"before_s\": " << JsonNum(f.push_before_s) << ", \"support_leg\": \""
        << SupportName(f.push_support_leg) << "\", \"phase\": " << JsonNum(f.push_phase) << "}"
        << ", \"video\": " << sim::JsonQuote(f.video) << "}";
      first = false;
    }
  }
  o << "\n  ]\n}\n";
  return o.str();
}

std::string FormatSoakReport(const SoakResult& r) {
  const SoakRates rates = ComputeRates(r);
  const double sim_s = r.simulated_s();
  std::ostringstream o;
  char buf[600];
  o << "# lipmwalk-soak\n\n";
  std::snprintf(buf, sizeof(buf),
                "Commit %s. %zu robots x %d seed(s), %.1f simulated min per game, pushes %s "
                "(all figures *simulated*).\n\n",
                r.git_commit.c_str(), r.robots.size(), r.options.seeds, r.options.minutes,
                r.options.pushes ? "0.5-1.5 N s every 4-12 s while walking" : "off");
  o << buf;
  std::snprintf(buf, sizeof(buf),
                "| simulated hours | falls | falls/h total | per robot: median | p90 | worst |\n"
                "|---|---|---|---|---|---|\n| %.3f | %d | %.2f | %.2f | %.2f | %.2f (%s) |\n\n",
                sim_s / 3600.0, r.falls(), rates.total_per_hour, rates.median, rates.p90,
                rates.worst, rates.worst_robot.c_str());
  o << buf;
  o << "## Per game\n\n| robot | seed | simulated min | falls | falls/h | segments | NaN cycles | "
       "limit cycles | hottest joint [C] |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const SoakGameResult& g : r.games) {
    std::snprintf(buf, sizeof(buf),
                  "| %s | %llu | %.1f | %zu | %.1f | %d | %ld | %ld | %s %.1f |\n", g.robot.c_str(),
                  static_cast<unsigned long long>(g.seed), g.simulated_s / 60.0, g.falls.size(),
                  g.falls_per_hour(), g.segments, g.nonfinite_outputs, g.limit_violations,
                  g.hottest_joint.c_str(), g.max_joint_temperature_c);
    o << buf;
  }
  auto table = [&](const char* title, const std::vector<std::pair<std::string, int>>& v) {
    o << "\n## Falls by " << title << "\n\n| " << title << " | falls |\n|---|---|\n";
    for (const auto& [k, n] : v) o << "| " << k << " | " << n << " |\n";
  };
  table("command in force",
        CountBy(r, [](const SoakGameResult&, const SoakFall& f) { return f.command_class; }));
  table("transition (previous -> in force)",
        CountBy(r, [](const SoakGameResult&, const SoakFall& f) {
          return f.previous_class + " -> " + f.command_class + (f.reversal ? " (reversal)" : "");
        }));
  table("robot kind and command", CountBy(r, [](const SoakGameResult& g, const SoakFall& f) {
          return g.robot_kind + ": " + f.command_class;
        }));
  table("pushed within 2 s before", CountBy(r, [](const SoakGameResult&, const SoakFall& f) {
          return std::string(f.pushed_before ? "pushed" : "not pushed");
        }));
  table("push direction and support (the last push within 2 s)",
        CountBy(r, [](const SoakGameResult&, const SoakFall& f) {
          if (!f.pushed_before || !std::isfinite(f.push_direction_rad)) return std::string("-");
          return PushSector(f.push_direction_rad) + ", " + SupportName(f.push_support_leg) +
                 (f.push_phase < 0.5 ? " early" : " late");
        }));
  o << "\n## Falls\n\n| robot | seed | game t [s] | since cmd [s] | previous | in force | "
       "speed measured | support, phase | CoM error [mm] | torso roll, pitch [deg] | "
       "hottest joint [C] | push: N s, dir [deg], support phase, before [s] |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  int listed = 0;
  for (const SoakGameResult& g : r.games) {
    for (const SoakFall& f : g.falls) {
      if (++listed > 200) break;
      std::snprintf(buf, sizeof(buf),
                    "| %s | %llu | %.1f | %.2f | %s | %s%s%s | (%.2f, %.2f, %.2f) | %s %.2f | "
                    "(%.1f, %.1f) | (%.1f, %.1f) | %s %.1f | %s |\n",
                    f.robot.c_str(), static_cast<unsigned long long>(f.seed), f.game_time_s,
                    f.since_command_s, RequestWords(f.previous).c_str(),
                    RequestWords(f.command).c_str(), f.reversal ? " reversal" : "",
                    f.pushed_before ? " pushed" : "", f.before.measured_speed.x,
                    f.before.measured_speed.y, f.before.measured_speed.theta,
                    SupportName(f.before.support_leg).c_str(), f.before.phase,
                    1e3 * f.before.com_error_m[0], 1e3 * f.before.com_error_m[1],
                    f.before.torso_angles[0] * 180.0 / kPi, f.before.torso_angles[1] * 180.0 / kPi,
                    f.hottest_joint.c_str(), f.max_joint_temperature_c, PushWords(f).c_str());
      o << buf;
    }
  }
  long nonfinite = 0, violations = 0, failures = 0;
  double excess = 0.0;
  for (const SoakGameResult& g : r.games) {
    nonfinite += g.nonfinite_outputs;
    violations += g.limit_violations;
    failures += g.planning_failures;
    excess = std::max(excess, g.max_limit_excess_rad);
  }
  std::snprintf(buf, sizeof(buf),
                "\n## Checks and cost\n\n- cycles with a non-finite joint target or stiffness: "
                "%ld\n- cycles with a joint target outside its range: %ld (largest excess %.2g "
                "rad)\n- planning failures (debug.planning_failures, summed): %ld\n- peak RSS: "
                "%.1f MiB\n- CPU %.1f s for %.3f simulated h: %.3f s CPU per simulated s (%.1fx "
                "real time per core); wall %.1f s with %d job(s)\n",
                nonfinite, violations, excess, failures, r.peak_rss_kb / 1024.0, r.cpu_s,
                sim_s / 3600.0, sim_s > 0 ? r.cpu_s / sim_s : kNaN,
                r.cpu_s > 0 ? sim_s / r.cpu_s : kNaN, r.wall_s, r.options.jobs);
  o << buf;
  o << "\nEvery fall's segment is in falls/ (`lipmwalk-sim falls/FILE.yaml --out DIR --video "
       "F.mp4` repeats it).\n";
  return o.str();
}

}  // namespace lipmwalk::eval
