# tests for engine: kinematics, neighbour search and critical robots, the Box2D world and its target and sample hand-overs.
multinav_add_test(engine_trajectory_test trajectory_test.cpp LIBS multinav_engine)
multinav_add_test(engine_critical_test critical_test.cpp LIBS multinav_engine)
multinav_add_test(engine_world_test world_test.cpp LIBS multinav_engine)
multinav_add_test(engine_targets_ahead_test targets_ahead_test.cpp LIBS multinav_engine)
multinav_add_test(engine_sample_hand_over_test sample_hand_over_test.cpp LIBS multinav_engine)
