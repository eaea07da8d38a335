# The ranks of a run: MPI when CMake finds it (Debian's OpenMPI), else the single process.
socnav_module(dist
  SOURCES communicator.cpp
  DEPENDS socnav::core)
if(SOCNAV_MPI)
  target_compile_definitions(socnav_dist PRIVATE SOCNAV_WITH_MPI)
  target_link_libraries(socnav_dist PRIVATE MPI::MPI_C)
endif()
