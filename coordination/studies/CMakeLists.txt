# studies: work over many runs: training Approach 1's network (fitness modes, GA driver,
# checkpoints) and experiments at scale (the job list and runner, summaries, compare's text).
add_library(multinav_studies
  training.cpp
  experiment.cpp
  experiment_summary.cpp
  experiment_format.cpp)
target_include_directories(multinav_studies PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(multinav_studies PUBLIC multinav_coordination)
