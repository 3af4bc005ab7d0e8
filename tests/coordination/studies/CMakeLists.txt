# tests for studies
# Approach 1 training (issue 3). training_bench times the pieces; it is not a test.
add_executable(training_bench training_bench.cpp)
target_link_libraries(training_bench PRIVATE multinav_studies multinav_options)
multinav_add_test(training_test training_test.cpp LIBS multinav_studies)
# multinav compare's experiment library (issue 5).
multinav_add_test(experiment_test experiment_test.cpp LIBS multinav_studies)
# The shared input reader across scene, network and checkpoint files (issue 16).
multinav_add_test(input_files_test input_files_test.cpp LIBS multinav_studies)
# The ranks of an MPI job (issue 27): one process, and under mpirun -n 3 when MPI is found.
multinav_add_test(rank_group_test rank_group_test.cpp LIBS multinav_studies)
multinav_add_mpi_test(rank_group_mpi_test rank_group_test)
multinav_add_test(experiment_ranks_test experiment_ranks_test.cpp LIBS multinav_studies)
multinav_add_mpi_test(experiment_ranks_mpi_test experiment_ranks_test)
