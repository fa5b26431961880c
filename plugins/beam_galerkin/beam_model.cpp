#include "beam_galerkin/beam_model.hpp"

#include <algorithm>
#include <astromic/errors.hpp>
#include <cmath>
#include <numbers>

#include "beam_galerkin/beam_functions.hpp"

namespace astromic::beam {
namespace {

using Exponents = std::array<int, kSectionPropertyCount>;

// Exponent vector of a product of sectional properties, e.g. {m, e} = m e.
Exponents product_of(std::initializer_list<std::pair<SectionProperty, int>> factors) {
  Exponents exponents{};
  for (const auto& [property, power] : factors) exponents[static_cast<int>(property)] += power;
  return exponents;
}

int family_index(const std::string& name, const char* what) {
  if (name == "flap") return 0;
  if (name == "edge") return 1;
  if (name == "torsion") return 2;
  throw astromic::ParameterError(
      std::string(what) + "." + name,
      "unknown mode family '" + name + "' (expected flap, edge or torsion)");
}

}  // namespace

void validate_beam_options(const BeamOptions& options) {
  auto check_modes = [](int count, const char* key) {
    if (count < 1 || count > 10) {
      throw astromic::ParameterError(key, std::string(key) + " must be between 1 and 10");
    }
  };
  check_modes(options.flap_modes, "modes.flap");
  check_modes(options.edge_modes, "modes.edge");
  check_modes(options.torsion_modes, "modes.torsion");
  if (options.quadrature_points < 2 || options.quadrature_points > 128) {
    throw astromic::ParameterError("quadrature_points", "quadrature_points must be in [2, 128]");
  }
  auto check_damping = [](double zeta, const char* key) {
    if (!(zeta >= 0.0 && zeta <= 0.5)) {
      throw astromic::ParameterError(key, std::string(key) + " must be in [0, 0.5]");
    }
  };
  check_damping(options.damping_flap, "damping.flap");
  check_damping(options.damping_edge, "damping.edge");
  check_damping(options.damping_torsion, "damping.torsion");
}

const std::vector<std::string>& BeamModel::property_names() {
  static const std::vector<std::string> names = {"EIxx", "EIzz", "GJ", "EA", "EB1", "EB2",
                                                 "m",    "e",    "eA", "kA", "km1", "km2"};
  return names;
}

BeamModel::BeamModel(const BladeDefinition& blade, const BeamOptions& options)
    : sections_(blade), options_(options) {
  validate_beam_options(options_);
  auto add_family = [&](astromic::ModeFamily family, int count) {
    for (int j = 1; j <= count; ++j) {
      dofs_.push_back(
          {family, j, std::string(astromic::to_string(family)) + " " + std::to_string(j)});
    }
  };
  add_family(astromic::ModeFamily::flap, options_.flap_modes);
  add_family(astromic::ModeFamily::edge, options_.edge_modes);
  add_family(astromic::ModeFamily::torsion, options_.torsion_modes);
  build();
}

BeamModel::Term& BeamModel::term(Target target, Exponents exponents) {
  for (Term& t : terms_) {
    if (t.target == target && t.exponents == exponents) return t;
  }
  const int n = dof_count();
  terms_.push_back({target, exponents, Eigen::MatrixXd::Zero(n, n)});
  return terms_.back();
}

void BeamModel::build() {
  using P = SectionProperty;
  const int n = dof_count();
  const int nf = options_.flap_modes;
  const int ne = options_.edge_modes;
  const int nt = options_.torsion_modes;
  const BladeReference& ref = sections_.definition().reference;
  const double L = sections_.span_m();
  const double b_ref = ref.reference_semichord_m;

  std::vector<CantileverFunction> bending;
  for (int j = 1; j <= std::max(nf, ne); ++j) bending.emplace_back(j);

  const Exponents m1 = product_of({{P::m, 1}});
  const Exponents me = product_of({{P::m, 1}, {P::e, 1}});
  const Exponents me2 = product_of({{P::m, 1}, {P::e, 2}});
  const Exponents mkm1 = product_of({{P::m, 1}, {P::km1, 2}});
  const Exponents mkm2 = product_of({{P::m, 1}, {P::km2, 2}});
  const Exponents meA = product_of({{P::m, 1}, {P::eA, 1}});
  const Exponents mkA = product_of({{P::m, 1}, {P::kA, 2}});

  // The strips sit at the quadrature_points Gauss points (the paper's 8
  // stations). The structural integrals use at least 4 points per function
  // of the largest family: with as many functions as points the rule
  // aliases the high functions onto the low ones (8 functions at 8 points
  // gave a spurious 1F of 5 Hz on the paper's blade), and products of two
  // functions of order j oscillate about 2j times along the span.
  const int structural_points = std::max(options_.quadrature_points, 4 * std::max({nf, ne, nt}));
  const QuadratureRule rule = gauss_legendre_unit(structural_points);
  const QuadratureRule strip_rule = gauss_legendre_unit(options_.quadrature_points);
  Eigen::VectorXd u0(n), u1(n), u2(n), w0(n), w1(n), w2(n), a0(n), a1(n);
  // Displacement fields per unit q_i and their r-derivatives (SI) at eta.
  auto fields = [&](double eta) {
    u0.setZero();
    u1.setZero();
    u2.setZero();
    w0.setZero();
    w1.setZero();
    w2.setZero();
    a0.setZero();
    a1.setZero();
    for (int j = 0; j < nf; ++j) {
      const BendingFunctionValue f = bending[j](eta);
      u0[j] = b_ref * f.value;
      u1[j] = b_ref * f.d1 / L;
      u2[j] = b_ref * f.d2 / (L * L);
    }
    for (int j = 0; j < ne; ++j) {
      const BendingFunctionValue f = bending[j](eta);
      w0[nf + j] = b_ref * f.value;
      w1[nf + j] = b_ref * f.d1 / L;
      w2[nf + j] = b_ref * f.d2 / (L * L);
    }
    for (int j = 0; j < nt; ++j) {
      const TorsionFunctionValue f = torsion_function(j + 1, eta);
      a0[nf + ne + j] = f.value;
      a1[nf + ne + j] = f.d1 / L;
    }
  };
  for (std::size_t k = 0; k < rule.nodes.size(); ++k) {
    const double eta = rule.nodes[k];
    const double dr = L * rule.weights[k];
    const SectionProperties s = sections_.at(eta);
    const double tension = sections_.tension_per_speed_squared(eta);  // T_c / Omega^2
    const double sin_xi = std::sin(s.pretwist_rad);
    const double cos_xi = std::cos(s.pretwist_rad);
    const double cos_2xi = std::cos(2.0 * s.pretwist_rad);
    fields(eta);
    // Curvatures in the principal axes (normal to / along the chord),
    // plunge h (normal to the chord) and chordwise motion g.
    const Eigen::VectorXd kappa_normal = sin_xi * u2 + cos_xi * w2;
    const Eigen::VectorXd kappa_chord = cos_xi * u2 - sin_xi * w2;
    const Eigen::VectorXd h0 = sin_xi * u0 + cos_xi * w0;
    const Eigen::VectorXd h1 = sin_xi * u1 + cos_xi * w1;
    const Eigen::VectorXd g0 = cos_xi * u0 - sin_xi * w0;

    auto square = [](const Eigen::VectorXd& a) -> Eigen::MatrixXd { return a * a.transpose(); };
    auto cross = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) -> Eigen::MatrixXd {
      return a * b.transpose() + b * a.transpose();
    };
    // Nominal properties; assemble() multiplies each term by its scale factors.
    const double mass = s.mass_kg_m;
    const double e = s.e_m;
    const double km1_sq = s.km1_m * s.km1_m;
    const double km2_sq = s.km2_m * s.km2_m;

    // Kinetic energy 1/2 int [m (u_t^2 + w_t^2) + 2 m e h_t alpha_t + m km^2 alpha_t^2] dr.
    term(Target::mass, m1).matrix += dr * mass * (square(u0) + square(w0));
    term(Target::mass, me).matrix += dr * mass * e * cross(h0, a0);
    term(Target::mass, mkm1).matrix += dr * mass * km1_sq * square(a0);
    term(Target::mass, mkm2).matrix += dr * mass * km2_sq * square(a0);

    // Strain energy (A14): flatwise and edgewise bending, torsion, warping terms.
    term(Target::elastic, product_of({{P::EIxx, 1}})).matrix +=
        dr * s.EIxx_N_m2 * square(kappa_normal);
    term(Target::elastic, product_of({{P::EIzz, 1}})).matrix +=
        dr * s.EIzz_N_m2 * square(kappa_chord);
    term(Target::elastic, product_of({{P::GJ, 1}})).matrix += dr * s.GJ_N_m2 * square(a1);
    term(Target::elastic, product_of({{P::EB1, 1}})).matrix +=
        dr * s.EB1_N_m4 * s.pretwist_rate_rad_m * s.pretwist_rate_rad_m * square(a1);
    term(Target::elastic, product_of({{P::EB2, 1}})).matrix +=
        dr * s.EB2_N_m3 * s.pretwist_rate_rad_m * cross(kappa_chord, a1);

    // Centrifugal potential per Omega^2: tension times foreshortening ...
    term(Target::rotational, m1).matrix += dr * tension * (square(u1) + square(w1));
    term(Target::rotational, meA).matrix += -dr * tension * s.eA_m * cross(kappa_normal, a0);
    term(Target::rotational, mkA).matrix += dr * tension * s.kA_m * s.kA_m * square(a1);
    // ... the radial shift of the mass centroid by alpha times the slope ...
    term(Target::rotational, me).matrix += dr * mass * e * s.radius_m * cross(h1, a0);
    // ... and -1/2 Omega^2 int rho Z^2 (Z: distance in the plane of rotation
    // perpendicular to the span axis): softening of w, propeller moment.
    term(Target::rotational, m1).matrix += -dr * mass * square(w0);
    term(Target::rotational, me).matrix += -dr * mass * e * cos_xi * cross(w0, a0);
    term(Target::rotational, mkm2).matrix += -dr * mass * km2_sq * cos_2xi * square(a0);
    term(Target::rotational, mkm1).matrix += dr * mass * km1_sq * cos_2xi * square(a0);

    // Kinetic-energy partition: mass-centroid motion normal to the chord,
    // motion along the chord, rotation about the mass centroid.
    term(Target::family_flap, m1).matrix += dr * mass * square(h0);
    term(Target::family_flap, me).matrix += dr * mass * e * cross(h0, a0);
    term(Target::family_flap, me2).matrix += dr * mass * e * e * square(a0);
    term(Target::family_edge, m1).matrix += dr * mass * square(g0);
    term(Target::family_torsion, mkm1).matrix += dr * mass * km1_sq * square(a0);
    term(Target::family_torsion, mkm2).matrix += dr * mass * km2_sq * square(a0);
    term(Target::family_torsion, me2).matrix += -dr * mass * e * e * square(a0);
  }
  for (std::size_t k = 0; k < strip_rule.nodes.size(); ++k) {
    const double eta = strip_rule.nodes[k];
    const double dr = L * strip_rule.weights[k];
    const SectionProperties s = sections_.at(eta);
    fields(eta);
    const Eigen::VectorXd h0 = std::sin(s.pretwist_rad) * u0 + std::cos(s.pretwist_rad) * w0;
    astromic::StripStation strip;
    strip.span_fraction = eta;
    strip.radius_m = s.radius_m;
    strip.weight_m = dr;
    strip.semichord_m = s.semichord_m;
    strip.stagger_rad = s.pretwist_rad;
    strip.gap_chord = 2.0 * std::numbers::pi * s.radius_m / (ref.blade_count * 2.0 * s.semichord_m);
    strip.pivot = s.elastic_axis;
    strip.plunge_m = h0;
    strip.pitch_rad = a0;
    strips_.push_back(std::move(strip));
  }
  // Symmetrise against rounding in the outer products (exactly symmetric in
  // exact arithmetic: every term derives from a quadratic form).
  for (Term& t : terms_) t.matrix = 0.5 * (t.matrix + t.matrix.transpose()).eval();
}

astromic::ModeShapeBasis BeamModel::shape_basis(const std::vector<double>& span_fractions) const {
  const int n = dof_count();
  const int nf = options_.flap_modes;
  const int ne = options_.edge_modes;
  const int nt = options_.torsion_modes;
  const double b_ref = sections_.definition().reference.reference_semichord_m;
  const auto stations = static_cast<Eigen::Index>(span_fractions.size());
  astromic::ModeShapeBasis basis;
  basis.span_fractions = span_fractions;
  basis.flap_m = Eigen::MatrixXd::Zero(stations, n);
  basis.edge_m = Eigen::MatrixXd::Zero(stations, n);
  basis.torsion_rad = Eigen::MatrixXd::Zero(stations, n);
  for (Eigen::Index k = 0; k < stations; ++k) {
    const double eta = span_fractions[static_cast<std::size_t>(k)];
    if (!(eta >= 0.0 && eta <= 1.0)) {
      throw astromic::ParameterError("span_fractions", "span fractions must lie in [0, 1]");
    }
    const SectionProperties s = sections_.at(eta);
    basis.semichord_m.push_back(s.semichord_m);
    const double sin_xi = std::sin(s.pretwist_rad);
    const double cos_xi = std::cos(s.pretwist_rad);
    for (int j = 0; j < nf; ++j) {
      const double u = b_ref * CantileverFunction(j + 1)(eta).value;
      basis.flap_m(k, j) = sin_xi * u;
      basis.edge_m(k, j) = cos_xi * u;
    }
    for (int j = 0; j < ne; ++j) {
      const double w = b_ref * CantileverFunction(j + 1)(eta).value;
      basis.flap_m(k, nf + j) = cos_xi * w;
      basis.edge_m(k, nf + j) = -sin_xi * w;
    }
    for (int j = 0; j < nt; ++j) {
      basis.torsion_rad(k, nf + ne + j) = torsion_function(j + 1, eta).value;
    }
  }
  return basis;
}

astromic::BladeGeometry BeamModel::geometry() const {
  const BladeReference& ref = sections_.definition().reference;
  return {ref.blade_count, ref.hub_radius_m, ref.tip_radius_m};
}

astromic::BladeMatrices BeamModel::assemble(double rotor_speed_rad_s,
                                            const astromic::BladeModification& mod) const {
  if (!std::isfinite(rotor_speed_rad_s)) {
    throw astromic::ParameterError("rotor_speed_rad_s", "rotor speed must be finite");
  }
  std::array<double, kSectionPropertyCount> scale;
  scale.fill(1.0);
  const std::vector<std::string>& names = property_names();
  for (const auto& [name, value] : mod.property_scale) {
    int index = -1;
    for (int p = 0; p < kSectionPropertyCount; ++p) {
      if (names[p] == name) index = p;
    }
    if (index < 0) {
      throw astromic::ParameterError("property_scale." + name,
                                     "unknown sectional property '" + name +
                                         "' (beam_galerkin accepts EIxx, EIzz, GJ, EA, EB1, EB2, "
                                         "m, e, eA, kA, km1, km2)");
    }
    const bool must_be_positive = index <= static_cast<int>(SectionProperty::GJ) ||
                                  index == static_cast<int>(SectionProperty::m);
    if (!std::isfinite(value) || value < 0.0 || (must_be_positive && value == 0.0)) {
      throw astromic::ParameterError("property_scale." + name,
                                     "scale factor of " + name + " must be finite and positive");
    }
    scale[index] = value;
  }
  std::array<double, 3> frequency_scale{1.0, 1.0, 1.0};
  for (const auto& [family, value] : mod.frequency_scale) {
    if (!std::isfinite(value) || value <= 0.0) {
      throw astromic::ParameterError("frequency_scale." + family,
                                     "frequency scale must be finite and positive");
    }
    frequency_scale[family_index(family, "frequency_scale")] = value;
  }
  std::array<double, 3> damping{options_.damping_flap, options_.damping_edge,
                                options_.damping_torsion};
  for (const auto& [family, value] : mod.damping_ratio) {
    if (!(value >= 0.0 && value <= 0.5)) {
      throw astromic::ParameterError("damping_ratio." + family,
                                     "damping ratio must be in [0, 0.5]");
    }
    damping[family_index(family, "damping_ratio")] = value;
  }

  const int n = dof_count();
  astromic::BladeMatrices out;
  out.mass = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd stiffness = Eigen::MatrixXd::Zero(n, n);
  for (auto& f : out.family_mass) f = Eigen::MatrixXd::Zero(n, n);
  const double speed_sq = rotor_speed_rad_s * rotor_speed_rad_s;
  for (const Term& t : terms_) {
    double factor = 1.0;
    for (int p = 0; p < kSectionPropertyCount; ++p) {
      for (int power = 0; power < t.exponents[p]; ++power) factor *= scale[p];
    }
    switch (t.target) {
      case Target::mass:
        out.mass.noalias() += factor * t.matrix;
        break;
      case Target::elastic:
        stiffness.noalias() += factor * t.matrix;
        break;
      case Target::rotational:
        stiffness.noalias() += (factor * speed_sq) * t.matrix;
        break;
      case Target::family_flap:
        out.family_mass[0].noalias() += factor * t.matrix;
        break;
      case Target::family_edge:
        out.family_mass[1].noalias() += factor * t.matrix;
        break;
      case Target::family_torsion:
        out.family_mass[2].noalias() += factor * t.matrix;
        break;
    }
  }
  // Frequency mistuning: K -> S K S with S = diag(scale of the DOF's family),
  // so an uncoupled family's frequencies scale by `scale`.
  Eigen::VectorXd row_scale(n);
  Eigen::VectorXcd damping_factor(n);
  for (int i = 0; i < n; ++i) {
    const int f = static_cast<int>(dofs_[i].family);
    row_scale[i] = frequency_scale[f];
    damping_factor[i] = std::complex<double>(1.0, 2.0 * damping[f]);
  }
  stiffness = row_scale.asDiagonal() * stiffness * row_scale.asDiagonal();
  out.stiffness = stiffness.cast<std::complex<double>>();
  // Structural damping on the direct terms only (seed paper, eq. B2).
  for (int i = 0; i < n; ++i) out.stiffness(i, i) *= damping_factor[i];
  out.dofs = dofs_;
  out.strips = strips_;
  return out;
}

}  // namespace astromic::beam
