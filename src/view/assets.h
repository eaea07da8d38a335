#pragma once
// The viewer page's files (src/view/assets/), compiled in by cmake/embed_assets.cmake.

#include <string_view>

namespace socnav::view::assets {

extern const std::string_view index_html, viewer_js, viewer_css;

}  // namespace socnav::view::assets
