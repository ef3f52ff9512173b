lipmwalk_add_test(NAME step_planner_test SOURCES step_planner_test.cc LIBS lipmwalk)
lipmwalk_add_test(NAME speed_region_test SOURCES speed_region_test.cc LIBS lipmwalk)
lipmwalk_add_test(NAME target_walk_test SOURCES target_walk_test.cc LIBS lipmwalk)
