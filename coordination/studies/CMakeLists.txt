# studies: work over many runs: training Approach 1's network (fitness modes, GA driver,
# checkpoints) and experiments at scale (the job list and runner, summaries, compare's text).
multinav_add_library(multinav_studies
  SOURCES training.cpp
          experiment.cpp
          experiment_summary.cpp
          experiment_format.cpp
          experiment_ranks.cpp
          rank_group.cpp
  PUBLIC multinav_coordination)
# The ranks of `mpirun -n K`: the MPI calls are in rank_group_mpi.cpp alone, linked privately, so
# nothing else includes mpi.h and a build without MPI has the same interface (one process).
if(MULTINAV_HAVE_MPI)
  target_sources(multinav_studies PRIVATE rank_group_mpi.cpp)
  target_link_libraries(multinav_studies PRIVATE MPI::MPI_CXX)
else()
  target_sources(multinav_studies PRIVATE rank_group_local_only.cpp)
endif()
