#include "eval/sensitivity.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <sstream>

#include "eval/report.h"
#include "eval/run_pool.h"
#include "lipmwalk/joints.h"

namespace lipmwalk::eval {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// LoLA indices of the leg joints: LHipYawPitch .. RAnkleRoll.
constexpr int kFirstLeg = Index(Joint::kLHipYawPitch);
constexpr int kLastLeg = Index(Joint::kRAnkleRoll);

void SetLegs(LolaJointArray* a, double value) {
  for (int i = kFirstLeg; i <= kLastLeg; ++i) (*a)[i] = value;
}

std::string Text(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

std::string Num(double v, int digits) { return FormatFixed(v, digits); }

std::string Signed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  const std::string s = Num(v, digits);
  return s[0] == '-' || s.find_first_not_of("0.") == std::string::npos ? s : "+" + s;
}

double PushHeld(const EvalResult& r, bool closed) {
  const PushResult* p = FindPush(r, PushAxis::kLateral, closed, false);
  return p == nullptr ? kNaN : p->search.LargestHolding();
}

// "value (delta)" against the nominal row; "fell" where every seed of it fell.
std::string Cell(double v, double nominal, int digits, bool fell) {
  if (fell) return "**fell**";
  if (!std::isfinite(v)) return "n/a";
  if (!std::isfinite(nominal)) return Num(v, digits);
  return Num(v, digits) + " (" + Signed(v - nominal, digits) + ")";
}

}  // namespace

std::vector<SensitivityCase> SensitivityCases() {
  std::vector<SensitivityCase> cases;
  const auto add = [&](const std::string& field, const std::string& value,
                       const std::function<void(sim::RobotVariation*)>& set) {
    SensitivityCase c;
    c.field = field;
    c.value = value;
    set(&c.variation);
    c.variation.name = field == "nominal" ? "nominal" : field + "=" + value;
    cases.push_back(c);
  };
  const int torso = static_cast<int>(body::Link::kTorso);
  add("nominal", "-", [](sim::RobotVariation*) {});
  for (double k : {0.9, 1.1}) {
    add("link_mass_scale.Torso", Text("x%.2f", k),
        [&](sim::RobotVariation* v) { v->link_mass_scale[torso] = k; });
  }
  for (int axis : {0, 1}) {
    for (double d : {-0.01, 0.01}) {
      add(std::string("link_com_offset_m.Torso.") + (axis == 0 ? "x" : "y"),
          Text("%+.1f cm", 100.0 * d),
          [&](sim::RobotVariation* v) { v->link_com_offset_m[torso][axis] = d; });
    }
  }
  for (Joint j : {Joint::kLHipRoll, Joint::kLAnklePitch}) {
    for (double deg : {-1.5, 1.5}) {
      add(std::string("joint_offset_rad.") + JointName(j), Text("%+.1f deg", deg),
          [&](sim::RobotVariation* v) { v->joint_offset_rad[Index(j)] = deg * kDegToRad; });
    }
  }
  for (double deg : {-1.5, 1.5}) {
    add("joint_offset_rad.legs", Text("%+.1f deg", deg),
        [&](sim::RobotVariation* v) { SetLegs(&v->joint_offset_rad, deg * kDegToRad); });
  }
  // B-Human's joint-play scale, 0.5 (good) .. 1.4 deg (bad); the nominal robot has none
  for (double deg : {0.5, 1.4}) {
    add("backlash_rad.legs", Text("%.1f deg", deg),
        [&](sim::RobotVariation* v) { SetLegs(&v->backlash_rad, deg * kDegToRad); });
  }
  // +-2 sigma of the draw (the datasheet's +-8 % stall torque), and weak_knees' 0.7
  for (double k : {0.7, 0.92, 1.08}) {
    add("servo_strength_scale.legs", Text("x%.2f", k),
        [&](sim::RobotVariation* v) { SetLegs(&v->servo_strength_scale, k); });
  }
  for (double k : {0.9, 1.1}) {  // +-2 sigma of the draw
    add("armature_scale.legs", Text("x%.1f", k),
        [&](sim::RobotVariation* v) { SetLegs(&v->armature_scale, k); });
  }
  for (double k : {0.5, 2.0}) {
    add("joint_friction_scale.legs", Text("x%.1f", k),
        [&](sim::RobotVariation* v) { SetLegs(&v->joint_friction_scale, k); });
  }
  for (double mu : {0.5, 0.9}) {
    add("floor_friction", Text("%.1f", mu),
        [&](sim::RobotVariation* v) { v->floor_friction = mu; });
  }
  for (int axis : {0, 1}) {
    for (double b : {-0.01, 0.01}) {
      add(std::string("imu_angle_bias_rad.") + (axis == 0 ? "roll" : "pitch"), Text("%+.2f rad", b),
          [&](sim::RobotVariation* v) { v->imu_angle_bias_rad[axis] = b; });
    }
  }
  // the draw's range is 0 .. 6 ms; 24 ms (two engine cycles) as a stress beyond it
  for (double ms : {6.0, 24.0}) {
    add("extra_latency_s", Text("%.0f ms", ms),
        [&](sim::RobotVariation* v) { v->extra_latency_s = 1e-3 * ms; });
  }
  return cases;
}

ProtocolOptions SensitivityOptions(int seeds) {
  ProtocolOptions o;
  o.seeds = seeds;
  o.push_bisection_steps = 4;
  ProtocolSelection& s = o.selection;
  s.ramps = {false, false, false, false};
  s.com = false;
  s.odometry = false;
  s.push_axes = {true, false, false};
  s.push_open_loop = true;
  s.half_speed_pushes = false;
  s.fixed_forward = true;
  return o;
}

std::vector<SensitivityRow> RunSensitivity(const std::vector<SensitivityCase>& cases,
                                           const ProtocolOptions& options,
                                           const std::function<void(const std::string&)>& log) {
  // one case per worker, each case's runs one at a time (no core waits for a round's last run)
  std::vector<SensitivityRow> rows(cases.size());
  std::mutex log_mutex;
  ForEachInParallel(static_cast<int>(cases.size()), options.workers, [&](int i) {
    ProtocolOptions o = options;
    o.workers = 1;
    o.variation = cases[i].variation;
    o.run_name_prefix = "sens" + std::to_string(i) + "__";
    rows[i] = {cases[i], RunProtocol(o)};
    const std::lock_guard<std::mutex> lock(log_mutex);
    if (log) {
      log("case " + std::to_string(i + 1) + "/" + std::to_string(cases.size()) +
          " done: " + cases[i].field + " " + cases[i].value + ", " +
          std::to_string(rows[i].result.runs_total) + " runs");
    }
  });
  return rows;
}

std::string FormatSensitivityTable(const std::vector<SensitivityRow>& rows) {
  std::ostringstream md;
  const EvalResult* nominal = nullptr;
  for (const SensitivityRow& r : rows) {
    if (r.c.field == "nominal") nominal = &r.result;
  }
  const auto speed = [](const EvalResult& r, int loop) { return r.fixed_forward[loop].speed_mean; };
  const auto com = [](const EvalResult& r, int loop) {
    return r.fixed_forward[loop].com_error_y_mm;
  };
  const double request = rows.empty() ? kNaN : rows.front().result.fixed_forward[0].request;
  const int seeds = rows.empty() ? 0 : rows.front().result.options.seeds;
  md << "*Simulated* (MuJoCo Nao V6, sensor noise on, " << seeds
     << (seeds == 1 ? " seed" : " seeds") << " per point). One field of the robot's variation "
     << "at a time; in brackets the change against the nominal simulated robot. Forward speed: "
     << "the true mean over the measured window at a " << Num(request, 2)
     << " m/s request, mean over the seeds that did not fall; **fell**: a seed fell at that "
     << "request. CoM y-error: mean |expected - measured| of the CoM's y over the same window. "
     << "Lateral push: the largest impulse held on the spot (no seed fell), bisection to the "
     << "resolution given in metrics.json.\n\n";
  md << "| field | value | speed closed [m/s] | speed open [m/s] | CoM y-err closed [mm] | "
        "CoM y-err open [mm] | lateral push closed [N s] | lateral push open [N s] | runs fell "
        "|\n|---|---|---|---|---|---|---|---|---|\n";
  for (const SensitivityRow& row : rows) {
    const EvalResult& r = row.result;
    const bool is_nominal = &r == nominal;
    const auto ref = [&](double nominal_value) { return is_nominal ? kNaN : nominal_value; };
    md << "| " << (row.c.field == "nominal" ? "*nominal*" : "`" + row.c.field + "`") << " | "
       << row.c.value;
    for (int loop = 0; loop < 2; ++loop) {
      const FixedRequestResult& f = r.fixed_forward[loop];
      md << " | "
         << Cell(speed(r, loop), ref(nominal ? speed(*nominal, loop) : kNaN), 3,
                 f.run() && !f.holds());
    }
    for (int loop = 0; loop < 2; ++loop) {
      const FixedRequestResult& f = r.fixed_forward[loop];
      md << " | "
         << Cell(com(r, loop), ref(nominal ? com(*nominal, loop) : kNaN), 2, f.run() && !f.holds());
    }
    for (bool closed : {true, false}) {
      const double v = PushHeld(r, closed);
      md << " | "
         << (std::isfinite(v) ? Cell(v, ref(nominal ? PushHeld(*nominal, closed) : kNaN), 3, false)
                              : std::string("none held"));
    }
    md << " | " << r.falls_total << " / " << r.runs_total << " |\n";
  }
  return md.str();
}

}  // namespace lipmwalk::eval
