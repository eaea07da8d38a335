# socnav view: the replay viewer (an evaluation's episodes, their camera frames rendered
# again, served over HTTP by cpp-httplib or exported as one page).
set(view_assets ${CMAKE_CURRENT_SOURCE_DIR}/assets/index.html ${CMAKE_CURRENT_SOURCE_DIR}/assets/viewer.js
                ${CMAKE_CURRENT_SOURCE_DIR}/assets/viewer.css)
# the script takes the list joined by '|': a custom command's arguments split at ';'
list(JOIN view_assets "|" view_asset_list)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/view_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/view_assets.cpp -DINPUTS=${view_asset_list}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  DEPENDS ${view_assets} ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  COMMENT "Embedding the viewer page"
  VERBATIM)
socnav_module(view
  SOURCES evaluated_run.cpp export_page.cpp gate.cpp server.cpp ${CMAKE_CURRENT_BINARY_DIR}/view_assets.cpp
  DEPENDS socnav::core
  PRIVATE_DEPENDS socnav::eval socnav::sensors socnav::sim nlohmann_json::nlohmann_json PkgConfig::HTTPLIB
                  Threads::Threads)
