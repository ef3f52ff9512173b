lipmwalk_add_test(NAME com_kalman_test SOURCES com_kalman_test.cc LIBS lipmwalk)
lipmwalk_add_test(NAME orientation_filter_test SOURCES orientation_filter_test.cc LIBS lipmwalk)
lipmwalk_add_test(NAME gyro_odometry_test SOURCES gyro_odometry_test.cc LIBS lipmwalk)
lipmwalk_add_test(NAME slow_loop_test SOURCES slow_loop_test.cc LIBS lipmwalk)
