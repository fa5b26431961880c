#include "beam_galerkin/beam_plugin.hpp"

#include <astromic/errors.hpp>

namespace astromic::beam {

BeamGalerkinModel::BeamGalerkinModel(const BladeDefinition& blade, const BeamOptions& options)
    : model_(blade, options) {}

astromic::BladeGeometry BeamGalerkinModel::geometry() const { return model_.geometry(); }

std::vector<std::string> BeamGalerkinModel::property_names() const {
  return BeamModel::property_names();
}

astromic::ModeShapeBasis BeamGalerkinModel::shape_basis(
    const std::vector<double>& span_fractions) const {
  return model_.shape_basis(span_fractions);
}

std::string BeamGalerkinModel::summary() const {
  return normalised_summary(model_.sections().definition());
}

astromic::BladeMatrices BeamGalerkinModel::assemble(const astromic::OperatingPoint& op,
                                                    const astromic::BladeModification& mod) const {
  return model_.assemble(op.rotor_speed_rad_s, mod);
}

BeamOptions parse_beam_options(const astromic::ParameterSet& parameters) {
  BeamOptions options;
  auto get_int = [&](const char* key, int fallback) {
    return parameters.has(key) ? static_cast<int>(parameters.get_int(key)) : fallback;
  };
  auto get_real = [&](const char* key, double fallback) {
    return parameters.has(key) ? parameters.get_real(key) : fallback;
  };
  options.flap_modes = get_int("modes.flap", options.flap_modes);
  options.edge_modes = get_int("modes.edge", options.edge_modes);
  options.torsion_modes = get_int("modes.torsion", options.torsion_modes);
  options.quadrature_points = get_int("quadrature_points", options.quadrature_points);
  options.damping_flap = get_real("damping.flap", options.damping_flap);
  options.damping_edge = get_real("damping.edge", options.damping_edge);
  options.damping_torsion = get_real("damping.torsion", options.damping_torsion);
  validate_beam_options(options);
  return options;
}

namespace {

std::vector<astromic::ParameterSpec> beam_parameters() {
  using astromic::ParameterType;
  std::vector<astromic::ParameterSpec> specs;
  const astromic::ParameterValue two = std::int64_t{2};
  specs.push_back(astromic::parameter_spec(
      "modes.flap", ParameterType::integer, "1", two, 1.0, 10.0,
      "cantilever functions for the axial displacement u (family flap; paper: 2)"));
  specs.push_back(astromic::parameter_spec(
      "modes.edge", ParameterType::integer, "1", two, 1.0, 10.0,
      "cantilever functions for the in-plane displacement w (family edge; paper: 2)"));
  specs.push_back(
      astromic::parameter_spec("modes.torsion", ParameterType::integer, "1", two, 1.0, 10.0,
                               "torsion functions sqrt(2) sin[(2j-1) pi eta / 2] (paper: 2)"));
  specs.push_back(astromic::parameter_spec(
      "quadrature_points", ParameterType::integer, "1", std::int64_t{8}, 2.0, 128.0,
      "Gauss-Legendre points along the span, one aerodynamic strip each (paper: 8, the Table I "
      "stations); the structural integrals use max(this, 4 x the largest mode count) points"));
  specs.push_back(astromic::parameter_spec(
      "damping.flap", ParameterType::real, "1", 0.0, 0.0, 0.5,
      "structural damping ratio of the flap DOFs: (1 + 2 i zeta) on K_ii"));
  specs.push_back(astromic::parameter_spec("damping.edge", ParameterType::real, "1", 0.0, 0.0, 0.5,
                                           "structural damping ratio of the edge DOFs"));
  specs.push_back(
      astromic::parameter_spec("damping.torsion", ParameterType::real, "1", 0.0, 0.0, 0.5,
                               "structural damping ratio of the torsion DOFs (paper: 0.002 case)"));
  for (astromic::ParameterSpec& spec : blade_definition_parameters("blade")) {
    specs.push_back(std::move(spec));
  }
  return specs;
}

astromic::Plugin* create_beam_galerkin(const astromic::ParameterSet& parameters) {
  BladeDefinition blade;
  try {
    blade = parse_blade_definition(parameters.subset("blade"));
  } catch (const astromic::ParameterError& e) {
    // Keys of the blade table are relative to it; the host locates "blade.<key>".
    throw astromic::ParameterError("blade." + e.key(), e.what());
  }
  const BeamOptions options = parse_beam_options(parameters);
  return new BeamGalerkinModel(blade, options);
}

}  // namespace
}  // namespace astromic::beam

const astromic::PluginEntry& beam_galerkin_entry() {
  static const astromic::PluginEntry entry{
      {"beam_galerkin", astromic::PluginKind::structural_model, "1.0.0",
       "Kaza-Kielb pretwisted rotating beam (coupled flap-edge-torsion), Galerkin on cantilever "
       "modes; mistunable properties (mistuning.property): EIxx, EIzz, GJ, EA, EB1, EB2, m, e, "
       "eA, kA, km1, km2",
       astromic::beam::beam_parameters()},
      &astromic::beam::create_beam_galerkin};
  return entry;
}
