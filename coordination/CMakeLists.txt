# coordination: conflicts, Strategies 1 and 2, partial coordination, decision rounds, routes around parked robots, the robot life cycle, the run loop and its report.
add_library(multinav_coordination
  interval_planner.cpp
  robot_lifecycle.cpp
  partial_coordination.cpp
  route.cpp
  run.cpp
  simulation.cpp
  report.cpp
  result_fields.cpp
  cost.cpp)
target_include_directories(multinav_coordination PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(multinav_coordination PUBLIC multinav_planners)
add_subdirectory(studies)
