find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
include(GoogleTest)
add_executable(test_beam
  test_beam_functions.cpp
  test_blade_definition.cpp
  test_uniform_beam.cpp
  test_rotating_beam.cpp
  test_nasa_fan.cpp
  test_plugin.cpp
  test_coupled_ritz.cpp
  test_mode_shapes.cpp)
target_link_libraries(test_beam PRIVATE
  astromic_beam_galerkin_static GTest::gtest_main Threads::Threads)
target_compile_definitions(test_beam PRIVATE
  ASTROMIC_BEAM_BLADE_TOML="${CMAKE_CURRENT_SOURCE_DIR}/../../configs/nasa_fan/blade.toml"
  ASTROMIC_BEAM_BLADE_SI_TOML="${CMAKE_CURRENT_SOURCE_DIR}/../../configs/nasa_fan/blade_si.toml")
gtest_discover_tests(test_beam DISCOVERY_TIMEOUT 60)
