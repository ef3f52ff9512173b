#include "eval/odometry_courses.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "config/params_yaml.h"
#include "eval/experiment.h"
#include "eval/odometry_error.h"
#include "eval/protocol.h"
#include "eval/report.h"
#include "eval/run_pool.h"
#include "eval/scenarios.h"
#include "eval/seed_stats.h"
#include "sim/controller_factory.h"
#include "sim/engine_controller.h"
#include "sim/runner.h"
#include "sim/scenario.h"

namespace lipmwalk::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToDeg = 180.0 / kPi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return v > 0 ? "inf" : (v < 0 ? "-inf" : "n/a");
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string Json(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6f", v);
  return buf;
}

CourseLeg TargetLeg(double x, double y, double theta) { return {false, {x, y, theta}, 0.0}; }

// A generous time for a leg: the target mode walks at most 0.7 of the limits (0.21 m/s forward,
// 1.1 rad/s), sideways far from the target at half of it (0.04 m/s), and accelerates per step
// [s].
double LegAllowance(const CourseLeg& leg) {
  if (leg.speed) return leg.duration_s + 3.0;
  return 4.0 + std::abs(leg.value.x) / 0.12 + std::abs(leg.value.y) / 0.03 +
         std::abs(leg.value.theta) / 0.5;
}

// One run to do: which item, which robot and seed.
struct Job {
  OdometryRunKind kind = OdometryRunKind::kCourse;
  std::string item;
  std::vector<CourseLeg> legs;
  const PopulationRobot* robot = nullptr;
  std::uint64_t seed = 1;
  bool keep_path = false;
  Pose2 target;
  double drift_speed = 0.0;
};

std::string ScenarioText(const Job& job, const std::string& params_yaml, double duration) {
  return "# lipmwalk-eval --odometry: " + job.item + "\nduration_s: " + YamlNumber(duration) +
         "\nseed: " + std::to_string(job.seed) +
         "\nnoise: default\nclosed_loop: true\nparams: " + params_yaml +
         "\ncommands:\n  - {t: 0, mode: stand}\n" + VariationScenarioText(job.robot->variation);
}

// Least-squares slope of y over t.
double Slope(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = t.size();
  if (n < 2) return kNaN;
  double mt = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mt += t[i];
    my += y[i];
  }
  mt /= n;
  my /= n;
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    num += (t[i] - mt) * (y[i] - my);
    den += (t[i] - mt) * (t[i] - mt);
  }
  return den > 0.0 ? num / den : kNaN;
}

}  // namespace

sim::RunOptions CourseRunOptions(std::vector<CourseLeg> legs, CourseController** course) {
  *course = nullptr;
  sim::RunOptions o;
  o.write_files = false;
  o.write_timing = false;
  o.make_controller = [legs = std::move(legs), course](const sim::Scenario& s,
                                                       const sim::Simulator& simulator) {
    sim::ControllerSetup setup = sim::MakeController(s, simulator);
    auto c = std::make_unique<CourseController>(std::move(setup.controller), legs, kCourseStandS,
                                                s.cycle_s);
    *course = c.get();
    setup.controller = std::move(c);
    return setup;
  };
  return o;
}

namespace {

OdometryRun RunJob(const Job& job, const std::string& params_yaml) {
  double duration = kCourseStandS + 1.0;
  for (const CourseLeg& leg : job.legs) duration += LegAllowance(leg);
  const sim::Scenario scenario =
      sim::ParseScenario(ScenarioText(job, params_yaml, duration), job.item + ".yaml");
  CourseController* course = nullptr;
  sim::RunOptions o = CourseRunOptions(job.legs, &course);
  OdometryRun run;
  run.kind = job.kind;
  run.item = job.item;
  run.robot = job.robot->name;
  run.seed = job.seed;
  run.target = job.target;
  run.drift_speed = job.drift_speed;
  GaitCyclePath path;
  std::vector<double> drift_t, drift_yaw;
  double last_yaw = 0.0, unwrapped = 0.0;
  bool first = true;
  int cycle = 0;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  o.on_cycle = [&](const sim::CycleRecord& c) {
    path.Add(Eigen::Vector2d(c.X_0T.x, c.X_0T.y), static_cast<int>(c.output->support_leg));
    for (int i = 0; i < 9; ++i) cov(i / 3, i % 3) = c.output->odometry_covariance[i];
    if (first) {
      last_yaw = unwrapped = c.X_0T.theta;
      first = false;
    }
    unwrapped += WrapAngle(c.X_0T.theta - last_yaw);
    last_yaw = c.X_0T.theta;
    if (job.kind == OdometryRunKind::kDrift) {
      const double from = kCourseStandS + kDriftSettleS;
      if (c.t >= from && c.t < kCourseStandS + kDriftWalkS) {
        drift_t.push_back(c.t);
        drift_yaw.push_back(unwrapped);
      }
    }
    if (job.keep_path && cycle % 5 == 0) run.path.push_back({c.t, c.X_0T, c.output->odometry});
    ++cycle;
  };
  const sim::RunResult r = sim::RunScenario(scenario, o);
  run.fell = r.fell;
  run.completed = course != nullptr && course->done();
  run.truth_end = r.gt_final_pose;
  run.odometry_end = r.odometry_final_pose;
  run.path_length_m = path.Length();
  run.predicted_position_std_m = std::sqrt(std::max(0.0, cov(0, 0) + cov(1, 1)));
  run.predicted_heading_std_deg = std::sqrt(std::max(0.0, cov(2, 2))) * kRadToDeg;
  if (job.kind == OdometryRunKind::kDrift)
    run.drift_deg_per_s = Slope(drift_t, drift_yaw) * kRadToDeg;
  ComputeRunErrors(&run);
  return run;
}

std::string OdometrySpreadJson(const OdometrySpread& s) {
  return "{\"n\": " + std::to_string(s.n) + ", \"falls\": " + std::to_string(s.falls) +
         ", \"median\": " + Json(s.median) + ", \"p90\": " + Json(s.p90) +
         ", \"max\": " + Json(s.max) + ", \"ci95_lo\": " + Json(s.ci95_lo) +
         ", \"ci95_hi\": " + Json(s.ci95_hi) + ", \"coverage\": " + Json(s.coverage) + "}";
}

// "lo .. hi unit (coverage)": the median's 95 % confidence interval of a spread.
std::string CiText(const OdometrySpread& s, int digits, const std::string& unit) {
  SampleStatistic st;
  st.n = s.n;
  st.ci95_lo = s.ci95_lo;
  st.ci95_hi = s.ci95_hi;
  st.coverage = s.coverage;
  return IntervalText(st, digits) + " " + unit + " (" + CoverageText(st) + ")";
}

// The values of one item over the runs; a fall or an unfinished course counts as +inf.
std::vector<double> Values(const OdometryResult& r, const std::string& item,
                           double OdometryRun::*field) {
  std::vector<double> v;
  for (const OdometryRun& run : r.runs) {
    if (run.item != item) continue;
    v.push_back(run.fell || !run.completed ? kInf : run.*field);
  }
  return v;
}

std::vector<double> KindValues(const OdometryResult& r, OdometryRunKind kind,
                               double OdometryRun::*field, double drift_speed = -1.0) {
  std::vector<double> v;
  for (const OdometryRun& run : r.runs) {
    if (run.kind != kind) continue;
    if (drift_speed >= 0.0 && std::abs(run.drift_speed - drift_speed) > 1e-9) continue;
    const double x = run.*field;
    v.push_back(run.fell || !run.completed ? kInf
                                           : (kind == OdometryRunKind::kDrift ? std::abs(x) : x));
  }
  return v;
}

// RMS of the finite values.
double Rms(const std::vector<double>& v) {
  double s = 0.0;
  int n = 0;
  for (double x : v) {
    if (!std::isfinite(x)) continue;
    s += x * x;
    ++n;
  }
  return n > 0 ? std::sqrt(s / n) : kNaN;
}

const std::vector<double> kDriftSpeeds = {0.2, 0.3};

}  // namespace

std::vector<CourseSpec> OdometryCourses() {
  std::vector<CourseSpec> c;
  c.push_back({"straight", {TargetLeg(5.0, 0.0, 0.0)}, 5.0, 0.0});
  c.push_back({"L",
               {TargetLeg(3.0, 0.0, 0.0), TargetLeg(0.0, 0.0, 0.5 * kPi), TargetLeg(2.0, 0.0, 0.0)},
               5.0,
               0.5 * kPi});
  CourseSpec square{"square", {}, 8.0, 2.0 * kPi};
  for (int i = 0; i < 4; ++i) {
    square.legs.push_back(TargetLeg(2.0, 0.0, 0.0));
    square.legs.push_back(TargetLeg(0.0, 0.0, 0.5 * kPi));
  }
  c.push_back(square);
  c.push_back({"sideways", {TargetLeg(0.0, 2.0, 0.0)}, 2.0, 0.0});
  c.push_back({"spot720", {{true, {0.0, 0.0, 1.0}, 4.0 * kPi}}, 0.0, 4.0 * kPi});
  return c;
}

std::vector<Pose2> TargetAccuracyTargets() {
  return {{1.0, 0.0, 0.0},  {2.0, 0.0, 3.0},   {1.2, 1.2, -1.6},  {0.0, 1.5, 1.57},
          {-1.0, 0.5, 2.5}, {0.5, -1.8, -3.0}, {-1.4, -1.4, 0.8}, {0.3, 0.3, -2.0}};
}

CourseController::CourseController(std::unique_ptr<sim::Controller> engine,
                                   std::vector<CourseLeg> legs, double start_s, double cycle_s)
    : engine_(std::move(engine)), legs_(std::move(legs)), start_s_(start_s), cycle_s_(cycle_s) {}

void CourseController::Update(const SensorFrame& frame, const WalkRequest& /*request*/,
                              MotionOutput* out) {
  t_ += cycle_s_;
  WalkRequest r;  // stand
  if (leg_ < 0 && t_ >= start_s_) {
    leg_ = 0;
    leg_t_ = 0.0;
    stood_s_ = 0.0;
    walked_ = false;
    ++id_;
    leg_starts_.push_back(t_);
  }
  if (leg_ >= 0 && !done()) {
    const CourseLeg& leg = legs_[leg_];
    leg_t_ += cycle_s_;
    const bool standing = out->state == WalkState::kStanding;
    if (!standing) walked_ = true;
    stood_s_ = standing && walked_ ? stood_s_ + cycle_s_ : 0.0;
    if (leg.speed) {
      if (leg_t_ < leg.duration_s) {
        r.mode = WalkRequest::Mode::kSpeed;
        r.speed = leg.value;
      }
    } else {
      r.mode = WalkRequest::Mode::kTarget;
      r.target = leg.value;
      r.id = id_;
    }
    const bool finished = (stood_s_ >= kLegSettleS) || leg_t_ > kLegTimeoutS;
    if (finished) {
      ++leg_;
      leg_t_ = 0.0;
      stood_s_ = 0.0;
      walked_ = false;
      ++id_;
      leg_starts_.push_back(t_);
    }
  }
  engine_->Update(frame, r, out);
}

OdometrySpread OdometrySpreadOf(const std::vector<double>& values) {
  OdometrySpread s;
  s.n = static_cast<int>(values.size());
  for (double v : values) s.falls += !std::isfinite(v);
  if (values.empty()) return s;
  s.median = Quantile(values, 0.5);
  s.p90 = Quantile(values, 0.9);
  s.max = *std::max_element(values.begin(), values.end());
  const SampleStatistic st = MakeSampleStatistic(values);
  s.ci95_lo = st.ci95_lo;
  s.ci95_hi = st.ci95_hi;
  s.coverage = st.coverage;
  return s;
}

void ComputeRunErrors(OdometryRun* run) {
  const OdometryError e = CalcOdometryError(run->odometry_end, run->truth_end, run->path_length_m);
  run->position_error_m = e.position_m;
  run->position_error_pct = run->path_length_m > 0.5 ? e.position_pct : kNaN;
  run->heading_error_deg = e.heading_deg;
  if (run->kind == OdometryRunKind::kTarget) {
    run->target_distance_m =
        std::hypot(run->truth_end.x - run->target.x, run->truth_end.y - run->target.y);
    run->target_heading_rad = std::abs(WrapAngle(run->truth_end.theta - run->target.theta));
  }
}

OdometryResult RunOdometry(const std::vector<PopulationRobot>& robots,
                           const OdometryOptions& options,
                           const std::function<void(const std::string&)>& log) {
  const auto start = std::chrono::steady_clock::now();
  OdometryResult result;
  result.options = options;
  for (const PopulationRobot& robot : robots) result.robots.push_back(robot.name);
  const sim::Scenario plain = sim::ParseScenario("duration_s: 1\n", "eval_params.yaml");
  Params params = sim::MakeEngineParams(plain);
  for (const std::string& file : options.param_files) config::ApplyParamsFile(file, &params);
  const std::string params_yaml = ParamsYaml(params);

  const auto wanted = [&](const std::string& item) {
    return options.items.empty() ||
           std::find(options.items.begin(), options.items.end(), item) != options.items.end();
  };
  std::vector<Job> jobs;
  const std::vector<CourseSpec> courses = OdometryCourses();
  std::vector<Pose2> targets = TargetAccuracyTargets();
  if (options.quick) targets.resize(4);
  for (const PopulationRobot& robot : robots) {
    for (int s = 1; s <= options.seeds; ++s) {
      for (const CourseSpec& c : courses) {
        if (!wanted(c.name)) continue;
        Job j;
        j.item = c.name;
        j.legs = c.legs;
        j.robot = &robot;
        j.seed = static_cast<std::uint64_t>(s);
        j.keep_path = s == 1 && &robot == &robots.front();
        jobs.push_back(j);
      }
      for (std::size_t i = 0; i < targets.size() && wanted("targets"); ++i) {
        Job j;
        j.kind = OdometryRunKind::kTarget;
        j.item = "target_" + std::to_string(i);
        j.legs = {TargetLeg(targets[i].x, targets[i].y, targets[i].theta)};
        j.target = targets[i];
        j.robot = &robot;
        j.seed = static_cast<std::uint64_t>(s);
        jobs.push_back(j);
      }
      for (double v : kDriftSpeeds) {
        if (options.quick && v > 0.25) continue;
        if (!wanted("drift_" + Fixed(v, 2))) continue;
        Job j;
        j.kind = OdometryRunKind::kDrift;
        j.item = "drift_" + Fixed(v, 2);
        j.legs = {{true, {v, 0.0, 0.0}, kDriftWalkS}};
        j.drift_speed = v;
        j.robot = &robot;
        j.seed = static_cast<std::uint64_t>(s);
        jobs.push_back(j);
      }
    }
  }
  result.runs.resize(jobs.size());
  if (log)
    log(std::to_string(jobs.size()) + " runs on " + std::to_string(options.workers) + " worker(s)");
  ForEachInParallel(static_cast<int>(jobs.size()), std::max(1, options.workers),
                    [&](int i) { result.runs[i] = RunJob(jobs[i], params_yaml); });
  for (const Job& j : jobs) {
    double d = kCourseStandS + 1.0;
    for (const CourseLeg& leg : j.legs) d += LegAllowance(leg);
    result.simulated_s += d;
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::string FormatOdometryJson(const OdometryResult& r, const std::string& command,
                               const std::string& commit) {
  std::string j = "{\n  \"mode\": \"odometry\",\n  \"command\": \"" + command +
                  "\",\n  \"git_commit\": \"" + commit + "\",\n  \"odometry\": {\n";
  j += "    \"seeds\": " + std::to_string(r.options.seeds) +
       ", \"quick\": " + (r.options.quick ? "true" : "false") + ", \"robots\": [";
  for (std::size_t i = 0; i < r.robots.size(); ++i) {
    j += (i ? ", \"" : "\"") + r.robots[i] + "\"";
  }
  j += "],\n    \"courses\": {\n";
  const std::vector<CourseSpec> courses = OdometryCourses();
  for (std::size_t c = 0; c < courses.size(); ++c) {
    const std::string& n = courses[c].name;
    j +=
        "      \"" + n + "\": {\"position_error_pct\": " +
        OdometrySpreadJson(OdometrySpreadOf(Values(r, n, &OdometryRun::position_error_pct))) +
        ", \"heading_error_deg\": " +
        OdometrySpreadJson(OdometrySpreadOf(Values(r, n, &OdometryRun::heading_error_deg))) +
        ", \"position_error_m\": " +
        OdometrySpreadJson(OdometrySpreadOf(Values(r, n, &OdometryRun::position_error_m))) +
        ", \"predicted_position_std_m_rms\": " +
        Json(Rms(Values(r, n, &OdometryRun::predicted_position_std_m))) +
        ", \"predicted_heading_std_deg_rms\": " +
        Json(Rms(Values(r, n, &OdometryRun::predicted_heading_std_deg))) +
        ", \"position_error_m_rms\": " + Json(Rms(Values(r, n, &OdometryRun::position_error_m))) +
        ", \"heading_error_deg_rms\": " + Json(Rms(Values(r, n, &OdometryRun::heading_error_deg))) +
        "}" + (c + 1 < courses.size() ? "," : "") + "\n";
  }
  j += "    },\n    \"targets\": {\"distance_m\": " +
       OdometrySpreadJson(OdometrySpreadOf(
           KindValues(r, OdometryRunKind::kTarget, &OdometryRun::target_distance_m))) +
       ", \"heading_rad\": " +
       OdometrySpreadJson(OdometrySpreadOf(
           KindValues(r, OdometryRunKind::kTarget, &OdometryRun::target_heading_rad))) +
       "},\n    \"drift_deg_per_s\": {";
  for (std::size_t i = 0; i < kDriftSpeeds.size(); ++i) {
    j += (i ? ", \"" : "\"") + Fixed(kDriftSpeeds[i], 2) + "\": " +
         OdometrySpreadJson(OdometrySpreadOf(KindValues(
             r, OdometryRunKind::kDrift, &OdometryRun::drift_deg_per_s, kDriftSpeeds[i])));
  }
  j += "},\n    \"runs\": [\n";
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    const OdometryRun& x = r.runs[i];
    j += "      {\"item\": \"" + x.item + "\", \"robot\": \"" + x.robot +
         "\", \"seed\": " + std::to_string(x.seed) + ", \"fell\": " + (x.fell ? "true" : "false") +
         ", \"completed\": " + (x.completed ? "true" : "false") + ", \"truth_end\": [" +
         Json(x.truth_end.x) + ", " + Json(x.truth_end.y) + ", " + Json(x.truth_end.theta) +
         "], \"odometry_end\": [" + Json(x.odometry_end.x) + ", " + Json(x.odometry_end.y) + ", " +
         Json(x.odometry_end.theta) + "], \"path_length_m\": " + Json(x.path_length_m) +
         ", \"position_error_pct\": " + Json(x.position_error_pct) +
         ", \"heading_error_deg\": " + Json(x.heading_error_deg) +
         ", \"predicted_position_std_m\": " + Json(x.predicted_position_std_m) +
         ", \"predicted_heading_std_deg\": " + Json(x.predicted_heading_std_deg) +
         ", \"target_distance_m\": " + Json(x.target_distance_m) +
         ", \"target_heading_rad\": " + Json(x.target_heading_rad) +
         ", \"drift_deg_per_s\": " + Json(x.drift_deg_per_s) + "}" +
         (i + 1 < r.runs.size() ? "," : "") + "\n";
  }
  j += "    ],\n    \"wall_time_s\": " + Json(r.wall_time_s) + "\n  }\n}\n";
  return j;
}

std::string FormatOdometryReport(const OdometryResult& r, const std::string& command,
                                 const std::string& commit) {
  std::string m = "# Odometry and target walking (issue 13), simulated\n\n";
  m += "`" + command + "`, commit " + commit + "; robots: ";
  for (std::size_t i = 0; i < r.robots.size(); ++i) m += (i ? ", " : "") + r.robots[i];
  m += "; " + std::to_string(r.options.seeds) + " seed(s) each; " + std::to_string(r.runs.size()) +
       " runs, " + Fixed(r.simulated_s, 0) + " s simulated in " + Fixed(r.wall_time_s, 1) +
       " s. Closed loop, default sensor noise and bias. Every figure is over the runs (robot x "
       "seed): the median, its 95 % confidence interval (the percentile bootstrap of the median "
       "over the runs, src/eval/seed_stats.h; in brackets the interval's exact probability of "
       "enclosing the true median, \"ties\" where values tie and it is not stated) and the 90th "
       "percentile; a fall or a course not finished counts as +inf (an error as large as can "
       "be: it stays in the sample, and a median or bound that reaches it is inf). The runs of "
       "one robot share its variation, so the interval over the runs is narrower than one over "
       "robots would be.\n\n";
  m += "## Targets\n\n| Target (issue 13) | median | 95 % confidence (coverage) | p90 | max | "
       "reached (median) |\n|---|---|---|---|---|---|\n";
  const std::vector<CourseSpec> courses = OdometryCourses();
  for (const CourseSpec& c : courses) {
    if (c.length_m > 0.0) {
      const OdometrySpread s =
          OdometrySpreadOf(Values(r, c.name, &OdometryRun::position_error_pct));
      m += "| " + c.name + ": end position error <= 3 % of the distance | " + Fixed(s.median, 2) +
           " % | " + CiText(s, 2, "%") + " | " + Fixed(s.p90, 2) + " % | " + Fixed(s.max, 2) +
           " % | " + (s.median <= 3.0 ? "yes" : "no") + " |\n";
    }
    const OdometrySpread h = OdometrySpreadOf(Values(r, c.name, &OdometryRun::heading_error_deg));
    m += "| " + c.name + ": end heading error <= 3 deg | " + Fixed(h.median, 2) + " deg | " +
         CiText(h, 2, "deg") + " | " + Fixed(h.p90, 2) + " deg | " + Fixed(h.max, 2) + " deg | " +
         (h.median <= 3.0 ? "yes" : "no") + " |\n";
  }
  const OdometrySpread td =
      OdometrySpreadOf(KindValues(r, OdometryRunKind::kTarget, &OdometryRun::target_distance_m));
  const OdometrySpread th =
      OdometrySpreadOf(KindValues(r, OdometryRunKind::kTarget, &OdometryRun::target_heading_rad));
  m += "| target mode: true end within 5 cm of the target | " + Fixed(td.median, 3) + " m | " +
       CiText(td, 3, "m") + " | " + Fixed(td.p90, 3) + " m | " + Fixed(td.max, 3) + " m | " +
       (td.median <= 0.05 ? "yes" : "no") + " |\n";
  m += "| target mode: true end heading within 0.05 rad | " + Fixed(th.median, 3) + " rad | " +
       CiText(th, 3, "rad") + " | " + Fixed(th.p90, 3) + " rad | " + Fixed(th.max, 3) + " rad | " +
       (th.median <= 0.05 ? "yes" : "no") + " |\n";
  for (double v : kDriftSpeeds) {
    const OdometrySpread d =
        OdometrySpreadOf(KindValues(r, OdometryRunKind::kDrift, &OdometryRun::drift_deg_per_s, v));
    if (d.n == 0) continue;
    m += "| heading drift walking straight at " + Fixed(v, 1) +
         " m/s, |true rate| <= 0.2 deg/s | " + Fixed(d.median, 3) + " deg/s | " +
         CiText(d, 3, "deg/s") + " | " + Fixed(d.p90, 3) + " deg/s | " + Fixed(d.max, 3) +
         " deg/s | " + (d.median <= 0.2 ? "yes" : "no") + " |\n";
  }
  m += "\n## The covariance against the errors\n\nPer course: the RMS of the odometry's own "
       "end-pose standard deviation (MotionOutput::odometry_covariance: sqrt(var x + var y), "
       "sqrt(var theta)) beside the RMS of the measured end errors over the runs (a consistent "
       "model has them about equal; the errors also hold systematic parts the model does not "
       "know).\n\n| course | predicted position std (RMS) | position error (RMS) | predicted "
       "heading std (RMS) | heading error (RMS) |\n|---|---|---|---|---|\n";
  for (const CourseSpec& c : courses) {
    m += "| " + c.name + " | " +
         Fixed(Rms(Values(r, c.name, &OdometryRun::predicted_position_std_m)), 3) + " m | " +
         Fixed(Rms(Values(r, c.name, &OdometryRun::position_error_m)), 3) + " m | " +
         Fixed(Rms(Values(r, c.name, &OdometryRun::predicted_heading_std_deg)), 2) + " deg | " +
         Fixed(Rms(Values(r, c.name, &OdometryRun::heading_error_deg)), 2) + " deg |\n";
  }
  m += "\n## Per run\n\n| item | robot | seed | fell | done | true end (x, y, theta) | odometry "
       "end | "
       "position error | heading error | target distance / heading | drift |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const OdometryRun& x : r.runs) {
    m += "| " + x.item + " | " + x.robot + " | " + std::to_string(x.seed) + " | " +
         (x.fell ? "yes" : "no") + " | " + (x.completed ? "yes" : "no") + " | (" +
         Fixed(x.truth_end.x, 3) + ", " + Fixed(x.truth_end.y, 3) + ", " +
         Fixed(x.truth_end.theta, 3) + ") | (" + Fixed(x.odometry_end.x, 3) + ", " +
         Fixed(x.odometry_end.y, 3) + ", " + Fixed(x.odometry_end.theta, 3) + ") | " +
         Fixed(x.position_error_m, 3) + " m, " + Fixed(x.position_error_pct, 2) + " % | " +
         Fixed(x.heading_error_deg, 2) + " deg | " +
         (x.kind == OdometryRunKind::kTarget
              ? Fixed(x.target_distance_m, 3) + " m / " + Fixed(x.target_heading_rad, 3) + " rad"
              : std::string("")) +
         " | " + (x.kind == OdometryRunKind::kDrift ? Fixed(x.drift_deg_per_s, 3) + " deg/s" : "") +
         " |\n";
  }
  m += "\n## Keys (metrics.json, \"odometry\")\n\n"
       "- `courses.<name>.position_error_pct`, `.heading_error_deg`, `.position_error_m`: "
       "{n, falls, median, p90, max, ci95_lo, ci95_hi, coverage} over the runs of the course: "
       "|odometry end - true end| in "
       "% of the true path length (once per gait cycle), |wrapped heading difference| [deg], the "
       "same in metres. Courses: straight (5 m), L (3 m, 90 deg on the spot, 2 m; the next "
       "target only once the robot has stood 0.5 s), square (2 m sides, 90 deg after each), "
       "sideways (2 m), spot720 (4 pi at 1 rad/s on the spot; heading only).\n"
       "- `courses.<name>.predicted_position_std_m_rms`, `.predicted_heading_std_deg_rms`, "
       "`.position_error_m_rms`, `.heading_error_deg_rms`: the covariance check above.\n"
       "- `targets.distance_m`, `targets.heading_rad`: the true end pose's distance and heading "
       "error to the target, over the targets (src/eval/odometry_courses.cc "
       "TargetAccuracyTargets: up to 2 m, any heading) and runs.\n"
       "- `drift_deg_per_s.<speed>`: |true heading rate| walking straight at that speed for 20 s "
       "(least squares from 3 s after the request) [deg/s].\n"
       "- ci95_lo, ci95_hi: the median's 95 % percentile-bootstrap confidence interval over "
       "the runs (robot x seed; 2000 resamples, fixed seed); coverage: the exact probability "
       "that the interval's order statistics enclose the true median (null where values tie). "
       "The same {n, falls, median, p90, max, ci95_lo, ci95_hi, coverage} for the targets and "
       "the drift. null: not measured, or +inf (a fall; counted in falls).\n"
       "- `runs[]`: every run (item, robot, seed, fell, completed, ends, errors).\n\n"
       "The paths: odometry_paths.svg (nominal robot, seed 1; solid ground truth, dashed "
       "odometry).\n";
  return m;
}

std::string FormatCoursePathsSvg(const OdometryResult& r) {
  const double W = 720, H = 720, M = 50;
  std::string svg =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"720\" height=\"720\" viewBox=\"0 0 720 "
      "720\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"720\" height=\"720\" "
      "fill=\"white\"/>\n<text x=\"360\" y=\"20\" text-anchor=\"middle\">Odometry (dashed) "
      "against ground truth (solid), simulated, nominal robot, seed 1 [m]</text>\n";
  double x0 = kInf, x1 = -kInf, y0 = kInf, y1 = -kInf;
  for (const OdometryRun& run : r.runs) {
    for (const PathSample& p : run.path) {
      for (const Pose2& q : {p.truth, p.odometry}) {
        x0 = std::min(x0, q.x);
        x1 = std::max(x1, q.x);
        y0 = std::min(y0, q.y);
        y1 = std::max(y1, q.y);
      }
    }
  }
  if (!(x1 > x0)) return svg + "<text x=\"360\" y=\"360\">no paths</text>\n</svg>\n";
  const double span = std::max(x1 - x0, y1 - y0) * 1.05 + 0.1;
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  const auto X = [&](double x) { return M + (x - cx + 0.5 * span) / span * (W - 2 * M); };
  const auto Y = [&](double y) { return H - M - (y - cy + 0.5 * span) / span * (H - 2 * M); };
  svg += "<rect x=\"" + Fixed(M, 1) + "\" y=\"" + Fixed(M, 1) + "\" width=\"" +
         Fixed(W - 2 * M, 1) + "\" height=\"" + Fixed(H - 2 * M, 1) +
         "\" fill=\"none\" stroke=\"black\"/>\n";
  for (int k = 0; k <= 4; ++k) {
    const double x = cx - 0.5 * span + k * span / 4, y = cy - 0.5 * span + k * span / 4;
    svg += "<text x=\"" + Fixed(X(x), 1) + "\" y=\"" + Fixed(H - M + 16, 1) +
           "\" text-anchor=\"middle\">" + Fixed(x, 1) + "</text>\n<text x=\"" + Fixed(M - 5, 1) +
           "\" y=\"" + Fixed(Y(y) + 4, 1) + "\" text-anchor=\"end\">" + Fixed(y, 1) + "</text>\n";
  }
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  int c = 0, legend = 0;
  for (const OdometryRun& run : r.runs) {
    if (run.path.empty()) continue;
    const char* colour = colours[c++ % 6];
    for (int odo = 0; odo < 2; ++odo) {
      std::string pts;
      for (const PathSample& p : run.path) {
        const Pose2& q = odo ? p.odometry : p.truth;
        pts += Fixed(X(q.x), 1) + "," + Fixed(Y(q.y), 1) + " ";
      }
      svg += std::string("<polyline fill=\"none\" stroke=\"") + colour + "\" stroke-width=\"1.5\"" +
             (odo ? " stroke-dasharray=\"5,3\"" : "") + " points=\"" + pts + "\"/>\n";
    }
    svg += "<text x=\"" + Fixed(M + 10, 1) + "\" y=\"" + Fixed(M + 16 + 14 * legend++, 1) +
           "\" fill=\"" + colour + "\">" + run.item + "</text>\n";
  }
  return svg + "</svg>\n";
}

int RunOdometryMode(int random_robots, int seeds, bool quick, int jobs,
                    const std::vector<std::string>& param_files, const std::string& out_dir,
                    const std::string& command, const std::string& commit,
                    const std::vector<std::string>& items,
                    const std::vector<std::string>& robot_names) {
  namespace fs = std::filesystem;
  try {
    std::vector<PopulationRobot> robots =
        BuildPopulation(std::max(0, random_robots), sim::DefaultProfileDir());
    if (random_robots < 0) robots.resize(1);  // the nominal robot alone
    if (!robot_names.empty()) {
      robots.erase(std::remove_if(robots.begin(), robots.end(),
                                  [&](const PopulationRobot& r) {
                                    return std::find(robot_names.begin(), robot_names.end(),
                                                     r.name) == robot_names.end();
                                  }),
                   robots.end());
      if (robots.empty()) throw std::invalid_argument("--odometry-robot: no such robot");
    }
    OdometryOptions o;
    o.quick = quick;
    o.seeds = seeds > 0 ? seeds : (quick ? 1 : 3);
    o.workers = jobs > 0 ? jobs : DefaultWorkers();
    o.param_files = param_files;
    o.items = items;
    fs::create_directories(out_dir);
    std::fprintf(stderr, "lipmwalk-eval: odometry (%s), %zu robot(s), %d seed(s), %d worker(s)\n",
                 quick ? "quick" : "full", robots.size(), o.seeds, o.workers);
    const OdometryResult r = RunOdometry(
        robots, o, [](const std::string& line) { std::fprintf(stderr, "  %s\n", line.c_str()); });
    const fs::path dir(out_dir);
    WriteTextFile((dir / "metrics.json").string(), FormatOdometryJson(r, command, commit));
    WriteTextFile((dir / "report.md").string(), FormatOdometryReport(r, command, commit));
    WriteTextFile((dir / "odometry_paths.svg").string(), FormatCoursePathsSvg(r));
    int falls = 0;
    for (const OdometryRun& x : r.runs) falls += x.fell;
    std::printf(
        "lipmwalk-eval: odometry, %zu runs (%d fell) in %.1f s\nwrote %s/report.md, "
        "%s/metrics.json, %s/odometry_paths.svg\n",
        r.runs.size(), falls, r.wall_time_s, out_dir.c_str(), out_dir.c_str(), out_dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lipmwalk-eval: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace lipmwalk::eval
