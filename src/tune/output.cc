#include "tune/output.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "eval/seed_stats.h"

namespace lipmwalk::tune {
namespace {

namespace fs = std::filesystem;

// Fixed decimals for tables (the CSV keeps every digit).
std::string Fixed(double v, int decimals) {
  if (!std::isfinite(v)) return std::isnan(v) ? "-" : (v > 0 ? "inf" : "-inf");
  char b[64];
  std::snprintf(b, sizeof(b), "%.*f", decimals, v);
  return b;
}

// Parameter values in tables: 6 significant digits.
std::string Short(double v) {
  char b[64];
  std::snprintf(b, sizeof(b), "%.6g", v);
  return b;
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

// A comment block: every line of `text` behind "# ".
std::string Commented(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) out += "# " + line + "\n";
  return out;
}

// Block style for every map under `node` (base_params was read in flow style).
void SetBlockStyle(YAML::Node node) {
  if (!node.IsMap()) return;
  node.SetStyle(YAML::EmitterStyle::Block);
  for (auto it = node.begin(); it != node.end(); ++it) SetBlockStyle(it->second);
}

}  // namespace

std::string EvaluationsCsv(const TuneSpec& spec, const TuneResult& result) {
  std::ostringstream s;
  s << "iteration,particle";
  for (const TunedParameter& p : spec.parameters) s << ',' << p.key;
  s << ",objective,com_error_y,speed_error,fall_penalty,valid";
  for (const TuneScenario& sc : spec.scenarios) {
    for (const char* col :
         {".com_error_y_mm", ".speed_error_mm_s", ".fell", ".fall_time_s", ".window_cycles"}) {
      s << ',' << sc.name << col;
    }
  }
  s << '\n';
  for (std::size_t k = 0; k < result.evaluations.size(); ++k) {
    const PsoEvaluation& pe = result.pso.evaluations[k];
    const Evaluation& e = result.evaluations[k];
    s << pe.iteration << ',' << pe.particle;
    for (Eigen::Index d = 0; d < pe.x.size(); ++d) s << ',' << FormatNumber(pe.x[d]);
    s << ',' << FormatNumber(e.value) << ',' << FormatNumber(e.com_error_y) << ','
      << FormatNumber(e.speed_error) << ',' << FormatNumber(e.fall_penalty) << ','
      << (e.valid ? 1 : 0);
    for (std::size_t i = 0; i < spec.scenarios.size(); ++i) {
      if (!e.valid) {
        s << ",,,,,";
        continue;
      }
      const ScenarioRating& r = e.ratings[i];
      s << ',' << FormatNumber(r.com_error_y_mm) << ',' << FormatNumber(r.speed_error_mm_s) << ','
        << (r.fell ? 1 : 0) << ',' << (r.fell ? FormatNumber(r.fall_time_s) : std::string()) << ','
        << r.window_cycles;
    }
    s << '\n';
  }
  return s.str();
}

std::string BestParamsYaml(const TuneSpec& spec, const TuneResult& result) {
  YAML::Node root = YAML::Load(spec.base_params_yaml);
  if (!root.IsMap()) root = YAML::Node(YAML::NodeType::Map);
  const Eigen::VectorXd& x = result.pso.best().x;
  for (std::size_t d = 0; d < spec.parameters.size(); ++d) {
    SetParamLeaf(&root, spec.parameters[d].key, FormatNumber(x[static_cast<Eigen::Index>(d)]));
  }
  SetBlockStyle(root);
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

std::string BestFile(const TuneSpec& spec, const TuneResult& result, const RunInfo& info) {
  const PsoEvaluation& best = result.pso.best();
  std::ostringstream h;
  h << "lipmwalk-tune: the best parameter set of " << spec.path << "\n"
    << "objective " << FormatNumber(result.best().value)
    << " (start values: " << FormatNumber(result.start().value) << "), iteration " << best.iteration
    << ", particle " << best.particle << ", " << result.evaluations.size() << " evaluations, seed "
    << spec.pso.seed << "\n"
    << "date " << info.date << "\n"
    << "An overlay: apply it after config/default/walk.yaml (or paste it under a scenario's "
       "params:).\n";
  return Commented(h.str()) + BestParamsYaml(spec, result);
}

std::string ReportMarkdown(const TuneSpec& spec, const TuneResult& result, const RunInfo& info) {
  std::ostringstream s;
  const PsoEvaluation& best = result.pso.best();
  const Evaluation& be = result.best();
  const Evaluation& st = result.start();
  s << "# lipmwalk-tune: " << spec.path << "\n\n"
    << "- command: `" << info.command << "`\n"
    << "- date: " << info.date << "\n"
    << "- swarm: " << spec.pso.particles << " particles x " << spec.pso.iterations
    << " iterations = " << result.evaluations.size() << " evaluations on " << spec.scenarios.size()
    << " scenarios (inertia " << Short(spec.pso.inertia) << ", personal "
    << Short(spec.pso.personal) << ", global " << Short(spec.pso.global) << ", random "
    << Short(spec.pso.random) << ", seed " << spec.pso.seed << ")\n"
    << "- threads: " << info.threads << "\n"
    << "- wall time: " << Fixed(info.wall_time_s, 1) << " s\n"
    << "- objective: start " << Fixed(st.value, 4) << ", best " << Fixed(be.value, 4)
    << " (iteration " << best.iteration << ", particle " << best.particle << ")\n\n";

  s << "## Best value per iteration\n\n| iteration | best so far | best of the iteration |\n"
    << "|---:|---:|---:|\n";
  const int n_p = spec.pso.particles;
  for (std::size_t it = 0; it < result.pso.best_value_per_iteration.size(); ++it) {
    double gen_best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n_p; ++i) {
      const std::size_t k = it * static_cast<std::size_t>(n_p) + static_cast<std::size_t>(i);
      if (k < result.evaluations.size()) gen_best = std::min(gen_best, result.evaluations[k].value);
    }
    s << "| " << it << " | " << Fixed(result.pso.best_value_per_iteration[it], 4) << " | "
      << Fixed(gen_best, 4) << " |\n";
  }

  s << "\n## Best parameters\n\n| parameter | unit | min | max | start | best | change |\n"
    << "|---|---|---:|---:|---:|---:|---:|\n";
  for (std::size_t d = 0; d < spec.parameters.size(); ++d) {
    const TunedParameter& p = spec.parameters[d];
    const double v = best.x[static_cast<Eigen::Index>(d)];
    s << "| " << p.key << " | " << p.unit << " | " << Short(p.min) << " | " << Short(p.max) << " | "
      << Short(p.start) << " | " << Short(v) << " | " << Short(v - p.start) << " |\n";
  }

  s << "\n## Rating per scenario (start -> best)\n\n"
    << "| scenario | weight | window [s] | CoM y error [mm] | speed error [mm/s] | fell |\n"
    << "|---|---:|---|---:|---:|---|\n";
  for (std::size_t i = 0; i < spec.scenarios.size(); ++i) {
    const TuneScenario& sc = spec.scenarios[i];
    const auto cell = [&](const Evaluation& e, auto get) {
      return e.valid ? get(e.ratings[i]) : std::string("invalid");
    };
    const auto com = [](const ScenarioRating& r) { return Fixed(r.com_error_y_mm, 2); };
    const auto speed = [](const ScenarioRating& r) { return Fixed(r.speed_error_mm_s, 1); };
    const auto fell = [](const ScenarioRating& r) {
      return r.fell ? "at " + Fixed(r.fall_time_s, 2) + " s" : std::string("no");
    };
    s << "| " << sc.name << " | " << Short(sc.weight) << " | " << Short(sc.window_from_s) << " - "
      << Short(sc.window_to_s) << " | " << cell(st, com) << " -> " << cell(be, com) << " | "
      << cell(st, speed) << " -> " << cell(be, speed) << " | " << cell(st, fell) << " -> "
      << cell(be, fell) << " |\n";
  }
  int invalid = 0, fallen = 0;
  for (const Evaluation& e : result.evaluations) {
    invalid += e.valid ? 0 : 1;
    for (const ScenarioRating& r : e.ratings) fallen += r.fell ? 1 : 0;
  }
  s << "\n"
    << invalid << " of " << result.evaluations.size()
    << " parameter sets were rejected by the engine; " << fallen << " runs fell.\n";
  s << "Objective weights: com_error_y " << Short(spec.objective.com_error_y) << ", fall_penalty "
    << Short(spec.objective.fall_penalty) << ", speed_error " << Short(spec.objective.speed_error)
    << ", invalid_penalty " << Short(spec.objective.invalid_penalty) << ".\n";

  if (spec.seeds > 1) {
    // the rating over the noise seeds: a set's value is the mean of its per-seed ratings
    const std::vector<double> rs = RatingPerSeed(spec, st), rb = RatingPerSeed(spec, be);
    std::vector<double> diff;
    int better = 0;
    for (std::size_t k = 0; k < rs.size() && k < rb.size(); ++k) {
      diff.push_back(rb[k] - rs[k]);
      better += rb[k] < rs[k] ? 1 : 0;
    }
    s << "\n## Over the noise seeds (start and best)\n\n"
      << "The rating of each set per noise seed (seed index k = 0.." << spec.seeds - 1
      << " after each scenario's own seed: every scenario's share on that seed, weighted), its "
         "median over the seeds and the 95 % percentile-bootstrap confidence interval of the "
         "median (src/eval/bootstrap.h); coverage: the exact probability that the interval "
         "encloses the true median (src/eval/seed_stats.h; with 3 or 5 seeds the interval is "
         "their range: 75 % or 93.8 %). best - start: the paired difference per seed.\n\n"
      << "| set | per seed | median | 95 % confidence | coverage |\n|---|---|---:|---|---:|\n";
    const auto row = [&](const std::string& name, const std::vector<double>& v) {
      const eval::SeedStatistic m = eval::MakeSeedStatistic("", name, "", 0.0, v);
      std::string seeds;
      for (double x : v) seeds += (seeds.empty() ? "" : " / ") + Fixed(x, 4);
      s << "| " << name << " | " << seeds << " | " << Fixed(m.median, 4) << " | "
        << Fixed(m.ci95_lo, 4) << " .. " << Fixed(m.ci95_hi, 4) << " | "
        << (std::isnan(m.coverage) ? std::string() : Fixed(100.0 * m.coverage, 1) + " %") << " |\n";
    };
    row("start", rs);
    row("best", rb);
    row("best - start", diff);
    s << "\nThe best set rates better than the start on " << better << " of " << diff.size()
      << " seeds.\n";
  }

  s << "\n## Spec\n\n```yaml\n"
    << spec.text << (spec.text.empty() || spec.text.back() == '\n' ? "" : "\n") << "```\n";
  return s.str();
}

std::vector<double> RatingPerSeed(const TuneSpec& spec, const Evaluation& e) {
  const std::size_t k_seeds = static_cast<std::size_t>(std::max(1, spec.seeds));
  if (!e.valid || spec.scenarios.size() % k_seeds != 0 ||
      e.ratings.size() != spec.scenarios.size()) {
    return {};
  }
  std::vector<double> out(k_seeds, 0.0);
  for (std::size_t i = 0; i < spec.scenarios.size(); ++i) {
    // WithNoiseSeeds: scenario s's copies lie at s K + k, each with 1/K of the weight
    // as CombineRatings: the weighted parts of the scenario's share
    const ScenarioRating& r = e.ratings[i];
    const ObjectiveWeights& a = spec.objective;
    out[i % k_seeds] += static_cast<double>(k_seeds) * spec.scenarios[i].weight *
                        (a.com_error_y * r.com_error_y_mm + a.speed_error * r.speed_error_mm_s +
                         a.fall_penalty * r.fall_factor);
  }
  return out;
}

void WriteTuneOutputs(const std::string& dir, const TuneSpec& spec, const TuneResult& result,
                      const RunInfo& info) {
  const fs::path d(dir);
  fs::create_directories(d);
  WriteFile(d / "evaluations.csv", EvaluationsCsv(spec, result));
  WriteFile(d / "best.yaml", BestFile(spec, result, info));
  WriteFile(d / "report.md", ReportMarkdown(spec, result, info));
}

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char b[32];
  std::strftime(b, sizeof(b), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return b;
}

}  // namespace lipmwalk::tune
