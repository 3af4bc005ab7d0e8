# tests for render
multinav_add_test(render_test render_test.cpp LIBS multinav_render multinav_stb)
if(MULTINAV_SANITIZE)
  # Mesa's own leaks (see the file) are suppressed for this test only (docs/robustness.md).
  set_tests_properties(render_test PROPERTIES
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/osmesa.lsan.supp")
endif()
