// lipmwalk-eval's arguments: bad values are rejected (exit status 2) before --out is created.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

namespace fs = std::filesystem;

std::string Binary() {
  const char* v = std::getenv("LIPMWALK_BINARY_DIR");
  return std::string(v != nullptr ? v : ".") + "/bin/lipmwalk-eval";
}

// The exit status of lipmwalk-eval with `args` and --out DIR; DIR must not exist afterwards.
int RunEval(const std::string& args, bool* created) {
  const fs::path dir =
      fs::temp_directory_path() / ("lipmwalk_eval_args_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::string cmd = Binary() + " " + args + " --out " + dir.string() + " 2>/dev/null";
  const int status = std::system(cmd.c_str());
  *created = fs::exists(dir);
  fs::remove_all(dir);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

GTEST_TEST(EvalArgsTest, BadValuesAreRejectedBeforeTheOutputDirectoryIsCreated) {
  for (const char* args : {"--robots -1", "--robots x", "--robots 3x", "--robots 201", "--robots",
                           "--seeds 0", "--seeds 21", "--seeds 1.5", "--seeds ''", "--jobs 0",
                           "--jobs two", "--robots 2 --sensitivity", "--robots 2 --quick",
                           "--sensitivity --quick", "--robots 1 --video", "--no-game-half",
                           "--params /nonexistent/overlay.yaml", "--robotz 2"}) {
    bool created = true;
    EXPECT_EQ(RunEval(args, &created), 2) << args;
    EXPECT_FALSE(created) << args;
  }
}

GTEST_TEST(EvalArgsTest, OutIsRequired) {
  const int status = std::system((Binary() + " --robots 2 2>/dev/null").c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

}  // namespace
