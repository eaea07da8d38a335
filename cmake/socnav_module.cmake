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
