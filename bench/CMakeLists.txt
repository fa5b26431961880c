# Benchmarks (Google Benchmark): scripts/bench builds and runs them.
find_package(benchmark REQUIRED)
set(bench_links
  bench_beam astromic_beam_core
  bench_smith astromic_smith_core
  bench_ag astromic_ag_core
  bench_solvers astromic_cascade_solvers_static
  bench_framework astromic_builtins
  bench_statistics astromic_builtins)
list(LENGTH bench_links n)
math(EXPR last "${n} - 1")
foreach(i RANGE 0 ${last} 2)
  math(EXPR j "${i} + 1")
  list(GET bench_links ${i} name)
  list(GET bench_links ${j} lib)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp AND TARGET ${lib})
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE ${lib} benchmark::benchmark)
    target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/plugins ${CMAKE_SOURCE_DIR}/framework ${CMAKE_SOURCE_DIR}/tests)
    target_compile_definitions(${name} PRIVATE ASTROMIC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endif()
endforeach()
