// The cycle record: one row per control cycle of what a Nao was told and what it measured, written
// by the robot program (lipmwalk-lola --record) and by the simulator (lipmwalk-sim --record), read
// by the fit (lipmwalk-sysid). Format: doc/record.md.
//
// A plain CSV file: optional metadata lines "# key: value" first, then one header row, then one
// row per cycle. Columns (SI units, LoLA joint order and names, 142 in all):
//   time_s                       when the controller received the cycle's sensor frame [s]
//   target_<Joint>   (25)        the joint targets sent this cycle [rad]
//   stiffness_<Joint> (25)       the stiffnesses sent this cycle [0..1]
//   meas_<Joint>     (25)        the measured joint angles of the frame [rad]
//   acc_x acc_y acc_z            accelerometer, specific force in the torso frame [m/s^2]
//   gyro_x gyro_y gyro_z         gyroscope in the torso frame [rad/s]
//   angle_roll angle_pitch       LoLA's torso angles [rad]
//   fsr_LFL ... fsr_RRR  (8)     FSRs, LoLA order (LFoot FL FR RL RR, RFoot FL FR RL RR) [kg]
//   current_<Joint>  (25)        motor currents [A]; NaN where the source has none
//   temperature_<Joint> (25)     motor temperatures [deg C]; NaN where the source has none
// Numbers are written with 9 significant digits ("nan" for NaN).
//
// The writer never allocates per cycle: rows are formatted with std::to_chars into a buffer owned
// by the writer, and written through a FILE with a large (1 MiB) setvbuf buffer, so that a write
// system call happens about every 800 cycles (10 s at LoLA's 12 ms).
#pragma once

#include <array>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "lipmwalk/joints.h"

namespace lipmwalk::record {

class RecordError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One cycle.
struct CycleRow {
  double time_s = 0.0;                    ///< [s]
  LolaJointArray target{};                ///< commanded joint targets [rad]
  LolaJointArray stiffness{};             ///< commanded stiffness [0..1]
  LolaJointArray measured{};              ///< measured joint angles [rad]
  std::array<double, 3> accelerometer{};  ///< torso frame [m/s^2]
  std::array<double, 3> gyroscope{};      ///< torso frame [rad/s]
  std::array<double, 2> torso_angles{};   ///< roll, pitch [rad]
  std::array<double, 8> fsr{};            ///< [kg], LoLA order
  LolaJointArray current_a{};             ///< [A]
  LolaJointArray temperature_c{};         ///< [deg C]
};

inline constexpr int kNumColumns = 1 + 5 * kNumLolaJoints + 3 + 3 + 2 + 8;

/// The header row's column names, in order (kNumColumns of them).
const std::vector<std::string>& ColumnNames();

/// A log in memory.
struct Record {
  std::vector<std::pair<std::string, std::string>> metadata;  ///< "# key: value" lines, in order
  std::vector<CycleRow> rows;
  /// The value of a metadata key, or `fallback` when absent.
  std::string Meta(const std::string& key, const std::string& fallback = "") const;
};

/// Writes a record file. Open, then Write once per cycle (no allocation), then Close (or let the
/// destructor close it).
class RecordWriter {
 public:
  RecordWriter() = default;
  ~RecordWriter();
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;

  /// Creates (truncates) the file, writes the metadata lines and the header row.
  /// @throws RecordError if the file cannot be opened
  void Open(const std::string& path,
            const std::vector<std::pair<std::string, std::string>>& metadata = {});
  bool is_open() const { return file_ != nullptr; }
  /// Appends one row. Returns false if the write failed (the file stays open; rows are counted).
  bool Write(const CycleRow& row) noexcept;
  /// Flushes and closes; returns false if anything failed to write.
  bool Close();
  long rows() const { return rows_; }
  long failed_rows() const { return failed_; }

 private:
  std::FILE* file_ = nullptr;
  std::vector<char> vbuf_;  ///< setvbuf buffer (allocated once, in Open)
  std::vector<char> line_;  ///< one formatted row (allocated once, in Open)
  long rows_ = 0;
  long failed_ = 0;
};

/// Formats one row (without the newline) into [begin, end); returns the end of the text, or null
/// if the buffer is too small. 3000 characters always suffice.
char* FormatRow(const CycleRow& row, char* begin, char* end) noexcept;

/// Reads a record file. @throws RecordError naming file:line and what is wrong (a missing or
/// misplaced column, a field that is not a number, a row of the wrong length).
Record ReadRecord(const std::string& path);
/// The same from text; `name` stands for the file in messages.
Record ParseRecord(const std::string& text, const std::string& name);

}  // namespace lipmwalk::record
