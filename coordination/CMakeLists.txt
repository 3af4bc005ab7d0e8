# coordination: conflicts, Strategies 1 and 2, partial coordination, decision rounds, routes around parked robots, stepping aside in crowds, the robot life cycle, the run loop and its report.
multinav_add_library(multinav_coordination
  SOURCES interval_planner.cpp
          progress.cpp
          robot_lifecycle.cpp
          partial_coordination.cpp
          route.cpp
          step_aside.cpp
          run.cpp
          simulation.cpp
          report.cpp
          result_fields.cpp
          cost.cpp
  PUBLIC multinav_planners)
add_subdirectory(studies)
