# tools: the thin `multinav` command-line program (parse arguments, call the libraries, print).
multinav_add_library(multinav_cli
  SOURCES cli_common.cpp
          run_setup.cpp
          admission.cpp
          cmd_run.cpp
          cmd_scene.cpp
          cmd_render.cpp
  PUBLIC multinav_studies multinav_render CLI11::CLI11)

add_executable(multinav main.cpp)
target_link_libraries(multinav PRIVATE multinav_cli)
# multinav train (issue 3).
target_sources(multinav_cli PRIVATE cmd_train.cpp)
# multinav compare (issue 5).
target_sources(multinav_cli PRIVATE cmd_compare.cpp)
# multinav view and run --view (issue 11): the HTML viewer, which needs no OSMesa.
target_sources(multinav_cli PRIVATE cmd_view.cpp)
# multinav export (issue 28): CSV tables of a report.
target_sources(multinav_cli PRIVATE cmd_export.cpp)
target_link_libraries(multinav_cli PUBLIC multinav_viewer)
# Python bindings (issue 12), when pybind11 is installed (Debian: pybind11-dev).
if(MULTINAV_WITH_PYTHON)
  # Debian's interpreter first: the python3-* packages (numpy, pytest, matplotlib) are installed
  # for it, and a version manager's python3 earlier on PATH lacks them. -DPython_EXECUTABLE=...
  # picks another one.
  if(NOT DEFINED Python_EXECUTABLE AND NOT DEFINED Python_ROOT_DIR)
    set(Python_ROOT_DIR /usr)
  endif()
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(pybind11_FOUND)
    set(MULTINAV_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
        "Where cmake --install puts the multinav Python package (relative to the prefix)")
    add_subdirectory(python)
  else()
    message(STATUS "multinav: pybind11 or Python not found, the Python module is not built")
  endif()
endif()
# Benchmarks (issue 5), not run by ctest.
if(MULTINAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
