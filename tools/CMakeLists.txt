# tools: the thin `multinav` command-line program (parse arguments, call the libraries, print).
add_library(multinav_cli
  cli_common.cpp
  run_setup.cpp
  cmd_run.cpp
  cmd_scene.cpp
  cmd_render.cpp)
target_include_directories(multinav_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(multinav_cli PUBLIC multinav_coordination multinav_render CLI11::CLI11)

add_executable(multinav main.cpp)
target_link_libraries(multinav PRIVATE multinav_cli)
# multinav train (issue 3).
target_sources(multinav_cli PRIVATE cmd_train.cpp)
# multinav compare (issue 5).
target_sources(multinav_cli PRIVATE cmd_compare.cpp)
# multinav view and run --view (issue 11): the HTML viewer, which needs no OSMesa.
target_sources(multinav_cli PRIVATE cmd_view.cpp)
target_link_libraries(multinav_cli PUBLIC multinav_viewer)
# Benchmarks (issue 5), not run by ctest.
if(MULTINAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
