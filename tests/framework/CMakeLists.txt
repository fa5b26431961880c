# Framework tests: configs, plugin loading, results, CLI behaviour.
set(BAD_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/bad_plugins)
foreach(bad missing_entry abi_mismatch wrong_kind throwing_factory)
  add_library(bad_${bad} MODULE bad_plugins/${bad}.cpp)
  target_link_libraries(bad_${bad} PRIVATE astromic::sdk)
  set_target_properties(bad_${bad} PROPERTIES PREFIX "" OUTPUT_NAME ${bad}
    CXX_VISIBILITY_PRESET hidden LIBRARY_OUTPUT_DIRECTORY ${BAD_PLUGIN_DIR})
  list(APPEND BAD_PLUGIN_TARGETS bad_${bad})
endforeach()

add_executable(test_framework
  test_config.cpp test_loader.cpp test_cli.cpp test_results.cpp test_assembly.cpp
  test_mistuning_stability.cpp test_results_safety.cpp test_cli_safety.cpp
  test_cli_outputs.cpp)
target_link_libraries(test_framework PRIVATE astromic_builtins GTest::gtest_main)
target_compile_definitions(test_framework PRIVATE
  ASTROMIC_CLI="$<TARGET_FILE:astromic>"
  ASTROMIC_BAD_PLUGIN_DIR="${BAD_PLUGIN_DIR}"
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
