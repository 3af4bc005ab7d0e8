# tests for foundation: atomic file IO and signals, the parallel-for, the input reader, suggestions.
multinav_add_test(foundation_file_io_test file_io_test.cpp LIBS multinav_scenes)  # scenes: the shared test::TempDir
multinav_add_test(foundation_parallel_test parallel_test.cpp LIBS multinav_foundation)
multinav_add_test(foundation_json_input_test json_input_test.cpp LIBS multinav_foundation)
multinav_add_test(foundation_options_test options_test.cpp LIBS multinav_foundation)
multinav_add_test(foundation_suggest_test suggest_test.cpp LIBS multinav_foundation)
