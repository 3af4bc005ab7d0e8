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
  target_compile_options(multinav_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                    -fno-sanitize-recover=undefined)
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

# Core (no OSMesa anywhere below render): scenes, engine <- planners <- coordination.
add_subdirectory(scenes)
add_subdirectory(engine)
add_subdirectory(planners)
add_subdirectory(coordination)
add_subdirectory(render)
add_subdirectory(tools)

if(MULTINAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(MULTINAV_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
