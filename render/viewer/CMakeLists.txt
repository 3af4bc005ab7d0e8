# multinav_viewer: the self-contained HTML viewer. The page's files are inlined at build time (their
# bytes become a generated .cpp, as planners/ embeds the network), so the binary needs no path and
# the page source stays readable and linted (eslint, see package.json here). No OSMesa.
# The page's scripts, in the order page.html runs them (each one's /*@name@*/ slot there): the
# data model first, the entry point that wires the others together last.
set(_viewer_scripts model.js state.js timeline.js drawing.js tables.js viewer.js)
set(_viewer_assets viewer.css ${_viewer_scripts})

function(_viewer_bytes file out_var)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
  file(READ ${file} _hex HEX)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," _bytes "${_hex}")
  set(${out_var} "${_bytes}" PARENT_SCOPE)
endfunction()

_viewer_bytes(${CMAKE_CURRENT_SOURCE_DIR}/page.html VIEWER_PAGE_BYTES)
set(VIEWER_ASSET_ARRAYS "")
set(VIEWER_ASSET_TABLE "")
set(_index 0)
foreach(_asset IN LISTS _viewer_assets)
  _viewer_bytes(${CMAKE_CURRENT_SOURCE_DIR}/${_asset} _bytes)
  string(APPEND VIEWER_ASSET_ARRAYS "constexpr unsigned char kAsset${_index}[] = {${_bytes} 0};\n")
  string(APPEND VIEWER_ASSET_TABLE "{\"${_asset}\", text_of(kAsset${_index}, sizeof kAsset${_index})},\n")
  math(EXPR _index "${_index} + 1")
endforeach()
configure_file(viewer_assets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp @ONLY)

add_library(multinav_viewer viewer.cpp ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp)
target_include_directories(multinav_viewer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(multinav_viewer PUBLIC multinav_report PRIVATE multinav_options ZLIB::ZLIB)
