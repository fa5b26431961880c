# Adamczyk-Goldstein supersonic cascade aerodynamics (aero plugin).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(astromic_ag_core STATIC supersonic_cascade.cpp collocation.cpp far_contour.cpp
                                    special_functions.cpp)
target_include_directories(astromic_ag_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# No BLAS/LAPACK: the small complex products, LU solves and Chebyshev sums
# come from plugins/numerics (a library call's overhead dominated at these
# sizes, and OpenBLAS brought worker threads into every process that loaded
# the plugin).
target_link_libraries(astromic_ag_core PUBLIC astromic::sdk Eigen3::Eigen astromic_numerics)
# Hidden visibility so that the MODULE exports only the plugin entry points.
set_target_properties(astromic_ag_core PROPERTIES POSITION_INDEPENDENT_CODE ON
                                                  CXX_VISIBILITY_PRESET hidden
                                                  VISIBILITY_INLINES_HIDDEN ON)
target_compile_features(astromic_ag_core PUBLIC cxx_std_20)
# Complex products and quotients of finite numbers without the C99 Annex G
# inf/nan recovery (a library call per operation otherwise). No FMA
# contraction (also a PUBLIC option of astromic_numerics): results
# independent of ASTROMIC_SIMD.
# No errno from the math functions: with it every sqrt carries a branch to
# the library call for negative arguments, and the loops over node pairs
# (Bessel arguments) stay scalar. The results are the same bits (sqrt is
# correctly rounded either way).
target_compile_options(astromic_ag_core PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fcx-limited-range>
                                                $<$<CXX_COMPILER_ID:GNU>:-ffp-contract=off>
                                                $<$<CXX_COMPILER_ID:GNU>:-fno-math-errno>)

add_library(astromic_adamczyk_goldstein_static STATIC ag_plugin.cpp)
target_link_libraries(astromic_adamczyk_goldstein_static PUBLIC astromic_ag_core)
set_target_properties(astromic_adamczyk_goldstein_static PROPERTIES POSITION_INDEPENDENT_CODE ON
                                                                    CXX_VISIBILITY_PRESET hidden
                                                                    VISIBILITY_INLINES_HIDDEN ON)

if(NOT DEFINED ASTROMIC_PLUGIN_OUTPUT_DIR)
  set(ASTROMIC_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins)
endif()
add_library(adamczyk_goldstein MODULE ag_export.cpp)
target_link_libraries(adamczyk_goldstein PRIVATE astromic_adamczyk_goldstein_static)
set_target_properties(adamczyk_goldstein PROPERTIES
  PREFIX ""
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${ASTROMIC_PLUGIN_OUTPUT_DIR})

