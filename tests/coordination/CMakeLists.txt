# tests for coordination
# Approach 1 training (issue 3). training_bench times the pieces; it is not a test.
add_executable(training_bench training_bench.cpp)
target_link_libraries(training_bench PRIVATE multinav_coordination multinav_options)
multinav_add_test(training_test training_test.cpp LIBS multinav_coordination)
# Coordination and the run loop (issue 2).
multinav_add_test(coordination_test coordination_test.cpp LIBS multinav_coordination)
# Robustness (issue 6): golden report and training hashes across workers and build types, and
# invariants over degenerate random scenes.
multinav_add_test(determinism_test determinism_test.cpp LIBS multinav_coordination)
multinav_add_test(robustness_test robustness_test.cpp LIBS multinav_coordination)
# multinav compare's experiment library (issue 5).
multinav_add_test(experiment_test experiment_test.cpp LIBS multinav_coordination)
# The step API (issue 12): Simulation, which run_scene loops over.
multinav_add_test(simulation_test simulation_test.cpp LIBS multinav_coordination)
