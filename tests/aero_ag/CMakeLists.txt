find_package(GTest REQUIRED)
find_package(Boost REQUIRED)
include(GoogleTest)
add_executable(test_aero_ag test_aero_ag.cpp test_ag_ladder.cpp)
target_link_libraries(test_aero_ag PRIVATE astromic_adamczyk_goldstein_static GTest::gtest_main
                                           Boost::headers)
gtest_discover_tests(test_aero_ag DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
