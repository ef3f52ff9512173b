#include "sysid/sysid.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>

#include "sim/sensors.h"

namespace lipmwalk::sysid {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kFallCos = 0.70710678118654752;  // cos(45 deg)

std::string Num(double v, const char* format = "%.6g") {
  if (!std::isfinite(v)) return "null";
  char buf[48];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

ReplayOptions ReplayFor(const Log& log, const FitOptions& o) {
  ReplayOptions r = o.replay;
  r.fixed_base = log.fixed_base;
  r.cycle_s = CycleOf(log.rec);
  return r;
}

ResidualOptions ResidualFor(const Log& log) {
  ResidualOptions r;
  r.use_angles = r.use_fsr = !log.fixed_base;
  return r;
}

}  // namespace

void Apply(const Parameter& p, double value, sim::RobotVariation* v) {
  switch (p.field) {
    case Field::kArmatureScale:
      for (int j : p.joints) v->armature_scale[j] = value;
      break;
    case Field::kFrictionScale:
      for (int j : p.joints) v->joint_friction_scale[j] = value;
      break;
    case Field::kBacklash:
      for (int j : p.joints) v->backlash_rad[j] = value;
      break;
    case Field::kStrengthScale:
      for (int j : p.joints) v->servo_strength_scale[j] = value;
      break;
    case Field::kLatency:
      v->extra_latency_s = value;
      break;
    case Field::kJointOffset:
      for (int j : p.joints) v->joint_offset_rad[j] = value;
      break;
    case Field::kImuBias:
      v->imu_angle_bias_rad[p.index] = value;
      break;
  }
}

double Value(const Parameter& p, const sim::RobotVariation& v) {
  const int j = p.joints.empty() ? 0 : p.joints[0];
  switch (p.field) {
    case Field::kArmatureScale:
      return v.armature_scale[j];
    case Field::kFrictionScale:
      return v.joint_friction_scale[j];
    case Field::kBacklash:
      return v.backlash_rad[j];
    case Field::kStrengthScale:
      return v.servo_strength_scale[j];
    case Field::kLatency:
      return v.extra_latency_s;
    case Field::kJointOffset:
      return v.joint_offset_rad[j];
    case Field::kImuBias:
      return v.imu_angle_bias_rad[p.index];
  }
  return kNaN;
}

std::vector<int> LegJoints() { return {7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17}; }

std::vector<Parameter> AirParameters() {
  const std::vector<int> legs = LegJoints();
  return {{"legs.armature_scale", Field::kArmatureScale, legs, 0, 0.2, 4.0, 1.0},
          {"legs.joint_friction_scale", Field::kFrictionScale, legs, 0, 0.0, 5.0, 1.0},
          {"legs.backlash_rad", Field::kBacklash, legs, 0, 0.0, 0.03, 0.0},
          {"legs.servo_strength_scale", Field::kStrengthScale, legs, 0, 0.3, 1.5, 1.0}};
}

std::vector<Parameter> FloorParameters() {
  std::vector<Parameter> p;
  for (int j : LegJoints()) {
    p.push_back({std::string(JointName(Joint(j))) + ".joint_offset_rad",
                 Field::kJointOffset,
                 {j},
                 0,
                 -0.1,
                 0.1,
                 0.0});
  }
  p.push_back({"imu_angle_bias_rad.roll", Field::kImuBias, {}, 0, -0.1, 0.1, 0.0});
  p.push_back({"imu_angle_bias_rad.pitch", Field::kImuBias, {}, 1, -0.1, 0.1, 0.0});
  return p;
}

Replay RunReplay(const record::Record& rec, const sim::RobotVariation& v, const ReplayOptions& o) {
  Replay out;
  const int n = o.max_rows >= 0 ? std::min<int>(o.max_rows, static_cast<int>(rec.rows.size()))
                                : static_cast<int>(rec.rows.size());
  if (n == 0) return out;
  sim::SimOptions so;
  so.version = o.version;
  so.cycle_s = o.cycle_s;
  so.model.timestep = kReplayPhysicsStep_s;
  so.model.fixed_base = o.fixed_base;
  so.model.fixed_base_height = o.fixed_base_height;
  so.noise = sim::NoNoise();
  so.latency = o.default_latency ? sim::DefaultLatency(o.cycle_s) : o.latency;
  so.variation = v;
  sim::Simulator s(so);
  // the true posture: what the encoders read less their offsets (a target where a reading is NaN)
  const record::CycleRow& first = rec.rows[0];
  LolaJointArray q0{};
  for (int j = 0; j < kNumLolaJoints; ++j) {
    const double m = std::isfinite(first.measured[j]) ? first.measured[j] : first.target[j];
    q0[j] = m - v.joint_offset_rad[j] + o.initial_perturbation_rad[j];
  }
  s.Reset(FromLola(q0), first.stiffness);
  out.q.reserve(n);
  out.torso_angles.reserve(n);
  out.fsr.reserve(n);
  for (int k = 0; k < n; ++k) {
    const SensorFrame& f = s.frame();
    out.q.push_back(f.joint_position);
    out.torso_angles.push_back(f.torso_angles);
    out.fsr.push_back(f.fsr);
    if (!o.fixed_base && s.ground_truth().R_WT(2, 2) < kFallCos) out.fell = true;
    s.Step(rec.rows[k].target, rec.rows[k].stiffness);
  }
  return out;
}

namespace {

// Visits every residual term: (group, unweighted difference, std).
template <typename F>
void ForEachTerm(const record::Record& rec, const Replay& r, const ResidualOptions& o, F&& f) {
  const int n = static_cast<int>(std::min(rec.rows.size(), r.q.size()));
  for (int k = o.skip_rows; k < n; ++k) {
    const record::CycleRow& row = rec.rows[k];
    for (int j : LegJoints()) f(j <= 12 ? 0 : 1, r.q[k][j] - row.measured[j], o.joint_std);
    if (o.use_angles) {
      for (int a = 0; a < 2; ++a) f(2, r.torso_angles[k][a] - row.torso_angles[a], o.angle_std);
    }
    if (o.use_fsr) {
      for (int i = 0; i < 8; ++i) f(3, r.fsr[k][i] - row.fsr[i], o.fsr_std);
    }
  }
}

}  // namespace

Residual Evaluate(const record::Record& rec, const Replay& r, const ResidualOptions& o) {
  std::array<double, 4> sum{}, count{};
  double cost = 0.0, terms = 0.0;
  ForEachTerm(rec, r, o, [&](int group, double d, double std) {
    if (!std::isfinite(d)) return;  // a NaN in the record
    sum[group] += d * d;
    count[group] += 1.0;
    cost += (d / std) * (d / std);
    terms += 1.0;
  });
  const auto rms = [&](int g) { return count[g] > 0 ? std::sqrt(sum[g] / count[g]) : kNaN; };
  Residual out;
  out.cost = terms > 0 ? cost / terms : kNaN;
  out.left_leg_rad = rms(0);
  out.right_leg_rad = rms(1);
  out.legs_rad =
      count[0] + count[1] > 0 ? std::sqrt((sum[0] + sum[1]) / (count[0] + count[1])) : kNaN;
  out.torso_angles_rad = rms(2);
  out.fsr_kg = rms(3);
  out.rows = std::max(0, static_cast<int>(std::min(rec.rows.size(), r.q.size())) - o.skip_rows);
  return out;
}

std::vector<double> ResidualVector(const record::Record& rec, const Replay& r,
                                   const ResidualOptions& o) {
  std::vector<double> v;
  ForEachTerm(rec, r, o,
              [&](int, double d, double std) { v.push_back(std::isfinite(d) ? d / std : 0.0); });
  return v;
}

bool IsFixedBase(const record::Record& rec, const std::string& name, const std::string& fallback) {
  const std::string base = rec.Meta("base", fallback);
  if (base == "fixed") return true;
  if (base == "free") return false;
  throw record::RecordError(name + ": base '" + base +
                            "': expected fixed (held in the air) or free (on the floor); give "
                            "--base fixed|free when the record has no `# base:` line");
}

double CycleOf(const record::Record& rec) {
  const std::string meta = rec.Meta("cycle_s");
  if (!meta.empty()) {
    char* end = nullptr;
    const double c = std::strtod(meta.c_str(), &end);
    if (*end == '\0' && c > 0.0) return c;
  }
  if (rec.rows.size() >= 3) {
    std::vector<double> d;
    for (std::size_t k = 1; k < rec.rows.size(); ++k) {
      d.push_back(rec.rows[k].time_s - rec.rows[k - 1].time_s);
    }
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    // whole milliseconds: the simulator needs a multiple of its physics step
    return std::round(d[d.size() / 2] * 1000.0) / 1000.0;
  }
  return 0.012;
}

Residual Predict(const Log& log, const sim::RobotVariation& v, const FitOptions& o) {
  return Evaluate(log.rec, RunReplay(log.rec, v, ReplayFor(log, o)), ResidualFor(log));
}

int SmoothRowsStart(const record::Record& rec, double jump_rad, double settle_s) {
  int last = -1;
  for (std::size_t k = 1; k < rec.rows.size(); ++k) {
    for (int j : LegJoints()) {
      if (std::abs(rec.rows[k].target[j] - rec.rows[k - 1].target[j]) > jump_rad) {
        last = static_cast<int>(k);
        break;
      }
    }
  }
  if (last < 0) return -1;
  const double t_start = rec.rows[static_cast<std::size_t>(last)].time_s + settle_s;
  for (std::size_t k = static_cast<std::size_t>(last); k < rec.rows.size(); ++k) {
    if (rec.rows[k].time_s >= t_start) return static_cast<int>(k);
  }
  return -1;
}

double ProfileMinimum(const std::vector<double>& x, const std::vector<double>& cost) {
  if (x.size() < 3 || x.size() != cost.size()) {
    throw std::invalid_argument("ProfileMinimum: needs at least 3 points, as many costs as x");
  }
  const std::size_t best =
      static_cast<std::size_t>(std::min_element(cost.begin(), cost.end()) - cost.begin());
  // c = a + b u + c2 u^2 about the centre u = x - x_mid (better conditioned)
  const double mid = 0.5 * (x.front() + x.back());
  Eigen::MatrixXd A(static_cast<Eigen::Index>(x.size()), 3);
  Eigen::VectorXd y(static_cast<Eigen::Index>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double u = x[i] - mid;
    A.row(static_cast<Eigen::Index>(i)) << 1.0, u, u * u;
    y[static_cast<Eigen::Index>(i)] = cost[i];
  }
  const Eigen::Vector3d c = A.colPivHouseholderQr().solve(y);
  if (!(c[2] > 0.0)) return x[best];
  const double vertex = mid - c[1] / (2.0 * c[2]);
  if (!(vertex >= x.front() && vertex <= x.back())) return x[best];
  return vertex;
}

BacklashProfile ProfileBacklash(const std::vector<const Log*>& air, const sim::RobotVariation& v,
                                const Parameter& p, const FitOptions& o) {
  BacklashProfile out;
  out.backlash_rad = out.coarse_minimum_rad = Value(p, v);
  std::vector<std::pair<const Log*, int>> smooth;
  for (const Log* l : air) {
    const int start = SmoothRowsStart(l->rec);
    if (start >= 0) smooth.push_back({l, start});
  }
  if (smooth.empty()) return out;
  const auto cost_at = [&](double b) {
    sim::RobotVariation w = v;
    Apply(p, b, &w);
    double sum = 0.0, terms = 0.0;
    for (const auto& [l, start] : smooth) {
      ResidualOptions ro = ResidualFor(*l);
      ro.skip_rows = start;
      const Residual r = Evaluate(l->rec, RunReplay(l->rec, w, ReplayFor(*l, o)), ro);
      sum += r.cost * r.rows;
      terms += r.rows;
    }
    ++out.evaluations;
    return terms > 0.0 ? sum / terms : kNaN;
  };
  double coarse_cost = std::numeric_limits<double>::infinity();
  const int coarse_n = static_cast<int>(std::floor((p.hi - p.lo) / o.backlash_coarse_step + 1e-9));
  for (int i = 0; i <= coarse_n; ++i) {
    const double b = p.lo + i * o.backlash_coarse_step;
    const double c = cost_at(b);
    if (c < coarse_cost) {
      coarse_cost = c;
      out.coarse_minimum_rad = b;
    }
  }
  for (int i = -o.backlash_fine_points; i <= o.backlash_fine_points; ++i) {
    const double b = out.coarse_minimum_rad + i * o.backlash_fine_step;
    if (b < p.lo - 1e-12 || b > p.hi + 1e-12) continue;
    out.b_rad.push_back(b);
    out.cost.push_back(i == 0 ? coarse_cost : cost_at(b));
  }
  out.backlash_rad =
      out.b_rad.size() >= 3 ? ProfileMinimum(out.b_rad, out.cost) : out.coarse_minimum_rad;
  return out;
}

Residual PredictMean(const Log& log, const sim::RobotVariation& v, const FitOptions& o, int replays,
                     unsigned seed) {
  Residual mean;
  if (replays <= 0) return mean;
  std::mt19937 rng(seed);
  const double half_step = 3.14159265358979323846 / 4096.0;  // half of 2 pi / 4096
  std::uniform_real_distribution<double> draw(-half_step, half_step);
  const ResidualOptions ro = ResidualFor(log);
  const auto add = [](double* sum, double rms) { *sum += rms * rms; };
  double legs = 0.0, left = 0.0, right = 0.0, angles = 0.0, fsr = 0.0, cost = 0.0;
  for (int k = 0; k < replays; ++k) {
    ReplayOptions r = ReplayFor(log, o);
    if (k > 0) {  // the first replay is Predict's
      for (int j : LegJoints()) r.initial_perturbation_rad[j] = draw(rng);
    }
    const Residual one = Evaluate(log.rec, RunReplay(log.rec, v, r), ro);
    add(&legs, one.legs_rad);
    add(&left, one.left_leg_rad);
    add(&right, one.right_leg_rad);
    add(&angles, one.torso_angles_rad);
    add(&fsr, one.fsr_kg);
    cost += one.cost;
    mean.rows = one.rows;
  }
  const double n = static_cast<double>(replays);
  mean.legs_rad = std::sqrt(legs / n);
  mean.left_leg_rad = std::sqrt(left / n);
  mean.right_leg_rad = std::sqrt(right / n);
  mean.torso_angles_rad = std::sqrt(angles / n);
  mean.fsr_kg = std::sqrt(fsr / n);
  mean.cost = cost / n;
  return mean;
}

namespace {

// Levenberg-Marquardt on r(x) (weighted residuals) plus the prior rows (x - prior) / prior_std,
// x kept inside [lo, hi]; forward differences with steps h. Returns the solution; *JtJ receives
// the last Jacobian's normal matrix, prior included (for the posterior).
struct LmProblem {
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> residual;
  Eigen::VectorXd lo, hi, h, prior, prior_std;
};

Eigen::VectorXd LevenbergMarquardt(const LmProblem& p, Eigen::VectorXd x, int iterations,
                                   const std::function<void(const std::string&)>& say,
                                   const std::string& what, Eigen::MatrixXd* JtJ_out,
                                   Eigen::VectorXd* r_out) {
  const Eigen::Index n = x.size();
  const auto full = [&](const Eigen::VectorXd& xs) {
    const Eigen::VectorXd r = p.residual(xs);
    Eigen::VectorXd out(r.size() + n);
    out << r, (xs - p.prior).cwiseQuotient(p.prior_std);
    return out;
  };
  const auto clamp = [&](Eigen::VectorXd xs) { return xs.cwiseMax(p.lo).cwiseMin(p.hi); };
  Eigen::VectorXd r = full(x);
  Eigen::MatrixXd JtJ = Eigen::MatrixXd::Identity(n, n);
  double lambda = 1e-3;
  for (int it = 0; it < iterations; ++it) {
    Eigen::MatrixXd J(r.size(), n);
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::VectorXd xp = x;
      // step into the box
      const double h = (x[i] + p.h[i] <= p.hi[i]) ? p.h[i] : -p.h[i];
      xp[i] += h;
      J.col(i) = (full(xp) - r) / h;
    }
    JtJ = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 4 && !improved; ++tries) {
      Eigen::MatrixXd A = JtJ;
      A.diagonal() += lambda * JtJ.diagonal();
      const Eigen::VectorXd xn = clamp(x - A.ldlt().solve(g));
      const Eigen::VectorXd rn = full(xn);
      if (rn.squaredNorm() < r.squaredNorm()) {
        improved = (xn - x).cwiseQuotient(p.h).cwiseAbs().maxCoeff() > 1e-3;
        x = xn;
        r = rn;
        lambda = std::max(1e-6, lambda / 10.0);
        if (!improved) break;  // converged: the step is a thousandth of a difference step
        improved = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (say) {
      say(what + ": Levenberg-Marquardt iteration " + std::to_string(it + 1) + ": cost " +
          Num(r.squaredNorm() / static_cast<double>(r.size())));
    }
    if (!improved) break;
  }
  if (JtJ_out != nullptr) {
    JtJ.diagonal() += p.prior_std.cwiseInverse().cwiseAbs2();
    *JtJ_out = JtJ;
  }
  if (r_out != nullptr) *r_out = r;
  return x;
}

}  // namespace

FitResult Fit(const std::vector<Log>& logs, const FitOptions& o) {
  const auto say = [&](const std::string& s) {
    if (o.log) o.log(s);
  };
  FitResult result;
  sim::RobotVariation v;
  const double dt = kReplayPhysicsStep_s;
  std::vector<const Log*> air, all;
  for (const Log& l : logs) {
    if (l.fixed_base) air.push_back(&l);
    all.push_back(&l);
  }
  int evaluations = 0;
  // the stacked weighted residuals of a set of logs on a variation
  const auto residuals = [&](const std::vector<const Log*>& set, const sim::RobotVariation& w) {
    std::vector<double> r;
    for (const Log* l : set) {
      const std::vector<double> rl =
          ResidualVector(l->rec, RunReplay(l->rec, w, ReplayFor(*l, o)), ResidualFor(*l));
      r.insert(r.end(), rl.begin(), rl.end());
    }
    ++evaluations;
    return Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size())).eval();
  };
  const auto cost_of = [&](const std::vector<const Log*>& set, const sim::RobotVariation& w) {
    const Eigen::VectorXd r = residuals(set, w);
    return r.squaredNorm() / static_cast<double>(std::max<Eigen::Index>(1, r.size()));
  };
  const auto report = [&](const std::string& stage, const Log& l,
                          const sim::RobotVariation& after) {
    StageReport s;
    s.stage = stage;
    s.log = l.name;
    s.before = Predict(l, sim::RobotVariation{}, o);
    s.after = Predict(l, after, o);
    return s;
  };
  // a parameter set as an LM problem on top of the variation `base`
  const auto problem = [&](const std::vector<Parameter>& params, const std::vector<const Log*>& set,
                           const sim::RobotVariation& base) {
    const Eigen::Index n = static_cast<Eigen::Index>(params.size());
    LmProblem p;
    p.lo.resize(n);
    p.hi.resize(n);
    p.h.resize(n);
    p.prior.resize(n);
    p.prior_std.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Parameter& q = params[i];
      const bool angle = q.field == Field::kJointOffset || q.field == Field::kImuBias;
      p.lo[i] = q.lo;
      p.hi[i] = q.hi;
      // the servo: differences of 1 % of the range, a weak prior of one range; the angles: the
      // offset step and the offset prior
      p.h[i] = angle ? o.offset_step : 0.01 * (q.hi - q.lo);
      p.prior[i] = q.nominal;
      p.prior_std[i] = angle ? o.offset_prior_std : (q.hi - q.lo);
    }
    p.residual = [&params, &set, &residuals, base](const Eigen::VectorXd& x) {
      sim::RobotVariation w = base;
      for (std::size_t i = 0; i < params.size(); ++i) {
        Apply(params[i], x[static_cast<Eigen::Index>(i)], &w);
      }
      return residuals(set, w);
    };
    return p;
  };
  const auto apply_all = [](const std::vector<Parameter>& params, const Eigen::VectorXd& x,
                            sim::RobotVariation* w) {
    for (std::size_t i = 0; i < params.size(); ++i) {
      Apply(params[i], x[static_cast<Eigen::Index>(i)], w);
    }
  };

  const auto latency_search = [&](const sim::RobotVariation& base) {
    int best_steps = 0;
    double best = std::numeric_limits<double>::infinity();
    for (int n = 0; n <= o.max_latency_steps; ++n) {
      sim::RobotVariation w = base;
      w.extra_latency_s = n * dt;
      const double c = cost_of(air, w);
      say("air: latency " + std::to_string(n) + " steps: cost " + Num(c));
      if (c < best) {
        best = c;
        best_steps = n;
      }
    }
    return best_steps;
  };
  const std::vector<Parameter> offsets = FloorParameters();
  // stage 1 fits the leg offsets with the servo: they change the air response too (below)
  // 0. the static solve on the floor logs' holds: after stage 1 where there is an air log (which
  // fits the servo with the offsets free: the air sees them through the backlash), else first
  std::vector<StaticWindow> windows;
  if (o.fit_offsets && o.fit_static) {
    for (const Log* l : all) {
      if (l->fixed_base) continue;
      const std::vector<StaticWindow> w = FindStaticWindows(l->rec, o.static_windows);
      say("static: " + l->name + ": " + std::to_string(w.size()) + " holds");
      windows.insert(windows.end(), w.begin(), w.end());
    }
    result.has_static = static_cast<int>(windows.size()) >= o.min_static_windows;
  }
  // (from 0: the determined directions from the holds, the others at the prior's mean; the air
  // log's offsets there came out worse than 0 in the recovery, doc/sysid.md run 3a)
  const auto static_solve = [&]() {
    Eigen::VectorXd x0(static_cast<Eigen::Index>(offsets.size()));
    for (std::size_t i = 0; i < offsets.size(); ++i) {
      x0[static_cast<Eigen::Index>(i)] = Value(offsets[i], v);
    }
    result.static_fit = FitStatic(windows, o.static_fit);
    const Eigen::VectorXd& x = result.static_fit.x;
    apply_all(offsets, x, &v);
    say("static: " + std::to_string(windows.size()) + " holds, " +
        std::to_string(result.static_fit.iterations) + " Gauss-Newton iterations, cost " +
        Num(result.static_fit.cost_before) + " -> " + Num(result.static_fit.cost_after));
    for (std::size_t i = 0; i < offsets.size(); ++i) {
      const Eigen::Index k = static_cast<Eigen::Index>(i);
      say("static: " + offsets[i].name + " = " + Num(1e3 * x[k], "%.2f") + " mrad (air " +
          Num(1e3 * x0[k], "%.2f") + "; std " + Num(1e3 * result.static_fit.std[k], "%.2f") +
          ", quantisation " + Num(1e3 * result.static_fit.quantisation_std[k], "%.2f") + ")");
    }
  };
  const bool static_first = result.has_static && air.empty();
  if (static_first) static_solve();
  const bool has_static = result.has_static;
  std::vector<Parameter> servo = o.fit_servo ? AirParameters() : std::vector<Parameter>{};
  const std::size_t n_servo = servo.size();
  if (o.fit_servo && o.fit_offsets) {
    servo.insert(servo.end(), offsets.begin(), offsets.end() - 2);  // not the IMU tilt
  }
  Eigen::VectorXd xs(static_cast<Eigen::Index>(servo.size()));
  for (std::size_t i = 0; i < servo.size(); ++i)
    xs[static_cast<Eigen::Index>(i)] = servo[i].nominal;
  Eigen::VectorXd xo = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(offsets.size()));
  Eigen::MatrixXd JtJ;
  Eigen::VectorXd r_offsets;
  int steps = 0;
  // with backlash the encoder offsets show in the air (the gravity torque of a leg hanging near
  // its vertical picks the side of the dead band): stage 1 fits the leg offsets with the servo,
  // stage 2 refines them with the IMU tilt on every log; `rounds` > 1 alternates again
  for (int round = 0; round < o.rounds; ++round) {
    if (!air.empty()) {
      // 1. the profile over the delay: the servo fitted at each delay (a slow servo looks like a
      // delay), warm-started from the neighbouring delay's fit, walking downhill in both
      // directions from the start (round 0: the nominal servo's best delay on a grid) until the
      // cost rises
      const int start = round == 0 ? latency_search(v) : steps;
      std::map<int, std::pair<double, Eigen::VectorXd>> profile;
      const auto fit_at = [&](int n, const Eigen::VectorXd& x0) {
        sim::RobotVariation w = v;
        w.extra_latency_s = n * dt;
        Eigen::VectorXd x = x0;
        if (!servo.empty()) {
          const LmProblem p = problem(servo, air, w);
          x = LevenbergMarquardt(p, x0, o.servo_iterations, say,
                                 "air, latency " + std::to_string(n), nullptr, nullptr);
        }
        apply_all(servo, x, &w);
        const double c = cost_of(air, w);
        say("air: latency " + std::to_string(n) + " steps, servo fitted: cost " + Num(c));
        profile[n] = {c, x};
        return c;
      };
      fit_at(start, xs);
      // downwards first (the nominal servo's grid overestimates the delay of a slower servo);
      // upwards only if that found nothing better
      for (int dir : {-1, 1}) {
        bool better = false;
        for (int n = start + dir; n >= 0 && n <= o.max_latency_steps; n += dir) {
          const double c = fit_at(n, profile[n - dir].second);
          if (c >= profile[n - dir].first) break;
          better = true;
        }
        if (better) break;
      }
      steps = start;
      for (const auto& [n, entry] : profile) {
        if (entry.first < profile[steps].first) steps = n;
      }
      xs = profile[steps].second;
      v.extra_latency_s = steps * dt;
      if (!servo.empty()) {
        // polish at the chosen delay
        const LmProblem p = problem(servo, air, v);
        xs = LevenbergMarquardt(p, xs, 2 * o.servo_iterations, say,
                                "air, latency " + std::to_string(steps) + " (polish)", nullptr,
                                nullptr);
      }
      apply_all(servo, xs, &v);
      // 1c. the dead band's profile on the smooth rows, then the others again with it held
      const auto backlash_at = std::find_if(servo.begin(), servo.end(), [](const Parameter& q) {
        return q.field == Field::kBacklash;
      });
      if (backlash_at != servo.end()) {
        const Parameter bp = *backlash_at;
        std::vector<Parameter> rest;
        for (const Parameter& q : servo) {
          if (q.field != Field::kBacklash) rest.push_back(q);
        }
        for (int pass = 0; pass < o.backlash_passes; ++pass) {
          const BacklashProfile prof = ProfileBacklash(air, v, bp, o);
          evaluations += prof.evaluations;
          if (prof.evaluations == 0) break;  // no smooth rows
          const double b = prof.backlash_rad;
          const double coarse_best = prof.coarse_minimum_rad;
          say("air: backlash profile, pass " + std::to_string(pass + 1) + ": coarse minimum " +
              Num(1e3 * coarse_best, "%.2f") + " mrad, " + std::to_string(prof.evaluations) +
              " replays of the smooth rows, fitted " + Num(1e3 * b, "%.3f") +
              " mrad (before: " + Num(1e3 * Value(bp, v), "%.3f") + ")");
          Apply(bp, b, &v);
          // the other parameters with the backlash held
          Eigen::VectorXd xr(static_cast<Eigen::Index>(rest.size()));
          for (std::size_t i = 0; i < rest.size(); ++i) {
            xr[static_cast<Eigen::Index>(i)] = Value(rest[i], v);
          }
          const LmProblem p = problem(rest, air, v);
          xr = LevenbergMarquardt(p, xr, 2 * o.servo_iterations, say,
                                  "air, backlash held (pass " + std::to_string(pass + 1) + ")",
                                  nullptr, nullptr);
          apply_all(rest, xr, &v);
        }
        for (std::size_t i = 0; i < servo.size(); ++i) {
          xs[static_cast<Eigen::Index>(i)] = Value(servo[i], v);
        }
      }
    }
    // 2. the offsets and the IMU tilt on every log: fixed-base logs through the gravity torque,
    // floor logs also through the torso angles and the FSRs
    if (has_static && !static_first) static_solve();
    if (o.fit_offsets && !all.empty() && !has_static) {
      const LmProblem p = problem(offsets, all, v);
      for (std::size_t i = 0; i + 2 < offsets.size(); ++i) {
        xo[static_cast<Eigen::Index>(i)] = Value(offsets[i], v);  // stage 1's values
      }
      xo = LevenbergMarquardt(p, xo, o.gauss_newton_iterations, say, "offsets", &JtJ, &r_offsets);
      apply_all(offsets, xo, &v);
    } else if (o.fit_offsets && has_static && o.polish_iterations > 0) {
      // the directions stage 0 left at the prior (singular value below min_singular_value), on
      // the replays of every log: x = x_static + V_weak y, y from 0 with the offset prior
      const StaticFitResult& st = result.static_fit;
      std::vector<Eigen::Index> weak;
      for (Eigen::Index i = 0; i < st.singular_values.size(); ++i) {
        if (st.singular_values[i] < o.static_fit.min_singular_value) weak.push_back(i);
      }
      if (!weak.empty()) {
        const Eigen::Index k = static_cast<Eigen::Index>(weak.size());
        Eigen::MatrixXd V(st.x.size(), k);
        for (Eigen::Index i = 0; i < k; ++i) V.col(i) = st.singular_vectors.col(weak[i]);
        const sim::RobotVariation base = v;
        LmProblem p;
        p.lo = Eigen::VectorXd::Constant(k, -0.1);
        p.hi = Eigen::VectorXd::Constant(k, 0.1);
        p.h = Eigen::VectorXd::Constant(k, o.offset_step);
        p.prior = Eigen::VectorXd::Zero(k);
        p.prior_std = Eigen::VectorXd::Constant(k, o.offset_prior_std);
        p.residual = [&, V, base](const Eigen::VectorXd& y) {
          sim::RobotVariation w = base;
          apply_all(offsets, st.x + V * y, &w);
          return residuals(all, w);
        };
        say("offsets (polish): " + std::to_string(k) + " weak directions on the replays");
        const Eigen::VectorXd y =
            LevenbergMarquardt(p, Eigen::VectorXd::Zero(k), o.polish_iterations, say,
                               "offsets (polish)", nullptr, nullptr);
        apply_all(offsets, st.x + V * y, &v);
      }
    }
  }

  for (const Log* l : air) {
    StageReport s = report("air", *l, v);
    for (std::size_t i = 0; i < n_servo; ++i) {
      s.values.push_back({servo[i].name, servo[i].nominal, Value(servo[i], v), -1.0});
    }
    s.values.push_back({"extra_latency_s", 0.0, v.extra_latency_s, -1.0});
    s.evaluations = evaluations;
    result.stages.push_back(s);
  }
  if (has_static) {
    for (const Log* l : all) {
      if (l->fixed_base) continue;
      StageReport s = report("static", *l, v);
      for (std::size_t i = 0; i < offsets.size(); ++i) {
        const Eigen::Index k = static_cast<Eigen::Index>(i);
        s.values.push_back(
            {offsets[i].name, offsets[i].nominal, Value(offsets[i], v), result.static_fit.std[k]});
      }
      s.evaluations = evaluations;
      result.stages.push_back(s);
    }
  }
  if (o.fit_offsets && !all.empty() && JtJ.size() > 0) {
    // the posterior, with the residuals' scale taken from the fit itself (reduced chi-square):
    // a lower bound, since the residuals are correlated in time
    const double dof = std::max(1.0, static_cast<double>(r_offsets.size() - xo.size()));
    const Eigen::MatrixXd cov = JtJ.inverse() * (r_offsets.squaredNorm() / dof);
    for (const Log* l : all) {
      StageReport s = report(l->fixed_base ? "offsets (air log)" : "offsets (floor log)", *l, v);
      for (std::size_t i = 0; i < offsets.size(); ++i) {
        const Eigen::Index k = static_cast<Eigen::Index>(i);
        s.values.push_back({offsets[i].name, offsets[i].nominal, Value(offsets[i], v),
                            std::sqrt(std::max(0.0, cov(k, k)))});
      }
      s.evaluations = evaluations;
      result.stages.push_back(s);
    }
  }
  v.name = "sysid";
  result.variation = v;
  return result;
}

std::string VariationYaml(const sim::RobotVariation& v) {
  return "# Fitted by lipmwalk-sysid (doc/sysid.md): the fields of a robot_variation map. In a\n"
         "# scenario: robot_variation: {profile: PATH/robot_variation.yaml}\n" +
         sim::FormatRobotVariationYaml(v);
}

namespace {

std::string ResidualJson(const Residual& r) {
  return "{\"cost\": " + Num(r.cost) + ", \"legs_rad\": " + Num(r.legs_rad) +
         ", \"left_leg_rad\": " + Num(r.left_leg_rad) +
         ", \"right_leg_rad\": " + Num(r.right_leg_rad) +
         ", \"torso_angles_rad\": " + Num(r.torso_angles_rad) + ", \"fsr_kg\": " + Num(r.fsr_kg) +
         ", \"rows\": " + std::to_string(r.rows) + "}";
}

std::string Quote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

std::string Mrad(double v) { return std::isfinite(v) ? Num(1000.0 * v, "%.2f") : "-"; }

}  // namespace

std::string FitJson(const FitResult& r,
                    const std::vector<std::pair<std::string, Residual>>& heldout,
                    const std::vector<std::pair<std::string, Residual>>& heldout_nominal) {
  std::string j = "{\n  \"stages\": [\n";
  for (std::size_t i = 0; i < r.stages.size(); ++i) {
    const StageReport& s = r.stages[i];
    j += "    {\"stage\": " + Quote(s.stage) + ", \"log\": " + Quote(s.log) +
         ", \"evaluations\": " + std::to_string(s.evaluations) +
         ",\n     \"residual_before\": " + ResidualJson(s.before) +
         ",\n     \"residual_after\": " + ResidualJson(s.after) + ",\n     \"values\": [";
    for (std::size_t k = 0; k < s.values.size(); ++k) {
      const FittedValue& f = s.values[k];
      j += std::string(k ? ", " : "") + "\n       {\"name\": " + Quote(f.name) +
           ", \"nominal\": " + Num(f.nominal) + ", \"value\": " + Num(f.value) +
           ", \"std\": " + (f.std >= 0.0 ? Num(f.std) : std::string("null")) + "}";
    }
    j += "]}" + std::string(i + 1 < r.stages.size() ? "," : "") + "\n";
  }
  j += "  ],\n  \"heldout\": [";
  for (std::size_t i = 0; i < heldout.size(); ++i) {
    j += std::string(i ? ", " : "") + "\n    {\"log\": " + Quote(heldout[i].first) +
         ", \"nominal\": " + ResidualJson(heldout_nominal[i].second) +
         ", \"fitted\": " + ResidualJson(heldout[i].second) + "}";
  }
  j += "]\n}\n";
  return j;
}

std::string FitMarkdown(const FitResult& r,
                        const std::vector<std::pair<std::string, Residual>>& heldout,
                        const std::vector<std::pair<std::string, Residual>>& heldout_nominal) {
  std::ostringstream m;
  m << "# lipmwalk-sysid fit\n\n";
  m << "Residual RMS of the replayed log, nominal robot -> fitted robot (joint angles in mrad, "
       "torso angles in mrad, FSRs in kg). Method: doc/sysid.md.\n\n";
  for (const StageReport& s : r.stages) {
    m << "## Stage " << s.stage << ": " << s.log << "\n\n";
    m << "| group | nominal | fitted |\n|---|---|---|\n";
    m << "| left leg [mrad] | " << Mrad(s.before.left_leg_rad) << " | "
      << Mrad(s.after.left_leg_rad) << " |\n";
    m << "| right leg [mrad] | " << Mrad(s.before.right_leg_rad) << " | "
      << Mrad(s.after.right_leg_rad) << " |\n";
    if (std::isfinite(s.before.torso_angles_rad)) {
      m << "| torso angles [mrad] | " << Mrad(s.before.torso_angles_rad) << " | "
        << Mrad(s.after.torso_angles_rad) << " |\n";
      m << "| FSRs [kg] | " << Num(s.before.fsr_kg, "%.3f") << " | " << Num(s.after.fsr_kg, "%.3f")
        << " |\n";
    }
    m << "\n" << s.evaluations << " replays so far.\n\n";
    m << "| parameter | nominal | fitted | std |\n|---|---|---|---|\n";
    for (const FittedValue& f : s.values) {
      m << "| " << f.name << " | " << Num(f.nominal) << " | " << Num(f.value, "%.5g") << " | "
        << (f.std >= 0.0 ? Num(f.std, "%.2g") : std::string("-")) << " |\n";
    }
    m << "\n";
  }
  if (r.has_static) {
    const StaticFitResult& s = r.static_fit;
    const std::vector<Parameter> params = FloorParameters();
    m << "## Stage static: the holds (" << s.windows << "), " << s.iterations
      << " Gauss-Newton iterations\n\n";
    m << "Cost " << Num(s.cost_before, "%.4g") << " -> " << Num(s.cost_after, "%.4g")
      << "; at the solution the IMU residual is " << Mrad(s.imu_rms_rad) << " mrad RMS, the CoP "
      << Num(1e3 * s.cop_rms_m, "%.3f") << " mm, the feet's closure " << Mrad(s.closure_rms_rad)
      << " mrad.\n\n| parameter | fitted [mrad] | std [mrad] | quantisation std [mrad] |\n"
         "|---|---|---|---|\n";
    for (std::size_t i = 0; i < params.size(); ++i) {
      const Eigen::Index k = static_cast<Eigen::Index>(i);
      m << "| " << params[i].name << " | " << Mrad(s.x[k]) << " | " << Mrad(s.std[k]) << " | "
        << Mrad(s.quantisation_std[k]) << " |\n";
    }
    m << "\nSingular values of the weighted Jacobian [1/rad] (the prior adds "
      << Num(1.0 / 0.03, "%.3g") << " to each direction):";
    for (Eigen::Index i = 0; i < s.singular_values.size(); ++i) {
      m << " " << Num(s.singular_values[i], "%.3g");
    }
    m << "\n\n";
  }
  if (!heldout.empty()) {
    m << "## Held-out logs (not fitted)\n\n| log | legs, nominal [mrad] | legs, fitted [mrad] | "
         "torso angles, nominal | fitted [mrad] |\n|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < heldout.size(); ++i) {
      m << "| " << heldout[i].first << " | " << Mrad(heldout_nominal[i].second.legs_rad) << " | "
        << Mrad(heldout[i].second.legs_rad) << " | "
        << Mrad(heldout_nominal[i].second.torso_angles_rad) << " | "
        << Mrad(heldout[i].second.torso_angles_rad) << " |\n";
    }
  }
  return m.str();
}

}  // namespace lipmwalk::sysid
