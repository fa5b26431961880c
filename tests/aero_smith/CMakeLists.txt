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
  test_smith_kernel.cpp
  test_smith_domain.cpp)
target_link_libraries(test_aero_smith PRIVATE
  astromic_smith_subsonic_static astromic_smith_core Eigen3::Eigen Boost::headers GTest::gtest_main Threads::Threads)
gtest_discover_tests(test_aero_smith DISCOVERY_TIMEOUT 60)
# The same physics on the other instruction sets of the vectorised code
# (as on processors without AVX-512, or without AVX2).
set(smith_physics_tests
  "SmithLimits.*:SmithCascade.*:SmithResonance.*:SmithConvergence.*:SmithVortexLattice.*:SmithPossio.CompressibleCascadesMatchIndependentSolver:SmithCutOn.CascadesWithPropagatingModesMatchCausalReference:SmithKernel.*:SmithDomain.*")
foreach(simd avx2 baseline)
  add_test(NAME SmithOn_${simd} COMMAND test_aero_smith --gtest_filter=${smith_physics_tests})
  set_tests_properties(SmithOn_${simd} PROPERTIES ENVIRONMENT ASTROMIC_SIMD=${simd} TIMEOUT 300)
endforeach()
