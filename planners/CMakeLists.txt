# planners: the Planner interface, its registry, and the planners (pfm, straight; nn in issue 3).
multinav_add_library(multinav_planners
  SOURCES planner.cpp
          pfm_planner.cpp
          straight_planner.cpp
          orca_lp.cpp
          orca_planner.cpp
  PUBLIC multinav_engine)

# Approach 1 (issue 3): the network, its genome, the GA, the oracle, and the shipped network,
# embedded at build time (the file's bytes become a generated .cpp) so the binary needs no path.
target_sources(multinav_planners PRIVATE
  genome.cpp
  ga.cpp
  nn_network.cpp
  nn_file.cpp
  training_options.cpp
  nn_planner.cpp
  oracle_planner.cpp)
target_link_libraries(multinav_planners PUBLIC Threads::Threads)
set(MULTINAV_DEFAULT_NET_FILE ${CMAKE_CURRENT_SOURCE_DIR}/networks/default.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MULTINAV_DEFAULT_NET_FILE})
set(MULTINAV_DEFAULT_NET_BYTES "")
if(EXISTS ${MULTINAV_DEFAULT_NET_FILE})
  file(READ ${MULTINAV_DEFAULT_NET_FILE} _multinav_net_hex HEX)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," MULTINAV_DEFAULT_NET_BYTES "${_multinav_net_hex}")
endif()
configure_file(nn_default_network.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/nn_default_network.cpp @ONLY)
target_sources(multinav_planners PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/nn_default_network.cpp)
