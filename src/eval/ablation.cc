#include "eval/ablation.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "eval/report.h"

namespace lipmwalk::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Number(const YAML::Node& n) {
  if (!n || n.IsNull()) return kNaN;
  return n.as<double>();
}

int DigitsFor(const std::string& key) {
  if (key == "turn_max_dps" || key == "odometry_error_deg") return 1;
  if (key.find("com_error") != std::string::npos || key.rfind("odometry", 0) == 0) return 2;
  return 3;
}

}  // namespace

std::map<std::string, MetricOverSeeds> ReadSeedStatistics(const std::string& metrics_json) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(metrics_json);  // JSON is YAML
  } catch (const std::exception& e) {
    throw std::runtime_error(metrics_json + ": " + e.what());
  }
  const YAML::Node stats = root["seed_statistics"];
  const YAML::Node balance = root["balance"] ? root["balance"]["statistics"] : YAML::Node();
  if ((!stats || !stats.IsMap()) && balance && balance.IsSequence()) {
    // lipmwalk-eval --balance: the closed loop's statistic per metric, over its sample (robots, or
    // robots x seeds), as "balance.<key>"; `seeds` is the sample's size
    std::map<std::string, MetricOverSeeds> out;
    for (const YAML::Node& row : balance) {
      if (!row.IsMap() || !row["key"] || !row["closed"] || !row["closed"].IsMap()) continue;
      const YAML::Node c = row["closed"];
      MetricOverSeeds m;
      m.median = m.reported = Number(c["median"]);
      m.ci95_lo = Number(c["ci95_lo"]);
      m.ci95_hi = Number(c["ci95_hi"]);
      m.seeds = c["n"] ? c["n"].as<int>() : 0;
      m.resolution = kNaN;
      out["balance." + row["key"].as<std::string>()] = m;
    }
    return out;
  }
  if (!stats || !stats.IsMap()) {
    throw std::runtime_error(metrics_json +
                             ": no seed_statistics (an evaluation of this version, "
                             "lipmwalk-eval without --robots, writes them)");
  }
  std::map<std::string, MetricOverSeeds> out;
  for (const auto& kv : stats) {
    if (!kv.second.IsMap()) continue;  // "what"
    MetricOverSeeds m;
    m.reported = Number(kv.second["reported"]);
    m.median = Number(kv.second["median"]);
    m.ci95_lo = Number(kv.second["ci95_lo"]);
    m.ci95_hi = Number(kv.second["ci95_hi"]);
    m.seeds = kv.second["seeds"] ? kv.second["seeds"].as<int>() : 0;
    m.resolution = Number(kv.second["resolution"]);
    out[kv.first.as<std::string>()] = m;
  }
  return out;
}

NoiseVerdict CompareToBaseline(const MetricOverSeeds& base, const MetricOverSeeds& x) {
  if (base.seeds == 0 || x.seeds == 0 || std::isnan(base.median) || std::isnan(x.median)) {
    return NoiseVerdict::kNotMeasured;
  }
  if (base.seeds < 2 || x.seeds < 2) return NoiseVerdict::kOneSeed;
  double res = 0.0;
  for (const double r : {base.resolution, x.resolution}) {
    if (std::isfinite(r) && r > res) res = r;
  }
  // a small margin: grid values are sums of halvings, exact, but read back from "%.6g"
  const double margin = res * (1.0 + 1e-6);
  if (x.ci95_lo > base.ci95_hi + margin) return NoiseVerdict::kHigher;
  if (x.ci95_hi < base.ci95_lo - margin) return NoiseVerdict::kLower;
  return NoiseVerdict::kWithinNoise;
}

NoiseVerdict PairedVerdict(const SampleStatistic& diff, double resolution) {
  if (diff.n == 0 || std::isnan(diff.median)) return NoiseVerdict::kNotMeasured;
  if (diff.n < 2) return NoiseVerdict::kOneSeed;
  const double margin = std::isfinite(resolution) && resolution > 0.0 ? resolution : 0.0;
  if (diff.ci95_lo > margin) return NoiseVerdict::kHigher;
  if (diff.ci95_hi < -margin) return NoiseVerdict::kLower;
  return NoiseVerdict::kWithinNoise;
}

const char* VerdictText(NoiseVerdict v) {
  switch (v) {
    case NoiseVerdict::kWithinNoise:
      return "within noise";
    case NoiseVerdict::kHigher:
      return "higher (beyond noise)";
    case NoiseVerdict::kLower:
      return "lower (beyond noise)";
    case NoiseVerdict::kOneSeed:
      return "one seed";
    case NoiseVerdict::kNotMeasured:
      return "not measured";
  }
  return "?";
}

const std::vector<std::string>& AblationKeys() {
  static const std::vector<std::string> keys = {
      "forward_max_mps", "backward_max_mps", "sideways_max_mps", "turn_max_dps",
      "com_error_y_mm.in_place", "com_error_y_mm.max_forward", "push_max_Ns.lateral",
      "push_max_Ns.forward", "push_max_Ns.backward", "push_max_Ns_open_loop.lateral",
      "odometry_error_pct", "odometry_error_deg",
      // lipmwalk-eval --balance (issue 12; the closed loop's, over its sample)
      "balance.com_error_y.on_the_spot", "balance.com_error_y.full_speed",
      "balance.tracking.forward_0.10", "balance.tracking.forward_0.20",
      "balance.tracking.forward_0.30", "balance.tracking.sideways_0.10",
      "balance.tracking.turning_1.00", "balance.max_speed.forward", "balance.max_speed.backward",
      "balance.max_speed.sideways", "balance.max_speed.turning", "balance.push.on_the_spot.lateral",
      "balance.push.on_the_spot.forward", "balance.push.on_the_spot.backward",
      "balance.push.half_speed.lateral", "balance.push.half_speed.forward",
      "balance.push.half_speed.backward", "balance.calibration.single_joint",
      "balance.calibration.joint_pairs"};
  return keys;
}

std::string FormatAblationTable(const std::vector<std::string>& names,
                                const std::vector<std::map<std::string, MetricOverSeeds>>& runs) {
  if (names.size() != runs.size() || runs.empty()) {
    throw std::invalid_argument("FormatAblationTable: one name per run, at least the baseline");
  }
  std::ostringstream md;
  md << "Each cell: the median over the seeds [its 95 % confidence interval] (seed_stats.h); "
        "against the baseline `"
     << names[0]
     << "`: *within noise* where the intervals overlap (with 3 seeds each interval is the "
        "seeds' range) or, for a push, lie no more than the search's resolution apart, *beyond "
        "noise* where they do not; *one seed*: no interval to tell.\n\n";
  md << "| metric |";
  for (const std::string& n : names) md << " " << n << " |";
  for (std::size_t i = 1; i < names.size(); ++i)
    md << " " << names[i] << " vs " << names[0] << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < 2 * names.size() - 1; ++i) md << "---|";
  md << "\n";
  const auto find = [](const std::map<std::string, MetricOverSeeds>& run, const std::string& key) {
    const auto it = run.find(key);
    return it == run.end() ? MetricOverSeeds{kNaN, kNaN, kNaN, kNaN, 0, kNaN} : it->second;
  };
  for (const std::string& key : AblationKeys()) {
    bool any = false;  // a metric that no evaluation has (the others' kind) gets no row
    for (const auto& run : runs) any = any || run.count(key) > 0;
    if (!any) continue;
    const int d = DigitsFor(key);
    md << "| " << key << " |";
    for (const auto& run : runs) {
      const MetricOverSeeds m = find(run, key);
      md << " " << FormatFixed(m.median, d);
      if (m.seeds >= 2)
        md << " [" << FormatFixed(m.ci95_lo, d) << " .. " << FormatFixed(m.ci95_hi, d) << "]";
      md << " |";
    }
    const MetricOverSeeds base = find(runs[0], key);
    for (std::size_t i = 1; i < runs.size(); ++i) {
      md << " " << VerdictText(CompareToBaseline(base, find(runs[i], key))) << " |";
    }
    md << "\n";
  }
  return md.str();
}

}  // namespace lipmwalk::eval
