# foundation: what every module uses and none owns: 2-D geometry, the seeded random generator,
# atomic file IO and signals, the thread pool, CPU clocks, a point grid, and the input error type
# with the JSON reading every input file goes through.
add_library(multinav_foundation
  file_io.cpp
  json_input.cpp
  parallel.cpp)
target_include_directories(multinav_foundation PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(multinav_foundation PUBLIC $<BUILD_INTERFACE:multinav_options> Eigen3::Eigen
                                                 Threads::Threads nlohmann_json::nlohmann_json)
# Installed: headers under include/multinav/, included as "scenes/scene.hpp" (the layout the
# sources use) or <multinav/scenes/scene.hpp>; consumers get the same floating-point contraction.
target_include_directories(multinav_foundation INTERFACE $<INSTALL_INTERFACE:include/multinav>
                                                         $<INSTALL_INTERFACE:include>)
target_compile_options(multinav_foundation INTERFACE $<INSTALL_INTERFACE:-ffp-contract=off>)
