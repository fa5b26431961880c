# The Python API's tests (pytest), when the module is built.
if(NOT ASTROMIC_PYTHON_MODULE_BUILT)
  message(STATUS "astromic: Python tests skipped (module not built)")
  return()
endif()
execute_process(COMMAND ${ASTROMIC_PYTHON_EXECUTABLE_FOUND} -c "import pytest"
                RESULT_VARIABLE astromic_pytest_missing OUTPUT_QUIET ERROR_QUIET)
if(astromic_pytest_missing)
  message(STATUS "astromic: Python tests skipped (install python3-pytest)")
  return()
endif()
add_test(NAME python_api
  COMMAND ${ASTROMIC_PYTHON_EXECUTABLE_FOUND} -m pytest -q -p no:cacheprovider
          ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_api PROPERTIES TIMEOUT 600
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;ASTROMIC_SOURCE_DIR=${CMAKE_SOURCE_DIR};ASTROMIC_CLI=$<TARGET_FILE:astromic>")
# Installed package: `cmake --install` into a scratch prefix, then import it
# from there with the installed plugins.
add_test(NAME python_install
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/install_prefix ${ASTROMIC_PYTHON_EXECUTABLE_FOUND})
set_tests_properties(python_install PROPERTIES TIMEOUT 600)
# The documented example runs as written (it needs matplotlib).
execute_process(COMMAND ${ASTROMIC_PYTHON_EXECUTABLE_FOUND} -c "import matplotlib"
                RESULT_VARIABLE astromic_matplotlib_missing OUTPUT_QUIET ERROR_QUIET)
if(astromic_matplotlib_missing)
  message(STATUS "astromic: Python example test skipped (install python3-matplotlib)")
else()
  add_test(NAME python_example
    COMMAND ${ASTROMIC_PYTHON_EXECUTABLE_FOUND}
            ${CMAKE_SOURCE_DIR}/docs/examples/design_point_and_campbell.py
            ${CMAKE_CURRENT_BINARY_DIR}/example)
  set_tests_properties(python_example PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
endif()
