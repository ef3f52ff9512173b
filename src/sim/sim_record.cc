#include "sim/sim_record.h"

#include <cstdio>

namespace lipmwalk::sim {

void FillRecordRow(const SensorFrame& frame, const MotionOutput& out, const Simulator& sim,
                   record::CycleRow* row) {
  row->time_s = frame.time;
  row->target = out.joint_target;
  row->stiffness = out.stiffness;
  row->measured = frame.joint_position;
  row->accelerometer = frame.accelerometer;
  row->gyroscope = frame.gyroscope;
  row->torso_angles = frame.torso_angles;
  row->fsr = frame.fsr;
  row->current_a = sim.joint_current_a();
  row->temperature_c = sim.joint_temperature_c();
}

std::vector<std::pair<std::string, std::string>> SimRecordMetadata(const Scenario& scenario) {
  char cycle[32];
  std::snprintf(cycle, sizeof(cycle), "%.6f", scenario.cycle_s);
  return {{"source", "lipmwalk-sim"},
          {"scenario", scenario.path},
          {"controller", scenario.controller},
          {"base", scenario.fixed_base ? "fixed" : "free"},
          {"cycle_s", cycle},
          {"seed", std::to_string(scenario.seed)},
          {"noise", scenario.noise_name},
          {"robot_variation", scenario.variation.name}};
}

}  // namespace lipmwalk::sim
