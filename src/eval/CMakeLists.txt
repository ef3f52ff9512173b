# lipmwalk_eval: the evaluation protocol of paper section 4 in the simulator (apps/eval,
# `lipmwalk-eval`): speed ramps, CoM y-error, push searches, odometry courses, cost, and the
# report (metrics.json, report.md). Depends on lipmwalk_sim.
add_library(lipmwalk_eval STATIC
  ablation.cc
  balance_protocol.cc
  bootstrap.cc
  seed_stats.cc
  experiment.cc
  impulse_search.cc
  odometry_courses.cc
  odometry_error.cc
  population.cc
  protocol.cc
  report.cc
  run_pool.cc
  scenarios.cc
  sensitivity.cc
  soak.cc
  speed_ramp.cc)
target_include_directories(lipmwalk_eval PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
find_package(Threads REQUIRED)
target_link_libraries(lipmwalk_eval PUBLIC lipmwalk_sim lipmwalk_config PRIVATE Threads::Threads)
lipmwalk_warnings(lipmwalk_eval)
