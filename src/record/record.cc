#include "record/record.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace lipmwalk::record {
namespace {

constexpr std::size_t kFileBuffer = 1 << 20;  // setvbuf buffer [bytes]
constexpr std::size_t kLineBuffer = 4096;     // one row: at most 142 * 17 characters
constexpr int kDigits = 9;                    // significant digits per number

const char* const kFsrNames[8] = {"LFL", "LFR", "LRL", "LRR", "RFL", "RFR", "RRL", "RRR"};

std::vector<std::string> MakeColumnNames() {
  std::vector<std::string> c;
  c.reserve(kNumColumns);
  c.push_back("time_s");
  const auto joints = [&](const char* prefix) {
    for (int j = 0; j < kNumLolaJoints; ++j) c.push_back(prefix + std::string(JointName(Joint(j))));
  };
  joints("target_");
  joints("stiffness_");
  joints("meas_");
  for (const char* n :
       {"acc_x", "acc_y", "acc_z", "gyro_x", "gyro_y", "gyro_z", "angle_roll", "angle_pitch"}) {
    c.push_back(n);
  }
  for (const char* n : kFsrNames) c.push_back(std::string("fsr_") + n);
  joints("current_");
  joints("temperature_");
  return c;
}

// Visits every value of a row in column order (const or not).
template <typename Row, typename F>
void ForEachValue(Row& r, F&& f) {
  f(r.time_s);
  for (auto& v : r.target) f(v);
  for (auto& v : r.stiffness) f(v);
  for (auto& v : r.measured) f(v);
  for (auto& v : r.accelerometer) f(v);
  for (auto& v : r.gyroscope) f(v);
  for (auto& v : r.torso_angles) f(v);
  for (auto& v : r.fsr) f(v);
  for (auto& v : r.current_a) f(v);
  for (auto& v : r.temperature_c) f(v);
}

}  // namespace

const std::vector<std::string>& ColumnNames() {
  static const std::vector<std::string> kNames = MakeColumnNames();
  return kNames;
}

std::string Record::Meta(const std::string& key, const std::string& fallback) const {
  for (const auto& kv : metadata) {
    if (kv.first == key) return kv.second;
  }
  return fallback;
}

char* FormatRow(const CycleRow& row, char* begin, char* end) noexcept {
  char* p = begin;
  bool first = true;
  bool ok = true;
  ForEachValue(row, [&](double v) {
    if (!ok) return;
    if (!first) {
      if (p == end) {
        ok = false;
        return;
      }
      *p++ = ',';
    }
    first = false;
    if (std::isnan(v)) {
      if (end - p < 3) {
        ok = false;
        return;
      }
      std::memcpy(p, "nan", 3);
      p += 3;
      return;
    }
    const std::to_chars_result r = std::to_chars(p, end, v, std::chars_format::general, kDigits);
    if (r.ec != std::errc()) {
      ok = false;
      return;
    }
    p = r.ptr;
  });
  return ok ? p : nullptr;
}

RecordWriter::~RecordWriter() { Close(); }

void RecordWriter::Open(const std::string& path,
                        const std::vector<std::pair<std::string, std::string>>& metadata) {
  Close();
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw RecordError(path + ": cannot open the record file for writing: " + std::strerror(errno));
  }
  vbuf_.assign(kFileBuffer, '\0');
  std::setvbuf(file_, vbuf_.data(), _IOFBF, vbuf_.size());
  line_.assign(kLineBuffer, '\0');
  rows_ = failed_ = 0;
  std::string head;
  for (const auto& kv : metadata) head += "# " + kv.first + ": " + kv.second + "\n";
  const std::vector<std::string>& names = ColumnNames();
  for (std::size_t i = 0; i < names.size(); ++i) head += (i ? "," : "") + names[i];
  head += '\n';
  if (std::fwrite(head.data(), 1, head.size(), file_) != head.size()) ++failed_;
}

bool RecordWriter::Write(const CycleRow& row) noexcept {
  if (file_ == nullptr) return false;
  ++rows_;
  char* end = FormatRow(row, line_.data(), line_.data() + line_.size() - 1);
  if (end == nullptr) {
    ++failed_;
    return false;
  }
  *end++ = '\n';
  const std::size_t n = static_cast<std::size_t>(end - line_.data());
  if (std::fwrite(line_.data(), 1, n, file_) != n) {
    ++failed_;
    return false;
  }
  return true;
}

bool RecordWriter::Close() {
  if (file_ == nullptr) return failed_ == 0;
  const bool flushed = std::fflush(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  vbuf_.clear();
  vbuf_.shrink_to_fit();
  return flushed && closed && failed_ == 0;
}

Record ParseRecord(const std::string& text, const std::string& name) {
  Record rec;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  bool have_header = false;
  const std::vector<std::string>& names = ColumnNames();
  const auto fail = [&](const std::string& what) {
    throw RecordError(name + ":" + std::to_string(line_no) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (!have_header && line[0] == '#') {
      const std::size_t colon = line.find(':');
      if (colon == std::string::npos) fail("a metadata line is \"# key: value\"");
      std::string key = line.substr(1, colon - 1), value = line.substr(colon + 1);
      const auto trim = [](std::string* s) {
        const std::size_t a = s->find_first_not_of(' ');
        const std::size_t b = s->find_last_not_of(' ');
        *s = a == std::string::npos ? std::string() : s->substr(a, b - a + 1);
      };
      trim(&key);
      trim(&value);
      rec.metadata.emplace_back(key, value);
      continue;
    }
    std::vector<std::string> fields;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      fields.push_back(line.substr(start, comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (!have_header) {
      if (fields.size() != names.size()) {
        fail("header has " + std::to_string(fields.size()) + " columns, a record has " +
             std::to_string(names.size()));
      }
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (fields[i] != names[i]) {
          fail("column " + std::to_string(i + 1) + " is '" + fields[i] + "', expected '" +
               names[i] + "'");
        }
      }
      have_header = true;
      continue;
    }
    if (fields.size() != names.size()) {
      fail("row has " + std::to_string(fields.size()) + " fields, expected " +
           std::to_string(names.size()));
    }
    CycleRow row;
    std::size_t i = 0;
    ForEachValue(row, [&](double& v) {
      const std::string& f = fields[i];
      char* e = nullptr;
      v = std::strtod(f.c_str(), &e);
      if (f.empty() || *e != '\0') fail(names[i] + ": '" + f + "' is not a number");
      ++i;
    });
    rec.rows.push_back(row);
  }
  if (!have_header) {
    line_no = std::max(line_no, 1);
    fail("no header row (time_s,target_HeadYaw,...)");
  }
  return rec;
}

Record ReadRecord(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RecordError(path + ": cannot open the record file");
  std::stringstream text;
  text << in.rdbuf();
  return ParseRecord(text.str(), path);
}

}  // namespace lipmwalk::record
