// Reading the nodes of one YAML file with errors that say where: every failure names the file, the
// line and column, and the dotted key, e.g. `scenarios/a.yaml:4:9: commands.speed: expected a
// number, got 'fast'`. Shared by the scenario files (sim) and the tuning specs (tune); each throws
// its own exception type, given as the template argument (constructible from a std::string).
// Not for the per-cycle path: it allocates and throws.
#pragma once

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace lipmwalk::config {

/// "a, b, c".
inline std::string JoinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

template <class Error>
class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  /// "where.key", or "key" at the top level.
  static std::string Child(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
  }

  [[noreturn]] void Fail(const YAML::Node& at, const std::string& key,
                         const std::string& what) const {
    Fail(at.Mark(), key, what);
  }

  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& key,
                         const std::string& what) const {
    std::ostringstream s;
    s << file_;
    if (!mark.is_null()) s << ':' << mark.line + 1 << ':' << mark.column + 1;
    s << ": " << (key.empty() ? std::string("(top level)") : key) << ": " << what;
    throw Error(s.str());
  }

  void RequireMap(const YAML::Node& n, const std::string& key) const {
    if (!n.IsMap()) Fail(n, key, "expected a map of keys");
  }

  /// Every key of `map` must be in `allowed`.
  void CheckKeys(const YAML::Node& map, const std::string& where,
                 const std::vector<std::string>& allowed) const {
    for (auto it = map.begin(); it != map.end(); ++it) {
      const YAML::Node k = it->first;  // a copy: it->first is a temporary
      const std::string name = k.IsScalar() ? k.Scalar() : std::string("?");
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
        Fail(k, Child(where, name), "unknown key (allowed: " + JoinNames(allowed) + ")");
      }
    }
  }

  /// A finite number in [lo, hi].
  double Number(const YAML::Node& n, const std::string& key, double lo, double hi) const {
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
      Fail(n, key, "expected a number" + Got(n));
    }
    if (v < lo || v > hi) {
      std::ostringstream s;
      s << "value " << n.Scalar() << " out of range [" << lo << ", " << hi << "]";
      Fail(n, key, s.str());
    }
    return v;
  }

  /// An integer in [lo, hi].
  long long Integer(const YAML::Node& n, const std::string& key, long long lo, long long hi) const {
    long long v = 0;
    if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v)) {
      Fail(n, key, "expected an integer" + Got(n));
    }
    if (v < lo || v > hi) {
      Fail(n, key,
           "value " + n.Scalar() + " out of range [" + std::to_string(lo) + ", " +
               std::to_string(hi) + "]");
    }
    return v;
  }

  bool Bool(const YAML::Node& n, const std::string& key) const {
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
      Fail(n, key, "expected true or false" + Got(n));
    }
    return v;
  }

  std::string String(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) Fail(n, key, "expected a string");
    return n.Scalar();
  }

  std::string OneOf(const YAML::Node& n, const std::string& key,
                    const std::vector<std::string>& values) const {
    if (!n.IsScalar()) Fail(n, key, "expected one of: " + JoinNames(values));
    const std::string v = n.Scalar();
    if (std::find(values.begin(), values.end(), v) == values.end()) {
      Fail(n, key, "'" + v + "' is not one of: " + JoinNames(values));
    }
    return v;
  }

 private:
  static std::string Got(const YAML::Node& n) {
    return n.IsScalar() ? ", got '" + n.Scalar() + "'" : std::string();
  }

  std::string file_;
};

}  // namespace lipmwalk::config
