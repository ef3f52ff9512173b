target_sources(lipmwalk PRIVATE odometry_model.cc heading_hold.cc)
