// Blade definition: parsing, validation, the shipped TOML file, spanwise
// properties and the centrifugal tension against closed forms.
#include <gtest/gtest.h>

#include <astromic/errors.hpp>
#include <astromic/parameters.hpp>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "beam_test_support.hpp"

namespace astromic::beam {
namespace {

// Reads the subset of TOML used by configs/nasa_fan/blade.toml (tables,
// scalars, single-line arrays of numbers, strings) into a ParameterSet; the
// framework's real TOML reader is not a dependency of this library.
astromic::ParameterSet read_simple_toml(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  astromic::ParameterSet set;
  std::string line;
  std::string table;
  auto trim = [](std::string s) {
    const auto first = s.find_first_not_of(" \t");
    if (first == std::string::npos) return std::string();
    const auto last = s.find_last_not_of(" \t\r");
    return s.substr(first, last - first + 1);
  };
  auto number = [](const std::string& token) -> astromic::ParameterValue {
    if (token.find_first_of(".eE") == std::string::npos) return std::int64_t{std::stoll(token)};
    return std::stod(token);
  };
  while (std::getline(in, line)) {
    line = trim(line.substr(0, line.find('#')));
    if (line.empty()) continue;
    if (line.front() == '[') {
      table = trim(line.substr(1, line.find(']') - 1));
      continue;
    }
    const auto eq = line.find('=');
    const std::string key = (table.empty() ? "" : table + ".") + trim(line.substr(0, eq));
    const std::string value = trim(line.substr(eq + 1));
    if (value.front() == '"') {
      set.set(key, value.substr(1, value.rfind('"') - 1));
    } else if (value.front() == '[') {
      std::vector<double> numbers;
      std::stringstream items(value.substr(1, value.find(']') - 1));
      std::string item;
      while (std::getline(items, item, ',')) numbers.push_back(std::stod(trim(item)));
      set.set(key, numbers);
    } else {
      set.set(key, number(value));
    }
  }
  return set;
}

// The NASA fan given in SI section properties (blade_si.toml, computed from
// Tables I/II) and in the paper's normalised form (blade.toml) is one blade:
// the in-vacuo frequencies agree to rounding, whatever references the SI
// conversion chose (they differ from Table II's: b_R = root semichord, ...).
TEST(BladeSiToml, SameFrequenciesAsNormalisedInput) {
  const BladeDefinition normalised =
      parse_blade_definition(read_simple_toml(ASTROMIC_BEAM_BLADE_TOML));
  const BladeDefinition si = parse_blade_definition(read_simple_toml(ASTROMIC_BEAM_BLADE_SI_TOML));
  EXPECT_NE(si.reference.reference_semichord_m, normalised.reference.reference_semichord_m);
  BeamOptions options;
  options.flap_modes = 3;
  options.edge_modes = 2;
  options.torsion_modes = 3;
  const BeamModel a(normalised, options);
  const BeamModel b(si, options);
  for (double speed : {0.0, 446.8, 900.0}) {
    const NaturalModes ma = natural_modes(a.assemble(speed));
    const NaturalModes mb = natural_modes(b.assemble(speed));
    for (Eigen::Index k = 0; k < ma.frequency_rad_s.size(); ++k) {
      EXPECT_NEAR(mb.frequency_rad_s[k] / ma.frequency_rad_s[k], 1.0, 1e-10)
          << "speed " << speed << " mode " << k;
    }
  }
  // Dimensional properties agree at any station (not only the table's).
  for (double eta : {0.0, 0.3, 0.77, 1.0}) {
    const SectionProperties pa = BladeSections(normalised).at(eta);
    const SectionProperties pb = BladeSections(si).at(eta);
    EXPECT_NEAR(pb.EIzz_N_m2 / pa.EIzz_N_m2, 1.0, 1e-12);
    EXPECT_NEAR(pb.km1_m / pa.km1_m, 1.0, 1e-12);
    EXPECT_NEAR(pb.EB1_N_m4 / pa.EB1_N_m4, 1.0, 1e-12);
    EXPECT_NEAR(pb.mass_kg_m / pa.mass_kg_m, 1.0, 1e-12);
  }
}

TEST(BladeSiToml, ChordPolarInertiaAndMixedUnitsErrors) {
  astromic::ParameterSet set = read_simple_toml(ASTROMIC_BEAM_BLADE_SI_TOML);
  const BladeDefinition base = parse_blade_definition(set);
  // chord instead of semichord, polar inertia instead of km2.
  std::vector<double> chord = set.get_real_array("sections.semichord_m");
  std::vector<double> polar = set.get_real_array("sections.mass_kg_m");
  const std::vector<double> km1 = set.get_real_array("sections.km1_m");
  const std::vector<double> km2 = set.get_real_array("sections.km2_m");
  for (std::size_t i = 0; i < chord.size(); ++i) {
    chord[i] *= 2.0;
    polar[i] *= km1[i] * km1[i] + km2[i] * km2[i];
  }
  astromic::ParameterSet rebuilt;
  for (const auto& [name, value] : set.values()) {
    if (name == "sections.semichord_m" || name == "sections.km2_m") continue;
    rebuilt.set(name, value);
  }
  rebuilt.set("sections.chord_m", chord);
  rebuilt.set("sections.polar_inertia_kg_m", polar);
  const BladeDefinition other = parse_blade_definition(rebuilt);
  for (std::size_t i = 0; i < base.sections.km2.size(); ++i) {
    EXPECT_NEAR(other.sections.km2[i], base.sections.km2[i], 1e-12);
    EXPECT_NEAR(other.sections.semichord[i], base.sections.semichord[i], 1e-12);
  }
  // A normalised row in an SI blade, an SI row in a normalised one, a
  // missing SI row: each names its key.
  auto key_of = [](const astromic::ParameterSet& p) {
    try {
      parse_blade_definition(p);
    } catch (const astromic::ParameterError& e) {
      return e.key();
    }
    return std::string("no error");
  };
  astromic::ParameterSet mixed = set;
  mixed.set("sections.GJ", std::vector<double>(8, 1.0));
  EXPECT_EQ(key_of(mixed), "sections.GJ");
  astromic::ParameterSet normalised = read_simple_toml(ASTROMIC_BEAM_BLADE_TOML);
  normalised.set("sections.GJ_N_m2", std::vector<double>(8, 1.0));
  EXPECT_EQ(key_of(normalised), "sections.GJ_N_m2");
  astromic::ParameterSet missing;
  for (const auto& [name, value] : set.values()) {
    if (name != "sections.GJ_N_m2") missing.set(name, value);
  }
  EXPECT_EQ(key_of(missing), "sections.GJ_N_m2");
}

TEST(BladeToml, MatchesTablesOneAndTwo) {
  const BladeDefinition parsed = parse_blade_definition(read_simple_toml(ASTROMIC_BEAM_BLADE_TOML));
  const BladeDefinition reference = kaza_kielb_fan_blade();
  EXPECT_EQ(parsed.reference.blade_count, 28);
  EXPECT_DOUBLE_EQ(parsed.reference.hub_radius_m, reference.reference.hub_radius_m);
  EXPECT_DOUBLE_EQ(parsed.reference.tip_radius_m, reference.reference.tip_radius_m);
  EXPECT_DOUBLE_EQ(parsed.reference.reference_j_m4, reference.reference.reference_j_m4);
  EXPECT_DOUBLE_EQ(parsed.reference.reference_radius_of_gyration, 0.5774);
  EXPECT_EQ(parsed.sections.GJ, reference.sections.GJ);
  EXPECT_DOUBLE_EQ(parsed.sections.GJ[0], 0.9719);  // OCR correction applied
  EXPECT_EQ(parsed.sections.EIzz, reference.sections.EIzz);
  EXPECT_EQ(parsed.sections.kA, reference.sections.kA);
  EXPECT_EQ(parsed.sections.km2, reference.sections.km2);
  EXPECT_EQ(parsed.sections.semichord, reference.sections.semichord);
  EXPECT_EQ(parsed.pretwist_law, PretwistLaw::arctangent);
  EXPECT_DOUBLE_EQ(parsed.pretwist_coefficient, 1.552);
  // Table I plate relations (seed notes): J0 = 4 Ixx0, r_alpha0 = 1/sqrt(3).
  EXPECT_NEAR(parsed.reference.reference_j_m4, 4 * parsed.reference.reference_ixx_m4, 1e-10);
  EXPECT_NEAR(parsed.reference.reference_radius_of_gyration, 1 / std::sqrt(3.0), 1e-4);
}

TEST(BladeSections, FanBladeDerivedQuantities) {
  const BladeSections sections(kaza_kielb_fan_blade());
  EXPECT_EQ(sections.interpolation(), InterpolationKind::lagrange);  // Gauss stations detected
  EXPECT_NEAR(sections.span_m(), 0.6334, 1e-12);
  EXPECT_NEAR(sections.hub_ratio(), 0.6119, 5e-5);
  const double root = sections.definition().sections.eta.front();
  EXPECT_NEAR(root, 0.019855071751231856, 1e-15);  // snapped to full precision
  const SectionProperties p = sections.at(root);
  EXPECT_NEAR(p.pretwist_rad * 180 / std::numbers::pi, 44.4, 0.05);
  EXPECT_NEAR(
      sections.at(sections.definition().sections.eta.back()).pretwist_rad * 180 / std::numbers::pi,
      68.0, 0.05);
  // Tabulated values are reproduced at the stations.
  EXPECT_NEAR(p.mass_kg_m, 0.9974 * 4374.0 * 0.0034, 1e-12);
  EXPECT_NEAR(p.GJ_N_m2, 0.9719 * 4.744e10 * 3.676e-7, 1e-6);
  EXPECT_NEAR(p.km2_m, 1.010 * 0.5774 * 0.0946, 1e-15);
  // d xi / dr of the arctangent law, against a central difference.
  const double h = 1e-6;
  const double fd =
      (sections.at(0.5 + h).pretwist_rad - sections.at(0.5 - h).pretwist_rad) / (2 * h * 0.6334);
  EXPECT_NEAR(sections.at(0.5).pretwist_rate_rad_m, fd, 1e-7);
}

TEST(BladeSections, CentrifugalTensionOfUniformAndLinearBlades) {
  testing::UniformBlade u;
  u.hub_radius_m = 0.35;
  u.span_m = 0.65;
  const BladeSections uniform(testing::make_uniform_blade(u));
  const double tip = u.hub_radius_m + u.span_m;
  for (double eta : {0.0, 0.3, 1.0}) {
    const double r = u.hub_radius_m + u.span_m * eta;
    EXPECT_NEAR(uniform.tension_per_speed_squared(eta), u.mass_kg_m * (tip * tip - r * r) / 2,
                1e-13);
  }
  // Mass falling linearly to half at the tip, tabulated at 8 Gauss nodes
  // (Lagrange) or at the two ends (pchip): both interpolants are exact.
  BladeDefinition linear = testing::make_uniform_blade(u);
  const double R = u.hub_radius_m;
  const double L = u.span_m;
  // int_eta^1 m0 (1 - s / 2) (R + L s) L ds in closed form.
  auto primitive = [&](double s) {
    return u.mass_kg_m * L * (R * s + (L - R / 2) * s * s / 2 - L * s * s * s / 6);
  };
  linear.sections.m = {1.0, 0.5};
  const BladeSections two_stations(linear);
  EXPECT_EQ(two_stations.interpolation(), InterpolationKind::pchip);
  BladeDefinition gauss = linear;
  gauss.sections = SectionTable{};
  gauss.sections.eta = gauss_legendre_unit(8).nodes;
  for (double s : gauss.sections.eta) {
    gauss.sections.m.push_back(1.0 - 0.5 * s);
    gauss.sections.EIxx.push_back(1.0);
    gauss.sections.EIzz.push_back(1.0);
    gauss.sections.GJ.push_back(1.0);
    gauss.sections.km1.push_back(0.2);
    gauss.sections.km2.push_back(1.0);
    gauss.sections.semichord.push_back(1.0);
  }
  const BladeSections eight_stations(gauss);
  EXPECT_EQ(eight_stations.interpolation(), InterpolationKind::lagrange);
  for (double eta : {0.0, 0.25, 0.9}) {
    const double expected = primitive(1.0) - primitive(eta);
    EXPECT_NEAR(two_stations.tension_per_speed_squared(eta), expected, 1e-13);
    EXPECT_NEAR(eight_stations.tension_per_speed_squared(eta), expected, 1e-13);
  }
}

TEST(BladeDefinitionParsing, RejectsInconsistentTablesWithTheirKey) {
  astromic::ParameterSet set = read_simple_toml(ASTROMIC_BEAM_BLADE_TOML);
  auto expect_key = [](const astromic::ParameterSet& s, const std::string& key) {
    try {
      parse_blade_definition(s);
      ADD_FAILURE() << "no error for " << key;
    } catch (const astromic::ParameterError& error) {
      EXPECT_EQ(error.key(), key) << error.what();
    }
  };
  astromic::ParameterSet short_row = set;
  short_row.set("sections.GJ", std::vector<double>{1.0, 1.0});
  expect_key(short_row, "sections.GJ");
  astromic::ParameterSet unordered = set;
  unordered.set("sections.eta", std::vector<double>{0.0199, 0.2372, 0.1017, 0.4083, 0.5917, 0.7628,
                                                    0.8983, 0.9801});
  expect_key(unordered, "sections.eta");
  astromic::ParameterSet negative = set;
  negative.set("sections.m", std::vector<double>(8, -1.0));
  expect_key(negative, "sections.m");
  astromic::ParameterSet tip_inside = set;
  tip_inside.set("tip_radius_m", 0.2);
  expect_key(tip_inside, "tip_radius_m");
  astromic::ParameterSet table_law = set;
  table_law.set("pretwist.law", std::string("table"));
  expect_key(table_law, "pretwist.xi_deg");
}

TEST(BladeDefinitionParameters, EveryKeyIsDeclaredWithUnitAndDescription) {
  const std::vector<astromic::ParameterSpec> specs = blade_definition_parameters("blade");
  const astromic::ParameterSet set = read_simple_toml(ASTROMIC_BEAM_BLADE_TOML);
  for (const auto& [key, value] : set.values()) {
    bool declared = false;
    for (const auto& spec : specs) declared = declared || spec.name == "blade." + key;
    EXPECT_TRUE(declared) << key;
  }
  for (const auto& spec : specs) {
    EXPECT_FALSE(spec.description.empty()) << spec.name;
    EXPECT_EQ(spec.name.rfind("blade.", 0), 0u) << spec.name;
    // Keys that only one input form needs (normalised or section_units = "SI")
    // are checked by the parser and say so in their description.
    const bool one_form = spec.description.find("normalised input") != std::string::npos ||
                          spec.description.find("section_units") != std::string::npos;
    EXPECT_TRUE(spec.required || spec.default_value.has_value() || one_form) << spec.name;
  }
}

}  // namespace
}  // namespace astromic::beam
