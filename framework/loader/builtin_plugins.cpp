// The plugins of this repository, linked statically: tests use them without
// loading any library. The CLI loads the same plugins as shared libraries.
#include "loader/builtin_plugins.hpp"

#include "adamczyk_goldstein/ag_plugin.hpp"
#include "beam_galerkin/beam_plugin.hpp"
#include "cascade_solvers/cascade_solvers.hpp"
#include "mistuning/mistuning.hpp"
#include "smith_subsonic/smith_plugin.hpp"
#include "theodorsen/theodorsen.hpp"
#include "typical_section/typical_section.hpp"

namespace astromic::plugins {

std::vector<const PluginEntry*> builtin_plugin_entries() {
  return {&beam_galerkin_entry(),
          &typical_section::typical_section_entry(),
          &smith::smith_subsonic_entry(),
          &adamczyk_goldstein_entry(),
          &theodorsen::theodorsen_aero_entry(),
          &mistuning::tuned_mistuning_entry(),
          &mistuning::alternate_mistuning_entry(),
          &mistuning::explicit_mistuning_entry(),
          &mistuning::random_mistuning_entry(),
          &cascade_solvers::tuned_solver_entry(),
          &cascade_solvers::alternate_solver_entry(),
          &cascade_solvers::general_solver_entry(),
          &cascade_solvers::auto_solver_entry()};
}

}  // namespace astromic::plugins
