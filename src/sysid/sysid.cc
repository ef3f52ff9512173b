#include "sysid/sysid.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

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

// A bounded Nelder-Mead on u in [0, 1]^n (each parameter scaled to its bounds).
std::vector<double> NelderMead(const std::function<double(const std::vector<double>&)>& f,
                               std::vector<double> u0, double step, int max_evaluations,
                               int* evaluations) {
  const std::size_t n = u0.size();
  const auto clamp = [](std::vector<double> u) {
    for (double& x : u) x = std::clamp(x, 0.0, 1.0);
    return u;
  };
  std::vector<std::vector<double>> s(n + 1, clamp(u0));
  for (std::size_t i = 0; i < n; ++i) {
    // step into the box: away from the nearer bound
    s[i + 1][i] += (s[i + 1][i] + step <= 1.0) ? step : -step;
  }
  std::vector<double> fs(n + 1);
  for (std::size_t i = 0; i <= n; ++i) {
    fs[i] = f(s[i]);
    ++*evaluations;
  }
  while (*evaluations < max_evaluations) {
    std::vector<std::size_t> order(n + 1);
    for (std::size_t i = 0; i <= n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return fs[a] < fs[b]; });
    std::vector<std::vector<double>> s2;
    std::vector<double> f2;
    for (std::size_t i : order) {
      s2.push_back(s[i]);
      f2.push_back(fs[i]);
    }
    s = s2;
    fs = f2;
    // converged: the simplex is smaller than 1e-4 of every range
    double size = 0.0;
    for (std::size_t i = 1; i <= n; ++i) {
      for (std::size_t k = 0; k < n; ++k) size = std::max(size, std::abs(s[i][k] - s[0][k]));
    }
    if (size < 1e-4) break;
    std::vector<double> c(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < n; ++k) c[k] += s[i][k] / n;
    }
    const auto along = [&](double t) {
      std::vector<double> u(n);
      for (std::size_t k = 0; k < n; ++k) u[k] = c[k] + t * (s[n][k] - c[k]);
      return clamp(u);
    };
    const std::vector<double> xr = along(-1.0);
    const double fr = f(xr);
    ++*evaluations;
    if (fr < fs[0]) {
      const std::vector<double> xe = along(-2.0);
      const double fe = f(xe);
      ++*evaluations;
      if (fe < fr) {
        s[n] = xe;
        fs[n] = fe;
      } else {
        s[n] = xr;
        fs[n] = fr;
      }
    } else if (fr < fs[n - 1]) {
      s[n] = xr;
      fs[n] = fr;
    } else {
      const bool outside = fr < fs[n];
      const std::vector<double> xc = along(outside ? -0.5 : 0.5);
      const double fc = f(xc);
      ++*evaluations;
      if (fc < std::min(fr, fs[n])) {
        s[n] = xc;
        fs[n] = fc;
      } else {
        // shrink towards the best
        for (std::size_t i = 1; i <= n; ++i) {
          for (std::size_t k = 0; k < n; ++k) s[i][k] = s[0][k] + 0.5 * (s[i][k] - s[0][k]);
          fs[i] = f(s[i]);
          ++*evaluations;
        }
      }
    }
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i <= n; ++i) {
    if (fs[i] < fs[best]) best = i;
  }
  return s[best];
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
    q0[j] = m - v.joint_offset_rad[j];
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

FitResult Fit(const std::vector<Log>& logs, const FitOptions& o) {
  const auto say = [&](const std::string& s) {
    if (o.log) o.log(s);
  };
  FitResult result;
  sim::RobotVariation v;
  const double dt = sim::ModelOptions{}.timestep;
  std::vector<const Log*> air, floor;
  for (const Log& l : logs) (l.fixed_base ? air : floor).push_back(&l);

  // the summed cost over a set of logs
  int evaluations = 0;
  const auto cost_of = [&](const std::vector<const Log*>& set, const sim::RobotVariation& var) {
    double c = 0.0;
    for (const Log* l : set) c += Predict(*l, var, o).cost;
    ++evaluations;
    return c;
  };
  const auto report = [&](const char* stage, const Log& l, const sim::RobotVariation& after) {
    StageReport s;
    s.stage = stage;
    s.log = l.name;
    s.before = Predict(l, sim::RobotVariation{}, o);
    s.after = Predict(l, after, o);
    return s;
  };

  if (!air.empty()) {
    // 1a. the delay, on the nominal servo
    int best_steps = 0;
    double best = std::numeric_limits<double>::infinity();
    const auto latency_search = [&](int from, int to) {
      for (int n = std::max(0, from); n <= std::min(to, o.max_latency_steps); ++n) {
        sim::RobotVariation w = v;
        w.extra_latency_s = n * dt;
        const double c = cost_of(air, w);
        say("air: latency " + std::to_string(n) + " steps: cost " + Num(c));
        if (c < best) {
          best = c;
          best_steps = n;
        }
      }
      v.extra_latency_s = best_steps * dt;
    };
    latency_search(0, o.max_latency_steps);
    // 1b. the servo, at that delay
    const std::vector<Parameter> params = o.fit_servo ? AirParameters() : std::vector<Parameter>{};
    std::vector<double> u0;
    for (const Parameter& p : params) u0.push_back((p.nominal - p.lo) / (p.hi - p.lo));
    const auto to_variation = [&](const std::vector<double>& u) {
      sim::RobotVariation w = v;
      for (std::size_t i = 0; i < params.size(); ++i) {
        Apply(params[i], params[i].lo + u[i] * (params[i].hi - params[i].lo), &w);
      }
      return w;
    };
    int nm_evaluations = 0;
    const std::vector<double> u = params.empty()
                                      ? std::vector<double>{}
                                      : NelderMead(
                                            [&](const std::vector<double>& x) {
                                              const double c = cost_of(air, to_variation(x));
                                              return c;
                                            },
                                            u0, 0.15, o.nelder_mead_evaluations, &nm_evaluations);
    v = to_variation(u);
    say("air: servo after " + std::to_string(nm_evaluations) + " evaluations");
    // 1c. the delay again, on the fitted servo
    best = std::numeric_limits<double>::infinity();
    latency_search(best_steps - 1, best_steps + 1);
    for (const Log* l : air) {
      StageReport s = report("air", *l, v);
      for (const Parameter& p : params) s.values.push_back({p.name, p.nominal, Value(p, v), -1.0});
      s.values.push_back({"extra_latency_s", 0.0, v.extra_latency_s, -1.0});
      s.evaluations = evaluations;
      result.stages.push_back(s);
    }
  }

  // 2. on every log: fixed-base logs see the offsets through the gravity torque (weakly), floor
  // logs through the torso angles and the FSRs
  floor.clear();
  for (const Log& l : logs) floor.push_back(&l);
  if (!floor.empty() && o.fit_offsets) {
    // 2. offsets and IMU tilt by Gauss-Newton with a Gaussian prior
    const std::vector<Parameter> params = FloorParameters();
    const int n = static_cast<int>(params.size());
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    const auto to_variation = [&](const Eigen::VectorXd& xs) {
      sim::RobotVariation w = v;
      for (int i = 0; i < n; ++i)
        Apply(params[i], std::clamp(xs[i], params[i].lo, params[i].hi), &w);
      return w;
    };
    const auto residuals = [&](const Eigen::VectorXd& xs) {
      std::vector<double> r;
      const sim::RobotVariation w = to_variation(xs);
      for (const Log* l : floor) {
        const std::vector<double> rl =
            ResidualVector(l->rec, RunReplay(l->rec, w, ReplayFor(*l, o)), ResidualFor(*l));
        r.insert(r.end(), rl.begin(), rl.end());
      }
      ++evaluations;
      Eigen::VectorXd out(static_cast<Eigen::Index>(r.size()) + n);
      for (std::size_t i = 0; i < r.size(); ++i) out[static_cast<Eigen::Index>(i)] = r[i];
      out.tail(n) = xs / o.offset_prior_std;  // the prior
      return out;
    };
    Eigen::VectorXd r = residuals(x);
    Eigen::MatrixXd JtJ = Eigen::MatrixXd::Identity(n, n);
    for (int it = 0; it < o.gauss_newton_iterations; ++it) {
      Eigen::MatrixXd J(r.size(), n);
      for (int i = 0; i < n; ++i) {
        Eigen::VectorXd xp = x;
        xp[i] += o.offset_step;
        J.col(i) = (residuals(xp) - r) / o.offset_step;
      }
      JtJ = J.transpose() * J;
      const Eigen::VectorXd dx = -JtJ.ldlt().solve(J.transpose() * r);
      // halve the step until the cost falls
      double t = 1.0;
      bool improved = false;
      for (int h = 0; h < 4; ++h, t *= 0.5) {
        const Eigen::VectorXd xn = x + t * dx;
        const Eigen::VectorXd rn = residuals(xn);
        if (rn.squaredNorm() < r.squaredNorm()) {
          x = xn;
          r = rn;
          improved = true;
          break;
        }
      }
      say("floor: Gauss-Newton iteration " + std::to_string(it + 1) + ": cost " +
          Num(r.squaredNorm() / static_cast<double>(r.size())));
      if (!improved || (t * dx).norm() < 1e-5) break;
    }
    v = to_variation(x);
    // the posterior: the residuals' noise scale is the fit's own (reduced chi-square)
    const double dof = std::max(1.0, static_cast<double>(r.size() - n));
    const double sigma2 = r.squaredNorm() / dof;
    const Eigen::MatrixXd cov = JtJ.inverse() * sigma2;
    for (const Log* l : floor) {
      StageReport s = report(l->fixed_base ? "offsets (air log)" : "offsets (floor log)", *l, v);
      for (int i = 0; i < n; ++i) {
        s.values.push_back({params[i].name, params[i].nominal, Value(params[i], v),
                            std::sqrt(std::max(0.0, cov(i, i)))});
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
