# The framework: config -> plugins -> assembled problem -> solver -> results -> plots.
configure_file(build_info.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.hpp @ONLY)

add_library(astromic_framework STATIC
  config/config_error.cpp
  config/config_document.cpp
  config/input_file.cpp
  plugins/plugin_registry.cpp
  model/strip_flow.cpp
  model/aero_matrices.cpp
  model/study.cpp
  model/frequency_iteration.cpp
  results/sha256.cpp
  results/json.cpp
  results/results_writer.cpp
  plots/gnuplot.cpp
  analyses/analysis_catalog.cpp
  analyses/modal.cpp
  analyses/mode_shapes.cpp
  analyses/cascade_modes.cpp
  analyses/campbell.cpp
  analyses/stability.cpp
  analyses/flutter_boundary.cpp
  analyses/section_comparison.cpp
  analyses/run_study.cpp)
target_include_directories(astromic_framework PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(astromic_framework PUBLIC BOOST_DLL_USE_STD_FS)
target_link_libraries(astromic_framework PUBLIC
  astromic::sdk astromic_eigen tomlplusplus::tomlplusplus Boost::headers Threads::Threads ${CMAKE_DL_LIBS})

# The statically linked list of plugins, for tests (no loading needed).
add_library(astromic_builtins STATIC plugins/builtin_plugins.cpp)
target_include_directories(astromic_builtins PRIVATE ${CMAKE_SOURCE_DIR}/plugins)
target_link_libraries(astromic_builtins PUBLIC astromic_framework
  astromic_beam_galerkin_static astromic_typical_section_static
  astromic_smith_subsonic_static astromic_adamczyk_goldstein_static
  astromic_theodorsen_static astromic_mistuning_static astromic_cascade_solvers_static)

add_executable(astromic cli/main.cpp cli/commands.cpp cli/coefficients_command.cpp)
target_link_libraries(astromic PRIVATE astromic_framework Boost::program_options)
set_target_properties(astromic PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS astromic RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Every loadable plugin module of this repository: built with the CLI and
# installed beside it.
set(ASTROMIC_PLUGIN_MODULES
  beam_galerkin astromic_typical_section smith_subsonic adamczyk_goldstein astromic_theodorsen
  astromic_mistuning_tuned astromic_mistuning_alternate astromic_mistuning_explicit
  astromic_mistuning_random tuned_solver alternate_solver general_solver auto_solver)
add_custom_target(astromic_plugins ALL)
foreach(module IN LISTS ASTROMIC_PLUGIN_MODULES)
  if(TARGET ${module})
    add_dependencies(astromic_plugins ${module})
    install(TARGETS ${module} LIBRARY DESTINATION ${ASTROMIC_INSTALL_PLUGIN_DIR})
  endif()
endforeach()
add_dependencies(astromic astromic_plugins)
