#include "eval/seed_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "eval/bootstrap.h"
#include "eval/population.h"

namespace lipmwalk::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// max over the finite values, NaN if none
void TakeMax(double* best, double v) {
  if (std::isfinite(v) && (std::isnan(*best) || v > *best)) *best = v;
}

}  // namespace

std::vector<double> RampPerSeed(const SpeedRamp& ramp, int seeds, double scale) {
  std::vector<double> out(static_cast<std::size_t>(seeds), kNaN);
  for (const RampPoint& p : ramp.points()) {
    for (std::size_t s = 0; s < out.size() && s < p.measured_per_seed.size(); ++s) {
      TakeMax(&out[s], p.measured_per_seed[s] * scale);
    }
  }
  return out;
}

std::vector<double> PushPerSeed(const PushResult* p, int seeds) {
  std::vector<double> out(static_cast<std::size_t>(seeds), kNaN);
  if (p == nullptr) return out;
  const std::vector<ImpulseTrial>& trials = p->search.trials();
  for (std::size_t t = 0; t < trials.size() && t < p->trial_fell_per_seed.size(); ++t) {
    const std::vector<bool>& fell = p->trial_fell_per_seed[t];
    for (std::size_t s = 0; s < out.size() && s < fell.size(); ++s) {
      if (!fell[s]) TakeMax(&out[s], trials[t].impulse_Ns);
    }
  }
  return out;
}

namespace {

std::vector<double> Padded(std::vector<double> v, int seeds) {
  v.resize(static_cast<std::size_t>(seeds), kNaN);
  return v;
}

}  // namespace

double OrderStatisticCoverage(int n, int i, int j) {
  if (n < 1 || i < 1 || j > n || i > j) return 0.0;
  // sum_{r=i}^{j-1} C(n, r) / 2^n, in doubles (n is a number of seeds: small)
  double c = 1.0, sum = 0.0;  // c = C(n, r)
  for (int r = 0; r < j; ++r) {
    if (r >= i) sum += c;
    c = c * (n - r) / (r + 1);
  }
  return sum / std::ldexp(1.0, n);
}

SampleStatistic MakeSampleStatistic(const std::vector<double>& values) {
  SampleStatistic st;
  std::vector<double> v;
  for (double x : values) {
    if (std::isnan(x)) continue;
    v.push_back(x);
    st.falls += std::isinf(x) ? 1 : 0;
  }
  st.n = static_cast<int>(v.size());
  if (v.empty()) return st;
  st.median = Quantile(v, 0.5);
  const ConfidenceInterval ci = BootstrapMedianCi95(v);
  st.ci95_lo = ci.lo;
  st.ci95_hi = ci.hi;
  std::sort(v.begin(), v.end());
  if (std::adjacent_find(v.begin(), v.end()) == v.end()) {
    // the interval's ends as order statistics: x(i) the lowest value inside it, x(j) the highest
    const int below = static_cast<int>(std::lower_bound(v.begin(), v.end(), ci.lo) - v.begin());
    const int above = static_cast<int>(v.end() - std::upper_bound(v.begin(), v.end(), ci.hi));
    st.coverage = OrderStatisticCoverage(st.n, below + 1, st.n - above);
  }
  return st;
}

SampleStatistic PairedDifference(const std::vector<double>& x, const std::vector<double>& base) {
  std::vector<double> d;
  for (std::size_t s = 0; s < x.size() && s < base.size(); ++s) {
    if (std::isnan(x[s]) || std::isnan(base[s])) continue;
    if (std::isinf(x[s]) && x[s] == base[s]) continue;  // both fell the same way
    d.push_back(x[s] - base[s]);
  }
  return MakeSampleStatistic(d);
}

std::string IntervalText(const SampleStatistic& s, int digits) {
  if (std::isnan(s.ci95_lo) || std::isnan(s.ci95_hi)) return "n/a";
  const auto text = [digits](double v) {
    if (std::isinf(v)) return std::string(v > 0 ? "inf" : "-inf");
    char buf[48];
    std::snprintf(buf, sizeof(buf), "%.*f", digits,
                  std::abs(v) < 0.5 * std::pow(10.0, -digits) ? 0.0 : v);
    return std::string(buf);
  };
  return text(s.ci95_lo) + " .. " + text(s.ci95_hi);
}

std::string CoverageText(const SampleStatistic& s) {
  if (s.n == 0) return "-";
  if (s.n == 1) return "one value";  // [v, v] encloses a continuous median with probability 0
  if (std::isnan(s.coverage)) return "ties";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f %%", 100.0 * s.coverage);
  return buf;
}

SeedStatistic MakeSeedStatistic(std::string key, std::string label, std::string unit,
                                double reported, std::vector<double> per_seed) {
  SeedStatistic st;
  st.key = std::move(key);
  st.label = std::move(label);
  st.unit = std::move(unit);
  st.reported = reported;
  st.per_seed = std::move(per_seed);
  // a seed without a finite value has none here (the file comment)
  std::vector<double> finite;
  for (double x : st.per_seed) finite.push_back(std::isfinite(x) ? x : kNaN);
  const SampleStatistic s = MakeSampleStatistic(finite);
  st.n = s.n;
  st.median = s.median;
  st.ci95_lo = s.ci95_lo;
  st.ci95_hi = s.ci95_hi;
  st.coverage = s.coverage;
  return st;
}

std::vector<SeedStatistic> SeedStatistics(const EvalResult& r) {
  const int k = r.options.seeds;
  std::vector<SeedStatistic> out;
  const char* names[kNumDirections] = {"forward_max_mps", "backward_max_mps", "sideways_max_mps",
                                       "turn_max_dps"};
  const char* labels[kNumDirections] = {"maximum speed forward", "maximum speed backward",
                                        "maximum speed sideways", "maximum turn rate on the spot"};
  for (int d = 0; d < kNumDirections && d < static_cast<int>(r.ramps.size()); ++d) {
    const bool turn = static_cast<Direction>(d) == Direction::kTurning;
    const double scale = turn ? kRadToDeg : 1.0;
    const SpeedRamp& ramp = r.ramps[static_cast<std::size_t>(d)].ramp;
    out.push_back(MakeSeedStatistic(names[d], labels[d], turn ? "deg/s" : "m/s",
                                    ramp.MaxMeasured() * scale, RampPerSeed(ramp, k, scale)));
  }
  out.push_back(MakeSeedStatistic("com_error_y_mm.in_place", "CoM y-error on the spot", "mm",
                                  r.com.in_place_mm, Padded(r.com.in_place_per_seed, k)));
  out.push_back(MakeSeedStatistic("com_error_y_mm.v10", "CoM y-error at 10 cm/s forward", "mm",
                                  r.com.v10_mm, Padded(r.com.v10_per_seed, k)));
  std::vector<double> full(static_cast<std::size_t>(k), kNaN);
  if (!r.ramps.empty()) {
    const SpeedRamp& forward = r.ramps[static_cast<int>(Direction::kForward)].ramp;
    const int i = forward.HighestHoldingRequestIndex();
    if (i >= 0) full = Padded(forward.points()[static_cast<std::size_t>(i)].com_error_per_seed, k);
  }
  out.push_back(MakeSeedStatistic("com_error_y_mm.max_forward", "CoM y-error at full forward speed",
                                  "mm", r.com.max_forward_mm, full));
  for (const bool half : {false, true}) {
    for (const bool closed : {true, false}) {
      const std::string key =
          std::string("push_max_Ns") + (half ? "_half_speed" : "") + (closed ? "" : "_open_loop");
      for (int a = 0; a < kNumPushAxes; ++a) {
        const PushAxis axis = static_cast<PushAxis>(a);
        const PushResult* p = FindPush(r, axis, closed, half);
        out.push_back(MakeSeedStatistic(
            key + "." + PushAxisName(axis),
            std::string("largest push held ") + (half ? "at half speed, " : "on the spot, ") +
                PushAxisName(axis) + (closed ? "" : ", open loop"),
            "N s", p == nullptr ? kNaN : p->search.LargestHolding(), PushPerSeed(p, k)));
        if (p != nullptr) out.back().resolution = p->search.Resolution();
      }
    }
  }
  std::vector<double> pct(static_cast<std::size_t>(k), kNaN), deg = pct;
  double pct_reported = kNaN, deg_reported = kNaN;
  if (r.courses.size() == 2) {
    const CourseResult &a = r.courses[0], &b = r.courses[1];
    pct_reported = 0.5 * (a.position_pct_mean + b.position_pct_mean);
    deg_reported = 0.5 * (a.heading_deg_mean + b.heading_deg_mean);
    for (std::size_t s = 0; s < pct.size(); ++s) {
      if (s < a.position_pct_per_seed.size() && s < b.position_pct_per_seed.size()) {
        pct[s] = 0.5 * (a.position_pct_per_seed[s] + b.position_pct_per_seed[s]);
        deg[s] = 0.5 * (a.heading_deg_per_seed[s] + b.heading_deg_per_seed[s]);
      }
    }
  }
  out.push_back(MakeSeedStatistic("odometry_error_pct", "odometry position error", "% of distance",
                                  pct_reported, pct));
  out.push_back(
      MakeSeedStatistic("odometry_error_deg", "odometry heading error", "deg", deg_reported, deg));
  return out;
}

}  // namespace lipmwalk::eval
