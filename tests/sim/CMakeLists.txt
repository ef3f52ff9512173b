# Simulation tests (label sim; the whole label runs in well under 2 minutes on 2 cores). Long runs
# are labelled eval and are left to `make eval`.
set(_sim_tests
  contact_test controller_factory_test delay_line_test json_test mjcf_test mujoco_model_test
  runner_test scenario_test robot_variation_test sensors_test servo_test simulator_test thermal_test
  timestep_test stand_controller_test video_test walk_scenarios_test sim_record_test
  excite_controller_test csv_format_test engine_stability_test push_reaction_sim_test
  odometry_sim_test slow_loop_sim_test turn_limit_sim_test capture_step_sim_test
  sideways_roll_fade_sim_test sole_tilt_sim_test)
foreach(_t IN LISTS _sim_tests)
  lipmwalk_add_test(NAME ${_t} SOURCES ${_t}.cc LIBS lipmwalk_sim LABELS sim)
endforeach()
# runner_test and scenario_test also run the command-line tool
add_dependencies(runner_test lipmwalk-sim)
add_dependencies(scenario_test lipmwalk-sim)

# Two independent implementations of the whole-body CoM: MuJoCo's and core/body/kinematics.h.
lipmwalk_add_test(NAME kinematics_crosscheck_test SOURCES kinematics_crosscheck_test.cc
  LIBS lipmwalk_sim LABELS sim)

lipmwalk_add_test(NAME sim_eval_test SOURCES sim_eval_test.cc LIBS lipmwalk_sim LABELS eval
  TIMEOUT 900)
