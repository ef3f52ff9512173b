#include "tune/spec.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "config/yaml_reader.h"
#include "lipmwalk/params.h"
#include "test_files.h"

namespace lipmwalk::tune {
namespace {

using testing::TempDir;
using testing::WriteText;

// The message of the TuneSpecError the spec text throws ("" if none).
std::string ErrorOf(const std::string& text, const std::string& dir) {
  try {
    ParseTuneSpec(text, "spec.yaml", dir);
  } catch (const TuneSpecError& e) {
    return e.what();
  }
  return "";
}

struct SpecFiles {
  SpecFiles() : dir("spec") {
    WriteText(dir.path / "runs" / "forward.yaml", testing::kForwardScenario);
    WriteText(dir.path / "runs" / "short.yaml", testing::kShortScenario);
  }
  std::string Dir() const { return dir.path.string(); }
  TempDir dir;
};

const char* kGoodSpec =
    "parameters:\n"
    "  - {key: pendulum.height_y, min: 0.22, max: 0.40}\n"
    "  - {key: pendulum.pivot_y, min: 0.035, max: 0.060, start: 0.04}\n"
    "  - {key: swing.step_height, min: 0.01, max: 0.02}\n"
    "base_params: {swing: {step_height: 0.012}}\n"
    "scenarios:\n"
    "  - {file: runs/forward.yaml, weight: 2.0}\n"
    "  - {file: runs/short.yaml, window_start_s: 1.0, window_end_s: 1.8}\n"
    "objective: {com_error_y: 1.0, fall_penalty: 50, speed_error: 0.5}\n"
    "pso: {particles: 4, iterations: 3, seed: 9}\n";

GTEST_TEST(TuneSpecTest, ReadsAGoodSpecWithItsDefaults) {
  const SpecFiles files;
  const TuneSpec spec = ParseTuneSpec(kGoodSpec, "spec.yaml", files.Dir());
  ASSERT_EQ(spec.parameters.size(), 3u);
  EXPECT_EQ(spec.parameters[0].key, "pendulum.height_y");
  EXPECT_EQ(spec.parameters[0].unit, "m");
  EXPECT_EQ(spec.parameters[0].start, Params{}.pendulum.height_y);  // the engine's default
  EXPECT_EQ(spec.parameters[1].start, 0.04);                        // given
  EXPECT_EQ(spec.parameters[2].start, 0.012);                       // base_params' value
  ASSERT_EQ(spec.scenarios.size(), 2u);
  const TuneScenario& fwd = spec.scenarios[0];
  EXPECT_EQ(fwd.name, "forward");
  EXPECT_EQ(fwd.weight, 2.0);
  EXPECT_EQ(fwd.duration_s, 8.0);
  EXPECT_EQ(fwd.window_from_s, 4.0);  // 3 s after the walk command at 1 s
  EXPECT_EQ(fwd.window_to_s, 8.0);
  EXPECT_TRUE(fwd.has_requested_speed);
  EXPECT_EQ(fwd.requested_speed.x, 0.1);
  EXPECT_EQ(fwd.requested_speed.theta, 0.2);
  EXPECT_EQ(spec.scenarios[1].name, "short");
  EXPECT_EQ(spec.scenarios[1].weight, 1.0);
  EXPECT_EQ(spec.scenarios[1].window_from_s, 1.0);
  EXPECT_EQ(spec.scenarios[1].window_to_s, 1.8);
  EXPECT_EQ(spec.objective.fall_penalty, 50.0);
  EXPECT_EQ(spec.objective.speed_error, 0.5);
  EXPECT_EQ(spec.objective.invalid_penalty, ObjectiveWeights{}.invalid_penalty);
  EXPECT_EQ(spec.pso.particles, 4);
  EXPECT_EQ(spec.pso.iterations, 3);
  EXPECT_EQ(spec.pso.seed, 9u);
  EXPECT_EQ(spec.pso.inertia, PsoOptions{}.inertia);
  const PsoBounds b = SearchBounds(spec);
  EXPECT_EQ(b.min[1], 0.035);
  EXPECT_EQ(b.max[0], 0.40);
  EXPECT_EQ(b.start[1], 0.04);
}

GTEST_TEST(TuneSpecTest, InlineScenarioText) {
  const SpecFiles files;
  const TuneSpec spec = ParseTuneSpec(
      "parameters: [{key: pendulum.height_y, min: 0.2, max: 0.3}]\n"
      "scenarios:\n"
      "  - name: tiny\n"
      "    window_start_s: 1.0\n"
      "    text: |\n"
      "      duration_s: 2\n"
      "      commands: [{t: 0, mode: stand}, {t: 0.5, mode: speed, vx: 0.0005}]\n",
      "spec.yaml", files.Dir());
  ASSERT_EQ(spec.scenarios.size(), 1u);
  EXPECT_EQ(spec.scenarios[0].name, "tiny");
  EXPECT_EQ(spec.scenarios[0].source, "spec.yaml:scenarios[0]");
  EXPECT_EQ(spec.scenarios[0].window_to_s, 2.0);
}

// Each bad spec must name the file, the line, the key and the problem.
struct BadSpec {
  const char* what;
  std::string text;
  std::string expected_location;  // "spec.yaml:<line>:<column>: <key>"
  std::string expected_words;
};

GTEST_TEST(TuneSpecTest, RejectsBadSpecsNamingFileLineAndKey) {
  const SpecFiles files;
  const std::string scen = "scenarios: [{file: runs/forward.yaml}]\n";
  const std::string par = "parameters: [{key: pendulum.height_y, min: 0.2, max: 0.3}]\n";
  const std::vector<BadSpec> cases = {
      {"unknown parameter key",
       "parameters:\n  - {key: pendulum.height_y, min: 0.2, max: 0.3}\n"
       "  - {key: pendulum.hieght_y, min: 0.2, max: 0.3}\n" +
           scen,
       "spec.yaml:3:11: parameters[1].key", "'pendulum.hieght_y' is not an engine parameter"},
      {"min > max", "parameters:\n  - {key: pendulum.pivot_y, min: 0.06, max: 0.04}\n" + scen,
       "spec.yaml:2:45: parameters[0].max", "must be smaller than max"},
      {"missing scenario file", par + "scenarios:\n  - {file: runs/nothing.yaml}\n",
       "spec.yaml:3:12: scenarios[0].file", "cannot read the scenario file"},
      {"bound outside the parameter's range",
       "parameters: [{key: pendulum.pivot_y, min: 0.01, max: 0.2}]\n" + scen,
       "spec.yaml:1:54: parameters[0].max", "outside the parameter's range"},
      {"integer parameter", "parameters: [{key: robot_version, min: 5, max: 6}]\n" + scen,
       "spec.yaml:1:20: parameters[0].key", "not tunable"},
      {"start outside the bounds",
       "parameters: [{key: pendulum.height_y, min: 0.2, max: 0.3, start: 0.35}]\n" + scen,
       "spec.yaml:1:66: parameters[0].start", "out of range"},
      {"default outside the bounds",
       "parameters: [{key: pendulum.height_y, min: 0.3, max: 0.4}]\n" + scen,
       "spec.yaml:1:14: parameters[0]", "the engine's default"},
      {"unknown top-level key", par + scen + "pso_options: {}\n", "spec.yaml:3:1: pso_options",
       "unknown key"},
      {"unknown pso key", par + scen + "pso: {particle: 3}\n", "spec.yaml:3:7: pso.particle",
       "unknown key"},
      {"unknown base_params key", par + "base_params: {pendulum: {heigth_x: 0.3}}\n" + scen,
       "spec.yaml:2:26", "pendulum.heigth_x: unknown parameter"},
      {"tuned key twice",
       "parameters:\n  - {key: pendulum.height_y, min: 0.2, max: 0.3}\n"
       "  - {key: pendulum.height_y, min: 0.2, max: 0.3}\n" +
           scen,
       "spec.yaml:3:11: parameters[1].key", "listed twice"},
      {"empty window", par + "scenarios: [{file: runs/short.yaml}]\n",
       "spec.yaml:2:13: scenarios[0].window_start_s", "is empty"},
      {"window outside the run", par + "scenarios: [{file: runs/short.yaml, window_start_s: 3}]\n",
       "spec.yaml:2:53: scenarios[0].window_start_s", "out of range"},
      {"file and text", par + "scenarios: [{file: runs/short.yaml, text: 'duration_s: 1'}]\n",
       "spec.yaml:2:13: scenarios[0]", "either file"},
      {"invalid scenario", par + "scenarios: [{text: 'duration_s: -1', window_start_s: 0}]\n",
       "spec.yaml:2:20: scenarios[0]", "duration_s"},
      {"stand controller",
       par + "scenarios: [{text: \"controller: stand\\nduration_s: 2\", window_start_s: 1}]\n",
       "spec.yaml:2:13: scenarios[0]", "'stand'"},
      {"speed error on a target walk",
       par + "objective: {speed_error: 1}\nscenarios: [{text: \"duration_s: 5\\ncommands: [{t: 0, "
             "mode: target, x: 1}]\", window_start_s: 1}]\n",
       "spec.yaml:3:13: scenarios[0]", "speed_error needs a speed"},
      {"speed error over two requests",
       par + "objective: {speed_error: 1}\nscenarios: [{text: \"duration_s: 5\\ncommands: [{t: 0, "
             "mode: speed, vx: 0.1}, {t: 2, mode: speed, vx: 0.2}]\", window_start_s: 1}]\n",
       "spec.yaml:3:13: scenarios[0]", "command at t = 2"},
      {"duplicate names",
       par + "scenarios: [{file: runs/forward.yaml}, {file: runs/forward.yaml}]\n",
       "spec.yaml:2:40: scenarios[1].name", "used twice"},
      {"invalid start set",
       "parameters: [{key: pendulum.pivot_y, min: 0.0, max: 0.1, start: 0.09}]\n" + scen,
       "spec.yaml:2:13: scenarios[0]", "pivot must lie under the foot"},
      {"YAML syntax", "parameters: [\n", "spec.yaml:2:1: (top level)", "YAML syntax error"},
      {"no parameters", scen, "spec.yaml:1:1: parameters", "missing"},
      {"negative weight", par + "scenarios: [{file: runs/forward.yaml, weight: -1}]\n",
       "spec.yaml:2:47: scenarios[0].weight", "out of range"},
  };
  for (const BadSpec& c : cases) {
    const std::string message = ErrorOf(c.text, files.Dir());
    EXPECT_EQ(message.rfind(c.expected_location, 0), 0u)
        << c.what << ": message '" << message << "'";
    EXPECT_NE(message.find(c.expected_words), std::string::npos)
        << c.what << ": message '" << message << "'";
  }
}

GTEST_TEST(TuneSpecTest, LoadTuneSpecReadsScenariosNextToTheSpec) {
  const SpecFiles files;
  WriteText(files.dir.path / "spec.yaml", kGoodSpec);
  const TuneSpec spec = LoadTuneSpec((files.dir.path / "spec.yaml").string());
  EXPECT_EQ(spec.scenarios[0].source, (files.dir.path / "runs" / "forward.yaml").string());
  EXPECT_EQ(spec.text, kGoodSpec);
  try {
    LoadTuneSpec((files.dir.path / "none.yaml").string());
    ADD_FAILURE() << "no exception";
  } catch (const TuneSpecError& e) {
    EXPECT_NE(std::string(e.what()).find("none.yaml: cannot open"), std::string::npos);
  }
}

// Issue 11: a tuning spec gets the checks of the parameter and scenario files
// (config/yaml_reader.h): before, a second document was ignored, a key twice inside base_params
// kept one of the values, a file over 1 MiB was read whole, and an empty spec or a directory was
// "a tuning spec is a map of keys" (a directory read as empty text).
GTEST_TEST(TuneSpecTest, ASpecIsOneNonEmptyDocumentWithNoKeyTwiceAndAtMostOneMiB) {
  const SpecFiles files;
  const std::string par = "parameters: [{key: pendulum.height_y, min: 0.2, max: 0.3}]\n";
  const std::string scen = "scenarios: [{file: runs/forward.yaml}]\n";
  const std::vector<BadSpec> cases = {
      {"empty", "", "spec.yaml: the file holds no tuning spec", "empty, or comments only"},
      {"comments only", "# later\n", "spec.yaml: the file holds no tuning spec", "comments only"},
      {"second document", par + scen + "---\npso: {particles: 3}\n", "spec.yaml:4:1: (top level)",
       "a second YAML document"},
      {"key twice in base_params",
       par + "base_params: {swing: {step_height: 0.012, step_height: 0.013}}\n" + scen,
       "spec.yaml:2:43: base_params.swing.step_height", "given twice (first at line 2, column 23)"},
      {"key twice in a parameter",
       "parameters: [{key: pendulum.height_y, min: 0.2, max: 0.3, "
       "min: 0.1}]\n" +
           scen,
       "spec.yaml:1:59: parameters[0].min", "given twice (first at line 1, column 39)"},
      {"text over 1 MiB", par + scen + "#" + std::string(config::kMaxYamlFileBytes, 'x') + "\n",
       "spec.yaml: (top level)", "more than the limit of 1048576 (1 MiB)"},
  };
  for (const BadSpec& c : cases) {
    const std::string message = ErrorOf(c.text, files.Dir());
    EXPECT_EQ(message.rfind(c.expected_location, 0), 0u)
        << c.what << ": message '" << message << "'";
    EXPECT_NE(message.find(c.expected_words), std::string::npos)
        << c.what << ": message '" << message << "'";
  }
  // the files: a spec over 1 MiB is refused before it is read, one at the limit loads
  const std::string good = std::string(kGoodSpec) + "#";
  const std::size_t fill = config::kMaxYamlFileBytes - good.size() - 1;  // then "\n"
  WriteText(files.dir.path / "at_limit.yaml", good + std::string(fill, 'x') + "\n");
  EXPECT_EQ(LoadTuneSpec((files.dir.path / "at_limit.yaml").string()).parameters.size(), 3u);
  WriteText(files.dir.path / "big.yaml", good + std::string(fill + 1, 'x') + "\n");
  const auto load_error = [](const std::filesystem::path& path) -> std::string {
    try {
      LoadTuneSpec(path.string());
    } catch (const TuneSpecError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(load_error(files.dir.path / "big.yaml"),
            (files.dir.path / "big.yaml").string() +
                ": the file has 1048577 bytes, more than the limit of 1048576 (1 MiB)");
  EXPECT_EQ(load_error(files.dir.path / "runs"),
            (files.dir.path / "runs").string() + ": is a directory, not a YAML file");
  // a scenario file that is a directory says so
  std::filesystem::create_directories(files.dir.path / "runs" / "sub.yaml");
  const std::string sub = ErrorOf(par + "scenarios: [{file: runs/sub.yaml}]\n", files.Dir());
  EXPECT_EQ(sub.rfind("spec.yaml:2:20: scenarios[0].file: cannot read the scenario file ", 0), 0u)
      << sub;
  EXPECT_NE(sub.find("sub.yaml: is a directory, not a YAML file"), std::string::npos) << sub;
}

GTEST_TEST(TuneSpecTest, TheRepositorysExampleSpecLoads) {
  const TuneSpec spec = LoadTuneSpec(testing::Env("LIPMWALK_SOURCE_DIR") + "/tune/lateral.yaml");
  ASSERT_EQ(spec.parameters.size(), 3u);
  EXPECT_EQ(spec.parameters[0].key, "pendulum.height_y");
  EXPECT_EQ(spec.parameters[1].key, "pendulum.pivot_y");
  EXPECT_EQ(spec.parameters[2].key, "pendulum.single_support_duration");
  ASSERT_EQ(spec.scenarios.size(), 2u);
  EXPECT_EQ(spec.scenarios[0].name, "in_place");
  EXPECT_EQ(spec.scenarios[1].name, "forward_20");
  EXPECT_EQ(spec.pso.particles, 8);
  EXPECT_EQ(spec.pso.iterations, 10);
}

// doc/cluster.md's held-out study: the training runs seeds 1-3, the test seeds 4-8, of the same
// two scenarios and search as tune/lateral.yaml
GTEST_TEST(TuneSpecTest, TheHeldOutStudysTrainAndTestSeedsAreDisjoint) {
  const std::string dir = testing::Env("LIPMWALK_SOURCE_DIR") + "/tune/";
  const TuneSpec lateral = LoadTuneSpec(dir + "lateral.yaml");
  const TuneSpec train = LoadTuneSpec(dir + "heldout/train.yaml");
  const TuneSpec test = LoadTuneSpec(dir + "heldout/test.yaml");
  EXPECT_EQ(train.seeds, 3);
  EXPECT_EQ(test.seeds, 5);
  EXPECT_EQ(train.pso.particles, 8);
  EXPECT_EQ(train.pso.iterations, 10);
  EXPECT_EQ(test.pso.particles, 1);  // particle 0: the start, nothing else
  std::set<long long> train_seeds, test_seeds;
  for (const auto& [spec, seeds] :
       {std::make_pair(&train, &train_seeds), std::make_pair(&test, &test_seeds)}) {
    ASSERT_EQ(spec->parameters.size(), lateral.parameters.size());
    for (std::size_t d = 0; d < lateral.parameters.size(); ++d) {
      EXPECT_EQ(spec->parameters[d].key, lateral.parameters[d].key);
      EXPECT_EQ(spec->parameters[d].min, lateral.parameters[d].min);
      EXPECT_EQ(spec->parameters[d].max, lateral.parameters[d].max);
    }
    for (const TuneScenario& s : WithNoiseSeeds(*spec, spec->seeds).scenarios) {
      seeds->insert(s.noise_seed);
    }
  }
  EXPECT_EQ(train_seeds, (std::set<long long>{1, 2, 3}));
  EXPECT_EQ(test_seeds, (std::set<long long>{4, 5, 6, 7, 8}));
}

GTEST_TEST(TuneSpecTest, NoiseSeedsRepeatEveryScenarioWithItsShareOfTheWeight) {
  const SpecFiles files;
  const TuneSpec spec =
      ParseTuneSpec(std::string(kGoodSpec) + "seeds: 3\n", "spec.yaml", files.Dir());
  EXPECT_EQ(spec.seeds, 3);
  ASSERT_EQ(spec.scenarios.size(), 2u);  // expanded only by WithNoiseSeeds
  const TuneSpec many = WithNoiseSeeds(spec, spec.seeds);
  ASSERT_EQ(many.scenarios.size(), 6u);
  // forward.yaml has no seed: (the default 1), short.yaml seed: 3
  const char* names[] = {"forward.seed1", "forward.seed2", "forward.seed3",
                         "short.seed3",   "short.seed4",   "short.seed5"};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(many.scenarios[i].name, names[i]);
    EXPECT_EQ(many.scenarios[i].weight, spec.scenarios[i / 3].weight / 3.0);
    EXPECT_EQ(many.scenarios[i].text, spec.scenarios[i / 3].text);
    EXPECT_EQ(many.scenarios[i].noise_seed, (i < 3 ? 1 : 3) + i % 3);
  }
  // one seed: the spec unchanged
  EXPECT_EQ(WithNoiseSeeds(spec, 1).scenarios.size(), 2u);
  EXPECT_EQ(WithNoiseSeeds(spec, 1).scenarios[0].noise_seed, -1);
  EXPECT_THROW(WithNoiseSeeds(spec, 0), std::invalid_argument);
  EXPECT_NE(ErrorOf(std::string(kGoodSpec) + "seeds: 0\n", files.Dir()).find("seeds"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kGoodSpec) + "seeds: 101\n", files.Dir()).find("seeds"),
            std::string::npos);
}

}  // namespace
}  // namespace lipmwalk::tune
