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

const std::vector<SensitivityMetric>& SensitivityMetrics() {
  static const std::vector<SensitivityMetric> metrics = {
      {"forward_speed_mps.closed_loop", "speed closed [m/s]", "m/s", 3, false},
      {"forward_speed_mps.open_loop", "speed open [m/s]", "m/s", 3, false},
      {"forward_com_error_y_mm.closed_loop", "CoM y-err closed [mm]", "mm", 2, false},
      {"forward_com_error_y_mm.open_loop", "CoM y-err open [mm]", "mm", 2, false},
      {"lateral_push_held_Ns.closed_loop", "lateral push closed [N s]", "N s", 3, true},
      {"lateral_push_held_Ns.open_loop", "lateral push open [N s]", "N s", 3, true},
  };
  return metrics;
}

std::vector<double> SensitivityPerSeed(const EvalResult& r, int metric) {
  const int loop = metric % 2;
  const bool closed = loop == 0;
  std::vector<double> v;
  if (metric < 4) {
    const FixedRequestResult& f = r.fixed_forward[loop];
    const std::vector<double>& per = metric < 2 ? f.speed_per_seed : f.com_error_y_mm_per_seed;
    for (double x : per) {
      // a fall: no speed over the window (0 m/s), the worst CoM error (+inf)
      v.push_back(std::isnan(x) ? (metric < 2 ? 0.0 : std::numeric_limits<double>::infinity()) : x);
    }
    return v;
  }
  const PushResult* p = FindPush(r, PushAxis::kLateral, closed, false);
  if (p == nullptr) return v;
  for (double x : PushPerSeed(p, r.options.seeds)) v.push_back(std::isnan(x) ? 0.0 : x);
  return v;
}

std::vector<std::vector<SensitivityCell>> SensitivityCells(
    const std::vector<SensitivityRow>& rows) {
  std::vector<std::vector<SensitivityCell>> cells(rows.size());
  int nominal = -1;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].c.field == "nominal") nominal = static_cast<int>(i);
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (int m = 0; m < kNumSensitivityMetrics; ++m) {
      SensitivityCell c;
      c.per_seed = SensitivityPerSeed(rows[i].result, m);
      c.value = MakeSampleStatistic(c.per_seed);
      if (SensitivityMetrics()[static_cast<std::size_t>(m)].push) {
        const PushResult* p = FindPush(rows[i].result, PushAxis::kLateral, m % 2 == 0, false);
        if (p != nullptr) c.resolution = p->search.Resolution();
      }
      cells[i].push_back(c);
    }
  }
  if (nominal < 0) return cells;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (static_cast<int>(i) == nominal) continue;
    for (int m = 0; m < kNumSensitivityMetrics; ++m) {
      SensitivityCell& c = cells[i][static_cast<std::size_t>(m)];
      const SensitivityCell& n =
          cells[static_cast<std::size_t>(nominal)][static_cast<std::size_t>(m)];
      c.vs_nominal = PairedDifference(c.per_seed, n.per_seed);
      double res = 0.0;
      for (double r : {c.resolution, n.resolution}) {
        if (std::isfinite(r) && r > res) res = r;
      }
      c.verdict = PairedVerdict(c.vs_nominal, res);
    }
  }
  return cells;
}

std::string FormatSensitivityTable(const std::vector<SensitivityRow>& rows) {
  std::ostringstream md;
  const double request = rows.empty() ? kNaN : rows.front().result.fixed_forward[0].request;
  const int seeds = rows.empty() ? 0 : rows.front().result.options.seeds;
  const std::vector<std::vector<SensitivityCell>> cells = SensitivityCells(rows);
  const std::vector<SensitivityMetric>& metrics = SensitivityMetrics();
  std::vector<double> ranks;  // K distinct values: the interval's coverage with K seeds
  for (int k = 1; k <= seeds; ++k) ranks.push_back(k);
  const auto name = [](const SensitivityRow& row) {
    return row.c.field == "nominal" ? std::string("*nominal*") : "`" + row.c.field + "`";
  };
  md << "*Simulated* (MuJoCo Nao V6, sensor noise on, " << seeds
     << (seeds == 1 ? " seed" : " seeds") << " per point). One field of the robot's variation "
     << "at a time. Each cell: the median over the seeds and its 95 % confidence interval "
     << "(percentile bootstrap of the median, src/eval/seed_stats.h; with " << seeds
     << (seeds == 1 ? " seed" : " seeds")
     << " and distinct values the exact probability that it encloses the true median is "
     << CoverageText(MakeSampleStatistic(ranks))
     << "). Forward speed: the true mean over the measured "
     << "window at a " << Num(request, 2)
     << " m/s request; a seed that fell counts as 0 m/s. CoM y-error: mean |expected - "
        "measured| of the CoM's y over the same window; a seed that fell counts as +inf (inf). "
        "Lateral push: per seed the largest impulse of the search's trials that the seed held "
        "(0 if none), on the search's grid (its resolution in metrics.json); the search itself "
        "bisects on no seed falling. (k fell): k seeds fell at the request.\n\n";
  md << "| field | value";
  for (const SensitivityMetric& m : metrics) md << " | " << m.label;
  md << " | runs fell |\n|---|---";
  for (std::size_t m = 0; m < metrics.size(); ++m) md << "|---";
  md << "|---|\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const EvalResult& r = rows[i].result;
    md << "| " << name(rows[i]) << " | " << rows[i].c.value;
    for (std::size_t m = 0; m < metrics.size(); ++m) {
      const SampleStatistic& v = cells[i][m].value;
      md << " | ";
      if (v.n == 0) {
        md << "n/a";
        continue;
      }
      md << (std::isinf(v.median) ? std::string("inf") : Num(v.median, metrics[m].digits)) << " ["
         << IntervalText(v, metrics[m].digits) << "]";
      if (m < 4) {
        const int falls = r.fixed_forward[m % 2].falls;
        if (falls > 0) md << " (" << falls << " fell)";
      }
    }
    md << " | " << r.falls_total << " / " << r.runs_total << " |\n";
  }
  md << "\n**Against the nominal robot.** Per case and metric the paired difference case - "
        "nominal on the same seeds (same seed, same noise): its median and 95 % confidence "
        "interval over the seeds (percentile bootstrap of the median of the differences; a "
        "pair where both fell is left out, one where one fell is +-inf). *within noise*: the "
        "interval contains 0 (for the pushes: reaches within the search's resolution of 0); "
        "*higher* / *lower*: the whole interval lies above / below; *one seed*: a single pair, "
        "no interval. Beyond noise says that the difference is larger than the seed-to-seed "
        "noise, not that it matters: in the open loop the engine does not read the noisy "
        "sensors, every seed walks the same, and a difference smaller than the digits shown "
        "(0.000) is beyond noise too.\n\n";
  md << "| field | value";
  for (const SensitivityMetric& m : metrics) md << " | " << m.label;
  md << " |\n|---|---";
  for (std::size_t m = 0; m < metrics.size(); ++m) md << "|---";
  md << "|\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].c.field == "nominal") continue;
    md << "| " << name(rows[i]) << " | " << rows[i].c.value;
    for (std::size_t m = 0; m < metrics.size(); ++m) {
      const SensitivityCell& c = cells[i][m];
      md << " | ";
      if (c.vs_nominal.n == 0) {
        md << VerdictText(c.verdict);
        continue;
      }
      const std::string median = std::isinf(c.vs_nominal.median)
                                     ? std::string(c.vs_nominal.median > 0 ? "+inf" : "-inf")
                                     : Signed(c.vs_nominal.median, metrics[m].digits);
      const bool within = c.verdict == NoiseVerdict::kWithinNoise;
      md << median << " [" << IntervalText(c.vs_nominal, metrics[m].digits) << "] "
         << (within ? "" : "**") << VerdictText(c.verdict) << (within ? "" : "**");
    }
    md << " |\n";
  }
  return md.str();
}

}  // namespace lipmwalk::eval
