// The real-robot control loop on LoLA: read sensors, WalkingEngine::Update, write actuators, with
// a watchdog. lipmwalk-lola is a thin command line around it.
//
// One cycle (RunCycle):
//   1. wait for the next sensor packet (at most `sensor_timeout`);
//   2. decode it (Decoder) and arm the watchdog: deadline = arrival + `compute_budget`;
//   3. WalkingEngine::Update with the request; encode the output (Encoder);
//   4. send it, unless the watchdog has already fired for this cycle.
//
// Watchdog (after the Nao Devils' base process, which sends the last actuator data 4 ms before
// LoLA's 12 ms deadline when their framework is late and sits the robot down after 10 dropped
// frames): a thread that, when a cycle's deadline passes before its command went out, resends the
// last packet that was sent: the previous joint targets with the same stiffness, so the legs keep
// holding the posture; a late result is then dropped. A sensor packet that does not come within
// `sensor_timeout` is answered the same way. After `max_missed_cycles` such cycles in a row the
// loop latches a stand request ("fault stand"): it no longer walks until the caller posts a new
// request. lipmwalk has no sit-down motion, so standing (with the engine's normal stiffness) is
// the conservative end state. If the socket closes, the loop tries to reconnect for
// `reconnect_timeout` (and latches the fault stand); after that it gives up.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "lipmwalk/motion_output.h"
#include "lipmwalk/params.h"
#include "lipmwalk/sensor_frame.h"
#include "lipmwalk/walk_request.h"
#include "lipmwalk/walking_engine.h"
#include "lola/client.h"
#include "lola/decoder.h"
#include "lola/encoder.h"
#include "lola/request_text.h"
#include "record/record.h"

namespace lipmwalk::lola {

struct RobotLoopOptions {
  ClientOptions client;
  Conventions conventions;
  EncoderOptions encoder;
  double connect_timeout = 10.0;           ///< [s] wait for LoLA's socket at start
  double sensor_timeout = 3 * kCycleTime;  ///< [s] wait for a sensor packet before a safe command
  /// [s] from a sensor packet's arrival to the deadline of its command (12 ms - 4 ms, Nao Devils)
  double compute_budget = kCycleTime - 0.004;
  double write_timeout = 0.004;    ///< [s] a full socket for longer is a missed cycle
  int max_missed_cycles = 10;      ///< missed cycles in a row before the fault stand
  double reconnect_timeout = 2.0;  ///< [s]
  /// Stopping (Run with *stop set): the robot counts as standing once the engine reports
  /// kStanding and no joint target moved more than `still_step` [rad] per cycle for
  /// `settle_time` [s]; Run gives up after `stop_timeout` [s].
  double settle_time = 0.5;
  double still_step = 1e-4;
  double stop_timeout = 10.0;
  /// Chest LED shows the loop's state: green standing, blue walking, red fault stand.
  bool status_leds = true;
};

enum class CycleResult : int {
  kOk = 0,         ///< the engine's command went out in time
  kLate,           ///< the deadline passed first: the watchdog sent the safe command
  kSensorTimeout,  ///< no sensor packet in time: the safe command was sent
  kWriteFailed,    ///< the command could not be written in time (nothing was sent)
  kDisconnected,   ///< the socket is closed
};

const char* CycleResultName(CycleResult result);

enum class RunResult : int {
  kStopped = 0,     ///< stop was requested and the robot stands still
  kCycleLimit,      ///< `max_cycles` cycles were run
  kStopTimeout,     ///< stop was requested but the robot did not come to stand in time
  kNoConnection,    ///< LoLA's socket could not be reached at start
  kConnectionLost,  ///< the socket closed and reconnecting failed
};

const char* RunResultName(RunResult result);

struct RobotLoopStats {
  std::uint64_t cycles = 0;           ///< RunCycle calls
  std::uint64_t commands_sent = 0;    ///< engine commands written in time
  std::uint64_t late_cycles = 0;      ///< CycleResult::kLate
  std::uint64_t sensor_timeouts = 0;  ///< CycleResult::kSensorTimeout
  std::uint64_t write_failures = 0;
  std::uint64_t safe_commands = 0;  ///< packets resent by the watchdog or on a sensor timeout
  std::uint64_t decode_errors = 0;  ///< packets whose DecodeResult was not ok()
  std::uint64_t engine_faults = 0;  ///< cycles whose MotionOutput::debug.faults was not 0
  std::uint64_t reconnects = 0;
  std::uint64_t fault_stands = 0;  ///< times the fault stand was latched
  int missed_in_a_row = 0;
  double max_compute_s = 0.0;  ///< longest decode + update + encode [s]
  bool fault_stand = false;    ///< latched now
};

class RobotLoop {
 public:
  /// @throws std::invalid_argument if the parameters are invalid (WalkingEngine)
  RobotLoop(const Params& params, RobotLoopOptions options);
  ~RobotLoop();
  RobotLoop(const RobotLoop&) = delete;
  RobotLoop& operator=(const RobotLoop&) = delete;

  IoStatus Connect(double timeout_s);

  /// One cycle with `request` (replaced by a stand request while the fault stand is latched).
  CycleResult RunCycle(const WalkRequest& request);

  /// Runs cycles: connects, then each cycle takes the latest request from `requests` (a new one
  /// also clears the fault stand). When *stop becomes true it requests stand and returns once the
  /// robot stands still. `max_cycles` < 0: no limit. `on_second` (may be empty) is called about
  /// once per second from the loop's thread, e.g. to print a status line.
  RunResult Run(const RequestMailbox& requests, const std::atomic<bool>& stop, long max_cycles,
                const std::function<void(const RobotLoop&)>& on_second);

  /// Latches the fault stand (as after too many missed cycles).
  void LatchFaultStand();
  /// Clears it (Run does so when a new request arrives).
  void ClearFaultStand();

  const RobotLoopStats& stats() const { return stats_; }
  const MotionOutput& output() const { return output_; }
  const SensorFrame& frame() const { return frame_; }
  const LolaSensors& sensors() const { return sensors_; }
  const DecodeResult& decode_result() const { return decode_result_; }
  const WalkRequest& request() const { return request_; }
  const Decoder& decoder() const { return decoder_; }
  const RobotLoopOptions& options() const { return options_; }

  /// Writes one record row (record/record.h, doc/record.md) per cycle that received a sensor
  /// packet, after the command went out: the frame, the joint targets and stiffness in force
  /// (the engine's, or on a late cycle the previous ones, which the watchdog resent), the currents
  /// and the temperatures. Null: no record. The writer must outlive the loop's cycles.
  void SetRecorder(record::RecordWriter* recorder) { recorder_ = recorder; }

  /// Replaces the engine's joint targets and stiffness after its update (null: none), e.g. the
  /// system-identification excitation of a robot held in the air (lipmwalk-lola --excite). Called
  /// with the number of cycles that received a sensor packet before this one.
  void SetCommandOverride(std::function<void(std::uint64_t cycle, MotionOutput* output)> f) {
    override_ = std::move(f);
  }

  /// Test hook, called after the engine's update each cycle (e.g. to make a cycle late).
  void SetComputeHook(std::function<void(std::uint64_t cycle)> hook) { hook_ = std::move(hook); }

 private:
  using Clock = std::chrono::steady_clock;

  void WatchdogThread();
  // Resends the last packet; call with mutex_ held.
  void SendSafeCommandLocked();
  void CountMissed();
  double Now() const;

  RobotLoopOptions options_;
  WalkingEngine engine_;
  Client client_;
  Decoder decoder_;
  Encoder encoder_;
  Clock::time_point t0_;

  SensorFrame frame_;
  LolaSensors sensors_;
  DecodeResult decode_result_;
  MotionOutput output_;
  WalkRequest request_;
  RobotLoopStats stats_;
  Leds leds_;
  std::function<void(std::uint64_t)> hook_;
  record::RecordWriter* recorder_ = nullptr;
  std::function<void(std::uint64_t, MotionOutput*)> override_;
  std::uint64_t sensed_cycles_ = 0;  ///< cycles that received a sensor packet
  record::CycleRow row_;
  LolaJointArray sent_target_{};     ///< the joint targets of the last packet sent [rad]
  LolaJointArray sent_stiffness_{};  ///< its stiffness
  bool have_sent_ = false;

  // shared with the watchdog thread (guarded by mutex_): the socket writes, the last packet
  std::mutex mutex_;
  std::condition_variable cv_;
  bool armed_ = false;
  bool fired_ = false;
  bool quit_ = false;
  Clock::time_point deadline_;
  std::array<std::uint8_t, Encoder::kCapacity> last_packet_{};
  std::size_t last_packet_size_ = 0;
  std::uint64_t watchdog_safe_commands_ = 0;
  std::thread watchdog_;
};

}  // namespace lipmwalk::lola
