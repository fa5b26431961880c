# The framework: config -> plugins -> assembled problem -> solver -> results -> plots.
configure_file(build_info.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.hpp @ONLY)

add_library(astromic_framework STATIC
  config/config_error.cpp
  config/config_document.cpp
  config/input_file.cpp
  loader/plugin_registry.cpp
  loader/plugin_probe.cpp
  loader/create_aero_model.cpp
  model/strip_flow.cpp
  model/aero_matrices.cpp
  model/study.cpp
  model/frequency_iteration.cpp
  model/distributed.cpp
  results/sha256.cpp
  results/json.cpp
  results/results_writer.cpp
  plots/gnuplot.cpp
  analyses/analysis_catalog.cpp
  analyses/modal.cpp
  analyses/mode_shapes.cpp
  analyses/mistuning_table.cpp
  analyses/cascade_modes.cpp
  analyses/campbell.cpp
  analyses/stability.cpp
  analyses/flutter_boundary.cpp
  analyses/stability_map.cpp
  analyses/stability_map_breakpoints.cpp
  analyses/stability_map_bytes.cpp
  analyses/section_comparison.cpp
  analyses/flutter_boundary_checks.cpp
  analyses/flutter_boundary_first_crossing.cpp
  analyses/flutter_boundary_vg.cpp
  analyses/run_study.cpp
  analyses/sensitivities.cpp
  analyses/sensitivities_analysis.cpp
  analyses/mistuning_design.cpp
  analyses/mistuning_design_outputs.cpp
  analyses/mistuning_design_discrete.cpp
  analyses/mistuning_design_entry.cpp
  analyses/mistuning_statistics.cpp
  analyses/mistuning_statistics_settings.cpp
  analyses/mistuning_statistics_units.cpp
  analyses/mistuning_statistics_outputs.cpp
  analyses/mistuning_statistics_aero_table.cpp
  analyses/mistuning_statistics_random.cpp
  analyses/mistuning_statistics_solver.cpp
  analyses/mistuning_statistics_summary.cpp)
target_include_directories(astromic_framework PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(astromic_framework PUBLIC BOOST_DLL_USE_STD_FS)
target_link_libraries(astromic_framework PUBLIC
  astromic::sdk astromic_eigen tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Boost::headers
  Threads::Threads ${CMAKE_DL_LIBS})
target_link_libraries(astromic_framework PRIVATE OpenSSL::Crypto)
target_include_directories(astromic_framework PRIVATE ${ASTROMIC_RANDOM123_INCLUDE_DIR})
if(ASTROMIC_WITH_MPI)
  target_link_libraries(astromic_framework PUBLIC MPI::MPI_CXX)
  target_compile_definitions(astromic_framework PUBLIC ASTROMIC_WITH_MPI)
endif()

# NLopt (found at the top level) for the mistuning_design analysis; optional:
# without it that analysis reports that it is not built in.
if(TARGET NLopt::nlopt)
  target_link_libraries(astromic_framework PRIVATE NLopt::nlopt)
  target_compile_definitions(astromic_framework PRIVATE ASTROMIC_HAVE_NLOPT)
  message(STATUS "NLopt found: the mistuning_design analysis is built")
elseif(TARGET NLopt::nlopt_cxx)
  target_link_libraries(astromic_framework PRIVATE NLopt::nlopt_cxx)
  target_compile_definitions(astromic_framework PRIVATE ASTROMIC_HAVE_NLOPT)
  message(STATUS "NLopt found: the mistuning_design analysis is built")
else()
  message(STATUS "NLopt not found (libnlopt-cxx-dev): mistuning_design is not built in")
endif()

# The statically linked list of plugins, for tests (no loading needed).
add_library(astromic_builtins STATIC loader/builtin_plugins.cpp)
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
