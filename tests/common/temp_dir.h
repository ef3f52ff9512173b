// A fresh folder for one test of this process: temp/lipmwalk_<pid>_<name>, emptied on creation and
// removed at the end of the test.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace lipmwalk::testing {

struct TempDir {
  explicit TempDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() /
             ("lipmwalk_" + std::to_string(getpid()) + "_" + name)) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::filesystem::path path;
};

}  // namespace lipmwalk::testing
