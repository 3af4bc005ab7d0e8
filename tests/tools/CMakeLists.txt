# tests for tools: end-to-end runs of the built `multinav` binary (issue 6: bad input, signals).
# MULTINAV_EXE is the binary under test; MULTINAV_SANITIZED drops the address-space limits that
# AddressSanitizer's shadow memory cannot live with.
foreach(_test cli_test signals_test reliability_test)
  multinav_add_test(${_test} ${_test}.cpp LIBS nlohmann_json::nlohmann_json multinav_foundation)
  target_compile_definitions(${_test} PRIVATE MULTINAV_EXE="$<TARGET_FILE:multinav>")
  if(MULTINAV_SANITIZE)
    target_compile_definitions(${_test} PRIVATE MULTINAV_SANITIZED=1)
  endif()
  add_dependencies(${_test} multinav)
endforeach()
# cli_test installs the program (the "program" component) into a temporary prefix and runs it.
target_compile_definitions(cli_test PRIVATE MULTINAV_CMAKE_COMMAND="${CMAKE_COMMAND}")
# `mpirun -n 3 multinav compare|train` against one process (issue 27), only when MPI is found.
if(MULTINAV_HAVE_MPI)
  add_test(NAME mpi_test
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.sh $<TARGET_FILE:multinav> ${MPIEXEC_EXECUTABLE})
  set_tests_properties(mpi_test PROPERTIES TIMEOUT 300)
endif()
# The run-cost estimate against measured peak memory and report size (issue 29): it computes the
# estimate itself, so it links the libraries.
multinav_add_test(cost_bound_test cost_bound_test.cpp LIBS multinav_studies nlohmann_json::nlohmann_json)
target_compile_definitions(cost_bound_test PRIVATE MULTINAV_EXE="$<TARGET_FILE:multinav>")
add_dependencies(cost_bound_test multinav)
# cli_test checks `multinav export`'s headers against the column tables (render/report_csv.hpp).
target_link_libraries(cli_test PRIVATE multinav_report)
