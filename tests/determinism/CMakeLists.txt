# Results must be the same bytes for any thread count and instruction set
# (docs/architecture.md, Threads): the CLI runs one config with 1, 3 and 5
# threads and with ASTROMIC_SIMD=avx2 and =baseline, and compares results.json.
# The subsonic-only case: the NASA fan at a lower rotor speed, all strips
# through smith_subsonic, alternately mistuned (all 28 phases per strip, so
# the strips are split across the threads).
add_test(NAME results_identical_for_threads_and_instruction_sets_subsonic
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/same_results.sh $<TARGET_FILE:astromic>
          ${CMAKE_SOURCE_DIR}/configs/nasa_fan/alternate_mistuned_design_point.toml
          ${CMAKE_CURRENT_BINARY_DIR}/subsonic
          --set operating_point.rotor_speed_rad_s=250 --set aero.transonic_rule=false)
set_tests_properties(results_identical_for_threads_and_instruction_sets_subsonic
  PROPERTIES TIMEOUT 300)
# The design point: the outer strips through adamczyk_goldstein, the inner
# ones through smith_subsonic, at the paper's operating point.
add_test(NAME results_identical_for_threads_and_instruction_sets_design_point
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/same_results.sh $<TARGET_FILE:astromic>
          ${CMAKE_SOURCE_DIR}/configs/nasa_fan/tuned_design_point.toml
          ${CMAKE_CURRENT_BINARY_DIR}/design_point)
set_tests_properties(results_identical_for_threads_and_instruction_sets_design_point
  PROPERTIES TIMEOUT 300)
