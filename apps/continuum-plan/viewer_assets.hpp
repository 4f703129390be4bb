/// @file viewer_assets.hpp
/// The files compiled into continuum-plan for the viewer page (cmake/ViewerAssets.cmake
/// generates their definitions from Debian's libjs-three and apps/continuum-plan/viewer/).
#pragma once

#include <string_view>

namespace cli::viewer_assets {

extern const std::string_view three_js;           ///< three.min.js (libjs-three)
extern const std::string_view orbit_controls_js;  ///< examples/js/controls/OrbitControls.js
/// examples/js/lines/: wide lines (WebGL draws GL lines 1 pixel wide), in dependency order
extern const std::string_view line_segments_geometry_js;
extern const std::string_view line_geometry_js;
extern const std::string_view line_material_js;
extern const std::string_view line_segments2_js;
extern const std::string_view line2_js;
extern const std::string_view page_html;  ///< viewer/page.html, the page's template
extern const std::string_view page_css;   ///< viewer/viewer.css
extern const std::string_view page_js;    ///< viewer/viewer.js

}  // namespace cli::viewer_assets
