add_executable(socnav main.cpp cmd_collect.cpp cmd_dataset.cpp cmd_demo.cpp cmd_render.cpp cmd_scenarios.cpp
                      cmd_simulate.cpp cmd_train.cpp)
target_compile_definitions(socnav PRIVATE SOCNAV_DEFAULT_CONFIGS="${PROJECT_SOURCE_DIR}/configs")
target_link_libraries(socnav PRIVATE socnav::collect socnav::data socnav::learn socnav::eval socnav::expert socnav::sensors socnav::sim CLI11::CLI11 spdlog::spdlog
                                     socnav_warnings)
