# tests for scenes: parameters, the arena's wall rule, scene files (parse, validate, write),
# generated and built-in scenes.
multinav_add_test(scenes_params_test params_test.cpp LIBS multinav_scenes)
multinav_add_test(scenes_parse_test scene_parse_test.cpp LIBS multinav_scenes)
multinav_add_test(scenes_validate_test scene_validate_test.cpp LIBS multinav_scenes)
multinav_add_test(scenes_random_test random_scene_test.cpp LIBS multinav_scenes)
multinav_add_test(scenes_crowd_test crowd_scenes_test.cpp LIBS multinav_scenes)
multinav_add_test(scenes_builtin_test builtin_scenes_test.cpp LIBS multinav_scenes)
multinav_add_test(scenes_arena_test arena_test.cpp LIBS multinav_scenes)
add_subdirectory(foundation)
multinav_add_test(scenes_robot_model_test robot_model_test.cpp LIBS multinav_scenes)
