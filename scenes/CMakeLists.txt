add_subdirectory(foundation)

# scenes: the scene format (parse, validate, write), parameters and presets, random, crowd and built-in scenes.
multinav_add_library(multinav_scenes
  SOURCES params.cpp
          robot_model.cpp
          scene_io.cpp
          scene_validate.cpp
          random_scene.cpp
          crowd_scenes.cpp
          builtin_scenes.cpp
  PUBLIC multinav_foundation nlohmann_json::nlohmann_json)
