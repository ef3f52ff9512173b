// Helpers of the tune tests: a temporary folder and small scenario texts.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/temp_dir.h"

namespace lipmwalk::tune::testing {

namespace fs = std::filesystem;

using lipmwalk::testing::TempDir;

inline void WriteText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string Env(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr ? v : ".";
}

// 2 s of simulated time: stand 0.5 s, then walk on the spot; measured from 1.0 s.
inline const char* kShortScenario =
    "robot: nao_v6\n"
    "controller: walk\n"
    "duration_s: 2\n"
    "seed: 3\n"
    "commands:\n"
    "  - {t: 0.0, mode: stand}\n"
    "  - {t: 0.5, mode: speed, vx: 0.0005}\n";

// 8 s: stand 1 s, walk forward at 0.1 m/s (default window: 4 s to the end).
inline const char* kForwardScenario =
    "robot: nao_v6\n"
    "duration_s: 8\n"
    "params: {swing: {step_height: 0.015}}\n"
    "commands:\n"
    "  - {t: 0.0, mode: stand}\n"
    "  - {t: 1.0, mode: speed, vx: 0.1, vtheta: 0.2}\n";

}  // namespace lipmwalk::tune::testing
