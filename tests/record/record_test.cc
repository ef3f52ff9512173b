#include "record/record.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "common/alloc_counter.h"

namespace lipmwalk::record {
namespace {

std::string TempPath(const char* name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

// A row whose every value differs: value i = (i + 1) * 0.1234567 (+ sign changes).
CycleRow MakeRow(int k) {
  CycleRow r;
  int i = 0;
  const auto next = [&]() {
    ++i;
    return (i % 3 == 0 ? -1.0 : 1.0) * (i + 100 * k) * 0.1234567;
  };
  r.time_s = 0.012 * k;
  for (double& v : r.target) v = next();
  for (double& v : r.stiffness) v = next();
  for (double& v : r.measured) v = next();
  for (double& v : r.accelerometer) v = next();
  for (double& v : r.gyroscope) v = next();
  for (double& v : r.torso_angles) v = next();
  for (double& v : r.fsr) v = next();
  for (double& v : r.current_a) v = next();
  for (double& v : r.temperature_c) v = next();
  return r;
}

void ExpectRowNear(const CycleRow& a, const CycleRow& b) {
  const auto near = [](double x, double y) {
    if (std::isnan(x)) return std::isnan(y);
    return std::abs(x - y) <= 1e-8 * std::max(1.0, std::abs(x));
  };
  EXPECT_TRUE(near(a.time_s, b.time_s));
  for (int j = 0; j < kNumLolaJoints; ++j) {
    EXPECT_TRUE(near(a.target[j], b.target[j])) << j;
    EXPECT_TRUE(near(a.stiffness[j], b.stiffness[j])) << j;
    EXPECT_TRUE(near(a.measured[j], b.measured[j])) << j;
    EXPECT_TRUE(near(a.current_a[j], b.current_a[j])) << j;
    EXPECT_TRUE(near(a.temperature_c[j], b.temperature_c[j])) << j;
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(near(a.accelerometer[k], b.accelerometer[k]));
    EXPECT_TRUE(near(a.gyroscope[k], b.gyroscope[k]));
  }
  for (int k = 0; k < 2; ++k) EXPECT_TRUE(near(a.torso_angles[k], b.torso_angles[k]));
  for (int k = 0; k < 8; ++k) EXPECT_TRUE(near(a.fsr[k], b.fsr[k]));
}

TEST(RecordTest, ColumnsAreTheDocumentedOnes) {
  const std::vector<std::string>& c = ColumnNames();
  ASSERT_EQ(static_cast<int>(c.size()), kNumColumns);
  EXPECT_EQ(kNumColumns, 142);
  EXPECT_EQ(c[0], "time_s");
  EXPECT_EQ(c[1], "target_HeadYaw");
  EXPECT_EQ(c[1 + 25], "stiffness_HeadYaw");
  EXPECT_EQ(c[1 + 50 + 8], "meas_LHipRoll");
  EXPECT_EQ(c[76], "acc_x");
  EXPECT_EQ(c[84], "fsr_LFL");
  EXPECT_EQ(c[91], "fsr_RRR");
  EXPECT_EQ(c[92], "current_HeadYaw");
  EXPECT_EQ(c[141], "temperature_RHand");
}

TEST(RecordTest, WriteReadRoundTripKeepsNineDigitsAndNaN) {
  const std::string path = TempPath("lipmwalk_record_roundtrip.csv");
  std::vector<CycleRow> rows;
  for (int k = 0; k < 50; ++k) rows.push_back(MakeRow(k));
  rows[3].current_a[7] = std::numeric_limits<double>::quiet_NaN();
  rows[4].temperature_c.fill(std::numeric_limits<double>::quiet_NaN());
  rows[5].measured[0] = 1e-12;  // tiny values keep their magnitude
  {
    RecordWriter w;
    w.Open(path, {{"source", "test"}, {"base", "fixed"}});
    for (const CycleRow& r : rows) EXPECT_TRUE(w.Write(r));
    EXPECT_EQ(w.rows(), 50);
    EXPECT_TRUE(w.Close());
  }
  const Record rec = ReadRecord(path);
  EXPECT_EQ(rec.Meta("source"), "test");
  EXPECT_EQ(rec.Meta("base"), "fixed");
  EXPECT_EQ(rec.Meta("absent", "x"), "x");
  ASSERT_EQ(rec.rows.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) ExpectRowNear(rows[k], rec.rows[k]);
  EXPECT_TRUE(std::isnan(rec.rows[3].current_a[7]));
  EXPECT_NEAR(rec.rows[5].measured[0], 1e-12, 1e-20);
  std::remove(path.c_str());
}

TEST(RecordTest, WriteDoesNotAllocate) {
  const std::string path = TempPath("lipmwalk_record_alloc.csv");
  RecordWriter w;
  w.Open(path);
  const CycleRow row = MakeRow(3);
  const long before = testing::AllocationCount();
  for (int k = 0; k < 2000; ++k) w.Write(row);  // several flushes of the 1 MiB buffer
  EXPECT_EQ(testing::AllocationCount(), before);
  EXPECT_TRUE(w.Close());
  EXPECT_EQ(ReadRecord(path).rows.size(), 2000u);
  std::remove(path.c_str());
}

TEST(RecordTest, ErrorsNameTheFileTheLineAndTheColumn) {
  const std::vector<std::string>& c = ColumnNames();
  std::string header;
  for (std::size_t i = 0; i < c.size(); ++i) header += (i ? "," : "") + c[i];
  char line[4096];
  char* end = FormatRow(MakeRow(1), line, line + sizeof(line));
  ASSERT_NE(end, nullptr);
  const std::string row(line, end);
  // a field that is not a number
  std::string bad = row;
  bad.replace(0, bad.find(','), "fast");
  try {
    ParseRecord("# a: b\n" + header + "\n" + row + "\n" + bad + "\n", "log.csv");
    FAIL() << "no error";
  } catch (const RecordError& e) {
    EXPECT_EQ(std::string(e.what()), "log.csv:4: time_s: 'fast' is not a number");
  }
  // a short row
  try {
    ParseRecord(header + "\n1,2,3\n", "log.csv");
    FAIL() << "no error";
  } catch (const RecordError& e) {
    EXPECT_EQ(std::string(e.what()), "log.csv:2: row has 3 fields, expected 142");
  }
  // a wrong column name
  std::string h2 = header;
  h2.replace(h2.find("meas_HeadYaw"), 12, "meas_HeadYay");
  try {
    ParseRecord(h2 + "\n", "log.csv");
    FAIL() << "no error";
  } catch (const RecordError& e) {
    EXPECT_EQ(std::string(e.what()),
              "log.csv:1: column 52 is 'meas_HeadYay', expected 'meas_HeadYaw'");
  }
  EXPECT_THROW(ParseRecord("", "empty.csv"), RecordError);
  EXPECT_THROW(ReadRecord("/nonexistent/dir/log.csv"), RecordError);
  RecordWriter w;
  EXPECT_THROW(w.Open("/nonexistent/dir/log.csv"), RecordError);
}

TEST(RecordTest, FormatRowRefusesATooSmallBuffer) {
  char small[100];
  EXPECT_EQ(FormatRow(MakeRow(2), small, small + sizeof(small)), nullptr);
}

}  // namespace
}  // namespace lipmwalk::record
