# tests for planners
# Approach 1 (issue 3): network, genome, network files, nn planner, oracle, GA.
multinav_add_test(nn_network_test nn_network_test.cpp LIBS multinav_planners)
multinav_add_test(oracle_planner_test oracle_planner_test.cpp LIBS multinav_planners)
multinav_add_test(ga_test ga_test.cpp LIBS multinav_planners)
# Approach 2 and the baseline.
multinav_add_test(pfm_test pfm_test.cpp LIBS multinav_planners)
# The ORCA baseline (issue 10): its linear programs and the planner.
multinav_add_test(orca_lp_test orca_lp_test.cpp LIBS multinav_planners)
multinav_add_test(orca_test orca_test.cpp LIBS multinav_studies)
