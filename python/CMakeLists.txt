# The Python module `socnav` (pybind11): VectorEnv over the simulator, its camera and the
# expert's labels, and load_policy. Built into ${CMAKE_BINARY_DIR}/python, which the tests
# (and a user's PYTHONPATH) point at.
pybind11_add_module(socnav_python MODULE src/module.cpp src/vector_env.cpp src/loaded_policy.cpp)
set_target_properties(socnav_python PROPERTIES OUTPUT_NAME socnav LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_include_directories(socnav_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(socnav_python PRIVATE SOCNAV_CONFIGS_DIR="${PROJECT_SOURCE_DIR}/configs"
                                                   SOCNAV_PYTHON_EXECUTABLE="${Python3_EXECUTABLE}")
target_link_libraries(socnav_python PRIVATE socnav::sim socnav::sensors socnav::expert socnav::eval socnav::rollout socnav::learn
                                            socnav::deploy Python3::NumPy socnav_warnings)
