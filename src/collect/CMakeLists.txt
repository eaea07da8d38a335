socnav_module(collect
  SOURCES collector.cpp
  DEPENDS socnav::sim socnav::dist
  PRIVATE_DEPENDS socnav::sensors socnav::expert socnav::data Threads::Threads)
target_compile_definitions(socnav_collect PRIVATE SOCNAV_VERSION="${PROJECT_VERSION}"
                                                  SOCNAV_GIT_COMMIT="${SOCNAV_GIT_COMMIT}")
