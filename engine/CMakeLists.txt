# engine: segment kinematics, spatial index and critical-robot geometry, and the Box2D world that executes and verifies motion.
multinav_add_library(multinav_engine
  SOURCES trajectory.cpp
          spatial_grid.cpp
          critical.cpp
          world.cpp
          targets_ahead.cpp
          sample_hand_over.cpp
  PUBLIC multinav_scenes box2d::box2d)
