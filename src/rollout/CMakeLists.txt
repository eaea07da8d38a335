# The closed loop: policies driving the robot from its own camera (sim, sensors, expert, learn).
socnav_module(rollout
  SOURCES dwa.cpp engine.cpp generator_policy.cpp orca.cpp planners.cpp policies.cpp ranks.cpp seed_sets.cpp torchscript_policy.cpp
  DEPENDS socnav::sim socnav::sensors socnav::dist
  PRIVATE_DEPENDS socnav::expert socnav::learn Threads::Threads)
