# numerics: internal static library of the numerics both cascade theories
# use (Chebyshev points, transform and Clenshaw sums, the vector-lane
# abstraction over AVX-512/AVX2/SSE2, the padded-row LU, small complex
# matrix products). See README.md.
add_library(astromic_numerics STATIC simd.cpp chebyshev.cpp padded_lu.cpp complex_dense.cpp)
target_include_directories(astromic_numerics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(astromic_numerics PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Same bits on every instruction set: no contraction of a * b + c into a
# fused multiply-add, which AVX2 and AVX-512 have and the baseline has not.
# Callers that use the lane helpers need the same option (PUBLIC).
target_compile_options(astromic_numerics PUBLIC -ffp-contract=off)
# Complex products of finite numbers without the C99 Annex G inf/nan
# recovery (a library call per product otherwise); only complex_dense.cpp
# has complex arithmetic.
target_compile_options(astromic_numerics PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fcx-limited-range>)
