# Two executables, so that commands without learning start without LibTorch (0.6-1 s to
# load): socnav runs every command and hands the learning ones to socnav-learn.

# what both share: the root options, the command checks and the error mapping, and
# collection (a command of socnav, a stage of socnav-learn's tour)
add_library(socnav_front_end STATIC front_end.cpp cmd_collect.cpp)
target_include_directories(socnav_front_end PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(socnav_front_end PRIVATE SOCNAV_DEFAULT_CONFIGS="${PROJECT_SOURCE_DIR}/configs")
target_link_libraries(socnav_front_end PUBLIC socnav::collect socnav::dist CLI11::CLI11 spdlog::spdlog PRIVATE socnav_warnings)

add_executable(socnav main.cpp cmd_crowds.cpp cmd_crowds_calibrate.cpp cmd_dataset.cpp cmd_render.cpp cmd_scenarios.cpp cmd_simulate.cpp cmd_view.cpp
                      episode_ending.cpp)
target_link_libraries(socnav PRIVATE socnav_front_end socnav::crowds socnav::data socnav::eval socnav::expert socnav::sensors
                                     socnav::sim socnav::view socnav_warnings)
# record only the libraries that the commands here call into: the modules are static and
# carry their dependencies' whole link lines (Cairo for the figures, which no command here draws)
target_link_options(socnav PRIVATE LINKER:--as-needed)

add_executable(socnav-learn main_learn.cpp cmd_tour.cpp cmd_evaluate.cpp cmd_export.cpp cmd_gail.cpp cmd_pipeline.cpp
                            cmd_train.cpp trained_platform.cpp)
target_link_libraries(socnav-learn PRIVATE socnav_front_end socnav::deploy socnav::gail socnav::learn socnav::rollout socnav::eval socnav::expert socnav::sim
                                           socnav_warnings)
# socnav runs socnav-learn from its own folder: building one builds both
add_dependencies(socnav socnav-learn)
socnav_unity_group(socnav-learn torch cmd_gail.cpp cmd_pipeline.cpp cmd_train.cpp trained_platform.cpp)
