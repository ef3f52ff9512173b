// Loading the generated MJCF into MuJoCo 2.2.2, and the addresses of the Nao's elements in it.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>

#include "lipmwalk/joints.h"

namespace lipmwalk::sim {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

/// Routes MuJoCo's warnings to stderr (counted, see MujocoWarningMessageCount) and its fatal
/// errors to stderr + abort, instead of MuJoCo's default of appending to MUJOCO_LOG.TXT in the
/// working directory. Idempotent and thread-safe; every loader here calls it.
void InstallMujocoMessageHandlers();

/// Warning messages MuJoCo printed through the handler since the process started. (MuJoCo prints
/// a warning type once per mjData; mjData::warning[] counts every occurrence.)
int MujocoWarningMessageCount();

/// Compiles MJCF text from memory: the text goes into a heap-allocated mjVFS (about 2 MB) as
/// `file_name`, and mj_loadXML reads it from there (MuJoCo 2.2.2 has no load-from-string call).
/// @throws std::runtime_error with MuJoCo's message if the model does not compile.
MjModelPtr LoadModelFromString(const std::string& xml, const std::string& file_name = "nao.xml");

/// Ids and addresses of the Nao's elements in a model made by GenerateNaoMjcf. Arrays indexed by
/// lipmwalk::Joint hold -1 where the element does not exist (the hands have no joint; only
/// LHipYawPitch of the two coupled joints has an actuator).
struct ModelIndex {
  std::array<int, kNumJoints> joint_id{};
  std::array<int, kNumJoints> qpos_adr{};
  std::array<int, kNumJoints> dof_adr{};
  std::array<int, kNumJoints> actuator_id{};
  int torso_body = -1;
  std::array<int, 2> foot_body{};  ///< [left, right]
  std::array<int, 2> sole_geom{};  ///< [left, right]
  int floor_geom = -1;
  int root_qpos_adr = -1;      ///< free joint (x y z qw qx qy qz); -1 with a fixed base
  int root_dof_adr = -1;       ///< free joint (v_W, w_B); -1 with a fixed base
  int accelerometer_adr = -1;  ///< sensordata address of the accelerometer (3 values)
  int gyrometer_adr = -1;      ///< sensordata address of the gyro (3 values)
};

/// Looks every element up by name. @throws std::runtime_error naming a missing element.
ModelIndex BuildModelIndex(const mjModel* m);

}  // namespace lipmwalk::sim
