# GAIL: the critic and TRPO of learn, sampling on the closed-loop engine of rollout.
socnav_module(gail
  SOURCES config.cpp returns.cpp trainer.cpp
  DEPENDS socnav::sim socnav::sensors socnav::learn
  PRIVATE_DEPENDS socnav::rollout Threads::Threads)
