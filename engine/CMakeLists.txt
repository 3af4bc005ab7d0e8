# engine: segment kinematics, spatial index and critical-robot geometry, and the Box2D world that executes and verifies motion.
add_library(multinav_engine
  trajectory.cpp
  spatial_grid.cpp
  critical.cpp
  world.cpp
  targets_ahead.cpp
  sample_hand_over.cpp)
target_include_directories(multinav_engine PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(multinav_engine PUBLIC multinav_scenes box2d::box2d)
