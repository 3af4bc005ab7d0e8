// The page's source files, embedded at build time by render/viewer/CMakeLists.txt.
#pragma once

#include <string_view>

namespace multinav::viewer {

std::string_view page_html();
std::string_view viewer_js();
std::string_view viewer_css();

}  // namespace multinav::viewer
