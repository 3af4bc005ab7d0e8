# studies: work over many runs: training Approach 1's network (fitness modes, GA driver,
# checkpoints) and experiments at scale (jobs on the thread pool, summaries, compare's tables).
add_library(multinav_studies
  training.cpp
  experiment.cpp)
target_include_directories(multinav_studies PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(multinav_studies PUBLIC multinav_coordination)
