# Fuzzing (issue 6). fuzz_regressions_test (part of the ordinary suite) replays the seed corpora
# and every committed finding in regressions/ through the fuzz targets' bodies. With
# -DMULTINAV_BUILD_FUZZ=ON (clang), the libFuzzer targets fuzz_scene, fuzz_network, fuzz_report,
# fuzz_checkpoint and fuzz_curve are built;
# run them with run_fuzz.sh BUILD_DIR SECONDS.
if(COMMAND multinav_add_test)
  multinav_add_test(fuzz_regressions_test fuzz_regressions_test.cpp LIBS multinav_planners
                    multinav_coordination multinav_render)
endif()

if(MULTINAV_BUILD_FUZZ)
  foreach(_target fuzz_scene fuzz_network fuzz_report fuzz_checkpoint fuzz_curve)
    add_executable(${_target} ${_target}.cpp)
    target_link_libraries(${_target} PRIVATE multinav_planners multinav_coordination
                          multinav_render multinav_options)
    target_link_options(${_target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
