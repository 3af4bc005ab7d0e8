# tests for render (under the sanitizers, Mesa's own leaks are suppressed with osmesa.lsan.supp:
# tests/CMakeLists.txt, docs/robustness.md).
multinav_add_test(render_test render_test.cpp LIBS multinav_render multinav_stb)
# `multinav export`'s CSV tables (issue 28): the report reader only, no OSMesa.
multinav_add_test(report_csv_test report_csv_test.cpp LIBS multinav_report nlohmann_json::nlohmann_json)
