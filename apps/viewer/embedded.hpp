#pragma once
// The files `spacedyn view` embeds in its page, compiled in by cmake/EmbedFile.cmake: Debian's
// three.js (libjs-three) and its OrbitControls, and the page's own template, script and style
// (apps/viewer/).
#include <string_view>

namespace spacedyn::cli::embedded {

std::string_view three_js();           ///< three.min.js (r111, defines the global THREE)
std::string_view orbit_controls_js();  ///< examples/js/controls/OrbitControls.js
std::string_view viewer_html();        ///< apps/viewer/viewer.html, the page with its markers
std::string_view viewer_js();          ///< apps/viewer/viewer.js
std::string_view viewer_css();         ///< apps/viewer/viewer.css

}  // namespace spacedyn::cli::embedded
