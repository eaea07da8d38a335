socnav_module(collect
  SOURCES collector.cpp
  DEPENDS socnav::sim socnav::dist
  PRIVATE_DEPENDS socnav::sensors socnav::expert socnav::data Threads::Threads)
