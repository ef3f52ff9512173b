#include "eval/balance_protocol.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>

#include "config/params_yaml.h"
#include "core/body/nao_data.h"
#include "eval/experiment.h"
#include "eval/protocol.h"
#include "eval/report.h"
#include "sim/engine_controller.h"
#include "sim/scenario.h"

namespace lipmwalk::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRadToDeg = 180.0 / kPi;

std::string Fixed(double v, int digits) { return FormatFixed(v, digits); }

std::string Num(double v) {  // JSON number; null for NaN / inf
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

const char* LegName(SupportLeg leg) {
  return leg == SupportLeg::kLeft ? "left" : leg == SupportLeg::kRight ? "right" : "both";
}

std::string Header(const std::string& name, std::uint64_t seed, double duration, bool closed,
                   const std::string& params_yaml) {
  return "# lipmwalk-eval --balance: " + name + "\nduration_s: " + YamlNumber(duration) +
         "\nseed: " + std::to_string(seed) +
         "\nnoise: default\nclosed_loop: " + (closed ? "true" : "false") +
         "\nparams: " + params_yaml + "\ncommands:\n" + "  - {t: 0, mode: stand}\n";
}

std::string SpeedCommand(double t, const Pose2& v) {
  return "  - {t: " + YamlNumber(t) + ", mode: speed, vx: " + YamlNumber(v.x) +
         ", vy: " + YamlNumber(v.y) + ", vtheta: " + YamlNumber(v.theta) + "}\n";
}

std::string LoopName(int loop) { return loop == 0 ? "closed" : "open"; }

class PushExperiment : public Experiment {
 public:
  PushExperiment(BalancePushSearch* s, const PopulationRobot& robot, const std::string& params,
                 const BalanceOptions& o, bool keep_all_series)
      : s_(s), robot_(robot), params_(params), o_(o), keep_(keep_all_series) {}
  bool done() const override { return s_->search.done(); }
  std::vector<RunSpec> Next() override {
    const double J = s_->search.Next();
    std::vector<RunSpec> runs;
    for (int seed = 1; seed <= o_.seeds; ++seed) {
      const std::string name = RobotSlug(robot_.name) + "__push_" + GaitName(s_->gait) + "_" +
                               BalancePushName(s_->dir) + "_" + LegName(s_->leg) + "_p" +
                               Fixed(s_->phase, 2) + "_" + LoopName(s_->closed_loop ? 0 : 1) + "_" +
                               Fixed(J, 4) + "Ns_s" + std::to_string(seed);
      RunSpec spec = BalancePushRun(name, s_->dir, J, o_.push_speeds[s_->gait], s_->leg, s_->phase,
                                    s_->closed_loop, params_, robot_.variation, seed, o_);
      spec.keep_series = seed == 1;
      runs.push_back(spec);
    }
    return runs;
  }
  void Take(const std::vector<const RunOutcome*>& outcomes) override {
    ImpulseTrial trial;
    for (std::size_t i = 0; i < outcomes.size(); ++i) {
      const RunOutcome* o = outcomes[i];
      ++trial.seeds;
      const std::vector<double>& t = o->result.push_times_s;
      const bool triggered = !t.empty() && std::isfinite(t.front());
      if (!triggered) ++s_->untriggered;
      if (o->result.fell || !triggered) ++trial.falls;
      if (i == 0 && triggered) {
        const double phase = MeasuredPhase(o->series, t.front());
        if (std::isfinite(phase)) {
          phase_sum_ += phase;
          ++s_->measured_phase_n;
          s_->measured_phase_mean = phase_sum_ / s_->measured_phase_n;
        }
        if (keep_) {
          series_.push_back(o->series);
          push_times_.push_back(t.front());
        }
      } else if (i == 0 && keep_) {
        series_.emplace_back();
        push_times_.push_back(kNaN);
      }
    }
    s_->search.Add(trial);
  }
  const std::vector<std::vector<SeriesSample>>& series() const { return series_; }
  const std::vector<double>& push_times() const { return push_times_; }

 private:
  BalancePushSearch* s_;
  const PopulationRobot& robot_;
  std::string params_;
  const BalanceOptions& o_;
  bool keep_;
  double phase_sum_ = 0.0;
  std::vector<std::vector<SeriesSample>> series_;
  std::vector<double> push_times_;
};

class RampExperiment : public Experiment {
 public:
  RampExperiment(SpeedRamp* ramp, Direction d, bool closed, const PopulationRobot& robot,
                 const std::string& params, int seeds)
      : ramp_(ramp), d_(d), closed_(closed), robot_(robot), params_(params), seeds_(seeds) {}
  bool done() const override { return ramp_->done(); }
  std::vector<RunSpec> Next() override {
    const double v = ramp_->NextRequest();
    std::vector<RunSpec> runs;
    for (int seed = 1; seed <= seeds_; ++seed) {
      const std::string name =
          RobotSlug(robot_.name) + "__ramp_" + DirectionName(d_) + "_" + LoopName(closed_ ? 0 : 1) +
          "_" +
          (d_ == Direction::kTurning ? Fixed(v * kRadToDeg, 0) + "dps" : Fixed(v, 3) + "mps") +
          "_s" + std::to_string(seed);
      runs.push_back(BalanceWalkRun(name, std::string("ramp_") + DirectionName(d_),
                                    DirectionSpeed(d_, v), kAccelS + kMeasureS, closed_, params_,
                                    robot_.variation, seed));
    }
    return runs;
  }
  void Take(const std::vector<const RunOutcome*>& outcomes) override {
    ramp_->Add(RampPointOf(d_, outcomes));
  }

 private:
  SpeedRamp* ramp_;
  Direction d_;
  bool closed_;
  const PopulationRobot& robot_;
  std::string params_;
  int seeds_;
};

std::string JointSign(Joint j, double offset_rad) {
  return std::string(JointName(j)) + (offset_rad >= 0.0 ? "+" : "") +
         Fixed(offset_rad * kRadToDeg, 1) + "deg";
}

const char* AxisKey(int a) { return PushAxisName(static_cast<PushAxis>(a)); }

double NominalPushTarget(int axis) {  // issue 12: today's nominal figures, backward 2.0
  return axis == 0 ? 3.25 : axis == 1 ? 2.19 : 2.0;
}

}  // namespace

// --- names and cases ---

const char* BalancePushName(BalancePush push) {
  switch (push) {
    case BalancePush::kLateralLeft:
      return "lateral_left";
    case BalancePush::kLateralRight:
      return "lateral_right";
    case BalancePush::kForward:
      return "forward";
    case BalancePush::kBackward:
      return "backward";
  }
  return "?";
}

std::array<double, 3> BalancePushImpulse(BalancePush push, double J) {
  switch (push) {
    case BalancePush::kLateralLeft:
      return {0.0, J, 0.0};
    case BalancePush::kLateralRight:
      return {0.0, -J, 0.0};
    case BalancePush::kForward:
      return {J, 0.0, 0.0};
    case BalancePush::kBackward:
      return {-J, 0.0, 0.0};
  }
  return {};
}

PushAxis AxisOf(BalancePush push) {
  switch (push) {
    case BalancePush::kLateralLeft:
    case BalancePush::kLateralRight:
      return PushAxis::kLateral;
    case BalancePush::kForward:
      return PushAxis::kForward;
    case BalancePush::kBackward:
      return PushAxis::kBackward;
  }
  return PushAxis::kLateral;
}

const char* GaitName(int gait) { return gait == 0 ? "on_the_spot" : "half_speed"; }

std::vector<TrackingRequest> TrackingRequests() {
  return {{"forward_0.10", Direction::kForward, 0.10},
          {"forward_0.20", Direction::kForward, 0.20},
          {"forward_0.30", Direction::kForward, 0.30},
          {"sideways_0.10", Direction::kSideways, 0.10},
          {"turning_1.00", Direction::kTurning, 1.00}};
}

std::vector<Joint> LegJoints() {
  return {Joint::kLHipYawPitch, Joint::kLHipRoll,    Joint::kLHipPitch, Joint::kLKneePitch,
          Joint::kLAnklePitch,  Joint::kLAnkleRoll,  Joint::kRHipRoll,  Joint::kRHipPitch,
          Joint::kRKneePitch,   Joint::kRAnklePitch, Joint::kRAnkleRoll};
}

std::vector<std::pair<Joint, Joint>> CalibrationPairs() {
  return {{Joint::kLHipRoll, Joint::kLAnklePitch},   {Joint::kRHipRoll, Joint::kRAnklePitch},
          {Joint::kLKneePitch, Joint::kLAnklePitch}, {Joint::kRKneePitch, Joint::kRAnklePitch},
          {Joint::kLHipPitch, Joint::kLKneePitch},   {Joint::kRHipPitch, Joint::kRKneePitch},
          {Joint::kLHipRoll, Joint::kLAnkleRoll},    {Joint::kRHipRoll, Joint::kRAnkleRoll},
          {Joint::kLHipRoll, Joint::kRHipRoll}};
}

std::vector<CalibrationCase> CalibrationCases(double offset_rad) {
  std::vector<CalibrationCase> cases = {{kCalibrationReference, {}}};
  for (Joint j : LegJoints()) {
    for (double s : {1.0, -1.0}) {
      cases.push_back({JointSign(j, s * offset_rad), {{j, s * offset_rad}}});
    }
  }
  for (const auto& [a, b] : CalibrationPairs()) {
    for (double s : {1.0, -1.0}) {
      cases.push_back({JointSign(a, s * offset_rad) + "," + JointSign(b, s * offset_rad),
                       {{a, s * offset_rad}, {b, s * offset_rad}}});
    }
  }
  return cases;
}

std::vector<DivergenceCase> DivergenceCases(double com_offset_m, double servo_scale,
                                            double backlash_rad) {
  std::vector<DivergenceCase> cases;
  const int torso = static_cast<int>(body::Link::kTorso);
  for (int axis = 0; axis < 2; ++axis) {
    for (double s : {1.0, -1.0}) {
      DivergenceCase c;
      c.variation.link_com_offset_m[torso][axis] = s * com_offset_m;
      c.name = std::string("torso_com_") + (axis == 0 ? "x" : "y") + (s > 0 ? "+" : "-") +
               Fixed(com_offset_m, 2) + "m";
      cases.push_back(c);
    }
  }
  DivergenceCase servo, backlash;
  servo.name = "servo_strength_legs_x" + Fixed(servo_scale, 2);
  backlash.name = "backlash_legs_" + Fixed(backlash_rad * kRadToDeg, 1) + "deg";
  for (int j = 0; j < kNumLolaJoints; ++j) {
    if (sim::GroupOf(static_cast<Joint>(j)) != sim::JointGroup::kLeg) continue;
    servo.variation.servo_strength_scale[j] = servo_scale;
    backlash.variation.backlash_rad[j] = backlash_rad;
  }
  cases.push_back(servo);
  cases.push_back(backlash);
  return cases;
}

sim::RobotVariation Combine(const sim::RobotVariation& base, const sim::RobotVariation& change) {
  sim::RobotVariation v = base;
  for (int l = 0; l < body::kNumLinks; ++l) {
    v.link_mass_scale[l] *= change.link_mass_scale[l];
    for (int k = 0; k < 3; ++k) v.link_com_offset_m[l][k] += change.link_com_offset_m[l][k];
  }
  for (int j = 0; j < kNumLolaJoints; ++j) {
    v.joint_offset_rad[j] += change.joint_offset_rad[j];
    v.backlash_rad[j] += change.backlash_rad[j];
    v.servo_strength_scale[j] *= change.servo_strength_scale[j];
    v.joint_friction_scale[j] *= change.joint_friction_scale[j];
    v.armature_scale[j] *= change.armature_scale[j];
  }
  if (std::isfinite(change.floor_friction)) v.floor_friction = change.floor_friction;
  for (int k = 0; k < 2; ++k) v.imu_angle_bias_rad[k] += change.imu_angle_bias_rad[k];
  v.extra_latency_s += change.extra_latency_s;
  if (!change.IsNominal()) v.name = base.name + "+custom";
  return v;
}

BalanceOptions BalanceOptions::Quick() {
  BalanceOptions o;
  o.quick = true;
  o.seeds = 1;
  o.push_phases = {0.5};
  o.push_first_Ns = 1.0;
  o.push_bisection_steps = 2;
  o.push_walk_in_s = 3.0;
  o.push_after_s = 3.0;
  o.calibration_all_robots = false;
  o.divergence_all_robots = false;
  o.ramp_step = {0.04, 0.04, 0.04, 20.0 * kPi / 180.0};
  return o;
}

BalanceOptions BalanceOptions::PushesOnly() const {
  BalanceOptions o = *this;
  o.calibration = false;
  o.divergence = false;
  o.tracking = false;
  o.ramps.fill(false);
  o.com = false;
  return o;
}

// --- logic ---

double BalancePushSearch::Held() const {
  const double h = search.LargestHolding();
  return std::isfinite(h) ? h : 0.0;
}

RobotBalance::RobotBalance() {
  for (auto& loop : push_mean_Ns) {
    for (auto& gait : loop) gait.fill(kNaN);
  }
  com_spot_mm.fill(kNaN);
  com_full_mm.fill(kNaN);
  turning_drop_dps.fill(kNaN);
}

double MeasuredPhase(const std::vector<SeriesSample>& series, double t_push_s) {
  std::size_t k = 0;
  while (k < series.size() && series[k].t + 5e-7 < t_push_s) ++k;
  if (k >= series.size() || std::abs(series[k].t - t_push_s) > 1e-6) return kNaN;
  const int leg = series[k].support_leg;
  if (leg == 0) return kNaN;
  std::size_t b = k;
  while (b > 0 && series[b - 1].support_leg == leg) --b;
  if (b == 0) return kNaN;  // the phase began before the series
  std::size_t e = k + 1;
  while (e < series.size() && series[e].support_leg == leg) ++e;
  if (e >= series.size()) return kNaN;  // the phase did not end within the series
  const double t_b = series[b].t, t_e = series[e].t;
  return (t_push_s - t_b) / (t_e - t_b);
}

double TurningDrop(const SpeedRamp& ramp) {
  const int top = ramp.HighestHoldingRequestIndex();
  if (top < 0) return kNaN;
  double best = -kInf, drop = 0.0;
  for (int i = 0; i <= top; ++i) {
    const RampPoint& p = ramp.points()[i];
    if (!p.holds() || !std::isfinite(p.measured_mean)) continue;
    if (best > 0.0) drop = std::max(drop, (best - p.measured_mean) / best);
    best = std::max(best, p.measured_mean);
  }
  return drop;
}

double PushMean(const std::vector<BalancePushSearch>& searches, int robot, bool closed_loop,
                int gait, PushAxis axis) {
  std::vector<double> v;
  for (const BalancePushSearch& s : searches) {
    if (s.robot == robot && s.closed_loop == closed_loop && s.gait == gait && AxisOf(s.dir) == axis)
      v.push_back(s.Held());
  }
  return Mean(v);
}

Spread SpreadOf(const std::vector<double>& values) {
  std::vector<double> x;
  for (double v : values) {
    if (!std::isnan(v)) x.push_back(v);
  }
  Spread s;
  s.n = static_cast<int>(x.size());
  if (x.empty()) return s;
  s.median = Quantile(x, 0.5);
  s.p10 = Quantile(x, 0.1);
  s.p90 = Quantile(x, 0.9);
  s.min = *std::min_element(x.begin(), x.end());
  s.max = *std::max_element(x.begin(), x.end());
  return s;
}

namespace {

// Per-robot values of one quantity, per loop.
std::vector<double> PerRobot(const BalanceResult& r, int loop,
                             const std::function<double(const RobotBalance&, int)>& f) {
  std::vector<double> v;
  for (const RobotBalance& b : r.per_robot) v.push_back(f(b, loop));
  return v;
}

double RampMax(const RobotBalance& b, int loop, Direction d) {
  const int i = static_cast<int>(d);
  if (b.ramps[loop].size() <= static_cast<std::size_t>(i)) return kNaN;
  const SpeedRamp& ramp = b.ramps[loop][i];
  if (ramp.points().empty()) return kNaN;  // not run
  const double m = ramp.MaxMeasured();
  return std::isfinite(m) ? m : 0.0;  // nothing held: 0
}

}  // namespace

std::vector<BalanceTarget> BalanceTargets(const BalanceResult& r) {
  std::vector<BalanceTarget> t;
  // pushes: closed/open ratio per robot, its population median
  for (int g = 0; g < kNumGaits; ++g) {
    for (int a = 0; a < kNumBalanceAxes; ++a) {
      BalanceTarget row;
      row.key = std::string("push_ratio.") + GaitName(g) + "." + AxisKey(a);
      row.what = std::string("largest push held, ") + AxisKey(a) + ", " +
                 (g == 0 ? "on the spot" : "at half speed") +
                 ": population median (open, closed) and of closed/open";
      row.target = "median closed/open >= 1.3";
      row.unit = "N s";
      std::vector<double> ratios, open, closed;
      for (const RobotBalance& b : r.per_robot) {
        const double c = b.push_mean_Ns[0][g][a], o = b.push_mean_Ns[1][g][a];
        closed.push_back(c);
        open.push_back(o);
        if (std::isfinite(c) && std::isfinite(o)) ratios.push_back(o > 0.0 ? c / o : kInf);
      }
      row.open = SpreadOf(open).median;
      row.closed = SpreadOf(closed).median;
      row.measured = !ratios.empty();
      row.ratio = SpreadOf(ratios).median;
      row.reached = row.measured && row.ratio >= 1.3;
      t.push_back(row);
    }
  }
  // pushes: the nominal robot on the spot, closed loop, not below today's figures
  for (std::size_t i = 0; i < r.robots.size() && i < r.per_robot.size(); ++i) {
    if (r.robots[i].name != "nominal") continue;
    for (int a = 0; a < kNumBalanceAxes; ++a) {
      BalanceTarget row;
      row.key = std::string("push_nominal.on_the_spot.") + AxisKey(a);
      row.what = std::string("largest push held by the nominal robot, ") + AxisKey(a) +
                 ", on the spot (mean over phases and legs)";
      row.target = "closed >= " + Fixed(NominalPushTarget(a), 2) + " N s";
      row.unit = "N s";
      row.open = r.per_robot[i].push_mean_Ns[1][0][a];
      row.closed = r.per_robot[i].push_mean_Ns[0][0][a];
      row.measured = std::isfinite(row.closed);
      row.reached = row.measured && row.closed >= NominalPushTarget(a);
      t.push_back(row);
    }
  }
  // calibration: robot-cases with a fall, single joints and pairs
  for (int pairs = 0; pairs < 2; ++pairs) {
    BalanceTarget row;
    row.key = pairs == 0 ? "calibration.single_joint" : "calibration.joint_pairs";
    row.what = std::string("encoder offsets +-") +
               Fixed(r.options.calibration_offset_rad * kRadToDeg, 1) + " deg on " +
               (pairs == 0 ? "one leg joint" : "two leg joints") + ", " +
               Fixed(r.options.calibration_speed, 2) + " m/s for " +
               Fixed(r.options.calibration_walk_s, 0) + " s: cases with a fall";
    row.target = "closed: 0 cases";
    row.unit = "cases";
    int n = 0;
    std::array<int, 2> falls{}, ref_falls{}, ref_runs{};
    for (const CaseFalls& c : r.calibration) {
      if (c.name == kCalibrationReference) {
        for (int l = 0; l < 2; ++l) {
          ref_falls[l] += c.falls[l];
          ref_runs[l] += c.runs[l];
        }
        continue;
      }
      if ((c.name.find(',') != std::string::npos) != (pairs == 1)) continue;
      ++n;
      for (int l = 0; l < 2; ++l) falls[l] += c.falls[l] > 0;
    }
    row.measured = n > 0;
    row.closed = row.measured ? falls[0] : kNaN;
    row.open = row.measured ? falls[1] : kNaN;
    row.note = std::to_string(n) + " cases";
    if (ref_runs[0] + ref_runs[1] > 0) {
      row.note += "; without offset " + std::to_string(ref_falls[0]) + "/" +
                  std::to_string(ref_runs[0]) + " closed, " + std::to_string(ref_falls[1]) + "/" +
                  std::to_string(ref_runs[1]) + " open runs fell";
    }
    row.reached = row.measured && falls[0] == 0;
    t.push_back(row);
  }
  // no divergence
  {
    BalanceTarget row;
    row.key = "divergence";
    row.what = "torso CoM +-3 cm, leg servos x0.5, leg backlash 1.5 deg: cases with a fall";
    row.target = "no case where closed falls and open walks";
    row.unit = "cases";
    int n = 0, diverging = 0;
    std::array<int, 2> falls{};
    for (const CaseFalls& c : r.divergence) {
      ++n;
      for (int l = 0; l < 2; ++l) falls[l] += c.falls[l] > 0;
      diverging += c.Diverges();
    }
    row.measured = n > 0;
    row.closed = row.measured ? falls[0] : kNaN;
    row.open = row.measured ? falls[1] : kNaN;
    row.ratio = row.measured ? diverging : kNaN;
    row.note =
        std::to_string(diverging) + " of " + std::to_string(n) + " cases: closed falls, open walks";
    row.reached = row.measured && diverging == 0;
    t.push_back(row);
  }
  // speed tracking
  const std::vector<TrackingRequest> requests = TrackingRequests();
  for (std::size_t k = 0; k < requests.size(); ++k) {
    BalanceTarget row;
    row.key = "tracking." + requests[k].key;
    row.what = "measured / requested speed, " + requests[k].key + ": population median";
    row.target = "closed within 1 +- 0.05";
    row.unit = "-";
    const auto f = [k](const RobotBalance& b, int loop) {
      return k < b.tracking_ratio[loop].size() ? b.tracking_ratio[loop][k] : kNaN;
    };
    row.open = SpreadOf(PerRobot(r, 1, f)).median;
    row.closed = SpreadOf(PerRobot(r, 0, f)).median;
    row.measured = std::isfinite(row.closed);
    row.reached = row.measured && std::abs(row.closed - 1.0) <= 0.05;
    t.push_back(row);
  }
  // maximum speeds
  const std::array<double, kNumDirections> max_target{0.35, 0.25, 0.20, 120.0};
  for (int d = 0; d < kNumDirections; ++d) {
    const Direction dir = static_cast<Direction>(d);
    const double scale = dir == Direction::kTurning ? kRadToDeg : 1.0;
    BalanceTarget row;
    row.key = std::string("max_speed.") + DirectionName(dir);
    row.what = std::string("maximum speed ") + DirectionName(dir) +
               " (ramp with the step-size limit raised): population median";
    row.unit = dir == Direction::kTurning ? "deg/s" : "m/s";
    row.target = ">= " + Fixed(max_target[d], dir == Direction::kTurning ? 0 : 2) + " " + row.unit;
    const auto f = [dir, scale](const RobotBalance& b, int loop) {
      return RampMax(b, loop, dir) * scale;
    };
    row.open = SpreadOf(PerRobot(r, 1, f)).median;
    row.closed = SpreadOf(PerRobot(r, 0, f)).median;
    row.measured = std::isfinite(row.closed);
    row.reached = row.measured && row.closed >= max_target[d];
    t.push_back(row);
  }
  {
    BalanceTarget row;
    row.key = "turning_monotonic";
    row.what = "turning ramp monotonic in the request up to its limit (no drop > " +
               Fixed(100.0 * r.options.monotonic_tolerance, 0) + " %): robots";
    row.target = "closed: every robot";
    row.unit = "robots";
    std::array<int, 2> n{}, yes{};
    for (const RobotBalance& b : r.per_robot) {
      for (int l = 0; l < 2; ++l) {
        if (std::isnan(b.turning_drop_dps[l])) continue;
        ++n[l];
        yes[l] += b.turning_monotonic[l];
      }
    }
    row.measured = n[0] > 0;
    row.closed = row.measured ? yes[0] : kNaN;
    row.open = n[1] > 0 ? yes[1] : kNaN;
    row.note = "of " + std::to_string(n[0]) + " robots";
    row.reached = row.measured && yes[0] == n[0];
    t.push_back(row);
  }
  // CoM y-error
  for (int which = 0; which < 2; ++which) {
    BalanceTarget row;
    row.key = which == 0 ? "com_error_y.on_the_spot" : "com_error_y.full_speed";
    row.what = which == 0 ? "CoM y-error on the spot: population median"
                          : "CoM y-error at the forward ramp's highest holding request: median";
    row.target = "closed <= 3 mm";
    row.unit = "mm";
    const auto f = [which](const RobotBalance& b, int loop) {
      return which == 0 ? b.com_spot_mm[loop] : b.com_full_mm[loop];
    };
    row.open = SpreadOf(PerRobot(r, 1, f)).median;
    row.closed = SpreadOf(PerRobot(r, 0, f)).median;
    row.measured = !std::isnan(row.closed);
    row.reached = row.measured && row.closed <= 3.0;
    t.push_back(row);
  }
  return t;
}

void Summarise(BalanceResult* r) {
  r->per_robot.resize(r->robots.size());
  for (std::size_t i = 0; i < r->robots.size(); ++i) {
    RobotBalance& b = r->per_robot[i];
    b.name = r->robots[i].name;
    for (int l = 0; l < 2; ++l) {
      for (int g = 0; g < kNumGaits; ++g) {
        for (int a = 0; a < kNumBalanceAxes; ++a) {
          b.push_mean_Ns[l][g][a] =
              PushMean(r->pushes, static_cast<int>(i), l == 0, g, static_cast<PushAxis>(a));
        }
      }
      const int turn = static_cast<int>(Direction::kTurning);
      const int fwd = static_cast<int>(Direction::kForward);
      if (b.ramps[l].size() == kNumDirections) {
        if (!b.ramps[l][turn].points().empty()) {
          const double drop = TurningDrop(b.ramps[l][turn]);
          // a ramp where nothing held is not monotonic up to a limit: drop 1 (all lost)
          b.turning_drop_dps[l] = std::isfinite(drop) ? drop : 1.0;
          b.turning_monotonic[l] = b.turning_drop_dps[l] <= r->options.monotonic_tolerance;
        }
        const SpeedRamp& f = b.ramps[l][fwd];
        if (!f.points().empty()) {
          const int k = f.HighestHoldingRequestIndex();
          b.com_full_mm[l] = k >= 0 ? f.points()[k].com_error_y_mm : kInf;
        }
      }
    }
  }
  r->targets = BalanceTargets(*r);
}

std::vector<BalanceStatistic> BalanceStatistics(const BalanceResult& r) {
  std::vector<BalanceStatistic> out;
  const int seeds = r.options.seeds;
  const auto add = [&](std::string key, std::string what, std::string unit, std::string sample,
                       std::string falls, const std::array<std::vector<double>, 2>& values) {
    BalanceStatistic st;
    st.key = std::move(key);
    st.what = std::move(what);
    st.unit = std::move(unit);
    st.sample = std::move(sample);
    st.falls = std::move(falls);
    for (int l = 0; l < 2; ++l) st.loop[l] = MakeSampleStatistic(values[l]);
    out.push_back(st);
  };
  const std::string kRobots = "robots", kRobotSeeds = "robots x seeds";
  // pushes: one value per robot (its searches bisect on "no seed falls")
  for (int g = 0; g < kNumGaits; ++g) {
    for (int a = 0; a < kNumBalanceAxes; ++a) {
      const std::string where = std::string(GaitName(g)) + "." + AxisKey(a);
      std::array<std::vector<double>, 2> v;
      std::array<std::vector<double>, 2> ratio;
      for (const RobotBalance& b : r.per_robot) {
        for (int l = 0; l < 2; ++l) v[l].push_back(b.push_mean_Ns[l][g][a]);
        const double c = b.push_mean_Ns[0][g][a], o = b.push_mean_Ns[1][g][a];
        ratio[0].push_back(std::isfinite(c) && std::isfinite(o) ? (o > 0.0 ? c / o : kInf) : kNaN);
      }
      add("push." + where,
          std::string("largest push held, ") + AxisKey(a) + ", " +
              (g == 0 ? "on the spot" : "at half speed"),
          "N s", kRobots, "a search that held nothing: 0", v);
      add("push_ratio." + where,
          std::string("closed/open of the push held, ") + AxisKey(a) + ", " +
              (g == 0 ? "on the spot" : "at half speed"),
          "-", kRobots, "open loop held nothing: +inf", ratio);
    }
  }
  // calibration and divergence: per robot, the per cent of its cases with a fall
  const auto case_share = [&](const std::vector<CaseFalls>& cases, int pairs) {
    std::array<std::vector<double>, 2> v;
    for (const PopulationRobot& robot : r.robots) {
      std::array<int, 2> n{}, fell{};
      for (const CaseFalls& c : cases) {
        if (c.robot != robot.name || c.name == kCalibrationReference) continue;
        if (pairs >= 0 && (c.name.find(',') != std::string::npos) != (pairs == 1)) continue;
        for (int l = 0; l < 2; ++l) {
          if (c.runs[l] == 0) continue;
          ++n[l];
          fell[l] += c.falls[l] > 0;
        }
      }
      for (int l = 0; l < 2; ++l) v[l].push_back(n[l] > 0 ? 100.0 * fell[l] / n[l] : kNaN);
    }
    return v;
  };
  add("calibration.single_joint", "encoder offset on one leg joint: cases with a fall", "%",
      kRobots, "counted: the share of the robot's cases", case_share(r.calibration, 0));
  add("calibration.joint_pairs", "encoder offsets on two leg joints: cases with a fall", "%",
      kRobots, "counted: the share of the robot's cases", case_share(r.calibration, 1));
  add("divergence", "no-divergence cases with a fall", "%", kRobots,
      "counted: the share of the robot's cases", case_share(r.divergence, -1));
  // tracking: robot x seed
  const std::vector<TrackingRequest> requests = TrackingRequests();
  for (std::size_t k = 0; k < requests.size(); ++k) {
    std::array<std::vector<double>, 2> v;
    for (const RobotBalance& b : r.per_robot) {
      for (int l = 0; l < 2; ++l) {
        if (k < b.tracking_ratio_per_seed[l].size()) {
          for (double x : b.tracking_ratio_per_seed[l][k]) v[l].push_back(x);
        }
      }
    }
    add("tracking." + requests[k].key, "measured / requested speed, " + requests[k].key, "-",
        kRobotSeeds, "a seed that fell: 0", v);
  }
  // maximum speeds: robot x seed
  for (int d = 0; d < kNumDirections; ++d) {
    const Direction dir = static_cast<Direction>(d);
    const double scale = dir == Direction::kTurning ? kRadToDeg : 1.0;
    std::array<std::vector<double>, 2> v;
    for (const RobotBalance& b : r.per_robot) {
      for (int l = 0; l < 2; ++l) {
        if (b.ramps[l].size() <= static_cast<std::size_t>(d) || b.ramps[l][d].points().empty()) {
          continue;  // not run
        }
        for (double x : RampPerSeed(b.ramps[l][d], seeds, scale)) {
          v[l].push_back(std::isnan(x) ? 0.0 : x);
        }
      }
    }
    add(std::string("max_speed.") + DirectionName(dir),
        std::string("maximum speed ") + DirectionName(dir) + " (a seed's highest point held)",
        dir == Direction::kTurning ? "deg/s" : "m/s", kRobotSeeds, "no point held: 0", v);
  }
  {
    std::array<std::vector<double>, 2> v;
    for (const RobotBalance& b : r.per_robot) {
      for (int l = 0; l < 2; ++l) v[l].push_back(b.turning_drop_dps[l]);
    }
    add("turning_drop", "turning ramp's largest drop below an earlier point (fraction)", "-",
        kRobots, "nothing held: 1", v);
  }
  // CoM y-error: robot x seed
  {
    std::array<std::vector<double>, 2> spot, full;
    for (const RobotBalance& b : r.per_robot) {
      for (int l = 0; l < 2; ++l) {
        for (double x : b.com_spot_mm_per_seed[l]) spot[l].push_back(x);
        const int fwd = static_cast<int>(Direction::kForward);
        if (b.ramps[l].size() <= static_cast<std::size_t>(fwd) ||
            b.ramps[l][fwd].points().empty()) {
          continue;
        }
        const SpeedRamp& f = b.ramps[l][fwd];
        const int i = f.HighestHoldingRequestIndex();
        for (int s = 0; s < seeds; ++s) {
          const std::vector<double>& per =
              i >= 0 ? f.points()[static_cast<std::size_t>(i)].com_error_per_seed
                     : std::vector<double>{};
          full[l].push_back(static_cast<std::size_t>(s) < per.size() ? per[s] : kInf);
        }
      }
    }
    add("com_error_y.on_the_spot", "CoM y-error on the spot", "mm", kRobotSeeds,
        "a seed that fell: +inf", spot);
    add("com_error_y.full_speed", "CoM y-error at the forward ramp's highest holding request", "mm",
        kRobotSeeds, "no forward point held: +inf", full);
  }
  return out;
}

// --- runs ---

RunSpec BalanceWalkRun(const std::string& name, const std::string& group, const Pose2& speed,
                       double walk_s, bool closed_loop, const std::string& params_yaml,
                       const sim::RobotVariation& variation, std::uint64_t seed) {
  RunSpec spec;
  spec.name = name;
  spec.group = group;
  const double end = kStandS + walk_s;
  spec.yaml = Header(name, seed, end, closed_loop, params_yaml) + SpeedCommand(kStandS, speed) +
              VariationScenarioText(variation);
  spec.window_from_s = end - std::min(kMeasureS, std::max(0.0, walk_s - kAccelS));
  spec.window_to_s = end;
  return spec;
}

RunSpec BalancePushRun(const std::string& name, BalancePush dir, double impulse_Ns,
                       double walk_speed, SupportLeg leg, double phase, bool closed_loop,
                       const std::string& params_yaml, const sim::RobotVariation& variation,
                       std::uint64_t seed, const BalanceOptions& o) {
  if (leg == SupportLeg::kBoth) throw std::invalid_argument("BalancePushRun: leg must be one leg");
  RunSpec spec;
  spec.name = name;
  spec.group = "push";
  const double t_push = kStandS + o.push_walk_in_s;
  const double end = t_push + o.push_trigger_window_s + kPushDurationS + o.push_after_s;
  const std::array<double, 3> J = BalancePushImpulse(dir, impulse_Ns);
  spec.yaml = Header(name, seed, end, closed_loop, params_yaml) +
              SpeedCommand(kStandS, {walk_speed, 0.0, 0.0}) +
              "pushes:\n  - {t: " + YamlNumber(t_push) + ", impulse_Ns: [" + YamlNumber(J[0]) +
              ", " + YamlNumber(J[1]) + ", " + YamlNumber(J[2]) +
              "], duration_s: " + YamlNumber(kPushDurationS) + ", at_support: " + LegName(leg) +
              ", at_phase: " + YamlNumber(phase) + "}\n" + VariationScenarioText(variation);
  spec.sample_time_s = t_push;
  return spec;
}

BalanceResult RunBalance(const std::vector<PopulationRobot>& robots, const BalanceOptions& o,
                         const std::function<void(const std::string&)>& log) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  const std::clock_t cpu_start = std::clock();
  BalanceResult r;
  r.options = o;
  r.robots = robots;
  r.per_robot.resize(robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i) r.per_robot[i].name = robots[i].name;

  // one snapshot of the engine's parameters (as RunProtocol)
  const sim::Scenario plain = sim::ParseScenario("duration_s: 1\n", "eval_params.yaml");
  Params params = sim::MakeEngineParams(plain);
  for (const std::string& file : o.param_files) config::ApplyParamsFile(file, &params);
  const std::string params_yaml = ParamsYaml(params);
  const SpeedLimits limits = ReadSpeedLimits(params);
  // a request above the configured limit gets the limit raised to it (nothing else changed)
  const auto params_for = [&](Direction d, double v) {
    return v > limits.configured[static_cast<int>(d)] ? ParamsYaml(params, LimitKey(d), v)
                                                      : params_yaml;
  };

  std::vector<std::unique_ptr<Experiment>> experiments;
  // pushes (reserve: experiments keep pointers)
  std::size_t n_push = robots.size() * 2 * o.push_speeds.size() * o.push_dirs.size() *
                       o.push_legs.size() * o.push_phases.size();
  r.pushes.reserve(n_push);
  PushExperiment* fig10_source = nullptr;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    for (int loop = 0; loop < 2; ++loop) {
      for (int g = 0; g < static_cast<int>(o.push_speeds.size()) && g < kNumGaits; ++g) {
        for (BalancePush dir : o.push_dirs) {
          for (SupportLeg leg : o.push_legs) {
            for (double phase : o.push_phases) {
              r.pushes.emplace_back(static_cast<int>(i), loop == 0, g, dir, leg, phase, o);
              const bool fig = fig10_source == nullptr && robots[i].name == "nominal" &&
                               loop == 0 && g == 0 && dir == BalancePush::kLateralLeft &&
                               leg == SupportLeg::kRight;
              auto e = std::make_unique<PushExperiment>(
                  &r.pushes.back(), robots[i], params_for(Direction::kForward, o.push_speeds[g]), o,
                  fig);
              if (fig) fig10_source = e.get();
              experiments.push_back(std::move(e));
            }
          }
        }
      }
    }
  }
  // ramps, tracking, CoM on the spot
  const std::vector<TrackingRequest> requests = TrackingRequests();
  for (std::size_t i = 0; i < robots.size(); ++i) {
    RobotBalance& b = r.per_robot[i];
    for (int loop = 0; loop < 2; ++loop) {
      const bool closed = loop == 0;
      for (int d = 0; d < kNumDirections; ++d) {
        b.ramps[loop].emplace_back(o.ramp_step[d], o.ramp_cap[d], o.ramp_failures_to_stop);
      }
      for (int d = 0; d < kNumDirections; ++d) {
        if (!o.ramps[d]) continue;
        const Direction dir = static_cast<Direction>(d);
        const std::string p =
            ParamsYaml(RampParams(params, dir), LimitKey(dir), RampLimit(limits, dir));
        experiments.push_back(std::make_unique<RampExperiment>(&b.ramps[loop][d], dir, closed,
                                                               robots[i], p, o.seeds));
      }
      if (o.tracking) {
        b.tracking_ratio[loop].assign(requests.size(), kNaN);
        b.tracking_ratio_per_seed[loop].assign(requests.size(), {});
        for (std::size_t k = 0; k < requests.size(); ++k) {
          const TrackingRequest& q = requests[k];
          std::vector<RunSpec> runs;
          for (int seed = 1; seed <= o.seeds; ++seed) {
            runs.push_back(BalanceWalkRun(
                RobotSlug(robots[i].name) + "__tracking_" + q.key + "_" + LoopName(loop) + "_s" +
                    std::to_string(seed),
                "tracking", DirectionSpeed(q.direction, q.request), kAccelS + kMeasureS, closed,
                params_for(q.direction, q.request), robots[i].variation, seed));
          }
          double* out = &b.tracking_ratio[loop][k];
          std::vector<double>* per_seed = &b.tracking_ratio_per_seed[loop][k];
          experiments.push_back(std::make_unique<OneRound>(
              runs, [out, per_seed, q](const std::vector<const RunOutcome*>& outcomes) {
                std::vector<double> v;
                bool fell = false;
                for (const RunOutcome* x : outcomes) {
                  fell = fell || x->result.fell;
                  // a seed that fell tracks nothing: 0 (BalanceStatistics)
                  per_seed->push_back(
                      x->result.fell
                          ? 0.0
                          : AlongDirection(q.direction, x->result.window.gt_mean_velocity) /
                                q.request);
                  v.push_back(per_seed->back());
                }
                *out = fell ? 0.0 : Mean(v);  // a fall tracks nothing
              }));
        }
      }
      if (o.com) {
        std::vector<RunSpec> runs;
        for (int seed = 1; seed <= o.seeds; ++seed) {
          runs.push_back(BalanceWalkRun(RobotSlug(robots[i].name) + "__com_on_the_spot_" +
                                            LoopName(loop) + "_s" + std::to_string(seed),
                                        "com", {0.0, 0.0, 0.0}, kAccelS + kMeasureS, closed,
                                        params_yaml, robots[i].variation, seed));
        }
        double* out = &b.com_spot_mm[loop];
        std::vector<double>* per_seed = &b.com_spot_mm_per_seed[loop];
        experiments.push_back(std::make_unique<OneRound>(
            runs, [out, per_seed](const std::vector<const RunOutcome*>& outs) {
              std::vector<double> v;
              bool fell = false;
              for (const RunOutcome* x : outs) {
                fell = fell || x->result.fell;
                // a seed that fell: the worst error, +inf (BalanceStatistics)
                per_seed->push_back(x->result.fell ? kInf : x->result.window.com_error_y_mm_mean);
                v.push_back(per_seed->back());
              }
              *out = fell ? kInf : Mean(v);  // a fall is the worst error
            }));
      }
    }
  }
  // calibration and divergence: cases on top of the robot's own variation, both loops
  const auto add_cases = [&](const std::string& group, const std::string& robot_name,
                             const sim::RobotVariation& base, const std::string& case_name,
                             const sim::RobotVariation& varied, double speed, double walk_s,
                             std::vector<CaseFalls>* into, std::size_t slot) {
    (void)base;
    std::vector<RunSpec> runs;
    for (int loop = 0; loop < 2; ++loop) {
      for (int seed = 1; seed <= o.seeds; ++seed) {
        runs.push_back(BalanceWalkRun(RobotSlug(robot_name) + "__" + group + "_" + case_name + "_" +
                                          Fixed(speed, 2) + "mps_" + LoopName(loop) + "_s" +
                                          std::to_string(seed),
                                      group, {speed, 0.0, 0.0}, walk_s, loop == 0,
                                      params_for(Direction::kForward, speed), varied, seed));
      }
    }
    const int seeds = o.seeds;
    experiments.push_back(std::make_unique<OneRound>(
        runs, [into, slot, seeds](const std::vector<const RunOutcome*>& outs) {
          CaseFalls& c = (*into)[slot];
          for (std::size_t k = 0; k < outs.size(); ++k) {
            const int loop = static_cast<int>(k) / seeds;
            ++c.runs[loop];
            c.falls[loop] += outs[k]->result.fell;
          }
        }));
  };
  if (o.calibration) {
    const std::vector<CalibrationCase> cases = o.calibration_cases.empty()
                                                   ? CalibrationCases(o.calibration_offset_rad)
                                                   : o.calibration_cases;
    for (const PopulationRobot& robot : robots) {
      if (!o.calibration_all_robots && robot.name != "nominal") continue;
      for (const CalibrationCase& c : cases) {
        r.calibration.push_back({robot.name, c.name, o.calibration_speed, {}, {}});
      }
    }
    std::size_t slot = 0;
    for (const PopulationRobot& robot : robots) {
      if (!o.calibration_all_robots && robot.name != "nominal") continue;
      for (const CalibrationCase& c : cases) {
        sim::RobotVariation change;
        for (const auto& [j, off] : c.offsets_rad) change.joint_offset_rad[Index(j)] = off;
        add_cases("calibration", robot.name, robot.variation, c.name,
                  Combine(robot.variation, change), o.calibration_speed, o.calibration_walk_s,
                  &r.calibration, slot++);
      }
    }
  }
  if (o.divergence) {
    const std::vector<DivergenceCase> cases =
        o.divergence_cases.empty()
            ? DivergenceCases(o.divergence_com_offset_m, o.divergence_servo_scale,
                              o.divergence_backlash_rad)
            : o.divergence_cases;
    for (const PopulationRobot& robot : robots) {
      if (!o.divergence_all_robots && robot.name != "nominal") continue;
      for (const DivergenceCase& c : cases) {
        for (double v : o.divergence_speeds)
          r.divergence.push_back({robot.name, c.name, v, {}, {}});
      }
    }
    std::size_t slot = 0;
    for (const PopulationRobot& robot : robots) {
      if (!o.divergence_all_robots && robot.name != "nominal") continue;
      for (const DivergenceCase& c : cases) {
        for (double v : o.divergence_speeds) {
          add_cases("divergence", robot.name, robot.variation, c.name,
                    Combine(robot.variation, c.variation), v, kAccelS + kMeasureS, &r.divergence,
                    slot++);
        }
      }
    }
  }

  // rounds
  while (true) {
    const Round round = CollectRound(experiments);
    const std::vector<RunSpec>& specs = round.specs;
    if (specs.empty()) break;
    const Clock::time_point t0 = Clock::now();
    const std::vector<RunOutcome> outcomes = RunAll(specs, o.workers);
    ++r.rounds;
    DistributeRound(round, outcomes);
    int falls = 0;
    for (std::size_t i = 0; i < outcomes.size(); ++i) {
      const RunOutcome& x = outcomes[i];
      ++r.runs_total;
      falls += x.result.fell;
      r.simulated_s += x.result.duration_s;
      ++r.runs_by_group[specs[i].group];
      r.simulated_s_by_group[specs[i].group] += x.result.duration_s;
    }
    r.falls_total += falls;
    if (log) {
      log("balance round " + std::to_string(r.rounds) + ": " + std::to_string(specs.size()) +
          " runs, " + std::to_string(falls) + " fell, " +
          Fixed(std::chrono::duration<double>(Clock::now() - t0).count(), 1) + " s");
    }
  }

  // Fig. 10: the largest holding trial of its search
  if (fig10_source != nullptr) {
    const BalancePushSearch* s = nullptr;
    for (const BalancePushSearch& x : r.pushes) {
      if (x.robot >= 0 && r.robots[x.robot].name == "nominal" && x.closed_loop && x.gait == 0 &&
          x.dir == BalancePush::kLateralLeft && x.leg == SupportLeg::kRight) {
        s = &x;
        break;
      }
    }
    int best = -1;
    const std::vector<ImpulseTrial>& trials = s->search.trials();
    for (int i = 0; i < static_cast<int>(trials.size()); ++i) {
      if (trials[i].holds() && (best < 0 || trials[i].impulse_Ns > trials[best].impulse_Ns))
        best = i;
    }
    if (best >= 0 && best < static_cast<int>(fig10_source->push_times().size())) {
      const double t_push = fig10_source->push_times()[best];
      r.fig10_push_t = t_push;
      r.fig10_impulse_Ns = trials[best].impulse_Ns;
      r.fig10 = Slice(fig10_source->series()[best], t_push - 1.5, t_push + 1.5);
    }
  }
  Summarise(&r);
  r.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  r.cpu_time_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  return r;
}

// --- outputs ---

namespace {

std::string SpreadJson(const Spread& s) {
  return "{\"median\": " + Num(s.median) + ", \"p10\": " + Num(s.p10) + ", \"min\": " + Num(s.min) +
         ", \"p90\": " + Num(s.p90) + ", \"max\": " + Num(s.max) +
         ", \"n\": " + std::to_string(s.n) + "}";
}

int DigitsOf(const std::string& unit) {
  return unit == "N s" || unit == "mm" ? 2 : unit == "deg/s" ? 1 : unit == "%" ? 0 : 3;
}

std::string StatJson(const SampleStatistic& s) {
  return "{\"n\": " + std::to_string(s.n) + ", \"falls\": " + std::to_string(s.falls) +
         ", \"median\": " + Num(s.median) + ", \"ci95_lo\": " + Num(s.ci95_lo) +
         ", \"ci95_hi\": " + Num(s.ci95_hi) + ", \"coverage\": " + Num(s.coverage) + "}";
}

// "median | lo .. hi (coverage)" of a statistic, two table cells; "- | -" for none.
std::string StatCells(const SampleStatistic& s, int digits) {
  if (s.n == 0) return "- | -";
  const std::string median =
      std::isinf(s.median) ? std::string(s.median > 0 ? "inf" : "-inf") : Fixed(s.median, digits);
  return median + " | " + IntervalText(s, digits) + " (" + CoverageText(s) + ")";
}

// "median / p10 / min" of a spread, text.
std::string SpreadText(const Spread& s, int digits) {
  return Fixed(s.median, digits) + " / " + Fixed(s.p10, digits) + " / " + Fixed(s.min, digits);
}

std::string OptionsText(const BalanceOptions& o) {
  std::string phases;
  for (double p : o.push_phases) phases += (phases.empty() ? "" : ", ") + Fixed(p, 2);
  return std::string(o.quick ? "quick" : "full") + ": " + std::to_string(o.seeds) +
         " seed(s) per point; pushes at phases {" + phases +
         "} of either support leg, search from " + Fixed(o.push_first_Ns, 2) +
         " N s doubling to at most " + Fixed(o.push_cap_Ns, 1) + " N s, then " +
         std::to_string(o.push_bisection_steps) + " bisection steps; " +
         Fixed(o.push_walk_in_s, 1) + " s walk-in, " + Fixed(o.push_after_s, 1) +
         " s after the push; calibration and divergence on " +
         (o.calibration_all_robots ? "every robot" : "the nominal robot only") + "; ramp steps " +
         Fixed(o.ramp_step[0], 2) + " m/s and " + Fixed(o.ramp_step[3] * kRadToDeg, 0) + " deg/s";
}

}  // namespace

std::string FormatBalanceJson(const BalanceResult& r, const std::string& command,
                              const std::string& commit) {
  std::string j = "{\n  \"mode\": \"balance\",\n  \"command\": " + Quote(command) +
                  ",\n  \"git_commit\": " + Quote(commit) + ",\n  \"simulated\": true,\n";
  j += "  \"balance\": {\n    \"options\": " + Quote(OptionsText(r.options)) + ",\n";
  j += "    \"robots\": [";
  for (std::size_t i = 0; i < r.robots.size(); ++i) {
    j += (i ? ", " : "") + Quote(r.robots[i].name);
  }
  j += "],\n    \"targets\": [\n";
  for (std::size_t i = 0; i < r.targets.size(); ++i) {
    const BalanceTarget& t = r.targets[i];
    j += "      {\"key\": " + Quote(t.key) + ", \"what\": " + Quote(t.what) +
         ", \"target\": " + Quote(t.target) + ", \"unit\": " + Quote(t.unit) +
         ", \"open\": " + Num(t.open) + ", \"closed\": " + Num(t.closed) +
         ", \"ratio\": " + Num(t.ratio) + ", \"note\": " + Quote(t.note) +
         ", \"measured\": " + (t.measured ? "true" : "false") +
         ", \"reached\": " + (t.reached ? "true" : "false") + "}" +
         (i + 1 < r.targets.size() ? ",\n" : "\n");
  }
  j += "    ],\n";
  // every metric over the population (x seeds): median and 95 % confidence
  const std::vector<BalanceStatistic> stats = BalanceStatistics(r);
  j += "    \"statistics\": [\n";
  for (std::size_t i = 0; i < stats.size(); ++i) {
    const BalanceStatistic& st = stats[i];
    j += "      {\"key\": " + Quote(st.key) + ", \"what\": " + Quote(st.what) +
         ", \"unit\": " + Quote(st.unit) + ", \"sample\": " + Quote(st.sample) +
         ", \"falls_as\": " + Quote(st.falls) + ", \"closed\": " + StatJson(st.loop[0]) +
         ", \"open\": " + StatJson(st.loop[1]) + "}" + (i + 1 < stats.size() ? ",\n" : "\n");
  }
  j += "    ],\n";
  // pushes per gait and axis
  j += "    \"pushes\": {";
  for (int g = 0; g < kNumGaits; ++g) {
    j += std::string(g ? ", " : "") + "\"" + GaitName(g) + "\": {";
    for (int a = 0; a < kNumBalanceAxes; ++a) {
      std::vector<double> c, op, ratio;
      std::string per;
      for (std::size_t i = 0; i < r.per_robot.size(); ++i) {
        const RobotBalance& b = r.per_robot[i];
        c.push_back(b.push_mean_Ns[0][g][a]);
        op.push_back(b.push_mean_Ns[1][g][a]);
        if (std::isfinite(c.back()) && std::isfinite(op.back()))
          ratio.push_back(op.back() > 0 ? c.back() / op.back() : kInf);
        per += (i ? ", " : "") + Quote(b.name) + ": {\"closed\": " + Num(c.back()) +
               ", \"open\": " + Num(op.back()) + "}";
      }
      j += std::string(a ? ", " : "") + "\"" + AxisKey(a) +
           "\": {\"closed\": " + SpreadJson(SpreadOf(c)) +
           ", \"open\": " + SpreadJson(SpreadOf(op)) +
           ", \"ratio\": " + SpreadJson(SpreadOf(ratio)) + ", \"per_robot\": {" + per + "}}";
    }
    j += "}";
  }
  j += "},\n    \"push_searches\": [\n";
  for (std::size_t i = 0; i < r.pushes.size(); ++i) {
    const BalancePushSearch& s = r.pushes[i];
    j += "      {\"robot\": " + Quote(r.robots[s.robot].name) + ", \"loop\": \"" +
         LoopName(s.closed_loop ? 0 : 1) + "\", \"gait\": \"" + GaitName(s.gait) +
         "\", \"dir\": \"" + BalancePushName(s.dir) + "\", \"support\": \"" + LegName(s.leg) +
         "\", \"phase\": " + Num(s.phase) + ", \"held_Ns\": " + Num(s.Held()) +
         ", \"cap_held\": " + (s.search.CapHeld() ? "true" : "false") +
         ", \"resolution_Ns\": " + Num(s.search.Resolution()) +
         ", \"runs\": " + std::to_string(s.search.trials().size()) +
         ", \"untriggered\": " + std::to_string(s.untriggered) +
         ", \"measured_phase\": " + Num(s.measured_phase_mean) + "}" +
         (i + 1 < r.pushes.size() ? ",\n" : "\n");
  }
  j += "    ],\n";
  const auto cases = [&](const char* key, const std::vector<CaseFalls>& v) {
    j += std::string("    \"") + key + "\": [\n";
    for (std::size_t i = 0; i < v.size(); ++i) {
      const CaseFalls& c = v[i];
      j += "      {\"robot\": " + Quote(c.robot) + ", \"case\": " + Quote(c.name) +
           ", \"speed_mps\": " + Num(c.speed) +
           ", \"closed_falls\": " + std::to_string(c.falls[0]) +
           ", \"closed_runs\": " + std::to_string(c.runs[0]) +
           ", \"open_falls\": " + std::to_string(c.falls[1]) +
           ", \"open_runs\": " + std::to_string(c.runs[1]) +
           ", \"diverges\": " + (c.Diverges() ? "true" : "false") + "}" +
           (i + 1 < v.size() ? ",\n" : "\n");
    }
    j += "    ],\n";
  };
  cases("calibration", r.calibration);
  cases("divergence", r.divergence);
  // per robot
  j += "    \"per_robot\": {\n";
  const std::vector<TrackingRequest> requests = TrackingRequests();
  for (std::size_t i = 0; i < r.per_robot.size(); ++i) {
    const RobotBalance& b = r.per_robot[i];
    j += "      " + Quote(b.name) + ": {";
    for (int l = 0; l < 2; ++l) {
      j += std::string(l ? ", " : "") + "\"" + LoopName(l) + "\": {\"max_speed\": {";
      for (int d = 0; d < kNumDirections; ++d) {
        const double scale = d == 3 ? kRadToDeg : 1.0;
        j += std::string(d ? ", " : "") + "\"" + DirectionName(static_cast<Direction>(d)) +
             (d == 3 ? "_dps" : "_mps") +
             "\": " + Num(RampMax(b, l, static_cast<Direction>(d)) * scale);
      }
      j += "}, \"tracking_ratio\": {";
      for (std::size_t k = 0; k < requests.size(); ++k) {
        j += std::string(k ? ", " : "") + Quote(requests[k].key) + ": " +
             Num(k < b.tracking_ratio[l].size() ? b.tracking_ratio[l][k] : kNaN);
      }
      j += "}, \"turning_drop\": " + Num(b.turning_drop_dps[l]) +
           ", \"turning_monotonic\": " + (b.turning_monotonic[l] ? "true" : "false") +
           ", \"com_error_y_mm\": {\"on_the_spot\": " + Num(b.com_spot_mm[l]) +
           ", \"full_speed\": " + Num(b.com_full_mm[l]) + "}}";
    }
    j += std::string("}") + (i + 1 < r.per_robot.size() ? ",\n" : "\n");
  }
  j += "    },\n";
  j += "    \"fig10\": {\"file\": \"fig10_push.svg\", \"push_t_s\": " + Num(r.fig10_push_t) +
       ", \"impulse_Ns\": " + Num(r.fig10_impulse_Ns) + "},\n";
  j += "    \"cost\": {\"runs\": " + std::to_string(r.runs_total) +
       ", \"falls\": " + std::to_string(r.falls_total) +
       ", \"rounds\": " + std::to_string(r.rounds) + ", \"simulated_s\": " + Num(r.simulated_s) +
       ", \"wall_s\": " + Num(r.wall_time_s) + ", \"cpu_s\": " + Num(r.cpu_time_s) +
       ", \"workers\": " + std::to_string(r.options.workers) + ", \"by_group\": {";
  for (auto it = r.runs_by_group.begin(); it != r.runs_by_group.end(); ++it) {
    j += std::string(it == r.runs_by_group.begin() ? "" : ", ") + Quote(it->first) +
         ": {\"runs\": " + std::to_string(it->second) +
         ", \"simulated_s\": " + Num(r.simulated_s_by_group.at(it->first)) + "}";
  }
  j += "}}\n  }\n}\n";
  return j;
}

std::string FormatBalanceReport(const BalanceResult& r, const std::string& command,
                                const std::string& commit) {
  std::string m =
      "# lipmwalk-eval --balance (issue 12)\n\nEverything here is **simulated** "
      "(MuJoCo, sensor noise on); the perturbations are the simulated robot's, the "
      "engine never sees them. Command: `" +
      command + "`, commit " + commit + ".\n\n";
  m += "Population: ";
  for (std::size_t i = 0; i < r.robots.size(); ++i) m += (i ? ", " : "") + r.robots[i].name;
  m += ". Settings (" + OptionsText(r.options) + ").\n\n";
  m += "Runs: " + std::to_string(r.runs_total) + " (" + std::to_string(r.falls_total) +
       " fell; falls end ramps and push searches), " + Fixed(r.simulated_s, 0) + " s simulated, " +
       Fixed(r.wall_time_s, 0) + " s wall time and " + Fixed(r.cpu_time_s, 0) +
       " s CPU time with " + std::to_string(r.options.workers) + " worker(s).\n\n";
  m += "## Balance (issue 12)\n\n";
  m += "Open = the observer's feedback off (scenario `closed_loop: false`), closed = on. Push "
       "figures are per robot the mean over phases and support legs (lateral: and both sides) "
       "of the largest impulse held, then the population median; the ratio is closed/open per "
       "robot, then its median.\n\n";
  m += "| target | criterion | open | closed | closed/open or note | reached |\n|---|---|---|---|"
       "---|---|\n";
  for (const BalanceTarget& t : r.targets) {
    const int digits = t.unit == "N s"     ? 2
                       : t.unit == "m/s"   ? 3
                       : t.unit == "-"     ? 3
                       : t.unit == "deg/s" ? 1
                       : t.unit == "mm"    ? 2
                                           : 0;
    std::string note = std::isfinite(t.ratio) && t.key.rfind("push_ratio", 0) == 0
                           ? "ratio " + Fixed(t.ratio, 2)
                           : t.note;
    m += "| " + t.what + " [" + t.unit + "] | " + t.target + " | " + Fixed(t.open, digits) + " | " +
         Fixed(t.closed, digits) + " | " + note + " | " +
         (!t.measured ? "not run"
          : t.reached ? "**yes**"
                      : "no") +
         " |\n";
  }
  {
    const std::vector<BalanceStatistic> stats = BalanceStatistics(r);
    m += "\n## Over the population and seeds: median and 95 % confidence\n\n"
         "Every metric as a sample over the robots, and over robots x seeds where the "
         "measurement has one value per seed (tracking, maximum speeds, CoM y-error; the push "
         "searches bisect on \"no seed falls\" and so give one value per robot): its median "
         "and the 95 % percentile-bootstrap confidence interval of the median (2000 resamples, "
         "src/eval/seed_stats.h, the same statistic as the population table's), with the "
         "interval's exact probability of enclosing the true median in brackets (\"ties\" "
         "where values tie and it is not stated). A fall is a value, as the column says (+inf "
         "for an error: a median or bound that reaches it is inf). The seeds of one robot share "
         "its variation, so an interval over robots x seeds is narrower than one over robots "
         "alone would be. With one robot or one value the interval is that value.\n\n"
         "| metric [unit] | sample | a fall counts as | n closed (of them +inf) | closed: median | "
         "closed: 95 % confidence (coverage) | open: median | open: 95 % confidence (coverage) "
         "|\n|---|---|---|---|---|---|---|---|\n";
    for (const BalanceStatistic& st : stats) {
      const int digits = DigitsOf(st.unit);
      m += "| " + st.what + " [" + st.unit + "] | " + st.sample + " | " + st.falls + " | " +
           std::to_string(st.loop[0].n) + " (" + std::to_string(st.loop[0].falls) + ") | " +
           StatCells(st.loop[0], digits) + " | " + StatCells(st.loop[1], digits) + " |\n";
    }
  }
  m += "\n## Pushes (N s): median / p10 / min over the robots\n\n";
  m += "| gait | axis | closed | open | closed/open |\n|---|---|---|---|---|\n";
  for (int g = 0; g < kNumGaits; ++g) {
    for (int a = 0; a < kNumBalanceAxes; ++a) {
      std::vector<double> c, op, ratio;
      for (const RobotBalance& b : r.per_robot) {
        c.push_back(b.push_mean_Ns[0][g][a]);
        op.push_back(b.push_mean_Ns[1][g][a]);
        if (std::isfinite(c.back()) && std::isfinite(op.back()))
          ratio.push_back(op.back() > 0 ? c.back() / op.back() : kInf);
      }
      m += std::string("| ") + GaitName(g) + " | " + AxisKey(a) + " | " +
           SpreadText(SpreadOf(c), 2) + " | " + SpreadText(SpreadOf(op), 2) + " | " +
           SpreadText(SpreadOf(ratio), 2) + " |\n";
    }
  }
  m += "\n## Per robot (closed / open)\n\n| robot | lateral spot | forward spot | backward spot "
       "| lateral half | forward half | backward half | max fwd m/s | max turn deg/s | CoM y "
       "spot mm |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const RobotBalance& b : r.per_robot) {
    m += "| " + b.name;
    for (int g = 0; g < kNumGaits; ++g) {
      for (int a = 0; a < kNumBalanceAxes; ++a) {
        m += " | " + Fixed(b.push_mean_Ns[0][g][a], 2) + " / " + Fixed(b.push_mean_Ns[1][g][a], 2);
      }
    }
    m += " | " + Fixed(RampMax(b, 0, Direction::kForward), 3) + " / " +
         Fixed(RampMax(b, 1, Direction::kForward), 3) + " | " +
         Fixed(RampMax(b, 0, Direction::kTurning) * kRadToDeg, 0) + " / " +
         Fixed(RampMax(b, 1, Direction::kTurning) * kRadToDeg, 0) + " | " +
         Fixed(b.com_spot_mm[0], 2) + " / " + Fixed(b.com_spot_mm[1], 2) + " |\n";
  }
  // phases as measured
  {
    std::vector<double> err;
    int untriggered = 0;
    for (const BalancePushSearch& s : r.pushes) {
      untriggered += s.untriggered;
      if (std::isfinite(s.measured_phase_mean)) err.push_back(s.measured_phase_mean - s.phase);
    }
    const Spread e = SpreadOf(err);
    m += "\nPush timing: the push begins at the first cycle in which the engine's reported phase "
         "of the wanted support leg rises past the wanted value; measured afterwards from the "
         "support-leg series, the phase at the push's start minus the wanted phase: median " +
         Fixed(e.median, 3) + ", range " + Fixed(e.min, 3) + " .. " + Fixed(e.max, 3) + " (" +
         std::to_string(e.n) +
         " searches); pushes that never found their phase: " + std::to_string(untriggered) +
         " (counted as falls).\n";
  }
  const auto list_cases = [&](const char* title, const std::vector<CaseFalls>& v) {
    m += std::string("\n## ") + title + " (falls closed / open, of runs)\n\n";
    int shown = 0;
    for (const CaseFalls& c : v) {
      if (c.falls[0] == 0 && c.falls[1] == 0) continue;
      ++shown;
      m += "- " + c.robot + ", " + c.name + ", " + Fixed(c.speed, 2) +
           " m/s: " + std::to_string(c.falls[0]) + "/" + std::to_string(c.runs[0]) + " closed, " +
           std::to_string(c.falls[1]) + "/" + std::to_string(c.runs[1]) + " open" +
           (c.Diverges() ? " (**closed falls, open walks**)" : "") + "\n";
    }
    m += shown == 0 ? "No case fell (" + std::to_string(v.size()) + " cases).\n"
                    : "Every other case (" + std::to_string(v.size() - shown) +
                          ") walked in both loops.\n";
  };
  list_cases("Calibration", r.calibration);
  list_cases("No divergence", r.divergence);
  m += "\n## Fig. 10\n\n![fig10_push.svg](fig10_push.svg)\n\nThe nominal robot, closed loop, "
       "on the spot, the largest holding lateral (+y) push at phase " +
       Fixed(r.options.push_phases.empty() ? kNaN : r.options.push_phases.front(), 2) +
       " of the right support phase: " + Fixed(r.fig10_impulse_Ns, 2) +
       " N s at t = " + Fixed(r.fig10_push_t, 2) + " s. Series: series/fig10_push.csv.\n";
  m += "\n## Keys of metrics.json\n\n"
       "`balance.targets[]`: key, what, target, unit, open, closed, ratio (push rows: the "
       "median of closed/open; divergence: the diverging cases), note, measured, reached. "
       "`balance.statistics[]`: the section \"Over the population and seeds\", one per "
       "metric: key (push.<gait>.<axis>, push_ratio.<gait>.<axis>, calibration.single_joint, "
       "calibration.joint_pairs, divergence, tracking.<request>, max_speed.<direction>, "
       "turning_drop, com_error_y.on_the_spot, com_error_y.full_speed), what, unit, sample "
       "(\"robots\" or \"robots x seeds\"), falls_as (how a fall enters the sample), closed and "
       "open as {n, falls (values that are +inf), median, ci95_lo, ci95_hi (the median's 95 % "
       "percentile-bootstrap interval), coverage (its exact probability of enclosing the true "
       "median; null where values tie)} (push_ratio: in closed, open has n = 0). "
       "`balance.pushes.<on_the_spot|half_speed>.<lateral|forward|backward>`: closed, open, "
       "ratio as {median, p10, min, p90, max, n} over the robots, per_robot {closed, open} [N s]. "
       "`balance.push_searches[]`: one per search (robot, loop, gait, dir, support, phase, "
       "held_Ns, cap_held, resolution_Ns, runs, untriggered, measured_phase). "
       "`balance.calibration[]`, `balance.divergence[]`: robot, case, speed_mps, closed_falls, "
       "closed_runs, open_falls, open_runs, diverges. `balance.per_robot.<name>.<closed|open>`: "
       "max_speed {forward_mps, backward_mps, sideways_mps, turning_dps}, tracking_ratio "
       "{forward_0.10, forward_0.20, forward_0.30, sideways_0.10, turning_1.00}, turning_drop "
       "(fraction), turning_monotonic, com_error_y_mm {on_the_spot, full_speed}. "
       "`balance.fig10`, `balance.cost` {runs, falls, rounds, simulated_s, wall_s, cpu_s, workers, "
       "by_group {GROUP: {runs, simulated_s}}}. "
       "null: not measured, or a fall where a value is an error.\n";
  return m;
}

std::string FormatFig10Svg(const std::vector<SeriesSample>& s, double push_t, double J) {
  const double W = 720, H = 360, L = 70, R = 20, T = 40, B = 50;
  std::string svg =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"720\" height=\"360\" "
      "viewBox=\"0 0 720 360\" font-family=\"sans-serif\" font-size=\"12\">\n"
      "<rect width=\"720\" height=\"360\" fill=\"white\"/>\n";
  svg += "<text x=\"360\" y=\"20\" text-anchor=\"middle\">Fig. 10 (simulated): CoM y around a " +
         Fixed(J, 2) + " N s lateral push, closed loop, nominal robot</text>\n";
  if (s.empty())
    return svg +
           "<text x=\"360\" y=\"180\" text-anchor=\"middle\">no push held"
           "</text>\n</svg>\n";
  double t0 = s.front().t, t1 = s.back().t, y0 = kInf, y1 = -kInf;
  for (const SeriesSample& x : s) {
    for (double y : {x.com_expected_y, x.com_measured_y}) {
      y0 = std::min(y0, 1000.0 * y);
      y1 = std::max(y1, 1000.0 * y);
    }
  }
  if (t1 <= t0) t1 = t0 + 1.0;
  if (y1 - y0 < 1.0) y1 = y0 + 1.0;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  const auto X = [&](double t) { return L + (t - t0) / (t1 - t0) * (W - L - R); };
  const auto Y = [&](double mm) { return T + (y1 - mm) / (y1 - y0) * (H - T - B); };
  svg += "<rect x=\"" + Fixed(L, 1) + "\" y=\"" + Fixed(T, 1) + "\" width=\"" +
         Fixed(W - L - R, 1) + "\" height=\"" + Fixed(H - T - B, 1) +
         "\" fill=\"none\" stroke=\"black\"/>\n";
  for (int k = 0; k <= 4; ++k) {  // y ticks
    const double mm = y0 + k * (y1 - y0) / 4;
    svg += "<text x=\"" + Fixed(L - 5, 1) + "\" y=\"" + Fixed(Y(mm) + 4, 1) +
           "\" text-anchor=\"end\">" + Fixed(mm, 0) + "</text>\n";
  }
  for (int k = 0; k <= 6; ++k) {  // t ticks
    const double t = t0 + k * (t1 - t0) / 6;
    svg += "<text x=\"" + Fixed(X(t), 1) + "\" y=\"" + Fixed(H - B + 16, 1) +
           "\" text-anchor=\"middle\">" + Fixed(t, 1) + "</text>\n";
  }
  svg += "<text x=\"" + Fixed((L + W - R) / 2, 1) + "\" y=\"" + Fixed(H - 12, 1) +
         "\" text-anchor=\"middle\">t [s]</text>\n<text x=\"16\" y=\"" + Fixed((T + H - B) / 2, 1) +
         "\" transform=\"rotate(-90 16 " + Fixed((T + H - B) / 2, 1) +
         ")\" text-anchor=\"middle\">CoM y, walking frame [mm]</text>\n";
  if (std::isfinite(push_t)) {
    svg += "<rect x=\"" + Fixed(X(push_t), 1) + "\" y=\"" + Fixed(T, 1) + "\" width=\"" +
           Fixed(X(push_t + kPushDurationS) - X(push_t), 1) + "\" height=\"" + Fixed(H - T - B, 1) +
           "\" fill=\"#ffd0d0\"/>\n";
  }
  const auto line = [&](bool expected, const char* colour) {
    std::string pts;
    for (const SeriesSample& x : s) {
      pts += Fixed(X(x.t), 1) + "," +
             Fixed(Y(1000.0 * (expected ? x.com_expected_y : x.com_measured_y)), 1) + " ";
    }
    svg += std::string("<polyline fill=\"none\" stroke=\"") + colour +
           "\" stroke-width=\"1.5\" points=\"" + pts + "\"/>\n";
  };
  line(false, "#d62728");
  line(true, "#1f77b4");
  svg += "<text x=\"" + Fixed(L + 10, 1) + "\" y=\"" + Fixed(T + 16, 1) +
         "\" fill=\"#1f77b4\">expected (com_expected_y)</text>\n<text x=\"" + Fixed(L + 10, 1) +
         "\" y=\"" + Fixed(T + 32, 1) +
         "\" fill=\"#d62728\">measured (com_measured_y)</text>\n<text x=\"" + Fixed(L + 10, 1) +
         "\" y=\"" + Fixed(T + 48, 1) + "\" fill=\"#c06060\">push</text>\n</svg>\n";
  return svg;
}

int RunBalanceMode(int random_robots, int seeds, bool quick, int jobs,
                   const std::vector<std::string>& param_files, const std::string& out_dir,
                   const std::string& command, const std::string& commit, bool pushes_only) {
  namespace fs = std::filesystem;
  try {
    const std::vector<PopulationRobot> robots =
        BuildPopulation(std::max(0, random_robots), sim::DefaultProfileDir());
    BalanceOptions o = quick ? BalanceOptions::Quick() : BalanceOptions::Full();
    if (pushes_only) o = o.PushesOnly();
    if (seeds > 0) o.seeds = seeds;
    if (jobs > 0) o.workers = jobs;
    o.param_files = param_files;
    fs::create_directories(out_dir);
    std::fprintf(stderr, "lipmwalk-eval: balance (%s), %zu robots, %d seed(s), %d worker(s)\n",
                 quick ? "quick" : "full", robots.size(), o.seeds, o.workers);
    const BalanceResult r = RunBalance(
        robots, o, [](const std::string& line) { std::fprintf(stderr, "  %s\n", line.c_str()); });
    const fs::path dir(out_dir);
    WriteTextFile((dir / "metrics.json").string(), FormatBalanceJson(r, command, commit));
    WriteTextFile((dir / "report.md").string(), FormatBalanceReport(r, command, commit));
    WriteTextFile((dir / "fig10_push.svg").string(),
                  FormatFig10Svg(r.fig10, r.fig10_push_t, r.fig10_impulse_Ns));
    fs::create_directories(dir / "series");
    std::string csv = "t,com_expected_y,com_measured_y,support_leg\n";
    for (const SeriesSample& x : r.fig10) {
      char buf[128];
      std::snprintf(buf, sizeof(buf), "%.6f,%.6f,%.6f,%d\n", x.t, x.com_expected_y,
                    x.com_measured_y, x.support_leg);
      csv += buf;
    }
    WriteTextFile((dir / "series" / "fig10_push.csv").string(), csv);
    int missed = 0;
    for (const BalanceTarget& t : r.targets) missed += t.measured && !t.reached;
    std::printf(
        "lipmwalk-eval: balance, %d runs (%d fell), %.0f s simulated in %.1f s; %d "
        "target(s) not reached\nwrote %s/report.md, %s/metrics.json\n",
        r.runs_total, r.falls_total, r.simulated_s, r.wall_time_s, missed, out_dir.c_str(),
        out_dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lipmwalk-eval: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace lipmwalk::eval
