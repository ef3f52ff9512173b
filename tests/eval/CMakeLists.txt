# Evaluation tests. The protocol's pure logic (label unit); scenarios, runs, the report and the
# runner's additions for in-process callers (label sim); the protocol on a reduced set and
# `lipmwalk-eval --quick` end to end (label eval_quick: the quick run takes well under 4 minutes on
# 2 cores).
foreach(_t ablation_test bootstrap_test seed_stats_test experiment_test impulse_search_test odometry_courses_test odometry_error_test population_test sensitivity_test
    speed_ramp_test)
  lipmwalk_add_test(NAME ${_t} SOURCES ${_t}.cc LIBS lipmwalk_eval)
endforeach()
foreach(_t report_test run_pool_test runner_window_test scenarios_test soak_test)
  lipmwalk_add_test(NAME ${_t} SOURCES ${_t}.cc LIBS lipmwalk_eval LABELS sim)
endforeach()
lipmwalk_add_test(NAME protocol_test SOURCES protocol_test.cc LIBS lipmwalk_eval
  LABELS eval_quick TIMEOUT 600)
lipmwalk_add_test(NAME eval_quick_test SOURCES eval_quick_test.cc LIBS yaml-cpp
  LABELS eval_quick TIMEOUT 600)
add_dependencies(eval_quick_test lipmwalk-eval)
lipmwalk_add_test(NAME eval_args_test SOURCES eval_args_test.cc)
add_dependencies(eval_args_test lipmwalk-eval)
# issue 12's balance measurement: its logic (unit), and a tiny measurement end to end (sim)
lipmwalk_add_test(NAME balance_protocol_test SOURCES balance_protocol_test.cc LIBS lipmwalk_eval)
lipmwalk_add_test(NAME balance_sim_test SOURCES balance_sim_test.cc LIBS lipmwalk_eval yaml-cpp
  LABELS sim)
