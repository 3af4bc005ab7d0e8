// The page's source files, embedded at build time by render/viewer/CMakeLists.txt.
#pragma once

#include <span>
#include <string_view>

namespace multinav::viewer {

/// One file the page inlines: page.html has a /*@name@*/ slot for it.
struct PageAsset {
  std::string_view name;  ///< e.g. "viewer.css", "drawing.js"
  std::string_view text;
};

/// The page's template (render/viewer/page.html).
std::string_view page_html();
/// Its style and scripts, in the order the page runs them.
std::span<const PageAsset> page_assets();

}  // namespace multinav::viewer
