# Fuzzing (issue 6). fuzz_regressions_test (part of the ordinary suite) replays the seed corpora
# and every committed finding in regressions/ through the fuzz targets' bodies. With
# -DMULTINAV_BUILD_FUZZ=ON (clang), the libFuzzer targets fuzz_scene, fuzz_network, fuzz_report,
# fuzz_checkpoint and fuzz_curve are built;
# run them with run_fuzz.sh BUILD_DIR SECONDS.
# It replays the report and curve readers too, which live with the renderer: not in a core-only
# build (-DMULTINAV_RENDER=OFF), where the fuzz targets' bodies for scenes, networks and
# checkpoints are still exercised by their own tests.
if(COMMAND multinav_add_test AND MULTINAV_RENDER)
  multinav_add_test(fuzz_regressions_test fuzz_regressions_test.cpp LIBS multinav_planners
                    multinav_studies multinav_render)
endif()

if(MULTINAV_BUILD_FUZZ)
  foreach(_target fuzz_scene fuzz_network fuzz_checkpoint)
    add_executable(${_target} ${_target}.cpp)
    target_link_libraries(${_target} PRIVATE multinav_planners multinav_studies
                          multinav_options)
    target_link_options(${_target} PRIVATE -fsanitize=fuzzer)
  endforeach()
  # The report reader is a library of its own (multinav_report, no OSMesa); fuzz_curve links the
  # renderer, whose training_plot.cpp holds the CSV reader next to the drawing code.
  add_executable(fuzz_report fuzz_report.cpp)
  target_link_libraries(fuzz_report PRIVATE multinav_report multinav_options)
  target_link_options(fuzz_report PRIVATE -fsanitize=fuzzer)
  add_executable(fuzz_curve fuzz_curve.cpp)
  target_link_libraries(fuzz_curve PRIVATE multinav_render multinav_options)
  target_link_options(fuzz_curve PRIVATE -fsanitize=fuzzer)
endif()
