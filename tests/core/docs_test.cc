// The repository's documents checked against the repository and the code (issue 14):
//   - self-contained: no file points to the session folder outside the repository or to a design
//     document that a clone does not have;
//   - every parameter key a document names (`observer.delay`, `planner.max_step_*`) exists;
//   - every key is SI (doc/frames.md): no document names a key with a non-SI suffix such as _ms,
//     and no parameter, scenario or tuning file has one.
// The files are read from LIPMWALK_SOURCE_DIR (set by CTest), else from the working directory.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "lipmwalk/params.h"

namespace lipmwalk {
namespace {

namespace fs = std::filesystem;

fs::path SourceDir() {
  const char* dir = std::getenv("LIPMWALK_SOURCE_DIR");
  return dir != nullptr ? fs::path(dir) : fs::current_path();
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string::size_type begin = 0;
  while (begin <= text.size()) {
    const std::string::size_type end = text.find('\n', begin);
    lines.push_back(text.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return lines;
}

// Folders that are no part of the sources: git's, build trees (a CMakeCache.txt, or named
// build*), run outputs (out), and a session's shared folder beside the sources.
bool IsForeignFolder(const fs::path& dir, const fs::path& root) {
  const std::string name = dir.filename().string();
  return name == ".git" || name.rfind("build", 0) == 0 || name == "out" ||
         fs::exists(dir / "CMakeCache.txt") ||
         (dir.parent_path() == root && name == std::string("sha") + "red");
}

// Every text file of the source tree (not over 4 MB, no NUL byte).
std::vector<fs::path> SourceTextFiles() {
  const fs::path root = SourceDir();
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    if (it->is_directory()) {
      if (IsForeignFolder(it->path(), root)) it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file() || it->file_size() > 4u << 20) continue;
    const std::string text = ReadFile(it->path());
    if (text.find('\0') == std::string::npos) files.push_back(it->path());
  }
  return files;
}

std::vector<fs::path> FilesUnder(const fs::path& dir, const std::string& extension) {
  std::vector<fs::path> files;
  if (!fs::exists(dir)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == extension) {
      files.push_back(entry.path());
    }
  }
  return files;
}

// The documents that name parameter keys: doc/, the README, the public headers, the shipped
// parameter files (their comments).
std::vector<fs::path> Documents() {
  const fs::path root = SourceDir();
  std::vector<fs::path> docs = FilesUnder(root / "doc", ".md");
  docs.push_back(root / "README.md");
  for (const fs::path& p : FilesUnder(root / "include" / "lipmwalk", ".h")) docs.push_back(p);
  for (const fs::path& p : FilesUnder(root / "config", ".yaml")) docs.push_back(p);
  return docs;
}

std::set<std::string> ParameterKeys() {
  std::set<std::string> keys;
  const Params params;
  VisitParams(params, [&](const char* key, const auto&, const ParamRange&, const char*) {
    keys.insert(key);
  });
  return keys;
}

std::string Where(const fs::path& path, std::size_t line) {
  return fs::relative(path, SourceDir()).string() + ":" + std::to_string(line + 1);
}

GTEST_TEST(DocsTest, NoFilePointsOutsideTheRepository) {
  // built from pieces, so that this file does not contain what it looks for
  const std::vector<std::string> forbidden = {std::string("sha") + "red/",
                                              std::string("DESIGN") + ".md"};
  const std::vector<fs::path> files = SourceTextFiles();
  ASSERT_GT(files.size(), 100u) << "the source tree was not found at " << SourceDir();
  for (const fs::path& path : files) {
    const std::vector<std::string> lines = Lines(ReadFile(path));
    for (std::size_t i = 0; i < lines.size(); ++i) {
      for (const std::string& f : forbidden) {
        EXPECT_EQ(lines[i].find(f), std::string::npos)
            << Where(path, i) << " points to " << f << ": " << lines[i];
      }
    }
  }
}

GTEST_TEST(DocsTest, DocumentsNameOnlyExistingParameterKeys) {
  const std::set<std::string> keys = ParameterKeys();
  ASSERT_GT(keys.size(), 50u);
  // section.key, not part of a path or a longer name; a trailing * names a family of keys
  const std::regex key_pattern(
      R"((^|[^A-Za-z0-9_./])(pendulum|stance|swing|body_motion|planner|observer|reaction|stiffness)\.([a-z_]+)(\*?))");
  const std::set<std::string> file_extensions = {"h", "cc", "md", "yaml"};
  int named = 0;
  for (const fs::path& path : Documents()) {
    const std::vector<std::string> lines = Lines(ReadFile(path));
    for (std::size_t i = 0; i < lines.size(); ++i) {
      // an example of the error a misspelt key gets names that key on purpose
      if (lines[i].find("unknown parameter") != std::string::npos) continue;
      for (auto m = std::sregex_iterator(lines[i].begin(), lines[i].end(), key_pattern);
           m != std::sregex_iterator(); ++m) {
        const std::string leaf = (*m)[3];
        if (file_extensions.count(leaf) > 0) continue;  // planner.h, observer.md
        const std::string key = std::string((*m)[2]) + "." + leaf;
        ++named;
        if ((*m)[4].length() > 0) {
          const auto first = keys.lower_bound(key);
          EXPECT_TRUE(first != keys.end() && first->rfind(key, 0) == 0)
              << Where(path, i) << " names the keys " << key << "*, none exists";
        } else {
          EXPECT_EQ(keys.count(key), 1u)
              << Where(path, i) << " names the key " << key << ", which does not exist";
        }
      }
    }
  }
  EXPECT_GT(named, 50);  // the documents do name keys: the pattern finds them
}

GTEST_TEST(DocsTest, EveryKeyIsSi) {
  // suffixes that would name a non-SI unit
  const std::regex non_si_suffix(R"(_(ms|deg|mm|cm)$)");
  const fs::path root = SourceDir();
  // the files the tools read: no key carries a non-SI suffix
  const std::regex yaml_key(R"(^\s*(- )?([A-Za-z_][A-Za-z0-9_]*)\s*:)");
  int yaml_keys = 0;
  for (const char* dir : {"config", "scenarios", "tune"}) {
    for (const fs::path& path : FilesUnder(root / dir, ".yaml")) {
      const std::vector<std::string> lines = Lines(ReadFile(path));
      for (std::size_t i = 0; i < lines.size(); ++i) {
        std::smatch m;
        if (!std::regex_search(lines[i], m, yaml_key)) continue;
        ++yaml_keys;
        EXPECT_FALSE(std::regex_search(std::string(m[2]), non_si_suffix))
            << Where(path, i) << ": key " << m[2] << " is not in SI units";
      }
    }
  }
  EXPECT_GT(yaml_keys, 100);
  // the documents name no such key either (none exists)
  const std::regex quoted(R"(`([A-Za-z_][A-Za-z0-9_.]*)`)");
  std::vector<fs::path> docs = FilesUnder(root / "doc", ".md");
  docs.push_back(root / "README.md");
  for (const fs::path& path : docs) {
    const std::vector<std::string> lines = Lines(ReadFile(path));
    for (std::size_t i = 0; i < lines.size(); ++i) {
      for (auto m = std::sregex_iterator(lines[i].begin(), lines[i].end(), quoted);
           m != std::sregex_iterator(); ++m) {
        const std::string name = (*m)[1];
        EXPECT_FALSE(std::regex_search(name, non_si_suffix))
            << Where(path, i) << " names `" << name << "`: no key has a non-SI unit";
      }
    }
  }
}

}  // namespace
}  // namespace lipmwalk
