#include "config/params_yaml.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <set>
#include <string>

#include "common/temp_dir.h"
#include "config/yaml_reader.h"

namespace lipmwalk::config {
namespace {

std::string DefaultFile() { return ConfigDir() + "/default/walk.yaml"; }

// Compares every parameter of two sets, exactly.
void ExpectEqual(const Params& a, const Params& b) {
  std::vector<double> va, vb;
  VisitParams(a, [&](const char*, const auto& v, ParamRange, const char*) { va.push_back(v); });
  VisitParams(b, [&](const char*, const auto& v, ParamRange, const char*) { vb.push_back(v); });
  ASSERT_EQ(va.size(), vb.size());
  std::vector<std::string> keys;
  VisitParams(a, [&](const char* k, const auto&, ParamRange, const char*) { keys.push_back(k); });
  for (size_t i = 0; i < va.size(); ++i) EXPECT_EQ(va[i], vb[i]) << keys[i];
}

// Collects the leaf keys of a YAML file.
void CollectKeys(const YAML::Node& node, const std::string& prefix, std::set<std::string>* keys) {
  for (const auto& kv : node) {
    const std::string key =
        prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>();
    if (kv.second.IsMap()) {
      CollectKeys(kv.second, key, keys);
    } else {
      keys->insert(key);
    }
  }
}

// The default file documents every parameter, and nothing else.
GTEST_TEST(ParamsYamlTest, DefaultFileListsEveryParameterOnce) {
  std::set<std::string> in_file;
  CollectKeys(YAML::LoadFile(DefaultFile()), "", &in_file);
  std::set<std::string> in_code;
  Params p;
  VisitParams(p, [&](const char* k, auto&, ParamRange, const char*) { in_code.insert(k); });
  EXPECT_EQ(in_file, in_code);
}

// The struct's initialisers and the default file agree, so code that builds Params by hand gets
// the same engine as code that loads the file.
GTEST_TEST(ParamsYamlTest, DefaultFileEqualsStructDefaults) {
  Params loaded;
  ApplyParamsFile(DefaultFile(), &loaded);
  ExpectEqual(loaded, Params{});
  EXPECT_EQ(ValidateParams(Params{}).key, nullptr);
}

// A program that loads no file runs the engine the shipped files describe: Params{} is what
// lipmwalk-lola and the simulator load for a V6 (config/default/walk.yaml, then
// config/robots/nao_v6/walk.yaml), every field exactly.
GTEST_TEST(ParamsYamlTest, DefaultConstructedParamsAreTheShippedV6Defaults) {
  ExpectEqual(LoadParams(DefaultParamFiles(6)), Params{});
}

GTEST_TEST(ParamsYamlTest, RobotOverlaysApplyInOrder) {
  const Params v5 = LoadParams(DefaultParamFiles(5));
  EXPECT_EQ(v5.robot_version, 5);
  EXPECT_DOUBLE_EQ(v5.cycle_time, 0.010);
  const Params v6 = LoadParams(DefaultParamFiles(6));
  EXPECT_EQ(v6.robot_version, 6);
  EXPECT_DOUBLE_EQ(v6.cycle_time, 0.012);
}

// The overlays shipped beside the defaults (the real-robot delay, the ablations of
// doc/parameters.md) load onto the defaults, and each changes what it names.
GTEST_TEST(ParamsYamlTest, ShippedOverlaysLoad) {
  const Params real = LoadParams({DefaultFile(), ConfigDir() + "/real_nao.yaml"});
  EXPECT_DOUBLE_EQ(real.observer.delay, 0.040);
  const Params gyro = LoadParams({DefaultFile(), ConfigDir() + "/ablations/gyro_pitch.yaml"});
  EXPECT_GT(gyro.observer.gyro_ankle_pitch_gain, 0.0);
  const Params strong =
      LoadParams({DefaultFile(), ConfigDir() + "/ablations/strong_observer.yaml"});
  EXPECT_LT(strong.observer.measurement_std_y, Params{}.observer.measurement_std_y);
  const std::string a = ConfigDir() + "/ablations/";
  EXPECT_EQ(LoadParams({DefaultFile(), a + "push_gate_off.yaml"}).reaction.gate_threshold, 0.0);
  EXPECT_EQ(LoadParams({DefaultFile(), a + "push_gate_x_off.yaml"}).reaction.gate_threshold_x,
            Params{}.reaction.gate_threshold);
  EXPECT_GT(LoadParams({DefaultFile(), a + "push_damping.yaml"}).reaction.damping_pitch_gain, 0.0);
  EXPECT_GT(LoadParams({DefaultFile()}).reaction.turn_rate_share, 0.0);
  EXPECT_EQ(LoadParams({DefaultFile(), a + "turn_limit_off.yaml"}).reaction.turn_rate_share, 0.0);
  EXPECT_EQ(LoadParams({DefaultFile()}).body_motion.max_torso_roll_rate, 0.0);  // off
  EXPECT_EQ(LoadParams({DefaultFile(), a + "torso_roll_rate.yaml"}).body_motion.max_torso_roll_rate,
            1.0);
  EXPECT_FALSE(LoadParams({DefaultFile()}).body_motion.torso_roll_planned);  // off
  EXPECT_TRUE(
      LoadParams({DefaultFile(), a + "torso_roll_planned.yaml"}).body_motion.torso_roll_planned);
  EXPECT_EQ(LoadParams({DefaultFile()}).observer.sole_tilt_time_constant, 0.0);  // off
  EXPECT_EQ(
      LoadParams({DefaultFile(), a + "sole_tilt_tilt14.yaml"}).observer.sole_tilt_time_constant,
      0.5);
  EXPECT_GT(LoadParams({DefaultFile(), a + "sole_tilt.yaml"}).observer.sole_tilt_edge_share, 0.0);
  EXPECT_EQ(LoadParams({DefaultFile(), a + "sole_tilt.yaml"}).observer.sole_tilt_common_deadband,
            0.0);
  EXPECT_EQ(LoadParams({DefaultFile(), a + "sole_tilt_no_veto.yaml"}).observer.sole_tilt_edge_share,
            0.0);
  EXPECT_FALSE(
      LoadParams({DefaultFile(), a + "sole_tilt_no_veto.yaml"}).observer.sole_tilt_standing);
  EXPECT_EQ(LoadParams({DefaultFile()}).capture.hold_forward_threshold, 0.01);  // on
  EXPECT_EQ(
      LoadParams({DefaultFile(), a + "forward_brace_off.yaml"}).capture.hold_forward_threshold,
      0.0);
  EXPECT_EQ(LoadParams({DefaultFile(), a + "forward_brace_off.yaml"}).capture.hold_time, 1.0);
  EXPECT_EQ(LoadParams({DefaultFile(), a + "backward_brace_off.yaml"}).capture.hold_threshold, 0.0);
  EXPECT_EQ(LoadParams({DefaultFile(), a + "brace14.yaml"}).capture.hold_rate_threshold, 1.0);
  for (const char* name :
       {"paper_only", "gyro_pitch_roll", "step_adjust", "bias", "strong_observer", "gyro_pitch",
        "push_gate_off", "push_gate_x_off", "push_damping", "no_lateral_rhythm",
        "step_ratio_commanded", "turn_limit_off", "torso_roll_rate", "torso_roll_planned"}) {
    EXPECT_NO_THROW(LoadParams({DefaultFile(), ConfigDir() + "/ablations/" + name + ".yaml"}))
        << name;
  }
}

GTEST_TEST(ParamsYamlTest, OverlayChangesOnlyItsKeys) {
  Params p;
  ApplyParamsText("pendulum:\n  height_y: 0.30\nobserver: {enabled: false}\n", "over.yaml", &p);
  EXPECT_DOUBLE_EQ(p.pendulum.height_y, 0.30);
  EXPECT_FALSE(p.observer.enabled);
  Params expected;
  expected.pendulum.height_y = 0.30;
  expected.observer.enabled = false;
  ExpectEqual(p, expected);
}

// Asserts that applying `text` throws with the key and the 1-based line in the message, and that
// the parameters are untouched.
void ExpectError(const std::string& text, const std::string& key, int line,
                 const std::string& fragment) {
  Params p;
  try {
    ApplyParamsText(text, "bad.yaml", &p);
    ADD_FAILURE() << "no error for: " << text;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.yaml:" + std::to_string(line)), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
  ExpectEqual(p, Params{});
}

GTEST_TEST(ParamsYamlTest, UnknownKeyNamesKeyLineAndSuggestion) {
  ExpectError("pendulum:\n  gravity: 9.81\n  heigth_y: 0.3\n", "pendulum.heigth_y", 3,
              "did you mean 'pendulum.height_y'");
}

GTEST_TEST(ParamsYamlTest, WrongTypeNamesKeyAndLine) {
  ExpectError("observer:\n  enabled: maybe\n", "observer.enabled", 2, "not a boolean");
  ExpectError("swing:\n  step_height: high\n", "swing.step_height", 2, "not a number");
  ExpectError("swing:\n  step_height: [1, 2]\n", "swing.step_height", 2, "single value");
  ExpectError("robot_version: 6.5\n", "robot_version", 1, "not an integer");
}

GTEST_TEST(ParamsYamlTest, OutOfRangeNamesKeyLineAndRange) {
  ExpectError("\nstance:\n  com_height: 0.5\n", "stance.com_height", 3,
              "out of range [0.18, 0.31]");
}

GTEST_TEST(ParamsYamlTest, RelationViolationNamesTheKey) {
  ExpectError("swing:\n  step_height: 0.04\n  step_height_full_speed: 0.02\n",
              "swing.step_height_full_speed", 3, "must not be below");
}

GTEST_TEST(ParamsYamlTest, DuplicateKeyIsAnError) {
  ExpectError("swing: {step_height: 0.01}\nswing.step_height: 0.02\n", "swing.step_height", 2,
              "given twice");
}

GTEST_TEST(ParamsYamlTest, SyntaxErrorNamesTheLine) {
  Params p;
  try {
    ApplyParamsText("a: 1\nb: [1, 2\n", "bad.yaml", &p);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_GT(e.line(), 0) << e.what();
  }
}

GTEST_TEST(ParamsYamlTest, MissingFileIsAnError) {
  Params p;
  EXPECT_THROW(ApplyParamsFile("/nonexistent/walk.yaml", &p), ConfigError);
}

GTEST_TEST(ParamsYamlTest, WrittenParametersReadBackExactly) {
  Params p;
  p.pendulum.height_y = 0.2987654321;
  p.observer.enabled = false;
  p.robot_version = 5;
  Params q;
  ApplyParamsText(ParamsToYaml(p), "written.yaml", &q);
  ExpectEqual(p, q);
}

// Issue 11: each of these was accepted silently (the parameters kept their values, no error).
// Every error names the file, the line and column where there is one, and the key.
GTEST_TEST(ParamsYamlTest, AnEmptyFileIsAnError) {
  for (const char* text : {"", "\n", "# comments only\n# nothing else\n", "~\n"}) {
    Params p;
    try {
      ApplyParamsText(text, "empty.yaml", &p);
      ADD_FAILURE() << "accepted: '" << text << "'";
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("empty.yaml: ", 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find("no parameters"), std::string::npos) << e.what();
    }
    ExpectEqual(p, Params{});
  }
  // an overlay that changes nothing says so
  Params p;
  EXPECT_NO_THROW(ApplyParamsText("{}\n", "nothing.yaml", &p));
  ExpectEqual(p, Params{});
}

GTEST_TEST(ParamsYamlTest, ADirectoryIsAnError) {
  const testing::TempDir dir("params_dir");
  Params p;
  try {
    ApplyParamsFile(dir.path.string(), &p);
    ADD_FAILURE() << "a directory was accepted as a parameter file";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), dir.path.string());
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
  ExpectEqual(p, Params{});
}

GTEST_TEST(ParamsYamlTest, ASecondDocumentIsAnError) {
  // the second document's height used to be ignored without a word
  ExpectError("pendulum: {height_y: 0.30}\n---\npendulum: {height_y: 0.25}\n", "", 3,
              "a second YAML document");
  Params p;
  try {
    ApplyParamsText("robot_version: 6\n---\n", "two.yaml", &p);
    ADD_FAILURE() << "an empty second document was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("second YAML document"), std::string::npos) << e.what();
  }
}

GTEST_TEST(ParamsYamlTest, AKeyTwiceInOneMapIsAnErrorAtEveryDepth) {
  // top level: both `pendulum` maps used to be merged
  ExpectError("pendulum:\n  height_y: 0.30\npendulum:\n  pivot_y: 0.05\n", "pendulum", 3,
              "given twice (first at line 1, column 1)");
  // nested: yaml-cpp kept both, the second value won
  ExpectError("pendulum:\n  height_y: 0.30\n  height_y: 0.25\n", "pendulum.height_y", 3,
              "given twice");
  ExpectError("observer: {enabled: true, enabled: false}\n", "observer.enabled", 1, "given twice");
}

GTEST_TEST(ParamsYamlTest, ErrorsGiveTheColumn) {
  Params p;
  try {
    ApplyParamsText("pendulum:\n  gravity: 9.81\n  heigth_y: 0.3\n", "bad.yaml", &p);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.column(), 3);
    EXPECT_EQ(std::string(e.what()).rfind("bad.yaml:3:3: pendulum.heigth_y: unknown parameter", 0),
              0u)
        << e.what();
  }
}

GTEST_TEST(ParamsYamlTest, ANonScalarKeyIsAConfigError) {
  // yaml-cpp's bad-conversion exception used to escape ApplyParamsText (found by the fuzzer)
  for (const char* text : {"[a, b]: 1\n", "? {x: 1}\n: 2\n", "pendulum:\n  [height_y]: 0.3\n"}) {
    Params p;
    EXPECT_THROW(ApplyParamsText(text, "bad.yaml", &p), ConfigError) << text;
    ExpectEqual(p, Params{});
  }
}

GTEST_TEST(ParamsYamlTest, AFileOverTheSizeLimitIsRejectedBeforeParsing) {
  const testing::TempDir dir("params_big");
  const std::string file = (dir.path / "big.yaml").string();
  {
    // a valid file (a comment, then one key) of 1 MiB + 1 byte
    std::ofstream out(file);
    const std::string tail = "robot_version: 6\n";
    out << "#" << std::string(kMaxYamlFileBytes - tail.size() - 1, 'x') << "\n" << tail;
  }
  ASSERT_EQ(std::filesystem::file_size(file), kMaxYamlFileBytes + 1);
  Params p;
  try {
    ApplyParamsFile(file, &p);
    ADD_FAILURE() << "a file over the limit was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("more than the limit of 1048576"), std::string::npos)
        << e.what();
  }
  ExpectEqual(p, Params{});
  // one byte less (the last newline) is read
  std::filesystem::resize_file(file, kMaxYamlFileBytes);
  EXPECT_NO_THROW(ApplyParamsFile(file, &p));
}

GTEST_TEST(ParamsYamlTest, NestedAliasesAreBounded) {
  // each level names the previous one 8 times: 8^9 > 10^8 leaves once expanded
  std::string text = "a0: &a0 {x: 1}\n";
  for (int i = 1; i <= 9; ++i) {
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 8; ++k) text += std::string(k ? ", " : "") + "*a" + std::to_string(i - 1);
    text += "]\n";
  }
  Params p;
  try {
    ApplyParamsText(text, "laughs.yaml", &p);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("aliases"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lipmwalk::config
