# planners: the Planner interface, its registry, and the planners (pfm, straight; nn in issue 3).
add_library(multinav_planners
  planner.cpp
  pfm_planner.cpp
  straight_planner.cpp)
target_include_directories(multinav_planners PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(multinav_planners PUBLIC multinav_engine)
