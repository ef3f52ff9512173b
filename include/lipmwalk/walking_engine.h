// lipmwalk's walking engine: the CoM-observing 3D-LIPM gait of Graf & Röfer (RoboCup 2010
// symposium, LNCS 6556, 2011; its equations as implemented: doc/paper_notes.md).
//
// Integrate it by calling Update() once per control cycle (12 ms on a Nao V6 through LoLA, 10 ms
// on the V5) with the cycle's sensor frame and the current walk request; send the returned joint
// targets and stiffnesses to the robot. Update() never allocates, never throws and does no I/O;
// invalid sensor values fall back to the model and are reported in MotionOutput::debug, invalid
// requests are rejected (walk_request.h, kFaultRequest), and no output is ever NaN or beyond the
// joint limits (IsFinite, JointLowerLimits/JointUpperLimits).
//
//   lipmwalk::Params params = lipmwalk::config::LoadParams(lipmwalk::config::DefaultParamFiles());
//   lipmwalk::WalkingEngine engine(params);
//   while (running) {
//     lipmwalk::SensorFrame frame = ReadSensors();        // joints (LoLA order), IMU, FSRs
//     lipmwalk::WalkRequest request;                       // stand / speed / target / steps
//     request.mode = lipmwalk::WalkRequest::Mode::kSpeed;
//     request.speed = {0.2, 0.0, 0.0};                     // m/s, m/s, rad/s
//     const lipmwalk::MotionOutput out = engine.Update(frame, request);
//     SendJoints(out.joint_target, out.stiffness);         // LoLA order
//   }
#pragma once

#include <memory>

#include "lipmwalk/joints.h"
#include "lipmwalk/motion_output.h"
#include "lipmwalk/params.h"
#include "lipmwalk/sensor_frame.h"
#include "lipmwalk/walk_request.h"

namespace lipmwalk {

class WalkingEngine {
 public:
  /// Builds the engine (allocates its state once).
  /// @throws std::invalid_argument naming the offending key if ValidateParams(params) fails.
  explicit WalkingEngine(const Params& params);
  ~WalkingEngine();
  WalkingEngine(const WalkingEngine&) = delete;
  WalkingEngine& operator=(const WalkingEngine&) = delete;
  WalkingEngine(WalkingEngine&&) noexcept;
  WalkingEngine& operator=(WalkingEngine&&) noexcept;

  /// One control cycle: sense, observe, correct, plan, control, act (doc/engine.md, "One cycle").
  /// The first call blends from the measured posture into the stand over one second. The measured
  /// angles are taken less params.calibration and the targets are returned with it added.
  MotionOutput Update(const SensorFrame& frame, const WalkRequest& request) noexcept;

  /// Forgets the walk, the request in force and the fault counters: the next Update starts again
  /// from the measured posture, the stand request in force until a valid one comes.
  void Reset() noexcept;

  /// The joint targets of the engine's stand posture (LoLA order, with the calibration added),
  /// e.g. to start a simulation in.
  LolaJointArray StandPosture() const noexcept;

  /// The joint ranges the targets never leave, from the first cycle on (the robot version's,
  /// LoLA order, with the calibration added) [rad]: with IsFinite (motion_output.h) the invariants
  /// of every output.
  LolaJointArray JointLowerLimits() const noexcept;
  LolaJointArray JointUpperLimits() const noexcept;

  /// Changes the parameters at run time (between games, by a tuning tool, for a game situation):
  /// checked like the constructor's (ValidateParams; an invalid set is refused with the error
  /// naming its key, and the engine keeps its parameters), then taken over at the next step
  /// boundary (the next support change, or the start or end of a walk; at once while standing)
  /// and blended from the values in force to the new ones over 0.5 s (InterpolateParams: the
  /// doubles linearly, ints and bools at once), so that no joint target jumps. robot_version and
  /// cycle_time cannot change (the body model, the cycle): refused. A later call replaces a change
  /// that has not been taken over yet. Not inside Update; no allocation, no exception.
  ParamError SetParams(const Params& params) noexcept;

  /// The parameters in force this cycle (during a SetParams blend: the blended ones).
  const Params& params() const noexcept;

 private:
  static JointArray CalcStandPosture(const Params& params) noexcept;
  LolaJointArray WithCalibration(LolaJointArray q) const noexcept;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lipmwalk
