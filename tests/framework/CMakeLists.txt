# Framework tests: configs, plugin loading, results, CLI behaviour.
# A plugin of bad_plugins/NAME.cpp built into DIR.
function(astromic_bad_plugin name dir)
  add_library(bad_${name} MODULE bad_plugins/${name}.cpp)
  target_link_libraries(bad_${name} PRIVATE astromic::sdk)
  set_target_properties(bad_${name} PROPERTIES PREFIX "" OUTPUT_NAME ${name}
    CXX_VISIBILITY_PRESET hidden LIBRARY_OUTPUT_DIRECTORY ${dir})
endfunction()
set(BAD_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/bad_plugins)
foreach(bad missing_entry abi_mismatch wrong_kind throwing_factory nan_aero)
  astromic_bad_plugin(${bad} ${BAD_PLUGIN_DIR})
  list(APPEND BAD_PLUGIN_TARGETS bad_${bad})
endforeach()
# Plugins whose code crashes, exits or hangs as soon as it is loaded: in a
# folder of their own, so that only the tests meant for them wait for them.
set(HOSTILE_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/hostile_plugins)
foreach(bad crash_in_init exit_in_init hang_in_init)
  astromic_bad_plugin(${bad} ${HOSTILE_PLUGIN_DIR})
  list(APPEND BAD_PLUGIN_TARGETS bad_${bad})
endforeach()

add_executable(test_framework
  test_config.cpp test_loader.cpp test_cli.cpp test_results.cpp test_assembly.cpp
  test_mistuning_stability.cpp test_results_safety.cpp test_cli_safety.cpp
  test_honest_results.cpp test_plugin_isolation.cpp test_early_checks.cpp
  test_transonic_rule.cpp test_fixed_points.cpp test_stability_map.cpp
  test_cli_outputs.cpp test_results_format.cpp test_outputs_polish.cpp test_first_crossing.cpp)
target_link_libraries(test_framework PRIVATE astromic_builtins GTest::gtest_main)
target_compile_definitions(test_framework PRIVATE
  ASTROMIC_CLI="$<TARGET_FILE:astromic>"
  ASTROMIC_BAD_PLUGIN_DIR="${BAD_PLUGIN_DIR}"
  ASTROMIC_HOSTILE_PLUGIN_DIR="${HOSTILE_PLUGIN_DIR}"
  ASTROMIC_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  ASTROMIC_TEST_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/configs")
add_dependencies(test_framework astromic ${BAD_PLUGIN_TARGETS} astromic_plugins)
gtest_discover_tests(test_framework DISCOVERY_TIMEOUT 60)

# The SDK example plugin, built out of tree against an installed SDK and run
# through the CLI.
add_test(NAME sdk_example_builds_and_runs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sdk_example_test.sh
          ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/sdk_example)
set_tests_properties(sdk_example_builds_and_runs PROPERTIES TIMEOUT 600)

# A test executable of NAME.cpp that runs the CLI on the configs of
# tests/framework/configs and configs/.
function(astromic_cli_gtest name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE astromic_builtins GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    ASTROMIC_CLI="$<TARGET_FILE:astromic>"
    ASTROMIC_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    ASTROMIC_TEST_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/configs")
  add_dependencies(${name} astromic astromic_plugins)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()
# Eigenvalue sensitivities against full iterated runs.
astromic_cli_gtest(test_sensitivities)
# Mistuning design: the designs verified by full runs, k-type assignments,
# boundary shift, robustness.
astromic_cli_gtest(test_mistuning_design)
# Mistuning statistics (random stream, aero table, fast sample solve, CLI).
astromic_cli_gtest(test_mistuning_statistics)
# Two MPI ranks give the same bytes as one process (skipped without MPI).
add_test(NAME mpi_two_ranks_byte_identical
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_byte_identical.sh $<TARGET_FILE:astromic>
          ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mpi_two_ranks ${ASTROMIC_WITH_MPI})
set_tests_properties(mpi_two_ranks_byte_identical PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# No BLAS thread pool beside the framework's own threads (issue: BLAS threads).
add_test(NAME blas_adds_no_threads
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blas_threads_test.sh $<TARGET_FILE:astromic>
          ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/blas_threads)
set_tests_properties(blas_adds_no_threads PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
