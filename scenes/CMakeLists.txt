# scenes: the scene format (parse, validate, write), parameters and presets, random and built-in scenes.
add_library(multinav_scenes
  params.cpp
  scene_io.cpp
  scene_validate.cpp
  random_scene.cpp
  builtin_scenes.cpp
  file_io.cpp)
target_include_directories(multinav_scenes PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(multinav_scenes PUBLIC $<BUILD_INTERFACE:multinav_options> Eigen3::Eigen
                                             nlohmann_json::nlohmann_json)
# Installed: headers under include/multinav/, included as "scenes/scene.hpp" (the layout the
# sources use) or <multinav/scenes/scene.hpp>; consumers get the same floating-point contraction.
target_include_directories(multinav_scenes INTERFACE $<INSTALL_INTERFACE:include/multinav>
                                                     $<INSTALL_INTERFACE:include>)
target_compile_options(multinav_scenes INTERFACE $<INSTALL_INTERFACE:-ffp-contract=off>)
