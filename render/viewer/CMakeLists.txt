# multinav_viewer: the self-contained HTML viewer. The page's files are inlined at build time (their
# bytes become a generated .cpp, as planners/ embeds the network), so the binary needs no path and
# the page source stays readable and linted (eslint, see package.json here). No OSMesa.
set(_viewer_assets page.html viewer.js viewer.css)
foreach(_asset IN LISTS _viewer_assets)
  set(_file ${CMAKE_CURRENT_SOURCE_DIR}/${_asset})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_file})
  file(READ ${_file} _hex HEX)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," _bytes "${_hex}")
  string(REGEX REPLACE "[^a-z]" "_" _name "${_asset}")
  string(TOUPPER "${_name}" _name)
  string(REPLACE "PAGE_HTML" "PAGE" _name "${_name}")
  string(REPLACE "VIEWER_JS" "JS" _name "${_name}")
  string(REPLACE "VIEWER_CSS" "CSS" _name "${_name}")
  set(VIEWER_${_name}_BYTES "${_bytes}")
endforeach()
configure_file(viewer_assets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp @ONLY)

add_library(multinav_viewer viewer.cpp ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp)
target_include_directories(multinav_viewer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(multinav_viewer PUBLIC multinav_report PRIVATE multinav_options ZLIB::ZLIB)
