# coordination: conflicts, Strategies 1 and 2, partial coordination, decision rounds, the run loop and its report.
add_library(multinav_coordination
  interval_planner.cpp
  partial_coordination.cpp
  run.cpp
  report.cpp
  cost.cpp)
target_include_directories(multinav_coordination PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(multinav_coordination PUBLIC multinav_planners)
# Training of Approach 1's network (issue 3): fitness modes, GA driver, checkpoints.
target_sources(multinav_coordination PRIVATE training.cpp)
# Experiments at scale (issue 5): jobs on a thread pool, summaries, multinav compare's output.
target_sources(multinav_coordination PRIVATE experiment.cpp)
