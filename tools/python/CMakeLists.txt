# tools/python: the Python bindings (pybind11), another thin front end over the libraries, like the
# `multinav` program next to it. The package is assembled in the build tree as
# build/tools/python/multinav/ (the pure-Python __init__.py plus the native _multinav module), so
# `PYTHONPATH=build/tools/python python3 -c "import multinav"` works without installing.
pybind11_add_module(_multinav bindings.cpp)
target_link_libraries(_multinav PRIVATE multinav_cli multinav_options)
set(MULTINAV_PY_PACKAGE ${CMAKE_CURRENT_BINARY_DIR}/multinav)
set_target_properties(_multinav PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MULTINAV_PY_PACKAGE})
add_custom_command(TARGET _multinav POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/multinav/__init__.py
          ${MULTINAV_PY_PACKAGE}/__init__.py)
# Installed next to the C++ package: <prefix>/lib/python3/dist-packages/multinav (Debian's layout).
install(TARGETS _multinav LIBRARY DESTINATION ${MULTINAV_PYTHON_INSTALL_DIR}/multinav)
install(FILES multinav/__init__.py DESTINATION ${MULTINAV_PYTHON_INSTALL_DIR}/multinav)

if(MULTINAV_BUILD_TESTS)
  # pytest exits 5 when it collected no test: that is a failure here, not a pass.
  add_test(NAME python_tests
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};MPLBACKEND=Agg"
    TIMEOUT 600)
  add_test(NAME python_example
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/study.py
                   ${CMAKE_CURRENT_BINARY_DIR}/study.png)
  set_tests_properties(python_example PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};MPLBACKEND=Agg" TIMEOUT 600)
endif()
