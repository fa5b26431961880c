# smith_subsonic: linearised subsonic cascade aerodynamics (Smith 1972).
# Targets:
#   astromic_smith_core              static library, the theory (smith_cascade.hpp)
#   astromic_smith_subsonic_static   static library, the AeroModel adapter (built-in use)
#   smith_subsonic                   loadable plugin module, smith_subsonic.so
# Files by responsibility: see smith_internal.hpp.
add_library(astromic_smith_core STATIC
  smith_case.cpp
  smith_family_lanes.cpp
  smith_mode_sum_lanes.cpp
  smith_interpolant.cpp
  smith_collocation.cpp
  smith_cascade.cpp)
target_include_directories(astromic_smith_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# No linear-algebra library: the small collocation systems are solved by the
# padded-row LU of plugins/numerics (LAPACK's call overhead dominated at n <= 32).
target_link_libraries(astromic_smith_core PUBLIC astromic::sdk PRIVATE astromic_numerics)
set_target_properties(astromic_smith_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Complex products and quotients of finite numbers without the C99 Annex G
# inf/nan recovery (a library call per operation otherwise); the theory never
# forms infinite intermediates.
target_compile_options(astromic_smith_core PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fcx-limited-range>)
# No contraction of a * b + c into a fused multiply-add: the AVX2 and AVX-512
# versions of the vector code could use it and the baseline cannot, and the
# results must be the same bits on every instruction set.
target_compile_options(astromic_smith_core PRIVATE -ffp-contract=off)

add_library(astromic_smith_subsonic_static STATIC smith_plugin.cpp)
target_link_libraries(astromic_smith_subsonic_static PUBLIC astromic_smith_core)
set_target_properties(astromic_smith_subsonic_static PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(NOT DEFINED ASTROMIC_PLUGIN_OUTPUT_DIR)
  set(ASTROMIC_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins)
endif()
add_library(smith_subsonic MODULE smith_plugin.cpp smith_export.cpp)
target_link_libraries(smith_subsonic PRIVATE astromic_smith_core)
set_target_properties(smith_subsonic PROPERTIES
  PREFIX ""
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${ASTROMIC_PLUGIN_OUTPUT_DIR})
