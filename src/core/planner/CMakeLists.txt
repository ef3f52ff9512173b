target_sources(lipmwalk PRIVATE step_planner.cc target_walk.cc)
