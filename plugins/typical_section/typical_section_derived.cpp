// mode = "derived_from_blade": the typical section of a beam blade at one
// span station (rule and reasoning: docs/theory/typical-section.md).
#include <astromic/errors.hpp>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>

#include "beam_galerkin/beam_model.hpp"
#include "beam_galerkin/blade_definition.hpp"
#include "beam_galerkin/modal_analysis.hpp"
#include "typical_section.hpp"

namespace astromic::typical_section {

namespace {

// Lowest non-divergent natural frequency whose kinetic energy is mostly of
// the given family.
double first_frequency_of(const beam::NaturalModes& modes, ModeFamily family,
                          double rotor_speed_rad_s) {
  for (Eigen::Index k = 0; k < modes.frequency_rad_s.size(); ++k) {
    if (modes.dominant_family[static_cast<std::size_t>(k)] == family &&
        modes.frequency_rad_s[k] > 0.0) {
      return modes.frequency_rad_s[k];
    }
  }
  std::ostringstream msg;
  msg << "typical_section (derived_from_blade): the beam has no " << to_string(family)
      << "-dominated mode at rotor speed " << rotor_speed_rad_s << " rad/s";
  throw DomainError(msg.str());
}

}  // namespace

TypicalSection* create_derived(const ParameterSet& p) {
  // Direct-mode parameters without defaults must not be given: silently
  // ignoring them would hide a config mistake.
  for (const char* name :
       {"mass_ratio", "radius_of_gyration", "frequency_ratio", "torsion_frequency_rad_s",
        "semichord_m", "reduced_velocity", "velocity_m_s"}) {
    if (p.has(name)) {
      throw ParameterError(name, std::string("'") + name +
                                     "' is not used when mode = \"derived_from_blade\" (the "
                                     "section comes from the blade)");
    }
  }
  beam::BladeDefinition blade;
  try {
    blade = beam::parse_blade_definition(p.subset("blade"));
  } catch (const ParameterError& e) {
    throw ParameterError("blade." + e.key(), e.what());  // keys relative to this plugin
  }
  const double eta = p.get_real("span_fraction");
  if (!(eta >= 0.0 && eta <= 1.0)) {
    throw ParameterError("span_fraction", "'span_fraction' must be in [0, 1]");
  }
  beam::BeamOptions options;
  options.flap_modes = options.edge_modes = options.torsion_modes =
      static_cast<int>(p.get_int("beam_modes"));
  beam::validate_beam_options(options);
  auto model = std::make_shared<const beam::BeamModel>(blade, options);

  const beam::SectionProperties s = model->sections().at(eta);
  SectionState base;
  base.mass_per_length_kg_m = s.mass_kg_m;
  base.semichord_m = s.semichord_m;
  // Polar mass radius of gyration about the elastic axis, k_m^2 = k_m1^2 +
  // k_m2^2: the inertia of the beam's torsion equation.
  base.radius_of_gyration = std::sqrt(s.km1_m * s.km1_m + s.km2_m * s.km2_m) / s.semichord_m;
  base.static_unbalance = s.e_m / s.semichord_m;
  base.elastic_axis = s.elastic_axis;
  base.plunge_damping_ratio = p.get_real("damping.plunge");
  base.pitch_damping_ratio = p.get_real("damping.pitch");
  base.stagger_rad = s.pretwist_rad;
  base.radius_m = s.radius_m;
  base.span_fraction = eta;
  const int blade_count = blade.reference.blade_count;
  base.gap_chord = 2.0 * std::numbers::pi * s.radius_m / (blade_count * 2.0 * s.semichord_m);
  base.fixed_flow.reset();  // the host computes the relative flow at radius_m
  if (!(base.radius_of_gyration * base.radius_of_gyration >
        base.static_unbalance * base.static_unbalance)) {
    throw ParameterError("span_fraction",
                         "the blade section at span_fraction has r_alpha^2 <= x_alpha^2");
  }

  // Stiffness properties of the beam change only the frequencies of the
  // section, so they are applied exactly by recomputing the beam's modes
  // (e.g. an alternate GJ mistuning, as in Kaza & Kielb's Fig. 5). Inertia
  // properties are left to the section's own names (mass_ratio, r_alpha,
  // x_alpha) to keep one meaning per name.
  std::vector<std::string> stiffness_names = {"EIxx", "EIzz", "GJ", "EA", "EB1", "EB2"};
  return new TypicalSection(
      [base, model](const OperatingPoint& op, const std::map<std::string, double>& scales) {
        SectionState state = base;
        BladeModification beam_mod;
        beam_mod.property_scale = scales;
        const beam::NaturalModes modes =
            beam::natural_modes(model->assemble(op.rotor_speed_rad_s, beam_mod));
        state.plunge_frequency_rad_s =
            first_frequency_of(modes, ModeFamily::flap, op.rotor_speed_rad_s);
        state.torsion_frequency_rad_s =
            first_frequency_of(modes, ModeFamily::torsion, op.rotor_speed_rad_s);
        return state;
      },
      model->geometry(), std::move(stiffness_names));
}

std::vector<ParameterSpec> derived_parameters() {
  std::vector<ParameterSpec> specs;
  specs.push_back(parameter_spec("span_fraction", ParameterType::real, "1", 0.7, 0.0, 1.0,
                                 "eta = (r - R_hub) / L of the section (derived_from_blade)"));
  specs.push_back(parameter_spec("beam_modes", ParameterType::integer, "1", std::int64_t{2}, 1.0,
                                 10.0,
                                 "Galerkin functions per family of the beam that gives the "
                                 "frequencies (derived_from_blade; paper: 2)"));
  // The blade keys are needed only in this mode, so none is required at
  // validation time; parse_blade_definition names a missing one.
  for (ParameterSpec& spec : beam::blade_definition_parameters("blade")) {
    spec.required = false;
    spec.description += " (derived_from_blade)";
    specs.push_back(std::move(spec));
  }
  return specs;
}

}  // namespace astromic::typical_section
