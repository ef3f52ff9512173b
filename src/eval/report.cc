#include "eval/report.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "eval/seed_stats.h"
#include "sim/json.h"

namespace lipmwalk::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / kPi;

// The paper's section 4 figures.
constexpr double kPaperForward = 0.31;     // [m/s]
constexpr double kPaperBackward = 0.22;    // [m/s]
constexpr double kPaperSideways = 0.12;    // [m/s]
constexpr double kPaperTurn = 92.0;        // [deg/s]
constexpr double kPaperComFull = 7.76;     // [mm] at full speed
constexpr double kPaperComV10 = 5.88;      // [mm] at 10 cm/s forward
constexpr double kPaperComInPlace = 4.26;  // [mm] on the spot (Fig. 9)

// A small ordered JSON value: objects keep their insertion order, NaN and inf become null.
class Json {
 public:
  enum class Kind { kNull, kNumber, kInt, kBool, kString, kObject, kArray };

  static Json Number(double v) {
    Json j(Kind::kNumber);
    j.number_ = v;
    if (!std::isfinite(v)) j.kind_ = Kind::kNull;
    return j;
  }
  static Json Int(long long v) {
    Json j(Kind::kInt);
    j.int_ = v;
    return j;
  }
  static Json Bool(bool v) {
    Json j(Kind::kBool);
    j.int_ = v ? 1 : 0;
    return j;
  }
  static Json String(const std::string& s) {
    Json j(Kind::kString);
    j.string_ = s;
    return j;
  }
  static Json Object() { return Json(Kind::kObject); }
  static Json Array() { return Json(Kind::kArray); }

  Json& Set(const std::string& key, Json value) {
    members_.emplace_back(key, std::move(value));
    return *this;
  }
  Json& Push(Json value) {
    members_.emplace_back(std::string(), std::move(value));
    return *this;
  }

  std::string Dump() const {
    std::string out;
    Write(&out, 0);
    return out + "\n";
  }

 private:
  explicit Json(Kind kind) : kind_(kind) {}

  bool Flat() const {
    for (const auto& m : members_) {
      if (m.second.kind_ == Kind::kObject || m.second.kind_ == Kind::kArray) {
        if (!m.second.members_.empty()) return false;
      }
    }
    return true;
  }

  void Write(std::string* out, int indent) const {
    switch (kind_) {
      case Kind::kNull:
        *out += "null";
        return;
      case Kind::kNumber: {
        char buf[40];
        std::snprintf(buf, sizeof(buf), "%.6g", std::abs(number_) < 5e-10 ? 0.0 : number_);
        *out += buf;
        return;
      }
      case Kind::kInt:
        *out += std::to_string(int_);
        return;
      case Kind::kBool:
        *out += int_ != 0 ? "true" : "false";
        return;
      case Kind::kString:
        *out += sim::JsonQuote(string_);
        return;
      case Kind::kObject:
      case Kind::kArray:
        break;
    }
    const bool object = kind_ == Kind::kObject;
    const char open = object ? '{' : '[', close = object ? '}' : ']';
    if (members_.empty()) {
      *out += open;
      *out += close;
      return;
    }
    // flat containers on one line, others one member per line
    const bool inline_ = Flat();
    const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
    *out += open;
    for (std::size_t i = 0; i < members_.size(); ++i) {
      *out += inline_ ? (i == 0 ? "" : " ") : "\n" + pad;
      if (object) *out += sim::JsonQuote(members_[i].first) + ": ";
      members_[i].second.Write(out, indent + 2);
      if (i + 1 < members_.size()) *out += ",";
    }
    if (!inline_) *out += "\n" + std::string(static_cast<std::size_t>(indent), ' ');
    *out += close;
  }

  Kind kind_;
  double number_ = 0.0;
  long long int_ = 0;
  std::string string_;
  std::vector<std::pair<std::string, Json>> members_;
};

double Mean2(double a, double b) { return 0.5 * (a + b); }

// The value of a metric key as reported (NaN where it cannot be measured).
double RampMax(const EvalResult& r, Direction d) {
  const double v = r.ramps.at(static_cast<int>(d)).ramp.MaxMeasured();
  return d == Direction::kTurning ? v * kRadToDeg : v;
}

double PushMax(const EvalResult& r, PushAxis axis, bool closed, bool half) {
  const PushResult* p = FindPush(r, axis, closed, half);
  return p == nullptr ? kNaN : p->search.LargestHolding();
}

double PushResolution(const EvalResult& r, PushAxis axis, bool closed, bool half) {
  const PushResult* p = FindPush(r, axis, closed, half);
  return p == nullptr ? kNaN : p->search.Resolution();
}

double OdometryPct(const EvalResult& r) {
  return r.courses.size() == 2
             ? Mean2(r.courses[0].position_pct_mean, r.courses[1].position_pct_mean)
             : kNaN;
}

double OdometryDeg(const EvalResult& r) {
  return r.courses.size() == 2 ? Mean2(r.courses[0].heading_deg_mean, r.courses[1].heading_deg_mean)
                               : kNaN;
}

std::string Num(double v, int digits) { return FormatFixed(v, digits); }

// metrics.json's last keys, alike for every mode: the plot files, the machine, the commit, the
// command.
void SetRunContext(Json* j, const ReportContext& ctx) {
  Json plots = Json::Array();
  for (const std::string& p : ctx.plots) plots.Push(Json::String(p));
  j->Set("plot_files", plots);
  j->Set("machine",
         Json::Object().Set("nproc", Json::Int(ctx.nproc)).Set("cpu", Json::String(ctx.cpu_model)));
  j->Set("git_commit", Json::String(ctx.git_commit));
  j->Set("command", Json::String(ctx.command));
}

bool IsTurn(Direction d) { return d == Direction::kTurning; }
double DisplayScale(Direction d) { return IsTurn(d) ? kRadToDeg : 1.0; }
const char* DisplayUnit(Direction d) { return IsTurn(d) ? "deg/s" : "m/s"; }

Json PushAxesJson(const EvalResult& r, bool closed, bool half) {
  Json j = Json::Object();
  for (int a = 0; a < kNumPushAxes; ++a) {
    const PushAxis axis = static_cast<PushAxis>(a);
    j.Set(PushAxisName(axis), Json::Number(PushMax(r, axis, closed, half)));
  }
  return j;
}

std::string TrialsText(const ImpulseSearch& s) {
  std::string t;
  for (const ImpulseTrial& trial : s.trials()) {
    if (!t.empty()) t += ", ";
    t += Num(trial.impulse_Ns, 3) + (trial.holds() ? " held" : " fell");
    if (trial.seeds > 1 && !trial.holds()) {
      t += " (" + std::to_string(trial.falls) + "/" + std::to_string(trial.seeds) + ")";
    }
  }
  return t;
}

// metrics.json "seed_statistics": per metric key (seed_stats.h) the reported value, the median
// over the seeds, its 95 % bootstrap interval, the interval's exact coverage, the seeds with a
// value and the value of each seed (null where it has none).
Json SeedStatisticsJson(const EvalResult& r) {
  Json out = Json::Object();
  out.Set("what",
          Json::String("per metric: one value per noise seed (src/eval/seed_stats.h), their median "
                       "and the 95 % percentile-bootstrap interval of the median; coverage: the "
                       "exact probability that the interval's order statistics enclose the true "
                       "median (null where values tie)"));
  for (const SeedStatistic& s : SeedStatistics(r)) {
    Json per_seed = Json::Array();
    for (double v : s.per_seed) per_seed.Push(Json::Number(v));
    out.Set(s.key, Json::Object()
                       .Set("reported", Json::Number(s.reported))
                       .Set("median", Json::Number(s.median))
                       .Set("ci95_lo", Json::Number(s.ci95_lo))
                       .Set("ci95_hi", Json::Number(s.ci95_hi))
                       .Set("coverage", Json::Number(s.coverage))
                       .Set("resolution", Json::Number(s.resolution))
                       .Set("seeds", Json::Int(s.n))
                       .Set("per_seed", per_seed));
  }
  return out;
}

int DigitsOf(const std::string& unit) {
  return unit == "deg/s" || unit == "deg" ? 1 : (unit == "mm" || unit[0] == '%' ? 2 : 3);
}

// report.md's section on the seeds: every metric's median and 95 % confidence interval.
std::string SeedStatisticsSection(const EvalResult& r) {
  std::ostringstream md;
  const int k = r.options.seeds;
  md << "## Over the seeds: median and 95 % confidence (simulated)\n\n";
  md << "Each metric as one value per noise seed (" << k << (k == 1 ? " seed" : " seeds")
     << "; a ramp's maximum: the highest speed that seed measured on a point it did not fall "
        "on; a push: the largest impulse of the search that seed held, at least the reported "
        "one, on the search's grid; src/eval/seed_stats.h), the median over the seeds and the "
        "95 % percentile-bootstrap confidence interval of that median (src/eval/bootstrap.h). "
        "With K seeds the bootstrap can only return the seeds' own values: for 3 or 5 seeds "
        "the interval is their range, which encloses the true median with probability "
     << Num(100.0 * OrderStatisticCoverage(3, 1, 3), 0) << " % (3 seeds) or "
     << Num(100.0 * OrderStatisticCoverage(5, 1, 5), 1)
     << " % (5), not 95 %; with more seeds it cuts inside the range, and its coverage swings "
        "between about 78 % (6 seeds) and 97 %. Column *coverage*: the exact, "
        "distribution-free probability that this interval encloses the true median (blank where "
        "values tie). Two figures whose intervals overlap are not shown to "
        "differ.\n\n";
  if (k < 2) {
    md << "One seed: no interval (run with --seeds 6 for a 95 % statement).\n\n";
  }
  md << "| Metric | reported | median over seeds | 95 % confidence | coverage | per seed |\n";
  md << "|---|---|---|---|---|---|\n";
  for (const SeedStatistic& s : SeedStatistics(r)) {
    if (s.n == 0 && std::isnan(s.reported)) continue;  // not measured
    const int d = DigitsOf(s.unit);
    std::string seeds;
    for (double v : s.per_seed) seeds += (seeds.empty() ? "" : " / ") + Num(v, d);
    md << "| " << s.label << " [" << s.unit << "] | " << Num(s.reported, d) << " | "
       << Num(s.median, d) << " | " << Num(s.ci95_lo, d) << " .. " << Num(s.ci95_hi, d) << " | "
       << (std::isnan(s.coverage) ? std::string() : Num(100.0 * s.coverage, 1) + " %") << " | "
       << seeds << " |\n";
  }
  md << "\n";
  return md.str();
}

std::string PushValueText(const PushResult* p) {
  if (p == nullptr) return "not run";
  if (p->search.trials().empty()) return "not run";
  const double v = p->search.LargestHolding();
  if (!std::isfinite(v)) {
    return "none held (down to " + Num(p->search.SmallestFailing(), 3) + ")";
  }
  return Num(v, 3) + (p->search.CapHeld() ? " (the cap held)" : "");
}

}  // namespace

bool ClearlyLarger(double closed_Ns, double open_Ns, double resolution_Ns) {
  if (!std::isfinite(closed_Ns)) return false;
  if (!std::isfinite(open_Ns)) return true;
  const double resolution = std::isfinite(resolution_Ns) ? resolution_Ns : 0.0;
  return closed_Ns >= 1.2 * open_Ns && closed_Ns - open_Ns > resolution;
}

std::vector<SummaryLine> SummaryLines(const EvalResult& r) {
  std::vector<SummaryLine> lines;
  const auto add = [&](const std::string& key, const std::string& metric, double measured,
                       const std::string& unit) {
    SummaryLine l;
    l.key = key;
    l.metric = metric;
    l.measured = measured;
    l.unit = unit;
    lines.push_back(l);
  };
  add("forward_max_mps", "maximum speed forward", RampMax(r, Direction::kForward), "m/s");
  add("backward_max_mps", "maximum speed backward", RampMax(r, Direction::kBackward), "m/s");
  add("sideways_max_mps", "maximum speed sideways (left)", RampMax(r, Direction::kSideways), "m/s");
  add("turn_max_dps", "maximum turn rate on the spot", RampMax(r, Direction::kTurning), "deg/s");
  add("com_error_y_mm.max_forward", "CoM y-error at full forward speed", r.com.max_forward_mm,
      "mm");
  add("com_error_y_mm.v10", "CoM y-error at 10 cm/s forward", r.com.v10_mm, "mm");
  add("com_error_y_mm.in_place", "CoM y-error on the spot (Fig. 9)", r.com.in_place_mm, "mm");
  for (int a = 0; a < kNumPushAxes; ++a) {
    const PushAxis axis = static_cast<PushAxis>(a);
    const double closed = PushMax(r, axis, true, false), open = PushMax(r, axis, false, false);
    const double res =
        std::max(PushResolution(r, axis, true, false), PushResolution(r, axis, false, false));
    SummaryLine l;
    l.key = std::string("push_max_Ns.") + PushAxisName(axis);
    l.metric = std::string("largest push held on the spot, ") + PushAxisName(axis);
    l.measured = closed;
    l.unit = "N s";
    l.is_push = true;
    l.open_loop = open;
    l.clearly_larger = ClearlyLarger(closed, open, res);
    lines.push_back(l);
  }
  return lines;
}

std::vector<PaperFigure> PaperFigures() {
  return {{"forward_max_mps", "maximum speed forward", kPaperForward, "m/s"},
          {"backward_max_mps", "maximum speed backward", kPaperBackward, "m/s"},
          {"sideways_max_mps", "maximum speed sideways", kPaperSideways, "m/s"},
          {"turn_max_dps", "maximum turn rate on the spot", kPaperTurn, "deg/s"},
          {"com_error_y_mm.max_forward", "CoM y-error at full speed", kPaperComFull, "mm"},
          {"com_error_y_mm.v10", "CoM y-error at 10 cm/s forward", kPaperComV10, "mm"},
          {"com_error_y_mm.in_place", "CoM y-error on the spot (Fig. 9)", kPaperComInPlace, "mm"}};
}

std::string FormatMetricsJson(const EvalResult& r, const ReportContext& ctx) {
  Json j = Json::Object();
  // the keys of the issue
  j.Set("forward_max_mps", Json::Number(RampMax(r, Direction::kForward)));
  j.Set("backward_max_mps", Json::Number(RampMax(r, Direction::kBackward)));
  j.Set("sideways_max_mps", Json::Number(RampMax(r, Direction::kSideways)));
  j.Set("turn_max_dps", Json::Number(RampMax(r, Direction::kTurning)));
  j.Set("com_error_y_mm", Json::Object()
                              .Set("in_place", Json::Number(r.com.in_place_mm))
                              .Set("v10", Json::Number(r.com.v10_mm))
                              .Set("max_forward", Json::Number(r.com.max_forward_mm)));
  j.Set("push_max_Ns", PushAxesJson(r, true, false));
  j.Set("push_max_Ns_open_loop", PushAxesJson(r, false, false));
  j.Set("push_max_Ns_half_speed", PushAxesJson(r, true, true));
  j.Set("push_max_Ns_half_speed_open_loop", PushAxesJson(r, false, true));
  j.Set("odometry_error_pct", Json::Number(OdometryPct(r)));
  j.Set("odometry_error_deg", Json::Number(OdometryDeg(r)));
  j.Set("engine_cycle_us_median", Json::Number(r.engine_cycle_us_median));
  j.Set("realtime_factor", Json::Number(r.realtime_factor));
  j.Set("falls_total", Json::Int(r.falls_total));

  // details
  j.Set("mode", Json::String(r.options.quick ? "quick" : "full"));
  j.Set("seeds", Json::Int(r.options.seeds));
  j.Set("workers", Json::Int(r.options.workers));
  j.Set("runs_total", Json::Int(r.runs_total));
  j.Set("rounds", Json::Int(r.rounds));
  j.Set("protocol_wall_time_s", Json::Number(r.wall_time_s));
  j.Set("total_wall_time_s", Json::Number(ctx.total_wall_s));
  Json falls = Json::Object(), runs = Json::Object();
  for (const auto& [group, n] : r.falls_by_group) falls.Set(group, Json::Int(n));
  for (const auto& [group, n] : r.runs_by_group) runs.Set(group, Json::Int(n));
  j.Set("falls_by_group", falls);
  j.Set("runs_by_group", runs);
  j.Set("com_error_y_mm_max_forward_request_mps", Json::Number(r.com.max_forward_request));
  j.Set("seed_statistics", SeedStatisticsJson(r));

  Json ramps = Json::Object();
  for (const RampResult& ramp : r.ramps) {
    const Direction d = ramp.direction;
    const double k = DisplayScale(d);
    Json points = Json::Array();
    for (const RampPoint& p : ramp.ramp.points()) {
      points.Push(Json::Object()
                      .Set("request", Json::Number(p.request * k))
                      .Set("engine_request", Json::Number(std::min(p.request, ramp.limit_used) * k))
                      .Set("measured_mean", Json::Number(p.measured_mean * k))
                      .Set("measured_min", Json::Number(p.measured_min * k))
                      .Set("measured_max", Json::Number(p.measured_max * k))
                      .Set("seeds", Json::Int(p.seeds))
                      .Set("falls", Json::Int(p.falls))
                      .Set("holds", Json::Bool(p.holds()))
                      .Set("com_error_y_mm", Json::Number(p.com_error_y_mm)));
    }
    const int i_hold = ramp.ramp.HighestHoldingRequestIndex();
    ramps.Set(DirectionName(d),
              Json::Object()
                  .Set("unit", Json::String(DisplayUnit(d)))
                  .Set("step", Json::Number(ramp.ramp.step() * k))
                  .Set("cap", Json::Number(ramp.ramp.cap() * k))
                  .Set("limit_key", Json::String(LimitKey(d)))
                  .Set("limit_configured", Json::Number(ramp.limit_configured * k))
                  .Set("limit_used", Json::Number(ramp.limit_used * k))
                  .Set("max_measured", Json::Number(ramp.ramp.MaxMeasured() * k))
                  .Set("highest_holding_request",
                       Json::Number(i_hold >= 0 ? ramp.ramp.points()[i_hold].request * k : kNaN))
                  .Set("stopped_at_cap", Json::Bool(ramp.ramp.StoppedAtCap()))
                  .Set("points", points));
  }
  j.Set("ramps", ramps);

  Json pushes = Json::Array();
  for (const PushResult& p : r.pushes) {
    Json trials = Json::Array();
    for (const ImpulseTrial& t : p.search.trials()) {
      trials.Push(Json::Object()
                      .Set("impulse_Ns", Json::Number(t.impulse_Ns))
                      .Set("seeds", Json::Int(t.seeds))
                      .Set("falls", Json::Int(t.falls))
                      .Set("holds", Json::Bool(t.holds())));
    }
    pushes.Push(Json::Object()
                    .Set("condition", Json::String(p.half_speed ? "half_speed" : "on_the_spot"))
                    .Set("axis", Json::String(PushAxisName(p.axis)))
                    .Set("closed_loop", Json::Bool(p.closed_loop))
                    .Set("walk_speed_mps", Json::Number(p.walk_speed))
                    .Set("largest_holding_Ns", Json::Number(p.search.LargestHolding()))
                    .Set("smallest_failing_Ns", Json::Number(p.search.SmallestFailing()))
                    .Set("resolution_Ns", Json::Number(p.search.Resolution()))
                    .Set("cap_held", Json::Bool(p.search.CapHeld()))
                    .Set("heading_at_push_max_deg", Json::Number(p.heading_at_push_max_deg))
                    .Set("trials", trials));
  }
  j.Set("pushes", pushes);

  Json courses = Json::Object();
  for (const CourseResult& c : r.courses) {
    Json seeds = Json::Array();
    for (const OdometryError& e : c.errors) {
      seeds.Push(Json::Object()
                     .Set("position_m", Json::Number(e.position_m))
                     .Set("position_pct", Json::Number(e.position_pct))
                     .Set("heading_deg", Json::Number(e.heading_deg))
                     .Set("path_length_m", Json::Number(e.path_length_m)));
    }
    courses.Set(c.name, Json::Object()
                            .Set("nominal_length_m", Json::Number(c.nominal_length_m))
                            .Set("runs", Json::Int(c.runs))
                            .Set("falls", Json::Int(c.falls))
                            .Set("position_pct", Json::Number(c.position_pct_mean))
                            .Set("heading_deg", Json::Number(c.heading_deg_mean))
                            .Set("path_length_m", Json::Number(c.path_length_mean_m))
                            .Set("seeds", seeds));
  }
  j.Set("odometry", courses);

  // simulated against simulated: the closed loop's pushes against the open loop's
  Json closed_vs_open = Json::Array();
  for (const SummaryLine& l : SummaryLines(r)) {
    if (!l.is_push) continue;
    closed_vs_open.Push(Json::Object()
                            .Set("key", Json::String(l.key))
                            .Set("closed_loop", Json::Number(l.measured))
                            .Set("open_loop", Json::Number(l.open_loop))
                            .Set("unit", Json::String(l.unit))
                            .Set("clearly_larger", Json::Bool(l.clearly_larger)));
  }
  j.Set("closed_vs_open", closed_vs_open);
  // the paper's real-robot figures, apart: not of the same kind as the simulated ones
  Json paper = Json::Array();
  for (const PaperFigure& f : PaperFigures()) {
    paper.Push(Json::Object()
                   .Set("key", Json::String(f.key))
                   .Set("metric", Json::String(f.metric))
                   .Set("value", Json::Number(f.value))
                   .Set("unit", Json::String(f.unit)));
  }
  j.Set("paper_real_robot", paper);
  j.Set("plots", Json::Object()
                     .Set("fig10_impulse_Ns", Json::Number(r.plots.fig10_impulse_Ns))
                     .Set("fig10_push_t_s", Json::Number(r.plots.fig10_push_t)));
  Json videos = Json::Array();
  for (const std::string& v : ctx.videos) videos.Push(Json::String(v));
  j.Set("video_files", videos);
  SetRunContext(&j, ctx);
  return j.Dump();
}

std::string FormatReport(const EvalResult& r, const ReportContext& ctx) {
  std::ostringstream md;
  const ProtocolOptions& o = r.options;
  md << "# lipmwalk evaluation (paper section 4, simulated)\n\n";
  if (!r.options.variation.IsNominal()) {
    md << "Robot: **" << r.options.variation.name << "** (a simulated robot that differs from "
       << "the engine's model; its `robot_variation` is in scenarios/*.yaml).\n\n";
  }
  md << "Mode: **" << (o.quick ? "quick (reduced set: not the paper's protocol)" : "full") << "**, "
     << o.seeds << (o.seeds == 1 ? " seed" : " seeds")
     << " per point, sensor noise on. A point *holds* when no seed falls.\n\n";

  // summary table: simulated figures only
  md << "## Summary (simulated)\n\n";
  md << "Every figure here is **simulated** (MuJoCo, a model of the Nao V6). The paper's figures, "
        "measured on a real Nao with the authors' walk, are listed apart below: they are not "
        "figures of the same kind, and none of these is checked against them.\n\n";
  md << "| Metric | lipmwalk, simulated |\n";
  md << "|---|---|\n";
  const std::vector<SummaryLine> lines = SummaryLines(r);
  for (const SummaryLine& l : lines) {
    const int digits = l.unit == "deg/s" ? 1 : (l.unit == "mm" ? 2 : 3);
    md << "| " << l.metric << " | " << Num(l.measured, digits) << " " << l.unit;
    if (l.is_push) {
      md << " closed loop, " << Num(l.open_loop, digits) << " " << l.unit << " open loop ("
         << (l.clearly_larger ? "clearly larger" : "**not** clearly larger")
         << ": >= 1.2x and by more than the search resolution)";
    }
    md << " |\n";
  }
  md << "| odometry end-pose error (mean of 2 courses) | " << Num(OdometryPct(r), 2) << " % of "
     << "distance, " << Num(OdometryDeg(r), 2) << " deg |\n";
  md << "| engine cycle (WalkingEngine::update), median over runs | "
     << Num(r.engine_cycle_us_median, 2) << " µs |\n";
  md << "| simulation real-time factor, median over runs | " << Num(r.realtime_factor, 1)
     << " x |\n";
  md << "| runs that fell (all groups; expected at the limits) | " << r.falls_total << " of "
     << r.runs_total << " |\n\n";

  md << SeedStatisticsSection(r);

  md << "## The paper's figures (a real Nao, not comparable)\n\n";
  md << "Graf & Röfer 2010, section 4, measured on a real Nao with their walk. Listed for "
        "reference; the simulated figures above are not of the same kind (a model, without a "
        "real robot's wear, calibration and floor).\n\n";
  md << "| Metric | paper, real robot |\n";
  md << "|---|---|\n";
  for (const PaperFigure& f : PaperFigures()) {
    md << "| " << f.metric << " | " << Num(f.value, 2) << " " << f.unit << " |\n";
  }
  md << "\n";

  // figures
  md << "## Figures\n\n";
  for (const std::string& p : ctx.plots) md << "![" << p << "](" << p << ")\n\n";
  if (!ctx.videos.empty()) {
    md << "Videos (640x480, 30 fps, seed 1):\n\n";
    for (const VideoSpec& v : r.videos) {
      const std::string file = "video_" + v.name + ".mp4";
      bool written = false;
      for (const std::string& f : ctx.videos) written = written || f == file;
      if (written) {
        md << "- [" << file << "](" << file << "): " << v.what << ", t = " << Num(v.from_s, 1)
           << " to " << Num(v.to_s, 1) << " s (scenario: scenarios/" << v.name << ".yaml)\n";
      }
    }
    md << "\n";
  }

  // ramps
  md << "## Maximum speed per direction\n\n";
  md << "Per point: stand " << Num(kStandS, 0) << " s, then the speed request for "
     << Num(kAccelS + kMeasureS, 0) << " s; measured: the true mean velocity over the last "
     << Num(kMeasureS, 0) << " s in the torso's heading frame, mean over the seeds that did not "
     << "fall. The ramp raises the request by one step per point and stops after "
     << o.ramp_failures_to_stop << " consecutive points that do not hold or at the cap. The "
     << "engine clips requests to its planner limit; for the ramp the limit of the measured "
     << "direction is raised to twice its configured value (at most the parameter's range), "
     << "other limits (step sizes, accelerations) stay as configured. The reported maximum is "
     << "the highest measured mean among the points that hold.\n\n";
  for (const RampResult& ramp : r.ramps) {
    const Direction d = ramp.direction;
    const double k = DisplayScale(d);
    const std::string u = DisplayUnit(d);
    const int digits = IsTurn(d) ? 1 : 3;
    md << "### " << DirectionName(d) << "\n\n";
    md << "Step " << Num(ramp.ramp.step() * k, digits) << " " << u << ", cap "
       << Num(ramp.ramp.cap() * k, digits) << " " << u << "; `" << LimitKey(d) << "` configured "
       << Num(ramp.limit_configured * k, digits) << " " << u << ", ramp ran with "
       << Num(ramp.limit_used * k, digits) << " " << u << " and `" << StepLimitKey(d)
       << "` at twice its value. Maximum that holds: **" << Num(ramp.ramp.MaxMeasured() * k, digits)
       << " " << u << "**"
       << (ramp.ramp.StoppedAtCap() ? " (the ramp reached its cap without a fall)" : "") << ".\n\n";
    md << "| request [" << u << "] | after the engine's clip | measured mean | min .. max | "
       << "falls / seeds | CoM y-error [mm] | holds |\n|---|---|---|---|---|---|---|\n";
    for (const RampPoint& p : ramp.ramp.points()) {
      md << "| " << Num(p.request * k, digits) << " | "
         << Num(std::min(p.request, ramp.limit_used) * k, digits) << " | "
         << Num(p.measured_mean * k, digits) << " | " << Num(p.measured_min * k, digits) << " .. "
         << Num(p.measured_max * k, digits) << " | " << p.falls << " / " << p.seeds << " | "
         << Num(p.com_error_y_mm, 2) << " | " << (p.holds() ? "yes" : "no") << " |\n";
    }
    md << "\n";
  }

  // CoM
  md << "## CoM y-error\n\n";
  md << "Mean |expected − measured| of the CoM's y in the walking frame (MotionOutput::debug, the "
        "paper's metric) over the measured window, mean over seeds.\n\n";
  md << "| Condition | lipmwalk, simulated [mm] | paper, real robot [mm] | falls |\n"
        "|---|---|---|---|\n";
  md << "| on the spot | " << Num(r.com.in_place_mm, 2) << " | " << Num(kPaperComInPlace, 2)
     << " (Fig. 9) | " << r.com.in_place_falls << " / " << o.seeds << " |\n";
  md << "| " << Num(o.com_speed * 100.0, 0) << " cm/s forward | " << Num(r.com.v10_mm, 2) << " | "
     << Num(kPaperComV10, 2) << " | " << r.com.v10_falls << " / " << o.seeds << " |\n";
  const SpeedRamp& forward = r.ramps.at(static_cast<int>(Direction::kForward)).ramp;
  const int i_fwd = forward.HighestHoldingRequestIndex();
  md << "| maximum forward (the highest holding request of the ramp, "
     << Num(r.com.max_forward_request, 2) << " m/s, measured "
     << Num(i_fwd >= 0 ? forward.points()[i_fwd].measured_mean : kNaN, 3) << " m/s) | "
     << Num(r.com.max_forward_mm, 2) << " | " << Num(kPaperComFull, 2) << " | 0 / " << o.seeds
     << " |\n\n";
  md << "\"On the spot\" is a speed request of zero: the engine steps in place.\n\n";

  // pushes
  md << "## Push recovery\n\n";
  md << "An impulse over " << Num(kPushDurationS, 1) << " s at the torso CoM, at the same gait "
     << "phase in every run: the first cycle from " << Num(kPushAfterS, 0)
     << " s after the walk request on in which the engine reports the " << kPushAtSupport
     << " support leg at phase " << Num(kPushAtPhase, 2)
     << " (a lateral push then comes while the other foot swings); the run lasts "
     << Num(kAfterPushS, 0) << " s after the push. Directions in the world frame at t = 0 "
     << "(lateral +y, forward +x, backward −x); the robot walks straight with heading about 0 "
     << "(the largest true heading at the push time is given per row). Search on [0, "
     << Num(o.push_cap_Ns, 1) << "] N s: the bracket doubles from " << Num(o.push_first_Ns, 2)
     << " N s until a trial does not hold, then " << o.push_bisection_steps
     << " bisection steps; reported: the largest impulse that held (no seed fell).\n\n";
  md << "| Walk | Axis | closed loop [N s] | open loop [N s] | closed clearly larger | heading at "
        "push (max) [deg] |\n|---|---|---|---|---|---|\n";
  for (bool half : {false, true}) {
    for (int a = 0; a < kNumPushAxes; ++a) {
      const PushAxis axis = static_cast<PushAxis>(a);
      const PushResult* c = FindPush(r, axis, true, half);
      const PushResult* op = FindPush(r, axis, false, half);
      const std::string walk =
          half ? "half max speed (" + (c != nullptr ? Num(c->walk_speed, 3) : std::string("n/a")) +
                     " m/s)"
               : std::string("on the spot");
      const double res =
          std::max(PushResolution(r, axis, true, half), PushResolution(r, axis, false, half));
      md << "| " << walk << " | " << PushAxisName(axis) << " | " << PushValueText(c) << " | "
         << PushValueText(op) << " | "
         << (c == nullptr
                 ? "n/a"
                 : (ClearlyLarger(PushMax(r, axis, true, half), PushMax(r, axis, false, half), res)
                        ? "yes"
                        : "no"))
         << " | "
         << (c == nullptr ? std::string("n/a")
                          : Num(std::max(c->heading_at_push_max_deg,
                                         op != nullptr ? op->heading_at_push_max_deg : 0.0),
                                1))
         << " |\n";
    }
  }
  if (FindPush(r, PushAxis::kLateral, true, true) == nullptr) {
    md << "\nThe half-speed pushes were not run: no forward ramp point held.\n";
  }
  md << "\nTrials (impulse [N s], held or fell):\n\n";
  for (const PushResult& p : r.pushes) {
    md << "- " << (p.half_speed ? "half speed" : "on the spot") << ", " << PushAxisName(p.axis)
       << ", " << (p.closed_loop ? "closed" : "open") << " loop: " << TrialsText(p.search) << "\n";
  }
  md << "\n";

  // odometry
  md << "## Odometry\n\n";
  md << "Courses of " << Num(o.course_length_m, 1) << " m, noise on: *straight* ("
     << Num(o.course_speed, 2) << " m/s forward until the length is done, then stand) and *L* "
     << "(target requests in sequence: " << Num(0.6 * o.course_length_m, 1)
     << " m forward, a 90° turn on the spot, " << Num(0.4 * o.course_length_m, 1)
     << " m forward). Error: |odometry end position − true end position| in % of the true path "
        "length (sampled once per gait cycle), and the end heading error.\n\n";
  md << "| Course | position error [%] | heading error [deg] | true path [m] | falls |\n"
        "|---|---|---|---|---|\n";
  for (const CourseResult& c : r.courses) {
    md << "| " << c.name << " | " << Num(c.position_pct_mean, 2) << " | "
       << Num(c.heading_deg_mean, 2) << " | " << Num(c.path_length_mean_m, 2) << " | " << c.falls
       << " / " << c.runs << " |\n";
  }
  md << "| mean | " << Num(OdometryPct(r), 2) << " | " << Num(OdometryDeg(r), 2) << " | | |\n\n";

  // cost
  md << "## Cost and machine\n\n";
  md << "- `WalkingEngine::update`: median over runs of each run's median wall time per cycle: "
     << Num(r.engine_cycle_us_median, 2) << " µs.\n";
  md << "- Simulation real-time factor (simulated / wall time of a run's cycle loop), median over "
        "runs: "
     << Num(r.realtime_factor, 1) << "x, with " << o.workers
     << " runs in parallel (runs share the cores, so both figures include that load).\n";
  md << "- Machine: " << ctx.nproc << " logical CPUs, " << ctx.cpu_model << ".\n";
  md << "- Runs: " << r.runs_total << " in " << r.rounds << " rounds; protocol "
     << Num(r.wall_time_s, 1) << " s, total (with plots and videos) " << Num(ctx.total_wall_s, 1)
     << " s wall time.\n\n";
  md << "Falls by group (runs that fell / runs):\n\n";
  for (const auto& [group, n] : r.runs_by_group) {
    const auto it = r.falls_by_group.find(group);
    md << "- " << group << ": " << (it == r.falls_by_group.end() ? 0 : it->second) << " / " << n
       << "\n";
  }
  md << "\n## Reproduce\n\n";
  md << "- Command: `" << ctx.command << "`\n";
  md << "- Git commit: " << ctx.git_commit << "\n";
  md << "- Engine parameters of the walk runs: params.yaml (ramps and fast pushes override one "
        "planner limit, as above). Every video's scenario is in scenarios/ and runs alone with "
        "`lipmwalk-sim scenarios/NAME.yaml --out OUT`.\n";
  return md.str();
}

namespace {

// A population value for report.md: "fell" for +inf (a fall), "n/a" for NaN.
std::string PopNum(double v, int digits) {
  if (std::isinf(v) && v > 0) return "fell";
  return Num(v, digits);
}

// The same for metrics.json: null for a fall or NaN.
Json PopJson(double v) { return Json::Number(std::isfinite(v) ? v : kNaN); }

std::string Plural(int n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// The paper's real-robot figures (Graf & Röfer 2011, section 4), for their own section.
std::string PaperSection() {
  std::ostringstream md;
  md << "## Paper, real robot (not comparable)\n\n";
  md << "For reference only: the figures Graf & Röfer (2011, section 4) measured on a *real* Nao "
        "with their own walk and their own measurement. The figures above are *simulated* "
        "(MuJoCo, a model of the Nao V6 driven by lipmwalk); a simulated figure above or below "
        "a paper figure says nothing about a real robot.\n\n";
  md << "| Metric | paper, real robot |\n|---|---|\n";
  md << "| maximum speed forward | " << Num(kPaperForward, 2) << " m/s |\n";
  md << "| maximum speed backward | " << Num(kPaperBackward, 2) << " m/s |\n";
  md << "| maximum speed sideways | " << Num(kPaperSideways, 2) << " m/s |\n";
  md << "| maximum turn rate on the spot | " << Num(kPaperTurn, 0) << " deg/s |\n";
  md << "| CoM y-error at full forward speed | " << Num(kPaperComFull, 2) << " mm |\n";
  md << "| CoM y-error at 10 cm/s forward | " << Num(kPaperComV10, 2) << " mm |\n";
  md << "| CoM y-error on the spot (Fig. 9) | " << Num(kPaperComInPlace, 2) << " mm |\n\n";
  return md.str();
}

std::string ProtocolSettingsText(const ProtocolOptions& o) {
  std::ostringstream md;
  md << o.seeds << (o.seeds == 1 ? " noise seed" : " noise seeds")
     << " per point (a point holds when no seed falls); ramp steps " << Num(o.ramp_step[0], 2)
     << " m/s (forward, backward, sideways) and " << Num(o.ramp_step[3] * kRadToDeg, 0)
     << " deg/s (turning); push search from " << Num(o.push_first_Ns, 2) << " N s, doubling, "
     << "then " << o.push_bisection_steps << " bisection steps; odometry courses "
     << Num(o.course_length_m, 1) << " m";
  if (o.selection.fixed_forward) {
    md << "; the fixed forward request " << Num(o.fixed_forward_request, 2)
       << " m/s, closed and open loop";
  }
  return md.str();
}

}  // namespace

std::string FormatGameHalf(const std::vector<GameHalfResult>& game_half) {
  std::ostringstream md;
  md << "## Game half: motor temperatures (simulated)\n\n";
  if (game_half.empty()) {
    md << "Not run.\n\n";
    return md.str();
  }
  md << "`scenarios/game_half.yaml`: 10 minutes of mixed walking, the simulated motor heat "
        "model (doc/simulator.md). The Nao's documented limits: from "
     << Num(kMotorLimitReduceC, 0) << " °C the robot starts to reduce the joint's stiffness, "
     << "further at " << Num(kMotorLimitFurtherC, 0) << " °C and " << Num(kMotorLimitStrongC, 0)
     << " °C.\n\n";
  md << "| robot | knee at the end, L / R [°C] | against " << Num(kMotorLimitReduceC, 0)
     << " °C | hottest joint (max °C) | fell |\n|---|---|---|---|---|\n";
  for (const GameHalfResult& g : game_half) {
    if (!g.run) {
      md << "| " << g.robot << " | not run: " << g.note << " | | | |\n";
      continue;
    }
    const double knee = g.knee_max_final_c();
    std::string verdict = "n/a";
    if (g.fell) {
      verdict = "— (fell: not a whole half)";
    } else if (std::isfinite(knee)) {
      verdict = knee >= kMotorLimitStrongC    ? "above " + Num(kMotorLimitStrongC, 0) + " °C"
                : knee >= kMotorLimitFurtherC ? "above " + Num(kMotorLimitFurtherC, 0) + " °C"
                : knee >= kMotorLimitReduceC  ? "**above: stiffness reduced**"
                                              : Num(kMotorLimitReduceC - knee, 1) + " K below";
    }
    md << "| " << g.robot << " | " << Num(g.knee_final_c[0], 1) << " / "
       << Num(g.knee_final_c[1], 1) << " | " << verdict << " | " << g.hottest_joint << " ("
       << Num(g.max_joint_temperature_c, 1) << ") | "
       << (g.fell ? "yes, at " + Num(g.fall_time_s, 1) + " s" : std::string("no")) << " |\n";
  }
  md << "\n";
  return md.str();
}

std::string FormatPopulationMetricsJson(const PopulationResult& pop, const ReportContext& ctx) {
  const std::vector<PopulationMetric>& metrics = PopulationMetrics();
  std::vector<std::vector<RobotValue>> values;  // [robot][metric]
  for (const EvalResult& r : pop.results) values.push_back(ExtractMetrics(r));
  Json j = Json::Object();
  j.Set("mode", Json::String("population"));
  j.Set("simulated", Json::Bool(true));
  j.Set("seeds", Json::Int(pop.options.seeds));
  Json robots = Json::Array();
  for (const PopulationRobot& r : pop.robots) {
    robots.Push(
        Json::Object()
            .Set("name", Json::String(r.name))
            .Set("kind", Json::String(r.kind))
            .Set("draw_seed", Json::Int(static_cast<long long>(r.draw_seed)))
            .Set("variation_yaml", Json::String(sim::FormatRobotVariationYaml(r.variation))));
  }
  j.Set("robots", robots);
  Json m = Json::Object();
  for (std::size_t k = 0; k < metrics.size(); ++k) {
    const PopulationMetric& pm = metrics[k];
    std::vector<RobotValue> column;
    for (const auto& v : values) column.push_back(v[k]);
    const Aggregate a = AggregateValues(column, pm.higher_is_better);
    Json per = Json::Object();
    Json fell = Json::Array();
    for (std::size_t i = 0; i < pop.robots.size(); ++i) {
      if (!column[i].measured) continue;
      per.Set(pop.robots[i].name, PopJson(column[i].value));
      if (column[i].fell) fell.Push(Json::String(pop.robots[i].name));
    }
    Json e = Json::Object();
    e.Set("label", Json::String(pm.label))
        .Set("unit", Json::String(pm.unit))
        .Set("better", Json::String(pm.higher_is_better ? "higher" : "lower"))
        .Set("median", PopJson(a.median))
        .Set("median_ci95",
             Json::Array().Push(PopJson(a.median_ci95_lo)).Push(PopJson(a.median_ci95_hi)))
        .Set(pm.higher_is_better ? "p10" : "p90", PopJson(a.bad_percentile))
        .Set(pm.higher_is_better ? "min" : "max", PopJson(a.worst))
        .Set("falls", Json::Int(a.falls))
        .Set("robots", Json::Int(a.robots))
        .Set("per_robot", per)
        .Set("fell", fell);
    m.Set(pm.key, e);
  }
  j.Set("metrics", m);
  Json per_robot = Json::Object();
  int runs = 0, falls = 0;
  for (std::size_t i = 0; i < pop.robots.size(); ++i) {
    const EvalResult& r = pop.results[i];
    runs += r.runs_total;
    falls += r.falls_total;
    Json e = Json::Object();
    for (std::size_t k = 0; k < metrics.size(); ++k) {
      if (values[i][k].measured) e.Set(metrics[k].key, PopJson(values[i][k].value));
    }
    Json fb = Json::Object();
    for (const auto& [group, n] : r.falls_by_group) fb.Set(group, Json::Int(n));
    e.Set("runs_total", Json::Int(r.runs_total))
        .Set("falls_total", Json::Int(r.falls_total))
        .Set("falls_by_group", fb)
        .Set("details", Json::String("robots/" + RobotSlug(pop.robots[i].name) + "/metrics.json"));
    per_robot.Set(pop.robots[i].name, e);
  }
  j.Set("per_robot", per_robot);
  Json gh = Json::Array();
  for (const GameHalfResult& g : pop.game_half) {
    gh.Push(Json::Object()
                .Set("robot", Json::String(g.robot))
                .Set("run", Json::Bool(g.run))
                .Set("note", Json::String(g.note))
                .Set("fell", Json::Bool(g.fell))
                .Set("duration_s", Json::Number(g.duration_s))
                .Set("hottest_joint", Json::String(g.hottest_joint))
                .Set("max_joint_temperature_c", Json::Number(g.max_joint_temperature_c))
                .Set("knee_final_c", Json::Object()
                                         .Set("LKneePitch", Json::Number(g.knee_final_c[0]))
                                         .Set("RKneePitch", Json::Number(g.knee_final_c[1]))));
  }
  j.Set("game_half", gh);
  j.Set("motor_limits_c", Json::Object()
                              .Set("stiffness_reduced", Json::Number(kMotorLimitReduceC))
                              .Set("further", Json::Number(kMotorLimitFurtherC))
                              .Set("strong", Json::Number(kMotorLimitStrongC)));
  const ProtocolOptions& o = pop.options;
  j.Set("protocol",
        Json::Object()
            .Set("ramp_step", Json::Object()
                                  .Set("forward_mps", Json::Number(o.ramp_step[0]))
                                  .Set("backward_mps", Json::Number(o.ramp_step[1]))
                                  .Set("sideways_mps", Json::Number(o.ramp_step[2]))
                                  .Set("turning_dps", Json::Number(o.ramp_step[3] * kRadToDeg)))
            .Set("push_bisection_steps", Json::Int(o.push_bisection_steps))
            .Set("push_first_Ns", Json::Number(o.push_first_Ns))
            .Set("push_cap_Ns", Json::Number(o.push_cap_Ns))
            .Set("course_length_m", Json::Number(o.course_length_m))
            .Set("fixed_forward_request_mps", Json::Number(o.fixed_forward_request)));
  j.Set("runs_total", Json::Int(runs));
  j.Set("falls_total", Json::Int(falls));
  j.Set("workers", Json::Int(o.workers));
  j.Set("protocol_wall_time_s", Json::Number(pop.wall_time_s));
  j.Set("total_wall_time_s", Json::Number(ctx.total_wall_s));
  SetRunContext(&j, ctx);
  return j.Dump();
}

std::string FormatPopulationReport(const PopulationResult& pop, const ReportContext& ctx) {
  const std::vector<PopulationMetric>& metrics = PopulationMetrics();
  std::vector<std::vector<RobotValue>> values;
  for (const EvalResult& r : pop.results) values.push_back(ExtractMetrics(r));
  int randoms = 0, runs = 0, falls = 0;
  for (const PopulationRobot& r : pop.robots) randoms += r.kind == "random" ? 1 : 0;
  for (const EvalResult& r : pop.results) {
    runs += r.runs_total;
    falls += r.falls_total;
  }
  std::ostringstream md;
  md << "# lipmwalk evaluation over a population of simulated robots\n\n";
  md << "Everything in this report is **simulated** (MuJoCo 2.2.2, a model of the Nao V6 driven "
        "by lipmwalk; sensor noise on). The population: "
     << Plural(static_cast<int>(pop.robots.size()), "robot", "robots")
     << " — the nominal robot, the shipped profiles (config/robot_variations/) and " << randoms
     << " random robots (DrawRandomVariation, seeds 1.." << randoms
     << ", spread 1.0; distributions in doc/robot_variation.md). Each robot walks the protocol "
        "of paper section 4 (details: robots/NAME/metrics.json), reduced for the population: "
     << ProtocolSettingsText(pop.options)
     << ". The single-robot protocol (`lipmwalk-eval` without --robots) uses 3 seeds, ramp "
        "steps of 0.02 m/s and 10 deg/s and 5 bisection steps.\n\n";
  md << "How to read the table: **median** over the robots; then the **bad end** of the "
        "population — for a metric where higher is better (speeds, pushes held) the 10th "
        "percentile (**p10**) and the minimum (**min**); for a metric where lower is better "
        "(errors, cost) the 90th percentile (**p90**) and the maximum (**max**). Percentiles "
        "interpolate linearly between robots (numpy's default). **median, 95 % confidence**: "
        "the percentile-bootstrap interval of the median (2000 resamples of the robots, "
        "src/eval/bootstrap.h): where the median of another population drawn alike could lie; "
        "two evaluations whose medians differ by less than this differ by noise. **falls**: "
        "robots whose "
        "measurement failed entirely (no ramp point or push held; a CoM, fixed-request or "
        "course run fell); such a robot enters with the worst possible value (0, or \"fell\" "
        "for an error), it is not dropped.\n\n";
  md << "## Population (simulated)\n\n";
  md << "| Metric | unit | bad end | median | median, 95 % confidence | p10 / p90 | min / max "
        "(worst) | falls |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < metrics.size(); ++k) {
    const PopulationMetric& pm = metrics[k];
    std::vector<RobotValue> column;
    for (const auto& v : values) column.push_back(v[k]);
    const Aggregate a = AggregateValues(column, pm.higher_is_better);
    if (a.robots == 0) continue;
    md << "| " << pm.label << " | " << pm.unit << " | "
       << (pm.higher_is_better ? "low (higher is better)" : "high (lower is better)") << " | "
       << PopNum(a.median, pm.digits) << " | " << PopNum(a.median_ci95_lo, pm.digits) << " .. "
       << PopNum(a.median_ci95_hi, pm.digits) << " | " << (pm.higher_is_better ? "p10 " : "p90 ")
       << PopNum(a.bad_percentile, pm.digits) << " | " << (pm.higher_is_better ? "min " : "max ")
       << PopNum(a.worst, pm.digits) << " | " << a.falls << " / " << a.robots << " |\n";
  }
  md << "\nRuns: " << runs << ", of which " << falls
     << " fell (falls at the top of a ramp or a push search are how those searches end). "
        "Wall time: protocol "
     << Num(pop.wall_time_s, 0) << " s, total " << Num(ctx.total_wall_s, 0) << " s, "
     << pop.options.workers << " runs in parallel on " << ctx.nproc << " logical CPUs ("
     << ctx.cpu_model << ").\n\n";
  for (const std::string& p : ctx.plots) md << "![" << p << "](" << p << ")\n\n";

  md << "## Per robot (simulated)\n\n";
  md << "| Metric |";
  for (const PopulationRobot& r : pop.robots) md << " " << r.name << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < pop.robots.size(); ++i) md << "---|";
  md << "\n";
  for (std::size_t k = 0; k < metrics.size(); ++k) {
    bool any = false;
    for (const auto& v : values) any = any || v[k].measured;
    if (!any) continue;
    md << "| " << metrics[k].label << " [" << metrics[k].unit << "] |";
    for (const auto& v : values) {
      md << " "
         << (!v[k].measured ? std::string("—")
             : v[k].fell    ? (metrics[k].higher_is_better ? "**0 (fell)**" : "**fell**")
                            : Num(v[k].value, metrics[k].digits))
         << " |";
    }
    md << "\n";
  }
  md << "| runs that fell / runs |";
  for (const EvalResult& r : pop.results)
    md << " " << r.falls_total << " / " << r.runs_total << " |";
  md << "\n\nThe robots' variations (as `robot_variation` YAML):\n\n";
  for (const PopulationRobot& r : pop.robots) {
    md << "- **" << r.name << "**";
    if (r.variation.IsNominal()) {
      md << ": the nominal robot\n";
      continue;
    }
    std::string yaml = sim::FormatRobotVariationYaml(r.variation);
    std::string flat;
    std::istringstream in(yaml);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      flat += (flat.empty() ? "" : "; ") + line;
    }
    md << ": `" << flat << "`\n";
  }
  md << "\n" << FormatGameHalf(pop.game_half);
  md << PaperSection();
  md << "## Reproduce\n\n";
  md << "- Command: `" << ctx.command << "`\n";
  md << "- Git commit: " << ctx.git_commit << "\n";
  md << "- Per robot: robots/NAME/metrics.json (the single-robot keys and details), "
        "robots/NAME/scenarios/*.yaml (one run per class, with its `robot_variation`; "
        "`lipmwalk-sim FILE --out OUT`).\n";
  return md.str();
}

std::string FormatSensitivityJson(const std::vector<SensitivityRow>& rows,
                                  const ReportContext& ctx) {
  Json j = Json::Object();
  j.Set("mode", Json::String("sensitivity"));
  j.Set("simulated", Json::Bool(true));
  const ProtocolOptions* o = rows.empty() ? nullptr : &rows.front().result.options;
  j.Set("seeds", Json::Int(o != nullptr ? o->seeds : 0));
  j.Set("fixed_forward_request_mps", Json::Number(o != nullptr ? o->fixed_forward_request : kNaN));
  j.Set("push_bisection_steps", Json::Int(o != nullptr ? o->push_bisection_steps : 0));
  Json cases = Json::Array();
  int runs = 0;
  const std::vector<std::vector<SensitivityCell>> cells = SensitivityCells(rows);
  const auto stat = [](const SampleStatistic& s) {
    return Json::Object()
        .Set("median", Json::Number(s.median))
        .Set("ci95_lo", Json::Number(s.ci95_lo))
        .Set("ci95_hi", Json::Number(s.ci95_hi))
        .Set("coverage", Json::Number(s.coverage))
        .Set("n", Json::Int(s.n))
        .Set("falls", Json::Int(s.falls));
  };
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const SensitivityRow& row = rows[i];
    const EvalResult& r = row.result;
    Json statistics = Json::Object();
    for (int m = 0; m < kNumSensitivityMetrics; ++m) {
      const SensitivityCell& c = cells[i][static_cast<std::size_t>(m)];
      Json per_seed = Json::Array();
      for (double v : c.per_seed) per_seed.Push(Json::Number(v));
      Json entry = stat(c.value);
      entry.Set("per_seed", per_seed).Set("resolution", Json::Number(c.resolution));
      if (row.c.field != "nominal") {
        entry.Set("vs_nominal",
                  stat(c.vs_nominal).Set("verdict", Json::String(VerdictText(c.verdict))));
      }
      statistics.Set(SensitivityMetrics()[static_cast<std::size_t>(m)].key, entry);
    }
    runs += r.runs_total;
    Json loops = Json::Object();
    for (int loop = 0; loop < 2; ++loop) {
      const FixedRequestResult& f = r.fixed_forward[loop];
      const PushResult* p = FindPush(r, PushAxis::kLateral, loop == 0, false);
      loops.Set(loop == 0 ? "closed_loop" : "open_loop",
                Json::Object()
                    .Set("forward_speed_mps", Json::Number(f.speed_mean))
                    .Set("forward_com_error_y_mm", Json::Number(f.com_error_y_mm))
                    .Set("forward_seeds", Json::Int(f.seeds))
                    .Set("forward_falls", Json::Int(f.falls))
                    .Set("lateral_push_held_Ns",
                         Json::Number(p != nullptr ? p->search.LargestHolding() : kNaN))
                    .Set("lateral_push_resolution_Ns",
                         Json::Number(p != nullptr ? p->search.Resolution() : kNaN)));
    }
    cases.Push(
        Json::Object()
            .Set("field", Json::String(row.c.field))
            .Set("value", Json::String(row.c.value))
            .Set("variation_yaml", Json::String(sim::FormatRobotVariationYaml(row.c.variation)))
            .Set("results", loops)
            .Set("statistics", statistics)
            .Set("runs_total", Json::Int(r.runs_total))
            .Set("falls_total", Json::Int(r.falls_total)));
  }
  j.Set("cases", cases);
  j.Set("runs_total", Json::Int(runs));
  j.Set("total_wall_time_s", Json::Number(ctx.total_wall_s));
  j.Set("machine",
        Json::Object().Set("nproc", Json::Int(ctx.nproc)).Set("cpu", Json::String(ctx.cpu_model)));
  j.Set("git_commit", Json::String(ctx.git_commit));
  j.Set("command", Json::String(ctx.command));
  return j.Dump();
}

std::string FormatSensitivityReport(const std::vector<SensitivityRow>& rows,
                                    const ReportContext& ctx) {
  std::ostringstream md;
  int runs = 0;
  for (const SensitivityRow& row : rows) runs += row.result.runs_total;
  md << "# Sensitivity of the simulated robot to its imperfections\n\n";
  md << "Every cell: the median over the noise seeds and its 95 % confidence interval; the "
        "second table says which differences against the nominal robot are within noise.\n\n";
  md << FormatSensitivityTable(rows) << "\n";
  md << "## Keys of metrics.json\n\n"
        "`cases[]`: field, value, variation_yaml, runs_total, falls_total; `results.<closed_loop|"
        "open_loop>`: forward_speed_mps and forward_com_error_y_mm (means over the seeds that did "
        "not fall), forward_seeds, forward_falls, lateral_push_held_Ns (the search's largest "
        "impulse that no seed fell at), lateral_push_resolution_Ns. `statistics.<key>` for the "
        "keys forward_speed_mps, forward_com_error_y_mm, lateral_push_held_Ns, each "
        ".closed_loop and .open_loop: the table's cell over the seeds, median, ci95_lo, ci95_hi "
        "(the 95 % percentile-bootstrap interval of the median), coverage (the interval's exact "
        "probability of enclosing the true median; null where values tie), n (seeds), falls "
        "(of them a fall: +inf mm; a fallen seed's speed is 0 and counted in forward_falls), "
        "per_seed (seed 1 first), resolution (pushes); and, for every case but the nominal, "
        "vs_nominal: the paired difference case - nominal over the same seeds, median, ci95_lo, "
        "ci95_hi, coverage, n (pairs), falls (pairs where one side fell), verdict (\"within "
        "noise\", \"higher (beyond noise)\", \"lower (beyond noise)\", \"one seed\"). null: not "
        "measured or infinite (a fall).\n\n";
  md << "Runs: " << runs << "; wall time " << Num(ctx.total_wall_s, 0) << " s on " << ctx.nproc
     << " logical CPUs (" << ctx.cpu_model << ").\n\n";
  md << "## Reproduce\n\n- Command: `" << ctx.command << "`\n- Git commit: " << ctx.git_commit
     << "\n";
  return md.str();
}

void WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("lipmwalk-eval: cannot write " + path);
}

void WriteSeries(const EvalResult& r, const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path series_dir = fs::path(dir) / "series";
  fs::create_directories(series_dir);
  const auto write = [&](const std::string& name, const std::vector<SeriesSample>& s) {
    std::string text =
        "t,com_expected_y,com_measured_y,gt_x,gt_y,gt_yaw,odom_x,odom_y,odom_theta,support_leg\n";
    char buf[256];
    for (const SeriesSample& x : s) {
      std::snprintf(buf, sizeof(buf), "%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%d\n", x.t,
                    x.com_expected_y, x.com_measured_y, x.X_0T.x, x.X_0T.y, x.X_0T.theta,
                    x.odometry.x, x.odometry.y, x.odometry.theta, x.support_leg);
      text += buf;
    }
    WriteTextFile((series_dir / name).string(), text);
  };
  write("fig9_on_the_spot.csv", r.plots.fig9);
  write("fig10_push.csv", r.plots.fig10);
  write("course_straight.csv", r.plots.course_straight);
  write("course_L.csv", r.plots.course_l);
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) {
        std::string v = line.substr(colon + 1);
        while (!v.empty() && v.front() == ' ') v.erase(v.begin());
        return v;
      }
    }
  }
  return "unknown";
}

std::string GitCommit(const std::string& source_dir) {
  const auto run = [](const std::string& cmd) {
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), &pclose);
    std::string out;
    if (pipe == nullptr) return out;
    char buf[256];
    while (std::fgets(buf, sizeof(buf), pipe.get()) != nullptr) out += buf;
    while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
    return out;
  };
  const std::string q = "'" + source_dir + "'";
  const std::string head = run("git -C " + q + " rev-parse HEAD 2>/dev/null");
  if (head.size() != 40) return "unknown";
  const std::string dirty =
      run("git -C " + q + " status --porcelain --untracked-files=no 2>/dev/null");
  return head + (dirty.empty() ? "" : " (uncommitted changes)");
}

std::string FormatFixed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*f", digits,
                std::abs(v) < 0.5 * std::pow(10.0, -digits) ? 0.0 : v);
  return buf;
}

}  // namespace lipmwalk::eval
