// The cycle record (record/record.h, doc/record.md) of a simulated run: what `lipmwalk-sim
// --record FILE` writes, the same format as `lipmwalk-lola --record`, so that lipmwalk-sysid reads
// both alike.
//
// Row k holds the frame the controller got at cycle k (its time stamp, delayed and noisy as on
// the robot) and the controller's output of cycle k (targets, stiffness). Currents and
// temperatures: Simulator::joint_current_a (the mean |current| over the last simulated cycle) and
// joint_temperature_c (the windings), as they are at t_k: not delayed like the frame.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "lipmwalk/motion_output.h"
#include "lipmwalk/sensor_frame.h"
#include "record/record.h"
#include "sim/scenario.h"
#include "sim/simulator.h"

namespace lipmwalk::sim {

/// The row of one cycle.
void FillRecordRow(const SensorFrame& frame, const MotionOutput& out, const Simulator& sim,
                   record::CycleRow* row);

/// Metadata of a simulated record: source, scenario, controller, base (fixed | free), cycle_s,
/// seed, noise, robot_variation (its name).
std::vector<std::pair<std::string, std::string>> SimRecordMetadata(const Scenario& scenario);

}  // namespace lipmwalk::sim
