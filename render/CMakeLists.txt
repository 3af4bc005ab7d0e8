# render: off-screen OSMesa drawing (and cairo for PDF) of saved reports (path plots, frames, training curves); the core never includes it.
# libOSMesa and cairo are not linked: render/dynlib.hpp opens them (dlopen) on the first drawing,
# so that commands which draw nothing do not load LLVM, cairo and their dependencies at start-up
# (issue 12). Only their headers are used at build time. libOSMesa alone provides the GL entry
# points (libGL would make glGetString and friends dispatch through GLX and return NULL).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# libcairo2-dev: vector PDF of the display list (cairo's PDF surface, text through FreeType).
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-pdf cairo-ft freetype2)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
# libstb-dev: headers in <stb/...>, implementations (stb_truetype, stb_image) in libstb.
find_path(STB_INCLUDE_DIR stb/stb_truetype.h REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)
add_library(multinav_stb INTERFACE)
target_include_directories(multinav_stb SYSTEM INTERFACE ${STB_INCLUDE_DIR})
target_link_libraries(multinav_stb INTERFACE ${STB_LIBRARY})

# The report reader on its own, without OSMesa, so the HTML viewer (render/viewer) can use it.
multinav_add_library(multinav_report
  SOURCES report_view.cpp
          report_csv.cpp
  PUBLIC multinav_scenes nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:multinav_options>)

multinav_add_library(multinav_render
  SOURCES display_list.cpp
          font.cpp
          rasterizer.cpp
          png.cpp
          plot_common.cpp
          figure.cpp
          path_plot.cpp
          pdf.cpp
          frames.cpp
          training_plot.cpp
          outputs.cpp
          dynlib.cpp
  PUBLIC multinav_report multinav_scenes nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:multinav_options> ZLIB::ZLIB multinav_stb Threads::Threads ${CMAKE_DL_LIBS})
target_include_directories(multinav_render SYSTEM PRIVATE ${OSMESA_INCLUDE_DIRS} ${CAIRO_INCLUDE_DIRS})

# Timing table for the speed targets; not a test (run it by hand on a quiet machine).
add_executable(render_bench bench.cpp)
target_link_libraries(render_bench PRIVATE multinav_render multinav_options nlohmann_json::nlohmann_json)

# The interactive HTML viewer (issue 11): no OSMesa, only the report reader.
add_subdirectory(viewer)
