# lipmwalk_sim: the MuJoCo 2.2.2 harness around the engine (model generation, servo and sensor
# models, latency, scenarios, the runner and offscreen video). Depends on lipmwalk, MuJoCo,
# yaml-cpp and EGL (headless rendering through EGL surfaceless with Mesa, no X server).
find_package(OpenGL REQUIRED COMPONENTS EGL)

add_library(lipmwalk_sim STATIC
  controller_factory.cc
  engine_controller.cc
  excite_controller.cc
  json.cc
  mjcf.cc
  mujoco_model.cc
  robot_variation.cc
  runner.cc
  sim_record.cc
  scenario.cc
  sensors.cc
  servo.cc
  thermal.cc
  simulator.cc
  stand_controller.cc
  video.cc)
target_include_directories(lipmwalk_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
target_link_libraries(lipmwalk_sim PUBLIC lipmwalk lipmwalk_config lipmwalk_record mujoco::mujoco yaml-cpp PRIVATE OpenGL::EGL)
lipmwalk_warnings(lipmwalk_sim)
