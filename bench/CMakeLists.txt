add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE socnav::sim socnav::expert benchmark::benchmark socnav_warnings)
target_compile_definitions(sim_bench PRIVATE SOCNAV_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs")

add_executable(sensor_bench sensor_bench.cpp)
target_link_libraries(sensor_bench PRIVATE socnav::sensors benchmark::benchmark socnav_warnings)
target_compile_definitions(sensor_bench PRIVATE SOCNAV_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs")

add_executable(collect_bench collect_bench.cpp)
target_link_libraries(collect_bench PRIVATE socnav::collect benchmark::benchmark socnav_warnings)
target_compile_definitions(collect_bench PRIVATE SOCNAV_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs")

add_executable(learn_bench learn_bench.cpp)
target_link_libraries(learn_bench PRIVATE socnav::learn socnav::data benchmark::benchmark socnav_warnings)

add_executable(rollout_bench rollout_bench.cpp)
target_link_libraries(rollout_bench PRIVATE socnav::rollout benchmark::benchmark socnav_warnings)
target_compile_definitions(rollout_bench PRIVATE SOCNAV_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs")

add_executable(trpo_bench trpo_bench.cpp)
target_link_libraries(trpo_bench PRIVATE socnav::learn benchmark::benchmark socnav_warnings)

add_executable(deploy_bench deploy_bench.cpp)
target_link_libraries(deploy_bench PRIVATE socnav::deploy socnav::learn benchmark::benchmark socnav_warnings)
target_compile_definitions(deploy_bench PRIVATE SOCNAV_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs")

add_executable(view_bench view_bench.cpp)
target_link_libraries(view_bench PRIVATE socnav::view benchmark::benchmark PkgConfig::HTTPLIB Threads::Threads socnav_warnings)
target_compile_definitions(view_bench PRIVATE SOCNAV_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs"
                                              SOCNAV_BINARY="$<TARGET_FILE:socnav>")
add_dependencies(view_bench socnav socnav-learn)

# end-to-end over ROS 1 (bench/ros_latency.sh runs it)
if(ROSCPP_FOUND)
  add_executable(ros_latency ros_latency.cpp)
  target_link_libraries(ros_latency PRIVATE socnav::deploy socnav::learn socnav::sensors PkgConfig::ROSCPP socnav_warnings)
  target_compile_definitions(ros_latency PRIVATE SOCNAV_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs")
endif()

# built by `make bench`, not by `make build` (the tests and the main job do not need them)
set(SOCNAV_BENCHMARKS sim_bench sensor_bench collect_bench learn_bench rollout_bench trpo_bench deploy_bench view_bench)
if(ROSCPP_FOUND)
  list(APPEND SOCNAV_BENCHMARKS ros_latency)
endif()
set_target_properties(${SOCNAV_BENCHMARKS} PROPERTIES EXCLUDE_FROM_ALL TRUE)
add_custom_target(benchmarks DEPENDS ${SOCNAV_BENCHMARKS})
