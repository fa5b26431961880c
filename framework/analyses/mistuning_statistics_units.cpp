// The units of the statistics (one sample of one spread, pattern and
// operating point): their random factors, blade modifications, symmetry and
// blade matrices, and the exact frequency-iterated solve of one unit.
#include <algorithm>

#include "analyses/mistuning_statistics_run.hpp"
#include "model/frequency_iteration.hpp"

namespace astromic::analyses::statistics_run {

Unit unit_of(std::size_t u, const Settings& s) {
  Unit unit;
  unit.sample = u % s.samples;
  u /= s.samples;
  unit.spread = u % s.spreads.size();
  u /= s.spreads.size();
  unit.pattern = u % s.patterns.size();
  unit.point = u / s.patterns.size();
  return unit;
}

std::size_t unit_count(const Settings& s) {
  return s.points.size() * s.patterns.size() * s.spreads.size() * s.samples;
}

// Random factors: property k of blade b is draw k N + b (properties, then
// frequency families). The same (spread, sample) draws the same factors for
// every pattern and operating point: the comparison is paired.
std::vector<double> factors_of(const Unit& unit, const Settings& s, int blades) {
  FactorLaw law = s.law;
  law.spread = s.spreads[unit.spread];
  const int count = static_cast<int>(s.properties.size() + s.families.size()) * blades;
  return statistics::sample_factors(s.seed, unit.spread, unit.sample, count, law);
}

std::vector<BladeModification> modifications_of(const Unit& unit, const std::vector<double>& f,
                                                const Settings& s, int blades) {
  std::vector<BladeModification> mods(static_cast<std::size_t>(blades));
  const bool alternate = s.patterns[unit.pattern] == "alternate";
  for (int b = 0; b < blades; ++b) {
    BladeModification& m = mods[static_cast<std::size_t>(b)];
    if (alternate)
      m.property_scale[s.intentional_property] = b % 2 == 0 ? s.odd_scale : s.even_scale;
    std::size_t k = 0;
    for (const auto& prop : s.properties) {
      const double x = f[k++ * static_cast<std::size_t>(blades) + static_cast<std::size_t>(b)];
      auto [it, fresh] = m.property_scale.emplace(prop, x);
      if (!fresh) it->second *= x;
    }
    for (const auto& fam : s.families)
      m.frequency_scale[fam] =
          f[k++ * static_cast<std::size_t>(blades) + static_cast<std::size_t>(b)];
    for (const auto& [name, scale] : m.property_scale)
      if (!(scale > 0.0))
        throw DomainError("blade " + std::to_string(b) + " drew " + name + " factor " +
                          std::to_string(scale) + " <= 0; reduce the spread or truncate");
    for (const auto& [name, scale] : m.frequency_scale)
      if (!(scale > 0.0))
        throw DomainError("blade " + std::to_string(b) + " drew " + name +
                          " frequency factor <= 0; reduce the spread or truncate");
  }
  return mods;
}

MistuningSymmetry symmetry_of(const Unit& unit, const Settings& s) {
  if (s.spreads[unit.spread] > 0.0) return MistuningSymmetry::general;
  return s.patterns[unit.pattern] == "alternate" ? MistuningSymmetry::alternate
                                                 : MistuningSymmetry::tuned;
}

std::vector<BladeMatrices> assemble(const model::Study& study, const OperatingPoint& op,
                                    const std::vector<BladeModification>& mods) {
  std::vector<BladeMatrices> blades;
  blades.reserve(mods.size());
  for (const auto& m : mods) blades.push_back(study.structure->assemble(op, m));
  return blades;
}

CascadeModesResult exact_solve(const model::Study& study, const OperatingPoint& op, double omega0,
                               std::vector<BladeMatrices> blades, MistuningSymmetry symmetry,
                               const CascadeModesSettings& settings) {
  CascadeModesResult r;
  r.omega0_rad_s = omega0;
  r.cascade.blades = std::move(blades);
  r.cascade.symmetry = symmetry;
  const auto start =
      model::solve_cascade(study, r.cascade, op, omega0, omega0, &r.problem, nullptr, &r.strips);
  std::vector<CascadeEigenpair> chosen;
  for (const auto& pair : start) {
    const EigenSummary s = summarize(pair, r.problem, r.cascade.blades);
    const auto& fam = settings.selection.families;
    if (std::find(fam.begin(), fam.end(), to_string(s.family)) == fam.end()) continue;
    if (s.nu_bar < settings.selection.min_frequency_ratio ||
        s.nu_bar > settings.selection.max_frequency_ratio)
      continue;
    chosen.push_back(pair);
  }
  if (settings.frequency_iteration) {
    const auto iterated =
        model::iterate_frequencies(study, r.cascade, op, omega0, chosen, settings.iteration);
    for (const auto& m : iterated) {
      if (!m.converged && !settings.report_unconverged)
        throw ConvergenceError("frequency iteration did not converge (exact solve)");
      CascadeMode mode;
      mode.summary = summarize(m.pair, r.problem, r.cascade.blades);
      mode.iterations = m.iterations;
      mode.converged = m.converged;
      mode.omega_aero_rad_s = m.omega_aero_rad_s;
      r.modes.push_back(std::move(mode));
    }
  } else {
    for (const auto& pair : chosen) {
      CascadeMode mode;
      mode.summary = summarize(pair, r.problem, r.cascade.blades);
      mode.omega_aero_rad_s = omega0;
      r.modes.push_back(std::move(mode));
    }
  }
  std::sort(r.modes.begin(), r.modes.end(), [](const CascadeMode& a, const CascadeMode& b) {
    if (a.summary.ibpa_index != b.summary.ibpa_index)
      return a.summary.ibpa_index < b.summary.ibpa_index;
    return a.summary.nu_bar < b.summary.nu_bar;
  });
  double worst = -1e300;
  for (std::size_t i = 0; i < r.modes.size(); ++i)
    if (r.modes[i].converged && r.modes[i].summary.mu_bar > worst) {
      worst = r.modes[i].summary.mu_bar;
      r.least_stable = static_cast<int>(i);
    }
  return r;
}

}  // namespace astromic::analyses::statistics_run
