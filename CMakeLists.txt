cmake_minimum_required(VERSION 3.22)
project(multinav VERSION 0.1.0 LANGUAGES CXX)

# multinav: coordinated motion planning of many wheeled robots (Hui's NN / Ge-Cui PFM planners),
# executed and verified in Box2D, rendered off-screen with OSMesa.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MULTINAV_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(MULTINAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MULTINAV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MULTINAV_BUILD_BENCH "Build the Google Benchmark target (not run by ctest)" ON)
option(MULTINAV_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# OFF: the core libraries only (scenes, engine, planners, coordination) and their tests, with no
# OSMesa, cairo or stb headers needed: no renderer, no viewer, no `multinav` program, no Python.
option(MULTINAV_RENDER "Build the renderer, the viewer and the tools" ON)
# The Python module (tools/python), built when pybind11 and Python are found. Not under the
# sanitizers or the fuzz build: an ASan-instrumented module cannot be loaded by a plain python3.
option(MULTINAV_PYTHON "Build the Python bindings when pybind11 is found" ON)
if(MULTINAV_PYTHON AND MULTINAV_RENDER AND NOT MULTINAV_SANITIZE AND NOT MULTINAV_BUILD_FUZZ)
  set(MULTINAV_WITH_PYTHON ON)
  # The static libraries are linked into the module, a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
else()
  set(MULTINAV_WITH_PYTHON OFF)
endif()

# Every target gets the same warnings; floating-point contraction is off so that Release and Debug,
# gcc and clang, compute the same numbers (reports must be byte-identical across build types).
add_library(multinav_options INTERFACE)
target_compile_options(multinav_options INTERFACE -Wall -Wextra -ffp-contract=off)
if(MULTINAV_WERROR)
  target_compile_options(multinav_options INTERFACE -Werror)
endif()
# GCC 12's -Wrestrict fires falsely inside libstdc++'s std::string operator+ (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(multinav_options INTERFACE -Wno-restrict)
endif()
if(MULTINAV_SANITIZE)
  # -O1: at -O0 (Debug) Eigen's expression templates make the Box2D scene tests run some 200x
  # slower than Release (coordination_test 450 s, orca_lp_test past 30 minutes); -O1 keeps the
  # asserts of a Debug build and the sanitizers' exact reports at a fraction of that. -g1: line
  # tables are all a sanitizer's stack trace needs, and full debug info slows the build.
  target_compile_options(multinav_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                    -fno-sanitize-recover=undefined -O1 -g1)
  target_link_options(multinav_options INTERFACE -fsanitize=address,undefined)
endif()
if(MULTINAV_BUILD_FUZZ)
  # Coverage for libFuzzer in every library, plus ASan/UBSan so that memory errors and undefined
  # behaviour are findings (tests/fuzz, docs/robustness.md).
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MULTINAV_BUILD_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  target_compile_options(multinav_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                                                    -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(multinav_options INTERFACE -fsanitize=address,undefined)
endif()

find_package(box2d 2.4 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.0 REQUIRED)
find_package(Threads REQUIRED)
# MPI (Debian: libopenmpi-dev, openmpi-bin) for `mpirun -n K multinav compare|train`: AUTO uses
# it when found, ON requires it, OFF builds without (the commands then run in one process).
set(MULTINAV_MPI AUTO CACHE STRING "Build with MPI: AUTO, ON or OFF")
set_property(CACHE MULTINAV_MPI PROPERTY STRINGS AUTO ON OFF)
# The C API only (no deprecated C++ bindings).
set(MPI_CXX_SKIP_MPICXX ON)
set(MULTINAV_HAVE_MPI OFF)
if(MULTINAV_MPI STREQUAL "ON")
  find_package(MPI REQUIRED COMPONENTS CXX)
  set(MULTINAV_HAVE_MPI ON)
elseif(MULTINAV_MPI STREQUAL "AUTO")
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(MULTINAV_HAVE_MPI ON)
  endif()
elseif(NOT MULTINAV_MPI STREQUAL "OFF")
  message(FATAL_ERROR "MULTINAV_MPI must be AUTO, ON or OFF, not ${MULTINAV_MPI}")
endif()
message(STATUS "multinav: MPI ${MULTINAV_HAVE_MPI}")

# Before the subdirectories: tools/python adds its pytest suite to ctest.
if(MULTINAV_BUILD_TESTS)
  enable_testing()
endif()

# One rule for every library of the project: its sources, the project root as the include
# directory while building (so every header is included as "engine/world.hpp"; installed consumers
# get include/multinav instead, see scenes/foundation), and its dependencies.
#   multinav_add_library(NAME SOURCES a.cpp ... [PUBLIC dep ...] [PRIVATE dep ...])
function(multinav_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(${name} ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  if(ARG_PUBLIC)
    target_link_libraries(${name} PUBLIC ${ARG_PUBLIC})
  endif()
  if(ARG_PRIVATE)
    target_link_libraries(${name} PRIVATE ${ARG_PRIVATE})
  endif()
endfunction()

# Core (no OSMesa anywhere below render): foundation (scenes/foundation), scenes, engine <-
# planners <- coordination <- studies (coordination/studies).
add_subdirectory(scenes)
add_subdirectory(engine)
add_subdirectory(planners)
add_subdirectory(coordination)
if(MULTINAV_RENDER)
  add_subdirectory(render)
  add_subdirectory(tools)
endif()

# The C++ package (issue 12): `cmake --install` puts the headers under include/multinav/, the
# libraries under lib/, the `multinav` program under bin/, and lib/cmake/multinav/ holds the
# config with the targets multinav::core (foundation, scenes, engine, planners, coordination,
# studies) and multinav::render (the renderer; OSMesa and cairo are opened at run time).
# tests/consumer is a project built against it.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
add_library(multinav_core INTERFACE)
target_link_libraries(multinav_core INTERFACE multinav_studies)
set_target_properties(multinav_core PROPERTIES EXPORT_NAME core)
foreach(_lib foundation scenes engine planners coordination studies)
  set_target_properties(multinav_${_lib} PROPERTIES EXPORT_NAME ${_lib})
endforeach()
set(MULTINAV_INSTALL_TARGETS multinav_core multinav_foundation multinav_scenes multinav_engine
                             multinav_planners multinav_coordination multinav_studies)
if(MULTINAV_RENDER)
  set_target_properties(multinav_report PROPERTIES EXPORT_NAME report)
  set_target_properties(multinav_render PROPERTIES EXPORT_NAME render)
  set_target_properties(multinav_stb PROPERTIES EXPORT_NAME stb)
  list(APPEND MULTINAV_INSTALL_TARGETS multinav_report multinav_render multinav_stb)
endif()
install(TARGETS ${MULTINAV_INSTALL_TARGETS} EXPORT multinavTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The `multinav` program goes to bin/ (its own component, so a test can install it alone).
if(MULTINAV_RENDER)
  install(TARGETS multinav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT program)
endif()
set(_multinav_header_dirs scenes scenes/foundation engine planners coordination coordination/studies)
if(MULTINAV_RENDER)
  list(APPEND _multinav_header_dirs render)
endif()
foreach(_dir ${_multinav_header_dirs})
  file(GLOB _headers ${_dir}/*.hpp)
  install(FILES ${_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/multinav/${_dir})
endforeach()
set(MULTINAV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/multinav)
install(EXPORT multinavTargets NAMESPACE multinav:: DESTINATION ${MULTINAV_CMAKE_DIR})
configure_package_config_file(multinavConfig.cmake.in
  ${PROJECT_BINARY_DIR}/multinavConfig.cmake INSTALL_DESTINATION ${MULTINAV_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/multinavConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/multinavConfig.cmake
              ${PROJECT_BINARY_DIR}/multinavConfigVersion.cmake DESTINATION ${MULTINAV_CMAKE_DIR})

if(MULTINAV_BUILD_TESTS)
  add_subdirectory(tests)
elseif(MULTINAV_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
