#include "sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "config/yaml_reader.h"
#include "lipmwalk/params.h"
#include "sim/controller_factory.h"

namespace lipmwalk::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

using Reader = config::YamlReader<ScenarioError>;

SensorNoise ReadNoise(const Reader& r, const YAML::Node& n, std::string* name) {
  if (n.IsScalar()) {
    *name = r.OneOf(n, "noise", {"default", "none"});
    return *name == "default" ? DefaultNoise() : NoNoise();
  }
  if (!n.IsMap()) r.Fail(n, "noise", "expected default, none or a map of noise fields");
  r.CheckKeys(n, "noise",
              {"base", "quantize_joints", "joint_std", "gyro_std", "gyro_bias_std", "accel_std",
               "accel_bias_std", "angle_std", "angle_bias_std", "fsr_std"});
  *name = "custom";
  SensorNoise s = DefaultNoise();
  if (n["base"])
    s = r.OneOf(n["base"], "noise.base", {"default", "none"}) == "default" ? DefaultNoise()
                                                                           : NoNoise();
  if (n["quantize_joints"])
    s.quantize_joints = r.Bool(n["quantize_joints"], "noise.quantize_joints");
  const auto field = [&](const char* key, double* v, double hi) {
    if (n[key]) *v = r.Number(n[key], std::string("noise.") + key, 0.0, hi);
  };
  field("joint_std", &s.joint_std, 0.5);
  field("gyro_std", &s.gyro_std, 5.0);
  field("gyro_bias_std", &s.gyro_bias_std, 5.0);
  field("accel_std", &s.accel_std, 20.0);
  field("accel_bias_std", &s.accel_bias_std, 20.0);
  field("angle_std", &s.angle_std, 0.5);
  field("angle_bias_std", &s.angle_bias_std, 0.5);
  field("fsr_std", &s.fsr_std, 5.0);
  return s;
}

ScenarioCommand ReadCommand(const Reader& r, const YAML::Node& n, const std::string& where,
                            double duration) {
  r.RequireMap(n, where);
  if (!n["mode"]) r.Fail(n, where + ".mode", "missing (stand, speed, target or steps)");
  if (!n["t"]) r.Fail(n, where + ".t", "missing");
  const std::string mode =
      r.OneOf(n["mode"], where + ".mode", {"stand", "speed", "target", "steps"});
  ScenarioCommand c;
  c.t = r.Number(n["t"], where + ".t", 0.0, duration);
  WalkRequest& q = c.request;
  const auto num = [&](const char* key, double lo, double hi) {
    return n[key] ? r.Number(n[key], where + "." + key, lo, hi) : 0.0;
  };
  if (mode == "stand") {
    r.CheckKeys(n, where, {"t", "mode", "head"});
    q.mode = WalkRequest::Mode::kStand;
  } else if (mode == "speed") {
    r.CheckKeys(n, where, {"t", "mode", "vx", "vy", "vtheta", "head"});
    q.mode = WalkRequest::Mode::kSpeed;
    q.speed = {num("vx", -1.0, 1.0), num("vy", -1.0, 1.0), num("vtheta", -4.0, 4.0)};
  } else if (mode == "target") {
    r.CheckKeys(n, where, {"t", "mode", "x", "y", "theta", "speed_ratio", "head"});
    q.mode = WalkRequest::Mode::kTarget;
    q.target = {num("x", -100.0, 100.0), num("y", -100.0, 100.0), num("theta", -2 * kPi, 2 * kPi)};
    if (n["speed_ratio"]) {
      q.target_speed_ratio = r.Number(n["speed_ratio"], where + ".speed_ratio", 1e-3, 1.0);
    }
  } else {
    r.CheckKeys(n, where, {"t", "mode", "steps", "head"});
    q.mode = WalkRequest::Mode::kSteps;
    const YAML::Node steps = n["steps"];
    if (!steps || !steps.IsSequence() || steps.size() == 0 ||
        steps.size() > static_cast<std::size_t>(kMaxRequestedSteps)) {
      r.Fail(
          steps ? steps : n, where + ".steps",
          "expected a list of 1 to " + std::to_string(kMaxRequestedSteps) + " steps [x, y, theta]");
    }
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const std::string key = where + ".steps[" + std::to_string(i) + "]";
      const YAML::Node s = steps[i];
      if (!s.IsSequence() || s.size() != 3) r.Fail(s, key, "expected [x, y, theta]");
      q.steps[i].step = {r.Number(s[0], key + "[0]", -0.5, 0.5),
                         r.Number(s[1], key + "[1]", -0.5, 0.5),
                         r.Number(s[2], key + "[2]", -kPi, kPi)};
    }
    q.num_steps = static_cast<int>(steps.size());
  }
  if (n["head"]) {  // [yaw, pitch] [rad]: the head request (walk_request.h UpperBodyRequest)
    const YAML::Node h = n["head"];
    if (!h.IsSequence() || h.size() != 2) r.Fail(h, where + ".head", "expected [yaw, pitch] [rad]");
    q.upper_body.head = true;
    q.upper_body.head_yaw_rad = r.Number(h[0], where + ".head[0]", -kPi, kPi);
    q.upper_body.head_pitch_rad = r.Number(h[1], where + ".head[1]", -kPi, kPi);
  }
  return c;
}

Push ReadPush(const Reader& r, const YAML::Node& n, const std::string& where, double duration,
              double dt) {
  r.RequireMap(n, where);
  r.CheckKeys(n, where, {"t", "impulse_Ns", "duration_s", "at_support", "at_phase"});
  for (const char* key : {"t", "impulse_Ns", "duration_s"}) {
    if (!n[key]) r.Fail(n, where + "." + key, "missing");
  }
  Push p;
  p.t = r.Number(n["t"], where + ".t", 0.0, duration);
  const YAML::Node imp = n["impulse_Ns"];
  if (!imp.IsSequence() || imp.size() != 3)
    r.Fail(imp, where + ".impulse_Ns", "expected [x, y, z]");
  for (int k = 0; k < 3; ++k) {
    p.impulse[k] =
        r.Number(imp[k], where + ".impulse_Ns[" + std::to_string(k) + "]", -100.0, 100.0);
  }
  p.duration = r.Number(n["duration_s"], where + ".duration_s", dt, 10.0);
  if (n["at_support"]) {
    const std::string leg = r.OneOf(n["at_support"], where + ".at_support", {"left", "right"});
    p.trigger_support = leg == "left" ? 1 : 2;
    p.trigger_phase = n["at_phase"] ? r.Number(n["at_phase"], where + ".at_phase", 0.0, 1.0) : 0.0;
  } else if (n["at_phase"]) {
    r.Fail(n["at_phase"], where + ".at_phase", "needs at_support (left or right)");
  }
  return p;
}

Scenario Parse(const YAML::Node& root, const std::string& name) {
  const Reader r(name);
  Scenario s;
  s.path = name;
  if (!root.IsMap()) r.Fail(root, "", "a scenario is a map of keys");
  r.CheckKeys(root, "",
              {"robot", "controller", "cycle_s", "physics_dt_s", "duration_s", "seed", "noise",
               "closed_loop", "latency", "stop_on_fall", "params", "commands", "pushes",
               "robot_variation", "fixed_base"});
  if (root["robot"]) s.robot = r.OneOf(root["robot"], "robot", {"nao_v6", "nao_v5"});
  s.version = s.robot == "nao_v5" ? body::RobotVersion::kV5 : body::RobotVersion::kV6;
  if (root["controller"])
    s.controller = r.OneOf(root["controller"], "controller", ControllerNames());
  s.cycle_s = body::NaoData(s.version).cycle_time;
  if (root["cycle_s"]) s.cycle_s = r.Number(root["cycle_s"], "cycle_s", 0.002, 0.05);
  // the file's step; else the robot's converged default for this cycle (always a divisor of
  // it), set below once robot_variation is read
  if (root["physics_dt_s"]) {
    s.physics_dt_s = r.Number(root["physics_dt_s"], "physics_dt_s", 0.0005, 0.005);
    const double ratio = s.cycle_s / s.physics_dt_s;
    if (std::abs(ratio - std::round(ratio)) > 1e-6) {
      std::ostringstream why;
      // the key to change: cycle_s where the file sets it, else the step against the robot's cycle
      if (root["cycle_s"]) {
        why << "must be a whole multiple of physics_dt_s (" << s.physics_dt_s << " s)";
        r.Fail(root["cycle_s"], "cycle_s", why.str());
      }
      why << s.robot << "'s cycle of " << s.cycle_s
          << " s must be a whole multiple of it (set a step that divides it, or cycle_s)";
      r.Fail(root["physics_dt_s"], "physics_dt_s", why.str());
    }
  }
  if (root["cycle_s"]) {
    // the engine's controller runs the engine at cycle_s (MakeEngineParams): a cycle its
    // parameters reject would fail only when the run starts, inside the engine's constructor
    if (s.controller == "walk") {
      ParamRange range{};
      const Params defaults;
      VisitParams(defaults, [&](const char* key, const auto&, ParamRange rg, const char*) {
        if (std::string(key) == "cycle_time") range = rg;
      });
      if (s.cycle_s < range.min || s.cycle_s > range.max) {
        std::ostringstream why;
        why << "value " << root["cycle_s"].Scalar() << " is outside the engine's cycle_time range ["
            << range.min << ", " << range.max << "] s (controller walk)";
        r.Fail(root["cycle_s"], "cycle_s", why.str());
      }
    }
  }
  if (!root["duration_s"]) r.Fail(root, "duration_s", "missing (simulated time in s)");
  s.duration_s = r.Number(root["duration_s"], "duration_s", s.cycle_s, 3600.0);
  if (root["seed"]) {
    s.seed = static_cast<std::uint64_t>(
        r.Integer(root["seed"], "seed", 0, std::numeric_limits<long long>::max()));
  }
  s.noise = DefaultNoise();
  if (root["noise"]) s.noise = ReadNoise(r, root["noise"], &s.noise_name);
  if (root["closed_loop"]) s.closed_loop = r.Bool(root["closed_loop"], "closed_loop");
  if (root["stop_on_fall"]) s.stop_on_fall = r.Bool(root["stop_on_fall"], "stop_on_fall");
  if (root["fixed_base"]) s.fixed_base = r.Bool(root["fixed_base"], "fixed_base");
  s.latency = DefaultLatency(s.cycle_s);
  if (const YAML::Node lat = root["latency"]) {
    r.RequireMap(lat, "latency");
    r.CheckKeys(lat, "latency", {"actuator_frames", "sensor_frames"});
    if (lat["actuator_frames"]) {
      s.latency.actuator_frames =
          static_cast<int>(r.Integer(lat["actuator_frames"], "latency.actuator_frames", 0, 20));
    }
    if (lat["sensor_frames"]) {
      s.latency.sensor_frames =
          static_cast<int>(r.Integer(lat["sensor_frames"], "latency.sensor_frames", 0, 20));
    }
  }
  if (const YAML::Node p = root["params"]) {
    if (!p.IsNull() && !p.IsMap()) r.Fail(p, "params", "expected a map of engine parameters");
    s.params = p;
  }
  if (const YAML::Node cmds = root["commands"]) {
    if (!cmds.IsSequence()) r.Fail(cmds, "commands", "expected a list of commands");
    for (std::size_t i = 0; i < cmds.size(); ++i) {
      const std::string where = "commands[" + std::to_string(i) + "]";
      ScenarioCommand c = ReadCommand(r, cmds[i], where, s.duration_s);
      if (!s.commands.empty() && c.t <= s.commands.back().t) {
        r.Fail(cmds[i]["t"], where + ".t",
               "command times must increase strictly (previous command at t = " +
                   std::to_string(s.commands.back().t) + ")");
      }
      c.request.id = static_cast<std::uint32_t>(i + 1);
      s.commands.push_back(c);
    }
  }
  if (const YAML::Node v = root["robot_variation"]) {
    try {
      s.variation = ReadRobotVariation(v, name, DefaultProfileDir(), "robot_variation");
    } catch (const RobotVariationError& e) {
      throw ScenarioError(e.what());  // the same file:line:column: key: what
    }
  }
  if (!root["physics_dt_s"]) s.physics_dt_s = DefaultPhysicsStep(s.version, s.variation, s.cycle_s);
  if (const YAML::Node pushes = root["pushes"]) {
    if (!pushes.IsSequence()) r.Fail(pushes, "pushes", "expected a list of pushes");
    for (std::size_t i = 0; i < pushes.size(); ++i) {
      s.pushes.push_back(ReadPush(r, pushes[i], "pushes[" + std::to_string(i) + "]", s.duration_s,
                                  s.physics_dt_s));
    }
  }
  return s;
}

}  // namespace

double DefaultPhysicsStep(body::RobotVersion version, const RobotVariation& variation) {
  // measured, doc/simulator.md "The default physics step": closed loop, seeds 1-3, the nominal
  // robot, worn and weak_knees; forward, sideways and turning against a quarter of the step
  constexpr double kFine = 0.002, kCoarse = 0.004;
  const bool play = std::any_of(variation.backlash_rad.begin(), variation.backlash_rad.end(),
                                [](double b) { return b > 0.0; });
  // the V5 with play: worn turning at 2 ms is +2.2 % against 0.5 ms, at 1 ms +0.3 %
  if (version == body::RobotVersion::kV5) return play ? 0.001 : kFine;
  // extra_latency_s is simulated in whole physics steps: keep the finer step's resolution for a
  // latency that is no whole multiple of the coarse step
  const double steps = variation.extra_latency_s / kCoarse;
  const bool latency_fits = std::abs(steps - std::round(steps)) < 1e-6;
  return play || !latency_fits ? kFine : kCoarse;
}

double DefaultPhysicsStep(body::RobotVersion version, const RobotVariation& variation,
                          double cycle_s) {
  const double h = DefaultPhysicsStep(version, variation);
  if (!(cycle_s > 0.0)) return h;
  // the tolerance keeps a cycle that is a whole multiple up to rounding at the robot's step
  const double n = std::max(1.0, std::ceil(cycle_s / h - 1e-6));
  return cycle_s / n;
}

Scenario ParseScenario(const std::string& text, const std::string& name) {
  // one document of at most 1 MiB, no key twice at any depth (config/yaml_reader.h)
  return Parse(Reader(name).Load(text), name);
}

Scenario LoadScenario(const std::string& path) {
  // a regular file (not a directory) of at most 1 MiB, checked before it is read
  return ParseScenario(Reader(path).ReadFile(), path);
}

WalkRequest RequestAt(const Scenario& scenario, double t) {
  WalkRequest request;  // stand
  for (const ScenarioCommand& c : scenario.commands) {
    // half a microsecond of tolerance: cycle times are sums of the cycle
    if (c.t <= t + 5e-7) request = c.request;
  }
  return request;
}

double CommandedPartStart(const Scenario& scenario) {
  for (const ScenarioCommand& c : scenario.commands) {
    if (c.request.mode != WalkRequest::Mode::kStand) return c.t;
  }
  return 0.0;
}

SimOptions MakeSimOptions(const Scenario& scenario) {
  SimOptions o;
  o.version = scenario.version;
  o.cycle_s = scenario.cycle_s;
  o.model.timestep = scenario.physics_dt_s;
  o.noise = scenario.noise;
  o.latency = scenario.latency;
  o.seed = scenario.seed;
  o.model.fixed_base = scenario.fixed_base;
  o.variation = scenario.variation;
  return o;
}

}  // namespace lipmwalk::sim
