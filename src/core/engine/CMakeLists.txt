target_sources(lipmwalk PRIVATE gait_geometry.cc phase_queue.cc posture.cc request_check.cc sense.cc
  push_reaction.cc capture_step.cc stability.cc swing_trajectory.cc walk_governor.cc walking_engine.cc
  turn_limit.cc)
