# foundation: what every module uses and none owns: 2-D geometry, the seeded random generator,
# atomic file IO and signals, the thread pool, CPU clocks, a point grid, and the input error type
# with the JSON reading every input file goes through, "did you mean" suggestions, the version.
# The version (scenes/foundation/version.hpp): the project's, plus `git describe` when the sources
# are a git checkout at configure time (reconfigure to refresh it).
set(MULTINAV_GIT_DESCRIBE "")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --tags --always
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE MULTINAV_GIT_DESCRIBE
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _git_result)
  if(NOT _git_result EQUAL 0)
    set(MULTINAV_GIT_DESCRIBE "")
  endif()
endif()
set(MULTINAV_VERSION_TEXT ${PROJECT_VERSION})
if(MULTINAV_GIT_DESCRIBE)
  set(MULTINAV_VERSION_TEXT "${PROJECT_VERSION} (git ${MULTINAV_GIT_DESCRIBE})")
endif()
configure_file(version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
multinav_add_library(multinav_foundation
  SOURCES file_io.cpp
          json_input.cpp
          parallel.cpp
          suggest.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  PUBLIC $<BUILD_INTERFACE:multinav_options> Eigen3::Eigen Threads::Threads nlohmann_json::nlohmann_json)
# Installed: headers under include/multinav/, included as "scenes/scene.hpp" (the layout the
# sources use) or <multinav/scenes/scene.hpp>; consumers get the same floating-point contraction.
target_include_directories(multinav_foundation INTERFACE $<INSTALL_INTERFACE:include/multinav>
                                                         $<INSTALL_INTERFACE:include>)
target_compile_options(multinav_foundation INTERFACE $<INSTALL_INTERFACE:-ffp-contract=off>)
