# Tests of plugins/numerics (target test_numerics), on every instruction set.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(test_numerics test_numerics.cpp)
target_link_libraries(test_numerics PRIVATE astromic_numerics GTest::gtest_main)
gtest_discover_tests(test_numerics DISCOVERY_TIMEOUT 60)
foreach(simd avx2 baseline)
  add_test(NAME NumericsOn_${simd} COMMAND test_numerics)
  set_tests_properties(NumericsOn_${simd} PROPERTIES ENVIRONMENT ASTROMIC_SIMD=${simd} TIMEOUT 60)
endforeach()
