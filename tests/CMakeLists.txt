# tests: GoogleTest suites mirroring the modules (tests/engine, tests/planners, ...), run by ctest.
find_package(GTest REQUIRED)

# Every test executable (and what they run, e.g. the multinav binary): CI builds this target
# rather than everything (benchmarks and tools that no test runs).
add_custom_target(multinav_tests)

# multinav_add_test(NAME source... LIBS lib...): one test executable = one ctest entry.
function(multinav_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main multinav_options)
  target_compile_definitions(${name} PRIVATE MULTINAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             MULTINAV_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT 600)
  # OSMesa (llvmpipe) keeps a few hundred bytes of its context until exit; under LeakSanitizer
  # every test that renders, itself or through the multinav program it runs, would report them.
  if(MULTINAV_SANITIZE)
    set_tests_properties(${name} PROPERTIES
      ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/render/osmesa.lsan.supp")
  endif()
  add_dependencies(multinav_tests ${name})
endfunction()

# multinav_add_mpi_test(NAME TARGET): TARGET's tests again as the 3 ranks of an MPI job (issue 27),
# when MPI is found.
function(multinav_add_mpi_test name target)
  if(MULTINAV_HAVE_MPI)
    add_test(NAME ${name}
             COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe
                     ${MPIEXEC_NUMPROC_FLAG} 3 $<TARGET_FILE:${target}>)
    set_tests_properties(${name} PROPERTIES TIMEOUT 300)
  endif()
endfunction()

add_subdirectory(scenes)
add_subdirectory(engine)
add_subdirectory(planners)
add_subdirectory(coordination)
add_subdirectory(fuzz)
# The Python module's tests (tools/python) run it from the build tree.
if(TARGET _multinav)
  add_dependencies(multinav_tests _multinav)
endif()
if(MULTINAV_RENDER)
  add_subdirectory(render)
  add_subdirectory(tools)
  add_subdirectory(viewer)
endif()
