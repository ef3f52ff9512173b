target_sources(lipmwalk PRIVATE com_kalman.cc orientation_filter.cc gyro_odometry.cc slow_loop.cc)
