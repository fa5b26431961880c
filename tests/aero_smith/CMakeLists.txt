# Tests of the smith_subsonic aero plugin (target test_aero_smith).
find_package(GTest REQUIRED)
find_package(Boost REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(GoogleTest)

add_executable(test_aero_smith
  test_smith_limits.cpp
  test_smith_cascade.cpp
  test_smith_vortex_lattice.cpp
  test_smith_possio.cpp
  test_smith_cut_on.cpp
  test_smith_plugin.cpp
  test_smith_kernel.cpp)
target_link_libraries(test_aero_smith PRIVATE
  astromic_smith_subsonic_static astromic_smith_core Eigen3::Eigen Boost::headers GTest::gtest_main Threads::Threads)
gtest_discover_tests(test_aero_smith DISCOVERY_TIMEOUT 60)
# The same physics on the baseline instruction set (the code without the
# AVX-512 clones, as on processors that lack AVX-512).
add_test(NAME SmithBaselineInstructionSet
  COMMAND test_aero_smith
    --gtest_filter=SmithLimits.*:SmithCascade.*:SmithResonance.*:SmithConvergence.*:SmithVortexLattice.*:SmithPossio.CompressibleCascadesMatchIndependentSolver:SmithCutOn.CascadesWithPropagatingModesMatchCausalReference:SmithKernel.*)
set_tests_properties(SmithBaselineInstructionSet PROPERTIES ENVIRONMENT ASTROMIC_NO_AVX512=1
  TIMEOUT 300)
