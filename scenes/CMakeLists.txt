add_subdirectory(foundation)

# scenes: the scene format (parse, validate, write), parameters and presets, random and built-in scenes.
add_library(multinav_scenes
  params.cpp
  robot_model.cpp
  scene_io.cpp
  scene_validate.cpp
  random_scene.cpp
  builtin_scenes.cpp)
target_include_directories(multinav_scenes PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(multinav_scenes PUBLIC multinav_foundation nlohmann_json::nlohmann_json)
