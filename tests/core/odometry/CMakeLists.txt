lipmwalk_add_test(NAME odometry_model_test SOURCES odometry_model_test.cc LIBS lipmwalk)
lipmwalk_add_test(NAME heading_hold_test SOURCES heading_hold_test.cc LIBS lipmwalk)
