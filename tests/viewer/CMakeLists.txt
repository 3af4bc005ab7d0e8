# tests for the HTML viewer (issue 11).
# viewer_test: the page's data and HTML (decimation, escaping, no network, the plot's palette) and `multinav view`'s
# bad-input handling, end to end.
# Links the drawing library too: the page's palette is checked against the plot's robot_colour.
multinav_add_test(viewer_test viewer_test.cpp LIBS multinav_viewer multinav_render nlohmann_json::nlohmann_json)
target_include_directories(viewer_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/tools)
target_compile_definitions(viewer_test PRIVATE MULTINAV_EXE="$<TARGET_FILE:multinav>")
add_dependencies(viewer_test multinav)

# viewer_browser_test: the generated pages in headless Chromium (render/viewer/test/browser_test.mjs,
# driven by playwright-core from render/viewer/node_modules). Exit 77 = skipped, with a message,
# where Chromium, node or `npm ci` is missing; CI installs all three (.ci/run).
find_program(MULTINAV_NODE node)
if(MULTINAV_NODE)
  add_test(NAME viewer_browser_test
           COMMAND ${MULTINAV_NODE} ${PROJECT_SOURCE_DIR}/render/viewer/test/browser_test.mjs
                   $<TARGET_FILE:multinav> ${CMAKE_CURRENT_BINARY_DIR}/browser)
else()
  add_test(NAME viewer_browser_test
           COMMAND sh -c "echo 'SKIP: node is not installed (apt-get install nodejs npm)'; exit 77")
endif()
set_tests_properties(viewer_browser_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
