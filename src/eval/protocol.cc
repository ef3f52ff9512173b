#include "eval/protocol.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "config/params_yaml.h"
#include "eval/experiment.h"
#include "sim/engine_controller.h"
#include "sim/scenario.h"

namespace lipmwalk::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string Fixed(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

// The `params:` value for a forward request: the snapshot, with the forward limit raised only
// where v exceeds it.
std::string ForwardParams(const Params& params, const SpeedLimits& limits, double v) {
  const int f = static_cast<int>(Direction::kForward);
  return v > limits.configured[f] ? ParamsYaml(params, LimitKey(Direction::kForward),
                                               RampLimit(limits, Direction::kForward))
                                  : ParamsYaml(params);
}

std::string SeedSuffix(std::uint64_t seed) { return "_s" + std::to_string(seed); }

// Every line of `text` indented by two spaces (a block map under a key); a leading
// "robot_variation:" line, if FormatRobotVariationYaml writes one, is dropped.
std::string Indented(const std::string& text) {
  std::string out;
  std::size_t begin = 0;
  bool first = true;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(begin, end - begin);
    begin = end + 1;
    const bool header = first && line.rfind("robot_variation:", 0) == 0 &&
                        line.find_first_not_of(' ', 16) == std::string::npos;
    first = false;
    if (header || line.find_first_not_of(' ') == std::string::npos) continue;
    out += "  " + line + "\n";
  }
  return out;
}

// A walk run with the observer's feedback off (the scenario's closed_loop: false).
void SetOpenLoop(RunSpec* spec) {
  const std::string on = "\nclosed_loop: true\n";
  const std::size_t at = spec->yaml.find(on);
  if (at != std::string::npos) spec->yaml.replace(at, on.size(), "\nclosed_loop: false\n");
}

class RampExperiment : public Experiment {
 public:
  RampExperiment(RampResult* result, const ProtocolOptions& o, const Params& params,
                 const SpeedLimits& limits)
      : result_(result), seeds_(o.seeds) {
    result_->limit_configured = limits.configured[static_cast<int>(result->direction)];
    result_->limit_used = RampLimit(limits, result->direction);
    params_ = ParamsYaml(RampParams(params, result->direction), LimitKey(result->direction),
                         result_->limit_used);
  }
  bool done() const override { return result_->ramp.done(); }
  std::vector<RunSpec> Next() override {
    const Direction d = result_->direction;
    const double v = result_->ramp.NextRequest();
    std::vector<RunSpec> runs;
    for (int s = 1; s <= seeds_; ++s) {
      runs.push_back(WalkRun(Name(d, v) + SeedSuffix(s), std::string("ramp_") + DirectionName(d),
                             DirectionSpeed(d, v), params_, s));
    }
    return runs;
  }
  void Take(const std::vector<const RunOutcome*>& outcomes) override {
    result_->ramp.Add(RampPointOf(result_->direction, outcomes));
  }
  /// The run of seed 1 at request v (for the video).
  RunSpec Spec(double v) const {
    const Direction d = result_->direction;
    return WalkRun(Name(d, v) + SeedSuffix(1), std::string("ramp_") + DirectionName(d),
                   DirectionSpeed(d, v), params_, 1);
  }
  static std::string Name(Direction d, double v) {
    return std::string("ramp_") + DirectionName(d) + "_" +
           (d == Direction::kTurning ? Fixed(v * 180.0 / kPi, 0) + "dps" : Fixed(v, 3) + "mps");
  }

 private:
  RampResult* result_;
  int seeds_;
  std::string params_;
};

class PushExperiment : public Experiment {
 public:
  PushExperiment(PushResult* result, const ProtocolOptions& o, const Params& params,
                 const SpeedLimits& limits, bool keep_series)
      : result_(result),
        seeds_(o.seeds),
        params_(ForwardParams(params, limits, result->walk_speed)),
        keep_series_(keep_series) {}
  bool done() const override { return result_->search.done(); }
  std::vector<RunSpec> Next() override {
    const double J = result_->search.Next();
    std::vector<RunSpec> runs;
    for (int s = 1; s <= seeds_; ++s) {
      RunSpec spec = Spec(J, s);
      spec.keep_series = keep_series_ && s == 1;
      runs.push_back(spec);
    }
    return runs;
  }
  void Take(const std::vector<const RunOutcome*>& outcomes) override {
    ImpulseTrial trial;
    std::vector<bool> fell;
    for (const RunOutcome* o : outcomes) {
      ++trial.seeds;
      if (o->result.fell) ++trial.falls;
      fell.push_back(o->result.fell);
      if (std::isfinite(o->sampled_pose.theta)) {
        result_->heading_at_push_max_deg = std::max(result_->heading_at_push_max_deg,
                                                    std::abs(o->sampled_pose.theta) * 180.0 / kPi);
      }
    }
    if (keep_series_ && !outcomes.empty()) {
      series_.push_back(outcomes.front()->series);
      const std::vector<double>& t = outcomes.front()->result.push_times_s;
      push_times_.push_back(t.empty() ? PushTime() : t.front());
    }
    result_->search.Add(trial);
    result_->trial_fell_per_seed.push_back(std::move(fell));
  }
  RunSpec Spec(double J, std::uint64_t seed) const {
    const std::string name =
        std::string("push_") + (result_->half_speed ? "half_speed_" : "spot_") +
        PushAxisName(result_->axis) + (result_->closed_loop ? "_closed_" : "_open_") + Fixed(J, 4) +
        "Ns" + SeedSuffix(seed);
    RunSpec spec =
        PushRun(name, result_->axis, J, result_->walk_speed, result_->closed_loop, params_, seed);
    spec.group = result_->half_speed ? "push_half_speed" : "push_on_the_spot";
    return spec;
  }
  /// Series of seed 1 per trial, in the order of search.trials() (keep_series only).
  const std::vector<std::vector<SeriesSample>>& series() const { return series_; }
  /// When the push of seed 1 started, per trial (keep_series only) [s].
  const std::vector<double>& push_times() const { return push_times_; }

 private:
  PushResult* result_;
  int seeds_;
  std::string params_;
  bool keep_series_;
  std::vector<std::vector<SeriesSample>> series_;
  std::vector<double> push_times_;
};

void TakeCourse(const std::vector<const RunOutcome*>& outcomes, CourseResult* course,
                std::vector<SeriesSample>* series) {
  std::vector<double> pct, deg, len;
  for (const RunOutcome* o : outcomes) {
    ++course->runs;
    if (o->result.fell) {
      ++course->falls;
      course->position_pct_per_seed.push_back(std::numeric_limits<double>::quiet_NaN());
      course->heading_deg_per_seed.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    const OdometryError e = CalcOdometryError(o->result.odometry_final_pose,
                                              o->result.gt_final_pose, o->gt_path_length_m);
    course->errors.push_back(e);
    course->position_pct_per_seed.push_back(e.position_pct);
    course->heading_deg_per_seed.push_back(e.heading_deg);
    pct.push_back(e.position_pct);
    deg.push_back(e.heading_deg);
    len.push_back(e.path_length_m);
  }
  course->position_pct_mean = Mean(pct);
  course->heading_deg_mean = Mean(deg);
  course->path_length_mean_m = Mean(len);
  if (!outcomes.empty()) *series = outcomes.front()->series;
}

}  // namespace

ProtocolOptions ProtocolOptions::Population(int seeds) {
  ProtocolOptions o;
  o.seeds = seeds;
  o.ramp_step = {0.04, 0.04, 0.04, 20.0 * kDegToRad};
  o.push_bisection_steps = 4;
  o.selection.fixed_forward = true;
  return o;
}

std::string VariationScenarioText(const sim::RobotVariation& variation) {
  if (variation.IsNominal()) return "";
  return "robot_variation:\n" + Indented(sim::FormatRobotVariationYaml(variation));
}

ProtocolOptions ProtocolOptions::Quick() {
  ProtocolOptions o;
  o.quick = true;
  o.seeds = 1;
  o.ramp_step = {0.04, 0.04, 0.04, 20.0 * kDegToRad};
  o.push_bisection_steps = 3;
  o.course_length_m = 2.0;
  return o;
}

const PushResult* FindPush(const EvalResult& result, PushAxis axis, bool closed_loop,
                           bool half_speed) {
  for (const PushResult& p : result.pushes) {
    if (p.axis == axis && p.closed_loop == closed_loop && p.half_speed == half_speed) return &p;
  }
  return nullptr;
}

EvalResult RunProtocol(const ProtocolOptions& options,
                       const std::function<void(const std::string&)>& log) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  EvalResult result;
  result.options = options;

  // one snapshot of the engine's parameters as a plain walk run gets them (defaults and the
  // robot's overlay): every run sets all of them, so editing config/ meanwhile changes nothing
  const sim::Scenario plain = sim::ParseScenario("duration_s: 1\n", "eval_params.yaml");
  Params params = sim::MakeEngineParams(plain);
  for (const std::string& file : options.param_files) config::ApplyParamsFile(file, &params);
  const std::string params_yaml = ParamsYaml(params);
  result.params_yaml = config::ParamsToYaml(params);
  result.limits = ReadSpeedLimits(params);
  const SpeedLimits& limits = result.limits;

  // reserve: experiments keep pointers into these vectors
  result.ramps.reserve(kNumDirections);
  result.pushes.reserve(2 * 2 * kNumPushAxes);  // {on the spot, half speed} x {closed, open}
  result.courses.resize(2);

  const ProtocolSelection& sel = options.selection;
  std::vector<std::unique_ptr<Experiment>> experiments;
  std::vector<std::unique_ptr<Experiment>> owned_unused;  // ramps not selected: for Spec() only
  std::vector<RampExperiment*> ramps;
  for (int d = 0; d < kNumDirections; ++d) {
    result.ramps.emplace_back(static_cast<Direction>(d), options.ramp_step[d], options.ramp_cap[d],
                              options.ramp_failures_to_stop);
    auto e = std::make_unique<RampExperiment>(&result.ramps.back(), options, params, limits);
    ramps.push_back(e.get());
    if (sel.ramps[d])
      experiments.push_back(std::move(e));
    else
      owned_unused.push_back(std::move(e));
  }

  // CoM y-error on the spot and at 10 cm/s
  const auto com_runs = [&](const std::string& name, double v, bool keep) {
    std::vector<RunSpec> runs;
    for (int s = 1; s <= options.seeds; ++s) {
      RunSpec spec = WalkRun(name + SeedSuffix(s), "com", DirectionSpeed(Direction::kForward, v),
                             ForwardParams(params, limits, v), s);
      spec.keep_series = keep && s == 1;
      runs.push_back(spec);
    }
    return runs;
  };
  const auto com_take = [](double* mm, int* falls, std::vector<double>* per_seed,
                           std::vector<SeriesSample>* series) {
    return [mm, falls, per_seed, series](const std::vector<const RunOutcome*>& outcomes) {
      std::vector<double> e;
      for (const RunOutcome* o : outcomes) {
        if (o->result.fell) {
          ++*falls;
          per_seed->push_back(std::numeric_limits<double>::quiet_NaN());
        } else {
          e.push_back(o->result.window.com_error_y_mm_mean);
          per_seed->push_back(e.back());
        }
      }
      *mm = Mean(e);
      if (series != nullptr && !outcomes.empty()) *series = outcomes.front()->series;
    };
  };
  std::vector<SeriesSample> spot_series;
  if (sel.com) {
    experiments.push_back(
        std::make_unique<OneRound>(com_runs("com_on_the_spot", kOnTheSpotSpeed, true),
                                   com_take(&result.com.in_place_mm, &result.com.in_place_falls,
                                            &result.com.in_place_per_seed, &spot_series)));
    experiments.push_back(std::make_unique<OneRound>(
        com_runs("com_" + Fixed(options.com_speed, 2) + "mps", options.com_speed, false),
        com_take(&result.com.v10_mm, &result.com.v10_falls, &result.com.v10_per_seed, nullptr)));
  }

  // the fixed forward request, closed and open loop
  if (sel.fixed_forward) {
    for (int loop = 0; loop < 2; ++loop) {
      FixedRequestResult* fixed = &result.fixed_forward[loop];
      fixed->closed_loop = loop == 0;
      fixed->request = options.fixed_forward_request;
      const double v = options.fixed_forward_request;
      std::vector<RunSpec> runs;
      for (int s = 1; s <= options.seeds; ++s) {
        RunSpec spec = WalkRun(std::string("fixed_forward_") + (loop == 0 ? "closed_" : "open_") +
                                   Fixed(v, 3) + "mps" + SeedSuffix(s),
                               "fixed_forward", DirectionSpeed(Direction::kForward, v),
                               ForwardParams(params, limits, v), s);
        if (loop == 1) SetOpenLoop(&spec);
        runs.push_back(spec);
      }
      experiments.push_back(
          std::make_unique<OneRound>(runs, [fixed](const std::vector<const RunOutcome*>& out) {
            std::vector<double> speeds, errors;
            for (const RunOutcome* o : out) {
              ++fixed->seeds;
              if (o->result.fell) {
                ++fixed->falls;
                fixed->speed_per_seed.push_back(std::numeric_limits<double>::quiet_NaN());
                fixed->com_error_y_mm_per_seed.push_back(std::numeric_limits<double>::quiet_NaN());
                continue;
              }
              fixed->speed_per_seed.push_back(o->result.window.gt_mean_velocity.x);
              fixed->com_error_y_mm_per_seed.push_back(o->result.window.com_error_y_mm_mean);
              speeds.push_back(o->result.window.gt_mean_velocity.x);
              errors.push_back(o->result.window.com_error_y_mm_mean);
            }
            fixed->speed_mean = Mean(speeds);
            fixed->com_error_y_mm = Mean(errors);
          }));
    }
  }

  // odometry courses
  const double course_v = options.course_speed;
  result.courses[0].name = "straight";
  result.courses[1].name = "L";
  std::vector<RunSpec> straight, l_course;
  for (int s = 1; s <= options.seeds; ++s) {
    straight.push_back(StraightCourse("odometry_straight" + SeedSuffix(s), options.course_length_m,
                                      std::min(course_v, limits.configured[0]), params_yaml, s));
    l_course.push_back(LCourse("odometry_L" + SeedSuffix(s), options.course_length_m, course_v,
                               limits, params_yaml, s));
    straight.back().keep_series = l_course.back().keep_series = s == 1;
  }
  for (CourseResult& c : result.courses) c.nominal_length_m = options.course_length_m;
  if (sel.odometry) {
    experiments.push_back(
        std::make_unique<OneRound>(straight, [&](const std::vector<const RunOutcome*>& o) {
          TakeCourse(o, &result.courses[0], &result.plots.course_straight);
        }));
    experiments.push_back(
        std::make_unique<OneRound>(l_course, [&](const std::vector<const RunOutcome*>& o) {
          TakeCourse(o, &result.courses[1], &result.plots.course_l);
        }));
  }

  // pushes on the spot; at half speed once the forward ramp is done
  PushExperiment* fig10_source = nullptr;
  const auto add_pushes = [&](bool half, double speed) {
    for (int a = 0; a < kNumPushAxes; ++a) {
      if (!sel.push_axes[a]) continue;
      for (bool closed : {true, false}) {
        if (!closed && !sel.push_open_loop) continue;
        result.pushes.emplace_back(static_cast<PushAxis>(a), closed, half, speed, options);
        const bool keep = !half && closed && static_cast<PushAxis>(a) == PushAxis::kLateral;
        auto e =
            std::make_unique<PushExperiment>(&result.pushes.back(), options, params, limits, keep);
        if (keep) fig10_source = e.get();
        experiments.push_back(std::move(e));
      }
    }
  };
  add_pushes(false, kOnTheSpotSpeed);
  bool half_speed_added = false;

  // every run: the robot's variation and the robot's name
  const std::string variation_text = VariationScenarioText(options.variation);
  const auto decorate = [&](RunSpec* spec) {
    spec->name = options.run_name_prefix + spec->name;
    spec->yaml += variation_text;
  };

  // rounds
  std::vector<double> cycle_us, rtf;  // per run, for the medians over all runs
  while (true) {
    const RampResult& forward = result.ramps[static_cast<int>(Direction::kForward)];
    if (!half_speed_added && sel.half_speed_pushes && sel.ramps[0] && forward.ramp.done()) {
      half_speed_added = true;
      const double v_max = forward.ramp.MaxMeasured();
      if (std::isfinite(v_max) && v_max > 0.0) add_pushes(true, 0.5 * v_max);
    }
    Round round = CollectRound(experiments);
    std::vector<RunSpec>& specs = round.specs;
    if (specs.empty()) break;
    for (RunSpec& spec : specs) decorate(&spec);
    const Clock::time_point t0 = Clock::now();
    const std::vector<RunOutcome> outcomes = RunAll(specs, options.workers);
    ++result.rounds;
    DistributeRound(round, outcomes);
    int falls = 0;
    for (std::size_t i = 0; i < specs.size(); ++i) {
      ++result.runs_total;
      ++result.runs_by_group[specs[i].group];
      result.falls_by_group[specs[i].group] += 0;  // every group is listed, with 0 falls too
      if (outcomes[i].result.fell) {
        ++falls;
        ++result.falls_total;
        ++result.falls_by_group[specs[i].group];
      }
    }
    for (const RunOutcome& o : outcomes) {
      cycle_us.push_back(o.result.engine_cycle_us_median);
      rtf.push_back(o.result.realtime_factor);
    }
    if (log) {
      log("round " + std::to_string(result.rounds) + ": " + std::to_string(specs.size()) +
          " runs, " + std::to_string(falls) + " fell, " +
          Fixed(std::chrono::duration<double>(Clock::now() - t0).count(), 1) + " s");
    }
  }
  result.engine_cycle_us_median = Median(cycle_us);
  result.realtime_factor = Median(rtf);

  // CoM y-error at the highest holding forward request
  const RampResult& forward = result.ramps[static_cast<int>(Direction::kForward)];
  const int i_fwd = forward.ramp.HighestHoldingRequestIndex();
  if (i_fwd >= 0) {
    result.com.max_forward_mm = forward.ramp.points()[i_fwd].com_error_y_mm;
    result.com.max_forward_request = forward.ramp.points()[i_fwd].request;
  }

  // plots: Fig. 9 (the last 3 s on the spot), Fig. 10 (+-1.5 s around the largest holding
  // lateral push on the spot, closed loop)
  const double spot_end = kStandS + kAccelS + kMeasureS;
  result.plots.fig9 = Slice(spot_series, spot_end - 3.0, spot_end);
  const PushResult* lateral = FindPush(result, PushAxis::kLateral, true, false);
  int i_lateral = -1;  // the trial of the video and of Fig. 10
  if (lateral != nullptr && fig10_source != nullptr) {
    const std::vector<ImpulseTrial>& trials = lateral->search.trials();
    for (int i = 0; i < static_cast<int>(trials.size()); ++i) {
      if (trials[i].holds() &&
          (i_lateral < 0 || trials[i].impulse_Ns > trials[i_lateral].impulse_Ns)) {
        i_lateral = i;
      }
    }
    if (i_lateral >= 0) {
      const double t_push = fig10_source->push_times()[i_lateral];
      result.plots.fig10_push_t = t_push;
      result.plots.fig10_impulse_Ns = trials[i_lateral].impulse_Ns;
      result.plots.fig10 = Slice(fig10_source->series()[i_lateral], t_push - 1.5, t_push + 1.5);
    }
  }

  // videos: one run per class, seed 1
  for (int d = 0; d < kNumDirections; ++d) {
    const SpeedRamp& ramp = result.ramps[d].ramp;
    if (ramp.points().empty()) continue;
    const int i = ramp.HighestHoldingRequestIndex();
    const RampPoint& p = ramp.points()[i >= 0 ? i : 0];
    VideoSpec v;
    v.name = DirectionName(static_cast<Direction>(d));
    v.run = ramps[d]->Spec(p.request);
    v.from_s = spot_end - kMeasureS;
    v.to_s = spot_end;
    v.what =
        std::string(i >= 0 ? "the highest holding request, " : "no point held: the first, ") +
        (d == static_cast<int>(Direction::kTurning) ? Fixed(p.request * 180.0 / kPi, 0) + " deg/s"
                                                    : Fixed(p.request, 2) + " m/s");
    result.videos.push_back(v);
  }
  if (lateral != nullptr && !lateral->search.trials().empty() && fig10_source != nullptr &&
      !fig10_source->push_times().empty()) {
    const int i = i_lateral >= 0 ? i_lateral : 0;
    const double J = lateral->search.trials()[i].impulse_Ns;
    VideoSpec v;
    v.name = "push_lateral";
    v.run = fig10_source->Spec(J, 1);
    v.from_s = 0.0;
    const double t_push = i < static_cast<int>(fig10_source->push_times().size())
                              ? fig10_source->push_times()[i]
                              : PushTime();
    v.to_s = t_push + kPushDurationS + kAfterPushS;
    v.what = (i_lateral >= 0 ? "the largest holding lateral push on the spot, "
                             : "no lateral push held: the first, ") +
             Fixed(J, 2) + " N s at t = " + Fixed(t_push, 2) + " s";
    result.videos.push_back(v);
  }
  {
    VideoSpec v;
    v.name = "odometry_L";
    v.run = l_course.front();
    v.run.keep_series = false;
    const double t_turn = LCourseTimes(options.course_length_m, course_v, limits)[0];
    v.from_s = std::max(0.0, t_turn - 3.0);
    v.to_s = v.from_s + 10.0;
    if (!sel.odometry) v.name.clear();  // not run: dropped below
    v.what =
        "the L course around its turn (the turn target is sent at t = " + Fixed(t_turn, 1) + " s)";
    result.videos.push_back(v);
  }
  result.videos.erase(std::remove_if(result.videos.begin(), result.videos.end(),
                                     [](const VideoSpec& v) { return v.name.empty(); }),
                      result.videos.end());
  for (VideoSpec& v : result.videos) decorate(&v.run);
  result.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

sim::RunResult RenderVideo(const VideoSpec& video, const std::string& path) {
  sim::RunOptions options;
  options.video_path = path;
  options.video_from_s = video.from_s;
  options.video_to_s = video.to_s;
  return RunOne(video.run, options).result;
}

}  // namespace lipmwalk::eval
