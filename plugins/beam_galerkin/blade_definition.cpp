#include "beam_galerkin/blade_definition.hpp"

#include <astromic/errors.hpp>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace astromic::beam {
namespace {

struct RowSpec {
  const char* name;
  std::vector<double> SectionTable::*row;
  bool required;
  double minimum;  // -inf: any sign
  bool strictly_positive;
  const char* description;
};

constexpr double kAnySign = -HUGE_VAL;

const std::vector<RowSpec>& row_specs() {
  static const std::vector<RowSpec> specs = {
      {"EIxx", &SectionTable::EIxx, true, 0.0, true,
       "flatwise bending stiffness (about the chord line) / (E Ixx0)"},
      {"EIzz", &SectionTable::EIzz, true, 0.0, true,
       "edgewise bending stiffness (about the chord normal) / (E Ixx0)"},
      {"GJ", &SectionTable::GJ, true, 0.0, true, "torsional stiffness / (G J0)"},
      {"EA", &SectionTable::EA, false, 0.0, false,
       "axial stiffness / (E A0); informative only (the beam is inextensible)"},
      {"EB1", &SectionTable::EB1, false, 0.0, false,
       "E B1 / (G J0 L^2), B1 = int (x^2 + z^2 - kA^2)^2 dA (pretwist-torsion stiffening)"},
      {"EB2", &SectionTable::EB2, false, kAnySign, false,
       "E B2 / (G J0 L), B2 = int (x - eA)(x^2 + z^2 - kA^2) dA (bending-torsion coupling)"},
      {"m", &SectionTable::m, true, 0.0, true, "mass per unit length / (rho_m A0)"},
      {"e", &SectionTable::e, false, kAnySign, false,
       "mass centroid aft of the elastic axis / b_R"},
      {"eA", &SectionTable::eA, false, kAnySign, false,
       "area centroid (tension axis) aft of the elastic axis / b_R"},
      {"kA", &SectionTable::kA, false, 0.0, false,
       "polar radius of gyration of the area about the elastic axis / b_R"},
      {"km1", &SectionTable::km1, true, 0.0, false,
       "mass radius of gyration about the chord line (thickness direction) / km0"},
      {"km2", &SectionTable::km2, true, 0.0, false,
       "mass radius of gyration about the chord normal (chordwise) / km0"},
      {"semichord", &SectionTable::semichord, true, 0.0, true, "semichord b / b_R"},
      {"elastic_axis", &SectionTable::elastic_axis, false, -1.0, false,
       "elastic axis position a, semichords aft of mid-chord (the strips' pitch axis)"},
  };
  return specs;
}

struct ReferenceSpec {
  const char* name;
  double BladeReference::*field;
  const char* unit;
  const char* description;
};

const std::vector<ReferenceSpec>& reference_specs() {
  static const std::vector<ReferenceSpec> specs = {
      {"reference_semichord_m", &BladeReference::reference_semichord_m, "m",
       "reference semichord b_R"},
      {"hub_radius_m", &BladeReference::hub_radius_m, "m",
       "hub radius R_H (blade root), from the rotation axis"},
      {"tip_radius_m", &BladeReference::tip_radius_m, "m", "tip radius R_T"},
      {"youngs_modulus_pa", &BladeReference::youngs_modulus_pa, "Pa", "Young's modulus E"},
      {"shear_modulus_pa", &BladeReference::shear_modulus_pa, "Pa", "shear modulus G"},
      {"density_kg_m3", &BladeReference::density_kg_m3, "kg/m^3", "blade material density rho_m"},
      {"reference_area_m2", &BladeReference::reference_area_m2, "m^2",
       "reference cross-section area A0"},
      {"reference_ixx_m4", &BladeReference::reference_ixx_m4, "m^4",
       "reference flatwise area moment Ixx0"},
      {"reference_j_m4", &BladeReference::reference_j_m4, "m^4", "reference torsion constant J0"},
      {"reference_radius_of_gyration", &BladeReference::reference_radius_of_gyration, "1",
       "r_alpha0 = km0 / b_R, reference mass radius of gyration over b_R"},
  };
  return specs;
}

// Dimensional rows of section_units = "SI" (SectionProperties' meaning).
struct SiRowSpec {
  const char* name;
  const char* unit;
  bool positive;
  const char* description;
};

const std::vector<SiRowSpec>& si_row_specs() {
  static const std::vector<SiRowSpec> specs = {
      {"chord_m", "m", true, "chord 2b (give chord_m or semichord_m)"},
      {"semichord_m", "m", true, "semichord b"},
      {"EIxx_N_m2", "N m^2", true, "flatwise bending stiffness (about the chord line)"},
      {"EIzz_N_m2", "N m^2", true, "edgewise bending stiffness (about the chord normal)"},
      {"GJ_N_m2", "N m^2", true, "torsional stiffness"},
      {"EA_N", "N", true, "axial stiffness (optional, informative)"},
      {"EB1_N_m4", "N m^4", true, "E B1, pretwist-torsion stiffening (optional)"},
      {"EB2_N_m3", "N m^3", false, "E B2, bending-torsion coupling (optional)"},
      {"mass_kg_m", "kg/m", true, "mass per unit length"},
      {"polar_inertia_kg_m", "kg m", true,
       "mass polar moment of inertia per unit length about the elastic axis, m km^2 (give it "
       "or km1_m and km2_m; with it, km2^2 = I/m - km1^2)"},
      {"km1_m", "m", true,
       "mass radius of gyration about the chord line (default 0 with "
       "polar_inertia_kg_m)"},
      {"km2_m", "m", true, "mass radius of gyration about the chord normal"},
      {"e_m", "m", false, "mass centroid aft of the elastic axis (optional)"},
      {"eA_m", "m", false, "area centroid (tension axis) aft of the elastic axis (optional)"},
      {"kA_m", "m", true, "polar radius of gyration of the area about the elastic axis (optional)"},
  };
  return specs;
}

std::string join(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

// A blade property: no default, no range (the callers set what applies).
astromic::ParameterSpec make_spec(std::string name, astromic::ParameterType type, std::string unit,
                                  std::string description) {
  return astromic::parameter_spec(std::move(name), type, std::move(unit), std::nullopt,
                                  std::nullopt, std::nullopt, std::move(description));
}

}  // namespace

std::vector<astromic::ParameterSpec> blade_definition_parameters(const std::string& prefix) {
  using astromic::ParameterSpec;
  using astromic::ParameterType;
  std::vector<ParameterSpec> specs;
  {
    ParameterSpec spec = make_spec(join(prefix, "blade_count"), ParameterType::integer, "1",
                                   "number of blades N in the row");
    spec.minimum = 1.0;
    spec.maximum = 1000.0;
    spec.required = true;
    specs.push_back(std::move(spec));
  }
  {
    ParameterSpec spec = make_spec(
        join(prefix, "section_units"), ParameterType::string, "",
        "\"normalised\": the paper's reference quantities and nondimensional sections.* rows "
        "(Kaza & Kielb Table I/II); \"SI\": dimensional sections.*_<unit> rows, converted by "
        "the plugin (docs/theory/beam.md)");
    spec.default_value = std::string("normalised");
    spec.choices = {"normalised", "SI"};
    specs.push_back(std::move(spec));
  }
  for (const ReferenceSpec& ref : reference_specs()) {
    const bool geometric =
        std::string(ref.name) == "hub_radius_m" || std::string(ref.name) == "tip_radius_m";
    ParameterSpec spec =
        make_spec(join(prefix, ref.name), ParameterType::real, ref.unit,
                  std::string(ref.description) + (geometric ? "" : " (normalised input only)"));
    spec.minimum = 0.0;
    spec.required = geometric;
    specs.push_back(std::move(spec));
  }
  {
    ParameterSpec spec = make_spec(
        join(prefix, "sections.eta"), ParameterType::real_array, "1",
        "span fractions (r - R_H) / L of the table stations, strictly increasing; Gauss-Legendre "
        "nodes (to 1e-4) are snapped to full precision");
    spec.minimum = 0.0;
    spec.maximum = 1.0;
    spec.required = true;
    specs.push_back(std::move(spec));
  }
  for (const RowSpec& row : row_specs()) {
    const bool shared = std::string(row.name) == "elastic_axis";  // both input forms
    std::string description =
        std::string(row.description) + " (one value per station" +
        (row.required ? "; required for normalised input)" : "; empty: zero)");
    ParameterSpec spec = make_spec(join(prefix, std::string("sections.") + row.name),
                                   ParameterType::real_array, "1", std::move(description));
    if (std::isfinite(row.minimum)) spec.minimum = row.minimum;
    if (shared) spec.maximum = 1.0;
    if (!row.required) spec.default_value = std::vector<double>{};
    specs.push_back(std::move(spec));
  }
  for (const SiRowSpec& row : si_row_specs()) {
    ParameterSpec spec =
        make_spec(join(prefix, std::string("sections.") + row.name), ParameterType::real_array,
                  row.unit, std::string(row.description) + " (section_units = \"SI\")");
    if (row.positive) spec.minimum = 0.0;
    specs.push_back(std::move(spec));
  }
  {
    ParameterSpec spec = make_spec(
        join(prefix, "pretwist.law"), ParameterType::string, "",
        "pretwist (chord angle from the axial direction): \"atan\" xi = atan[c (eta + R_H/L)], "
        "or \"table\" (pretwist.xi_deg at the stations)");
    spec.default_value = std::string("atan");
    spec.choices = {"atan", "table"};
    specs.push_back(std::move(spec));
  }
  {
    ParameterSpec spec =
        make_spec(join(prefix, "pretwist.coefficient"), ParameterType::real, "1",
                  "c of the arctangent pretwist law (Kaza & Kielb Table II: 1.552)");
    spec.default_value = 0.0;
    specs.push_back(std::move(spec));
  }
  {
    ParameterSpec spec = make_spec(join(prefix, "pretwist.xi_deg"), ParameterType::real_array,
                                   "deg", "pretwist at the stations for law = \"table\"");
    spec.default_value = std::vector<double>{};
    spec.minimum = -90.0;
    spec.maximum = 90.0;
    specs.push_back(std::move(spec));
  }
  {
    ParameterSpec spec = make_spec(
        join(prefix, "interpolation"), ParameterType::string, "",
        "spanwise interpolation of the table: auto = Lagrange polynomial through Gauss-Legendre "
        "stations, monotone cubic (pchip) otherwise");
    spec.default_value = std::string("auto");
    spec.choices = {"auto", "lagrange", "pchip"};
    specs.push_back(std::move(spec));
  }
  return specs;
}

void validate_blade_definition(const BladeDefinition& definition) {
  const BladeReference& ref = definition.reference;
  if (ref.blade_count < 1) throw ParameterError("blade_count", "blade count must be at least 1");
  for (const ReferenceSpec& spec : reference_specs()) {
    const double value = ref.*spec.field;
    const bool may_be_zero = std::string(spec.name) == "hub_radius_m";
    if (!std::isfinite(value) || value < 0.0 || (!may_be_zero && value == 0.0)) {
      throw ParameterError(spec.name, std::string(spec.name) + " must be positive and finite");
    }
  }
  if (!(ref.tip_radius_m > ref.hub_radius_m)) {
    throw ParameterError("tip_radius_m", "tip radius must exceed the hub radius");
  }
  const SectionTable& table = definition.sections;
  const std::size_t n = table.eta.size();
  if (n == 0) throw ParameterError("sections.eta", "the section table needs at least one station");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(table.eta[i] >= 0.0 && table.eta[i] <= 1.0)) {
      throw ParameterError("sections.eta", "span fractions must lie in [0, 1]");
    }
    if (i > 0 && !(table.eta[i] > table.eta[i - 1])) {
      throw ParameterError("sections.eta", "span fractions must increase strictly");
    }
  }
  for (const RowSpec& row : row_specs()) {
    const std::vector<double>& values = table.*row.row;
    const std::string key = std::string("sections.") + row.name;
    if (values.empty() && !row.required) continue;
    if (values.size() != n) {
      throw ParameterError(key, key + " has " + std::to_string(values.size()) +
                                    " values but sections.eta has " + std::to_string(n));
    }
    for (double v : values) {
      if (!std::isfinite(v) || v < row.minimum || (row.strictly_positive && v <= 0.0) ||
          (std::string(row.name) == "elastic_axis" && v > 1.0)) {
        throw ParameterError(key, key + " value " + std::to_string(v) + " is out of range");
      }
    }
  }
  if (definition.pretwist_law == PretwistLaw::table) {
    if (definition.pretwist_xi_deg.size() != n) {
      throw ParameterError("pretwist.xi_deg",
                           "pretwist.xi_deg needs one value per station for law = \"table\"");
    }
  } else if (!std::isfinite(definition.pretwist_coefficient)) {
    throw ParameterError("pretwist.coefficient", "pretwist coefficient must be finite");
  }
  const std::string& kind = definition.interpolation;
  if (kind != "auto" && kind != "lagrange" && kind != "pchip") {
    throw ParameterError("interpolation", "interpolation must be auto, lagrange or pchip");
  }
}

namespace {

std::vector<double> si_row(const astromic::ParameterSet& blade, const std::string& name,
                           std::size_t stations) {
  const std::string key = "sections." + name;
  if (!blade.has(key)) return {};
  std::vector<double> values = blade.get_real_array(key);
  if (values.size() != stations) {
    throw ParameterError(key, key + " has " + std::to_string(values.size()) +
                                  " values but sections.eta has " + std::to_string(stations));
  }
  for (double v : values) {
    if (!std::isfinite(v)) throw ParameterError(key, key + " values must be finite");
  }
  return values;
}

std::vector<double> required_si_row(const astromic::ParameterSet& blade, const std::string& name,
                                    std::size_t stations) {
  const std::string key = "sections." + name;
  if (!blade.has(key)) {
    throw ParameterError(key, "missing required key " + key + " (section_units = \"SI\")");
  }
  std::vector<double> values = si_row(blade, name, stations);
  for (double v : values) {
    if (!(v > 0.0)) throw ParameterError(key, key + " values must be positive");
  }
  return values;
}

std::vector<double> divided(std::vector<double> values, double reference) {
  for (double& v : values) v /= reference;
  return values;
}

// SI sections -> the normalised form. References (docs/theory/beam.md):
// b_R = b, E Ixx0 = EIxx, G J0 = GJ, m0 = m at the first station, km0 = b_R
// (r_alpha0 = 1), E A0 = EA at the first station (1 N without EA). Only
// these products enter the model, so E = 1 Pa and A0 = E A0 / E carry them;
// BladeSections::at() multiplies back, and the physics does not depend on
// the choice (only rounding, ~1e-16).
void convert_si_sections(const astromic::ParameterSet& blade, BladeDefinition& definition) {
  for (const ReferenceSpec& spec : reference_specs()) {
    const std::string name = spec.name;
    if (name != "hub_radius_m" && name != "tip_radius_m" && blade.has(name)) {
      throw ParameterError(name, name +
                                     " is a normalised-input reference; with section_units = "
                                     "\"SI\" the plugin chooses the references");
    }
  }
  for (const RowSpec& row : row_specs()) {
    const std::string key = std::string("sections.") + row.name;
    if (key != "sections.elastic_axis" && blade.has(key) && !blade.get_real_array(key).empty()) {
      throw ParameterError(key, key +
                                    " is a normalised row; with section_units = \"SI\" give "
                                    "the dimensional rows (e.g. sections." +
                                    row.name + "_...)");
    }
  }
  const std::size_t n = definition.sections.eta.size();
  std::vector<double> semichord = si_row(blade, "semichord_m", n);
  const std::vector<double> chord = si_row(blade, "chord_m", n);
  if (!semichord.empty() && !chord.empty()) {
    throw ParameterError("sections.chord_m",
                         "give sections.chord_m or sections.semichord_m, not both");
  }
  if (semichord.empty()) {
    if (chord.empty()) {
      throw ParameterError("sections.semichord_m",
                           "missing required key sections.semichord_m (or sections.chord_m)");
    }
    semichord = chord;
    for (double& b : semichord) b *= 0.5;
  }
  for (double b : semichord) {
    if (!(b > 0.0)) throw ParameterError("sections.semichord_m", "semichords must be positive");
  }
  const std::vector<double> EIxx = required_si_row(blade, "EIxx_N_m2", n);
  const std::vector<double> EIzz = required_si_row(blade, "EIzz_N_m2", n);
  const std::vector<double> GJ = required_si_row(blade, "GJ_N_m2", n);
  const std::vector<double> mass = required_si_row(blade, "mass_kg_m", n);
  const std::vector<double> EA = si_row(blade, "EA_N", n);
  std::vector<double> km1 = si_row(blade, "km1_m", n);
  std::vector<double> km2 = si_row(blade, "km2_m", n);
  const std::vector<double> polar = si_row(blade, "polar_inertia_kg_m", n);
  if (!polar.empty()) {
    if (!km2.empty()) {
      throw ParameterError("sections.km2_m",
                           "give sections.polar_inertia_kg_m or sections.km2_m, not both");
    }
    if (km1.empty()) km1.assign(n, 0.0);
    km2.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double km2_sq = polar[i] / mass[i] - km1[i] * km1[i];
      if (!(km2_sq >= 0.0)) {
        throw ParameterError(
            "sections.polar_inertia_kg_m",
            "polar inertia / mass per length is below km1^2 at station " + std::to_string(i + 1));
      }
      km2[i] = std::sqrt(km2_sq);
    }
  } else {
    if (km1.empty()) {
      throw ParameterError("sections.km1_m",
                           "missing required key sections.km1_m (or sections.polar_inertia_kg_m)");
    }
    if (km2.empty()) {
      throw ParameterError("sections.km2_m",
                           "missing required key sections.km2_m (or sections.polar_inertia_kg_m)");
    }
  }
  BladeReference& ref = definition.reference;
  const double span_m = ref.tip_radius_m - ref.hub_radius_m;
  if (!(span_m > 0.0))
    throw ParameterError("tip_radius_m", "tip radius must exceed the hub radius");
  const double b_ref = semichord[0];
  const double EI0 = EIxx[0];
  const double GJ0 = GJ[0];
  const double m0 = mass[0];
  const double EA0 = EA.empty() || !(EA[0] > 0.0) ? 1.0 : EA[0];
  ref.reference_semichord_m = b_ref;
  ref.youngs_modulus_pa = 1.0;
  ref.reference_ixx_m4 = EI0;
  ref.shear_modulus_pa = 1.0;
  ref.reference_j_m4 = GJ0;
  ref.reference_area_m2 = EA0;
  ref.density_kg_m3 = m0 / EA0;
  ref.reference_radius_of_gyration = 1.0;
  SectionTable& t = definition.sections;
  t.semichord = divided(semichord, b_ref);
  t.EIxx = divided(EIxx, EI0);
  t.EIzz = divided(EIzz, EI0);
  t.GJ = divided(GJ, GJ0);
  t.m = divided(mass, m0);
  t.EA = divided(EA, EA0);
  t.EB1 = divided(si_row(blade, "EB1_N_m4", n), GJ0 * span_m * span_m);
  t.EB2 = divided(si_row(blade, "EB2_N_m3", n), GJ0 * span_m);
  t.km1 = divided(km1, b_ref);
  t.km2 = divided(km2, b_ref);
  t.e = divided(si_row(blade, "e_m", n), b_ref);
  t.eA = divided(si_row(blade, "eA_m", n), b_ref);
  t.kA = divided(si_row(blade, "kA_m", n), b_ref);
}

}  // namespace

BladeDefinition parse_blade_definition(const astromic::ParameterSet& blade) {
  BladeDefinition definition;
  definition.reference.blade_count = static_cast<int>(blade.get_int("blade_count"));
  const std::string units =
      blade.has("section_units") ? blade.get_string("section_units") : "normalised";
  if (units != "normalised" && units != "SI") {
    throw ParameterError("section_units", "section_units must be \"normalised\" or \"SI\"");
  }
  definition.sections.eta = blade.get_real_array("sections.eta");
  if (units == "SI") {
    definition.reference.hub_radius_m = blade.get_real("hub_radius_m");
    definition.reference.tip_radius_m = blade.get_real("tip_radius_m");
    convert_si_sections(blade, definition);
    if (blade.has("sections.elastic_axis")) {
      definition.sections.elastic_axis = blade.get_real_array("sections.elastic_axis");
    }
  } else {
    for (const ReferenceSpec& spec : reference_specs()) {
      if (!blade.has(spec.name)) {
        throw ParameterError(spec.name, std::string("missing required key ") + spec.name + " (" +
                                            spec.description + ")");
      }
      definition.reference.*spec.field = blade.get_real(spec.name);
    }
    for (const SiRowSpec& row : si_row_specs()) {
      const std::string key = std::string("sections.") + row.name;
      if (blade.has(key)) {
        throw ParameterError(key, key +
                                      " is an SI row: set section_units = \"SI\" (and give "
                                      "every section property in SI)");
      }
    }
    for (const RowSpec& row : row_specs()) {
      const std::string key = std::string("sections.") + row.name;
      if (blade.has(key)) {
        definition.sections.*row.row = blade.get_real_array(key);
      } else if (row.required) {
        throw ParameterError(key, "missing required blade table row " + key);
      }
    }
  }
  const std::string law = blade.has("pretwist.law") ? blade.get_string("pretwist.law") : "atan";
  if (law == "atan") {
    definition.pretwist_law = PretwistLaw::arctangent;
  } else if (law == "table") {
    definition.pretwist_law = PretwistLaw::table;
  } else {
    throw ParameterError("pretwist.law", "pretwist.law must be \"atan\" or \"table\"");
  }
  if (blade.has("pretwist.coefficient")) {
    definition.pretwist_coefficient = blade.get_real("pretwist.coefficient");
  }
  if (blade.has("pretwist.xi_deg"))
    definition.pretwist_xi_deg = blade.get_real_array("pretwist.xi_deg");
  if (blade.has("interpolation")) definition.interpolation = blade.get_string("interpolation");
  validate_blade_definition(definition);
  return definition;
}

BladeSections::BladeSections(const BladeDefinition& definition) : definition_(definition) {
  validate_blade_definition(definition_);
  std::vector<double>& eta = definition_.sections.eta;
  const bool gauss_stations = are_gauss_legendre_nodes(eta);
  if (gauss_stations) eta = gauss_legendre_unit(static_cast<int>(eta.size())).nodes;
  if (definition_.interpolation == "lagrange") {
    kind_ = InterpolationKind::lagrange;
  } else if (definition_.interpolation == "pchip") {
    kind_ = InterpolationKind::pchip;
  } else {
    kind_ = gauss_stations ? InterpolationKind::lagrange : InterpolationKind::pchip;
  }
  const BladeReference& ref = definition_.reference;
  span_m_ = ref.tip_radius_m - ref.hub_radius_m;
  hub_ratio_ = ref.hub_radius_m / span_m_;
  auto make = [&](const std::vector<double>& row) {
    if (row.empty()) return SpanInterpolant({0.0}, {0.0}, InterpolationKind::pchip);
    return SpanInterpolant(eta, row, kind_);
  };
  const SectionTable& t = definition_.sections;
  EIxx_ = make(t.EIxx);
  EIzz_ = make(t.EIzz);
  GJ_ = make(t.GJ);
  EA_ = make(t.EA);
  EB1_ = make(t.EB1);
  EB2_ = make(t.EB2);
  m_ = make(t.m);
  e_ = make(t.e);
  eA_ = make(t.eA);
  kA_ = make(t.kA);
  km1_ = make(t.km1);
  km2_ = make(t.km2);
  semichord_ = make(t.semichord);
  elastic_axis_ = make(t.elastic_axis);
  if (definition_.pretwist_law == PretwistLaw::table)
    pretwist_deg_ = make(definition_.pretwist_xi_deg);
}

SectionProperties BladeSections::at(double eta) const {
  const BladeReference& ref = definition_.reference;
  const double b_ref = ref.reference_semichord_m;
  const double EI0 = ref.youngs_modulus_pa * ref.reference_ixx_m4;
  const double GJ0 = ref.shear_modulus_pa * ref.reference_j_m4;
  const double km0 = ref.reference_radius_of_gyration * b_ref;
  SectionProperties p;
  p.eta = eta;
  p.radius_m = ref.hub_radius_m + span_m_ * eta;
  p.EIxx_N_m2 = EI0 * EIxx_.value(eta);
  p.EIzz_N_m2 = EI0 * EIzz_.value(eta);
  p.GJ_N_m2 = GJ0 * GJ_.value(eta);
  p.EA_N = ref.youngs_modulus_pa * ref.reference_area_m2 * EA_.value(eta);
  p.EB1_N_m4 = GJ0 * span_m_ * span_m_ * EB1_.value(eta);
  p.EB2_N_m3 = GJ0 * span_m_ * EB2_.value(eta);
  p.mass_kg_m = ref.density_kg_m3 * ref.reference_area_m2 * m_.value(eta);
  p.e_m = b_ref * e_.value(eta);
  p.eA_m = b_ref * eA_.value(eta);
  p.kA_m = b_ref * kA_.value(eta);
  p.km1_m = km0 * km1_.value(eta);
  p.km2_m = km0 * km2_.value(eta);
  p.semichord_m = b_ref * semichord_.value(eta);
  p.elastic_axis = elastic_axis_.value(eta);
  if (definition_.pretwist_law == PretwistLaw::arctangent) {
    const double c = definition_.pretwist_coefficient;
    const double s = c * (eta + hub_ratio_);
    p.pretwist_rad = std::atan(s);
    p.pretwist_rate_rad_m = c / (1.0 + s * s) / span_m_;
  } else {
    const double deg = std::numbers::pi / 180.0;
    p.pretwist_rad = deg * pretwist_deg_.value(eta);
    p.pretwist_rate_rad_m = deg * pretwist_deg_.derivative(eta) / span_m_;
  }
  return p;
}

double BladeSections::tension_per_speed_squared(double eta) const {
  const BladeReference& ref = definition_.reference;
  const double m0 = ref.density_kg_m3 * ref.reference_area_m2;
  // int_r^RT m r dr with r = L (e_H + s), dr = L ds.
  return m0 * span_m_ * span_m_ * m_.integral_times_linear(eta, 1.0, hub_ratio_, 1.0);
}

std::string normalised_summary(const BladeDefinition& definition) {
  const BladeReference& ref = definition.reference;
  auto number = [](double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", v);
    return std::string(buffer);
  };
  std::string out = "normalised blade (" + std::to_string(ref.blade_count) + " blades, R_H " +
                    number(ref.hub_radius_m) + " m, R_T " + number(ref.tip_radius_m) + " m)\n";
  out += "references: b_R " + number(ref.reference_semichord_m) + " m, E Ixx0 " +
         number(ref.youngs_modulus_pa * ref.reference_ixx_m4) + " N m^2, G J0 " +
         number(ref.shear_modulus_pa * ref.reference_j_m4) + " N m^2, m0 " +
         number(ref.density_kg_m3 * ref.reference_area_m2) + " kg/m, E A0 " +
         number(ref.youngs_modulus_pa * ref.reference_area_m2) + " N, km0 " +
         number(ref.reference_radius_of_gyration * ref.reference_semichord_m) + " m\n";
  auto row = [&](const char* name, const std::vector<double>& values) {
    std::string line = std::string(name) + " =";
    if (values.empty()) return line + " 0\n";
    for (double v : values) line += " " + number(v);
    return line + "\n";
  };
  const SectionTable& t = definition.sections;
  out += row("eta", t.eta);
  for (const RowSpec& spec : row_specs()) out += row(spec.name, t.*spec.row);
  return out;
}

BladeDefinition kaza_kielb_fan_blade() {
  BladeDefinition d;
  BladeReference& r = d.reference;
  r.blade_count = 28;
  r.reference_semichord_m = 0.0946;
  r.hub_radius_m = 0.3876;
  r.tip_radius_m = 1.021;
  r.youngs_modulus_pa = 1.23e11;
  r.shear_modulus_pa = 4.744e10;
  r.density_kg_m3 = 4374.0;
  r.reference_area_m2 = 0.0034;
  r.reference_ixx_m4 = 9.19e-8;
  r.reference_j_m4 = 3.676e-7;
  r.reference_radius_of_gyration = 0.5774;
  SectionTable& t = d.sections;
  t.eta = {0.0199, 0.1017, 0.2372, 0.4083, 0.5917, 0.7628, 0.8983, 0.9801};
  t.EIxx = {0.9719, 0.9665, 0.7827, 0.6072, 0.3067, 0.1633, 0.1149, 0.0839};
  t.EIzz = {112.4, 124.8, 152.4, 139.4, 122.7, 119.3, 127.7, 124.1};
  // Printed 0.0719 at the root: OCR error for 0.9719 (thin plate: GJ row = EIxx row).
  t.GJ = {0.9719, 0.9665, 0.7827, 0.6072, 0.3067, 0.1633, 0.1149, 0.0839};
  t.EA = {0.9974, 1.0225, 0.9711, 0.9358, 0.7641, 0.6482, 0.6038, 0.5541};
  t.EB1 = {0.4436, 0.5338, 0.5675, 0.7275, 0.6901, 0.7694, 0.9458, 0.9734};
  t.EB2 = std::vector<double>(8, 0.0);
  t.m = {0.9974, 1.0225, 0.9711, 0.9358, 0.7641, 0.6482, 0.6038, 0.5541};
  t.e = std::vector<double>(8, 0.0);
  t.eA = std::vector<double>(8, 0.0);
  t.kA = {0.5859, 0.6095, 0.6265, 0.6722, 0.6972, 0.7461, 0.7995, 0.8226};
  t.km1 = {0.0940, 0.0925, 0.0854, 0.0767, 0.0603, 0.0478, 0.0415, 0.0370};
  // Last (unlabelled) row: km2 / km0 = b / b_R for a flat plate.
  t.km2 = {1.010, 1.051, 1.082, 1.161, 1.206, 1.291, 1.384, 1.425};
  t.semichord = {1.010, 1.051, 1.082, 1.161, 1.206, 1.291, 1.384, 1.425};
  t.elastic_axis = std::vector<double>(8, 0.0);
  d.pretwist_law = PretwistLaw::arctangent;
  d.pretwist_coefficient = 1.552;
  d.interpolation = "auto";
  return d;
}

}  // namespace astromic::beam
