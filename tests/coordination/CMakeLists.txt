# tests for coordination
# Coordination and the run loop (issue 2).
multinav_add_test(coordination_test coordination_test.cpp LIBS multinav_coordination)
# Robustness (issue 6): golden report and training hashes across workers and build types, and
# invariants over degenerate random scenes.
multinav_add_test(determinism_test determinism_test.cpp LIBS multinav_studies)
multinav_add_test(robustness_test robustness_test.cpp LIBS multinav_coordination)
# The step API (issue 12): Simulation, which run_scene loops over.
multinav_add_test(simulation_test simulation_test.cpp LIBS multinav_coordination)
# The robot life cycle (issue 16): courses from phases, phases after an interval.
multinav_add_test(robot_lifecycle_test robot_lifecycle_test.cpp LIBS multinav_coordination)
# Routes around parked robots (issue 9).
multinav_add_test(route_test route_test.cpp LIBS multinav_coordination)
# The run's summary field table (issue 22): the report, compare and Python walk it.
multinav_add_test(result_fields_test result_fields_test.cpp LIBS multinav_coordination)
add_subdirectory(studies)
# Mixed fleets (issue 23): each robot its own size and limits.
multinav_add_test(fleet_test fleet_test.cpp LIBS multinav_coordination)
# Crowds (issue 25): progress, stepping aside, runs that need it.
multinav_add_test(step_aside_test step_aside_test.cpp LIBS multinav_coordination)
# Lack of progress (issue 25): stuck robots, since when, behind whom.
multinav_add_test(progress_test progress_test.cpp LIBS multinav_coordination)
