# socnav_module(NAME SOURCES ... DEPENDS ...): one library per module, socnav::NAME,
# public headers under include/socnav/NAME.
function(socnav_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(socnav_${name} ${ARG_SOURCES})
  add_library(socnav::${name} ALIAS socnav_${name})
  target_include_directories(socnav_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include
                                            PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(socnav_${name} PUBLIC ${ARG_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS} socnav_warnings)
  if(SOCNAV_PYTHON_MODULE)
    set_target_properties(socnav_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
endfunction()

# socnav_unity_group(TARGET GROUP SOURCES...): compiles these sources of TARGET as one
# translation unit (CMake's unity build, group mode). Parsing LibTorch's headers takes about
# 20 s of a unit's 25-40 s, once per unit, so the sources that include them share it. Two
# groups per target keep -j2 busy; sources in no group compile alone.
function(socnav_unity_group target group)
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  set_source_files_properties(${ARGN} TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP ${target}_${group})
endfunction()
