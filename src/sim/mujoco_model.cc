#include "sim/mujoco_model.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace lipmwalk::sim {
namespace {

std::atomic<int> g_warning_messages{0};

void WarningHandler(const char* msg) {
  g_warning_messages.fetch_add(1);
  std::fprintf(stderr, "MuJoCo warning: %s\n", msg);
}

void ErrorHandler(const char* msg) {
  // MuJoCo requires that an error handler does not return
  std::fprintf(stderr, "MuJoCo error: %s\n", msg);
  std::abort();
}

int RequireId(const mjModel* m, int type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::runtime_error("MuJoCo model: element '" + name + "' not found");
  return id;
}

int SensorAddress(const mjModel* m, const char* name) {
  return m->sensor_adr[RequireId(m, mjOBJ_SENSOR, name)];
}

}  // namespace

void InstallMujocoMessageHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = WarningHandler;
    mju_user_error = ErrorHandler;
  });
}

int MujocoWarningMessageCount() { return g_warning_messages.load(); }

MjModelPtr LoadModelFromString(const std::string& xml, const std::string& file_name) {
  InstallMujocoMessageHandlers();
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), file_name.c_str(), static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("MuJoCo VFS: cannot create " + file_name);
  }
  const int file = mj_findFileVFS(vfs.get(), file_name.c_str());
  std::memcpy(vfs->filedata[file], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(file_name.c_str(), vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (m == nullptr) throw std::runtime_error("MuJoCo could not load " + file_name + ": " + error);
  return MjModelPtr(m);
}

ModelIndex BuildModelIndex(const mjModel* m) {
  ModelIndex ix;
  for (int j = 0; j < kNumJoints; ++j) {
    const Joint joint = static_cast<Joint>(j);
    const char* name = JointName(joint);
    ix.joint_id[j] = ix.qpos_adr[j] = ix.dof_adr[j] = ix.actuator_id[j] = -1;
    if (joint == Joint::kLHand || joint == Joint::kRHand) continue;
    ix.joint_id[j] = RequireId(m, mjOBJ_JOINT, name);
    ix.qpos_adr[j] = m->jnt_qposadr[ix.joint_id[j]];
    ix.dof_adr[j] = m->jnt_dofadr[ix.joint_id[j]];
    if (joint != Joint::kRHipYawPitch) ix.actuator_id[j] = RequireId(m, mjOBJ_ACTUATOR, name);
  }
  ix.torso_body = RequireId(m, mjOBJ_BODY, "Torso");
  ix.foot_body = {RequireId(m, mjOBJ_BODY, "LFoot"), RequireId(m, mjOBJ_BODY, "RFoot")};
  ix.sole_geom = {RequireId(m, mjOBJ_GEOM, "LSoleBox"), RequireId(m, mjOBJ_GEOM, "RSoleBox")};
  ix.floor_geom = RequireId(m, mjOBJ_GEOM, "floor");
  const int root = mj_name2id(m, mjOBJ_JOINT, "root");
  if (root >= 0) {
    ix.root_qpos_adr = m->jnt_qposadr[root];
    ix.root_dof_adr = m->jnt_dofadr[root];
  }
  ix.accelerometer_adr = SensorAddress(m, "accelerometer");
  ix.gyrometer_adr = SensorAddress(m, "gyrometer");
  return ix;
}

}  // namespace lipmwalk::sim
