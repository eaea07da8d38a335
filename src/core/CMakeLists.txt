set(git_commit_source ${CMAKE_CURRENT_BINARY_DIR}/git_commit.cpp)
add_custom_target(socnav_git_commit
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${git_commit_source}
                          -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
                  BYPRODUCTS ${git_commit_source}
                  COMMENT "" VERBATIM)
socnav_module(core
  SOURCES config.cpp csv.cpp error.cpp io.cpp json.cpp names.cpp output.cpp rng.cpp sectioned_file.cpp text.cpp version.cpp ${git_commit_source}
  DEPENDS Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPENDS yaml-cpp)
add_dependencies(socnav_core socnav_git_commit)
target_compile_definitions(socnav_core PRIVATE SOCNAV_VERSION="${PROJECT_VERSION}")
