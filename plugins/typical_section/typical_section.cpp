#include "typical_section.hpp"

#include <astromic/errors.hpp>
#include <cmath>
#include <complex>
#include <numbers>
#include <sstream>

namespace astromic::typical_section {

namespace {

double scale_of(const std::map<std::string, double>& scales, const std::string& name) {
  auto it = scales.find(name);
  return it == scales.end() ? 1.0 : it->second;
}

void check_modification(const BladeModification& mod) {
  const std::vector<std::string> names = section_property_names();
  for (const auto& [name, value] : mod.property_scale) {
    bool known = false;
    for (const auto& n : names) known = known || n == name;
    if (!known) {
      throw ParameterError(name, "typical_section has no property '" + name +
                                     "' (known: omega_h, omega_alpha, mass_ratio, x_alpha, "
                                     "r_alpha; with mode = \"derived_from_blade\" also the "
                                     "beam's EIxx, EIzz, GJ, EA, EB1, EB2)");
    }
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw ParameterError(name, "scale of '" + name + "' must be finite and > 0");
    }
  }
  // "edge" is accepted and has no DOF here: a pattern written for a beam
  // model must still run on a typical section.
  for (const auto* table : {&mod.frequency_scale, &mod.damping_ratio}) {
    for (const auto& [family, value] : *table) {
      if (family != "flap" && family != "edge" && family != "torsion") {
        throw ParameterError(family,
                             "unknown mode family '" + family + "' (known: flap, edge, torsion)");
      }
      if (!std::isfinite(value) || value < 0.0 || (table == &mod.frequency_scale && value == 0.0)) {
        throw ParameterError(family, "value for family '" + family + "' out of range");
      }
    }
  }
}

}  // namespace

std::vector<std::string> section_property_names() {
  return {"omega_h", "omega_alpha", "mass_ratio", "x_alpha", "r_alpha"};
}

BladeMatrices section_matrices(const SectionState& state, const BladeModification& mod) {
  check_modification(mod);
  const auto& ps = mod.property_scale;
  const auto& fs = mod.frequency_scale;
  // Scaling the mass ratio at fixed frequencies changes the inertia relative
  // to the air, not the frequencies: both M and K scale with m.
  const double mass = state.mass_per_length_kg_m * scale_of(ps, "mass_ratio");
  const double x_alpha = state.static_unbalance * scale_of(ps, "x_alpha");
  const double r_alpha = state.radius_of_gyration * scale_of(ps, "r_alpha");
  const double omega_h =
      state.plunge_frequency_rad_s * scale_of(ps, "omega_h") * scale_of(fs, "flap");
  const double omega_alpha =
      state.torsion_frequency_rad_s * scale_of(ps, "omega_alpha") * scale_of(fs, "torsion");
  const auto damping = [&](const char* family, double fallback) {
    auto it = mod.damping_ratio.find(family);
    return it == mod.damping_ratio.end() ? fallback : it->second;
  };
  const double zeta_h = damping("flap", state.plunge_damping_ratio);
  const double zeta_alpha = damping("torsion", state.pitch_damping_ratio);

  if (!(r_alpha * r_alpha > x_alpha * x_alpha)) {
    std::ostringstream msg;
    msg << "typical_section: r_alpha^2 = " << r_alpha * r_alpha
        << " must exceed x_alpha^2 = " << x_alpha * x_alpha
        << " (the moment of inertia about the centre of mass is positive)";
    throw DomainError(msg.str());
  }

  const double b = state.semichord_m;
  const double mb2 = mass * b * b;
  const std::complex<double> i(0.0, 1.0);

  BladeMatrices out;
  out.mass.resize(2, 2);
  out.mass << mb2, mb2 * x_alpha, mb2 * x_alpha, mb2 * r_alpha * r_alpha;
  out.stiffness = Eigen::MatrixXcd::Zero(2, 2);
  out.stiffness(0, 0) = mb2 * omega_h * omega_h * (1.0 + 2.0 * i * zeta_h);
  out.stiffness(1, 1) =
      mb2 * r_alpha * r_alpha * omega_alpha * omega_alpha * (1.0 + 2.0 * i * zeta_alpha);
  out.dofs = {DofInfo{ModeFamily::flap, 1, "plunge"}, DofInfo{ModeFamily::torsion, 1, "pitch"}};

  StripStation strip;
  strip.span_fraction = state.span_fraction;
  strip.radius_m = state.radius_m;
  strip.weight_m = 1.0;
  strip.semichord_m = b;
  strip.stagger_rad = state.stagger_rad;
  strip.gap_chord = state.gap_chord;
  strip.pivot = state.elastic_axis;
  strip.plunge_m = Eigen::Vector2d(b, 0.0);
  strip.pitch_rad = Eigen::Vector2d(0.0, 1.0);
  strip.fixed_flow = state.fixed_flow;
  out.strips = {strip};

  // Koenig's split of the kinetic energy: translation of the centre of mass
  // (normal to the chord, displacement b (q0 + x_a q1)) is "flap", rotation
  // about the centre of mass is "torsion". The two add up to M exactly.
  out.family_mass[static_cast<int>(ModeFamily::flap)] =
      mb2 * (Eigen::Matrix2d() << 1.0, x_alpha, x_alpha, x_alpha * x_alpha).finished();
  out.family_mass[static_cast<int>(ModeFamily::edge)] = Eigen::MatrixXd::Zero(2, 2);
  out.family_mass[static_cast<int>(ModeFamily::torsion)] =
      mb2 * (Eigen::Matrix2d() << 0.0, 0.0, 0.0, r_alpha * r_alpha - x_alpha * x_alpha).finished();
  return out;
}

TypicalSection::TypicalSection(SectionStateFunction state, BladeGeometry geometry,
                               std::vector<std::string> source_property_names)
    : state_(std::move(state)),
      geometry_(geometry),
      source_property_names_(std::move(source_property_names)) {}

std::vector<std::string> TypicalSection::property_names() const {
  std::vector<std::string> names = section_property_names();
  names.insert(names.end(), source_property_names_.begin(), source_property_names_.end());
  return names;
}

ModeShapeBasis TypicalSection::shape_basis(const std::vector<double>&) const {
  const SectionState s = state(OperatingPoint{});
  ModeShapeBasis basis;
  basis.span_fractions = {s.span_fraction};
  basis.semichord_m = {s.semichord_m};
  basis.flap_m = Eigen::MatrixXd::Zero(1, 2);
  basis.flap_m(0, 0) = s.semichord_m;
  basis.edge_m = Eigen::MatrixXd::Zero(1, 2);
  basis.torsion_rad = Eigen::MatrixXd::Zero(1, 2);
  basis.torsion_rad(0, 1) = 1.0;
  return basis;
}

BladeMatrices TypicalSection::assemble(const OperatingPoint& op,
                                       const BladeModification& mod) const {
  std::map<std::string, double> source_scales;
  BladeModification section_mod = mod;
  for (const auto& name : source_property_names_) {
    auto it = section_mod.property_scale.find(name);
    if (it == section_mod.property_scale.end()) continue;
    if (!(it->second > 0.0) || !std::isfinite(it->second)) {
      throw ParameterError(name, "scale of '" + name + "' must be finite and > 0");
    }
    source_scales.insert(*it);
    section_mod.property_scale.erase(it);
  }
  return section_matrices(state_(op, source_scales), section_mod);
}

namespace {

std::optional<double> optional_real(const ParameterSet& p, const std::string& name) {
  if (!p.has(name)) return std::nullopt;
  return p.get_real(name);
}

double required_real(const ParameterSet& p, const std::string& name, const std::string& mode) {
  if (!p.has(name)) {
    throw ParameterError(name, "'" + name + "' is required when mode = \"" + mode + "\"");
  }
  return p.get_real(name);
}

void require_positive(double value, const std::string& name) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw ParameterError(name, "'" + name + "' must be finite and > 0");
  }
}

TypicalSection* create_direct(const ParameterSet& p) {
  const std::string mode = "direct";
  SectionState base;
  const double mass_ratio = required_real(p, "mass_ratio", mode);
  base.radius_of_gyration = required_real(p, "radius_of_gyration", mode);
  base.static_unbalance = p.get_real("static_unbalance");
  base.elastic_axis = p.get_real("elastic_axis");
  const double frequency_ratio = required_real(p, "frequency_ratio", mode);
  base.torsion_frequency_rad_s = required_real(p, "torsion_frequency_rad_s", mode);
  base.plunge_frequency_rad_s = frequency_ratio * base.torsion_frequency_rad_s;
  base.semichord_m = required_real(p, "semichord_m", mode);
  base.plunge_damping_ratio = p.get_real("damping.plunge");
  base.pitch_damping_ratio = p.get_real("damping.pitch");
  base.gap_chord = p.get_real("gap_chord");
  base.stagger_rad = p.get_real("stagger_deg") * std::numbers::pi / 180.0;
  const int blade_count = static_cast<int>(p.get_int("blade_count"));
  for (const char* name : {"mass_ratio", "radius_of_gyration", "frequency_ratio",
                           "torsion_frequency_rad_s", "semichord_m", "gap_chord"}) {
    require_positive(p.get_real(name), name);
  }
  if (blade_count < 1) throw ParameterError("blade_count", "'blade_count' must be >= 1");
  if (!(base.radius_of_gyration * base.radius_of_gyration >
        base.static_unbalance * base.static_unbalance)) {
    throw ParameterError("radius_of_gyration",
                         "radius_of_gyration^2 must exceed static_unbalance^2");
  }
  // The radius that makes gap/chord = 2 pi r / (N 2 b) hold; only reported.
  base.radius_m = blade_count * base.gap_chord * 2.0 * base.semichord_m / (2.0 * std::numbers::pi);
  base.span_fraction = 0.0;

  const auto reduced_velocity = optional_real(p, "reduced_velocity");
  const auto velocity = optional_real(p, "velocity_m_s");
  if (reduced_velocity.has_value() == velocity.has_value()) {
    throw ParameterError(reduced_velocity ? "velocity_m_s" : "reduced_velocity",
                         "give exactly one of 'reduced_velocity' and 'velocity_m_s' when mode = "
                         "\"direct\"");
  }
  FixedFlow flow;
  flow.mach = p.get_real("mach");
  // The flow follows the nominal torsion frequency, so a frequency mistuning
  // never changes the free stream.
  flow.velocity_m_s =
      velocity ? *velocity : *reduced_velocity * base.semichord_m * base.torsion_frequency_rad_s;
  require_positive(flow.velocity_m_s, velocity ? "velocity_m_s" : "reduced_velocity");
  base.fixed_flow = flow;

  BladeGeometry geometry{blade_count, base.radius_m, base.radius_m};
  return new TypicalSection(
      [base, mass_ratio](const OperatingPoint& op, const std::map<std::string, double>&) {
        SectionState s = base;
        s.mass_per_length_kg_m =
            mass_ratio * std::numbers::pi * op.air_density_kg_m3 * s.semichord_m * s.semichord_m;
        return s;
      },
      geometry);
}

std::vector<ParameterSpec> direct_parameters() {
  using T = ParameterType;
  const std::nullopt_t none = std::nullopt;
  ParameterSpec mode =
      parameter_spec("mode", T::string, "", std::string("direct"), none, none,
                     "\"direct\": section given by the nondimensional parameters below; "
                     "\"derived_from_blade\": from a beam blade at span station "
                     "span_fraction");
  mode.choices = {"direct", "derived_from_blade"};
  return {
      mode,
      parameter_spec("mass_ratio", T::real, "1", none, 0.0, none,
                     "mu = m / (pi rho b^2), rho from the operating point (direct mode)"),
      parameter_spec("radius_of_gyration", T::real, "1", none, 0.0, none,
                     "r_alpha about the elastic axis, semichords (direct mode)"),
      parameter_spec("static_unbalance", T::real, "1", 0.0, none, none,
                     "x_alpha: centre of mass aft of the elastic axis, semichords (direct mode)"),
      parameter_spec("elastic_axis", T::real, "1", 0.0, -1.0, 1.0,
                     "a: elastic (pitch) axis aft of mid-chord, semichords (direct mode)"),
      parameter_spec("frequency_ratio", T::real, "1", none, 0.0, none,
                     "omega_h / omega_alpha, uncoupled (direct mode)"),
      parameter_spec("torsion_frequency_rad_s", T::real, "rad/s", none, 0.0, none,
                     "omega_alpha, uncoupled pitch frequency about the elastic axis (direct mode)"),
      parameter_spec("semichord_m", T::real, "m", none, 0.0, none, "b (direct mode)"),
      parameter_spec("damping.plunge", T::real, "1", 0.0, 0.0, none,
                     "zeta_h: K_hh carries (1 + 2 i zeta_h)"),
      parameter_spec("damping.pitch", T::real, "1", 0.0, 0.0, none,
                     "zeta_alpha: K_aa carries (1 + 2 i zeta_alpha)"),
      parameter_spec("gap_chord", T::real, "1", 1.0, 0.0, none,
                     "s / c of the cascade (direct mode)"),
      parameter_spec("stagger_deg", T::real, "deg", 0.0, -90.0, 90.0,
                     "chord angle from the axial direction (direct mode)"),
      parameter_spec("blade_count", T::integer, "1", std::int64_t{1}, 1.0, none, "N (direct mode)"),
      parameter_spec("mach", T::real, "1", 0.0, 0.0, none, "chordwise Mach number (direct mode)"),
      parameter_spec("reduced_velocity", T::real, "1", none, 0.0, none,
                     "U / (b omega_alpha); give this or velocity_m_s (direct mode)"),
      parameter_spec("velocity_m_s", T::real, "m/s", none, 0.0, none,
                     "chordwise speed U; give this or reduced_velocity (direct mode)"),
  };
}

}  // namespace

// Defined in typical_section_derived.cpp (or a stub when the beam library is
// not part of the build).
TypicalSection* create_derived(const ParameterSet& parameters);
std::vector<ParameterSpec> derived_parameters();

TypicalSection* create_typical_section(const ParameterSet& parameters) {
  const std::string& mode = parameters.get_string("mode");
  if (mode == "direct") return create_direct(parameters);
  if (mode == "derived_from_blade") return create_derived(parameters);
  throw ParameterError("mode", "unknown mode \"" + mode + "\" (direct, derived_from_blade)");
}

namespace {
Plugin* create_plugin(const ParameterSet& parameters) { return create_typical_section(parameters); }

std::vector<ParameterSpec> all_parameters() {
  std::vector<ParameterSpec> specs = direct_parameters();
  for (auto& spec : derived_parameters()) specs.push_back(std::move(spec));
  return specs;
}
}  // namespace

const PluginEntry& typical_section_entry() {
  static const PluginEntry entry{
      PluginDescriptor{"typical_section", PluginKind::structural_model, "1.0.0",
                       "Two-DOF (plunge, pitch) typical section per blade, given directly or "
                       "derived from a beam blade at one span station; mistunable properties "
                       "(mistuning.property): omega_h, omega_alpha, mass_ratio, x_alpha, r_alpha "
                       "(derived_from_blade: also EIxx, EIzz, GJ, EA, EB1, EB2)",
                       all_parameters()},
      &create_plugin};
  return entry;
}

}  // namespace astromic::typical_section
