// Nonrotating uniform and twisted cantilevers against closed forms, and the
// algebraic properties of the assembled matrices.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <astromic/errors.hpp>
#include <cmath>
#include <numbers>

#include "beam_galerkin/beam_functions.hpp"
#include "beam_test_support.hpp"

namespace astromic::beam {
namespace {

using testing::family_block_frequencies;
using testing::make_uniform_blade;
using testing::modes;
using testing::UniformBlade;

TEST(UniformCantilever, BendingAndTorsionFrequenciesMatchClosedForms) {
  UniformBlade u;
  u.hub_radius_m = 0.4;  // irrelevant without rotation
  u.span_m = 0.8;
  u.EI_edgewise_N_m2 = 4.0 * u.EI_flatwise_N_m2;
  const BeamModel model(make_uniform_blade(u), modes(10, 10, 10, 48));
  const BladeMatrices matrices = model.assemble(0.0);
  const NaturalModes all = natural_modes(matrices);
  // Untwisted (xi = 0): the chord is axial, so u bends edgewise (EIzz) and w
  // flatwise (EIxx); e = eA = 0 decouples all families.
  const Eigen::VectorXd flap = family_block_frequencies(matrices, ModeFamily::flap);
  const Eigen::VectorXd edge = family_block_frequencies(matrices, ModeFamily::edge);
  const Eigen::VectorXd torsion = family_block_frequencies(matrices, ModeFamily::torsion);
  const double L4 = std::pow(u.span_m, 4);
  // Published to six digits (Blevins): tolerance half a unit in the last digit.
  const double reference_p2[] = {3.51602, 22.0345, 61.6972, 120.902};
  const double half_unit[] = {5e-6, 5e-5, 5e-5, 5e-4};
  for (int j = 0; j < 4; ++j) {
    const double flap_p2 = flap[j] * std::sqrt(u.mass_kg_m * L4 / u.EI_edgewise_N_m2);
    const double edge_p2 = edge[j] * std::sqrt(u.mass_kg_m * L4 / u.EI_flatwise_N_m2);
    EXPECT_NEAR(flap_p2, reference_p2[j], half_unit[j]) << j;
    EXPECT_NEAR(edge_p2, reference_p2[j], half_unit[j]) << j;
  }
  for (int j = 0; j < 10; ++j) {
    const double p2 = std::pow(cantilever_eigenvalue(j + 1), 2);
    EXPECT_NEAR(flap[j] * std::sqrt(u.mass_kg_m * L4 / u.EI_edgewise_N_m2) / p2, 1.0, 1e-9) << j;
    const double km_sq = u.km1_m * u.km1_m + u.km2_m * u.km2_m;
    const double torsion_nd =
        torsion[j] * std::sqrt(u.mass_kg_m * km_sq * u.span_m * u.span_m / u.GJ_N_m2);
    EXPECT_NEAR(torsion_nd / ((2 * j + 1) * std::numbers::pi / 2), 1.0, 1e-10) << j;
  }
  // The coupled solve sees the same 30 frequencies.
  std::vector<double> blocks;
  for (int j = 0; j < 10; ++j) blocks.insert(blocks.end(), {flap[j], edge[j], torsion[j]});
  std::sort(blocks.begin(), blocks.end());
  for (int k = 0; k < 30; ++k) EXPECT_NEAR(all.frequency_rad_s[k] / blocks[k], 1.0, 1e-10);
}

TEST(UniformCantilever, LargeBasisOnThePapersEightStripsMatchesClosedForms) {
  // The paper's 8 strips with up to 10 functions per direction: the
  // cantilever functions are the exact modes of a uniform beam, so every
  // frequency must equal the closed form however many functions there are.
  // (With the 8-point rule also used for the structural integrals, 8
  // functions aliased into a spurious low mode.)
  UniformBlade u;
  u.span_m = 0.8;
  u.EI_edgewise_N_m2 = 4.0 * u.EI_flatwise_N_m2;
  const double L4 = std::pow(u.span_m, 4);
  for (int n : {2, 6, 8, 10}) {
    const BeamModel model(make_uniform_blade(u), modes(n, n, n, 8));
    const BladeMatrices matrices = model.assemble(0.0);
    EXPECT_EQ(matrices.strips.size(), 8u);
    const Eigen::VectorXd flap = family_block_frequencies(matrices, ModeFamily::flap);
    const Eigen::VectorXd torsion = family_block_frequencies(matrices, ModeFamily::torsion);
    const double km_sq = u.km1_m * u.km1_m + u.km2_m * u.km2_m;
    for (int j = 0; j < n; ++j) {
      const double p2 = std::pow(cantilever_eigenvalue(j + 1), 2);
      EXPECT_NEAR(flap[j] * std::sqrt(u.mass_kg_m * L4 / u.EI_edgewise_N_m2) / p2, 1.0, 1e-6)
          << n << " functions, mode " << j;
      const double torsion_nd =
          torsion[j] * std::sqrt(u.mass_kg_m * km_sq * u.span_m * u.span_m / u.GJ_N_m2);
      EXPECT_NEAR(torsion_nd / ((2 * j + 1) * std::numbers::pi / 2), 1.0, 1e-6)
          << n << " functions, mode " << j;
    }
  }
}

TEST(UniformCantilever, TwistDoesNotChangeFrequenciesWhenBendingStiffnessesAreEqual) {
  UniformBlade straight;
  straight.hub_radius_m = 0.5;
  straight.span_m = 0.7;
  UniformBlade twisted = straight;
  twisted.pretwist_coefficient = 1.6;  // 38.7 to 65.4 degrees along the span
  for (double speed : {0.0, 150.0}) {
    // With km1 = km2 the propeller moment vanishes for any xi; with
    // EIxx = EIzz the bending stiffness is isotropic, so twist is invisible.
    straight.km1_m = straight.km2_m;
    twisted.km1_m = twisted.km2_m;
    const BeamModel a(make_uniform_blade(straight), modes(6, 6, 4, 32));
    const BeamModel b(make_uniform_blade(twisted), modes(6, 6, 4, 32));
    const NaturalModes fa = natural_modes(a.assemble(speed));
    const NaturalModes fb = natural_modes(b.assemble(speed));
    for (int k = 0; k < fa.frequency_rad_s.size(); ++k) {
      EXPECT_NEAR(fb.frequency_rad_s[k] / fa.frequency_rad_s[k], 1.0, 1e-11) << speed << " " << k;
    }
  }
  // And with unequal stiffnesses twist does matter (the test can fail).
  straight.EI_edgewise_N_m2 = twisted.EI_edgewise_N_m2 = 30.0 * straight.EI_flatwise_N_m2;
  const NaturalModes fa =
      natural_modes(BeamModel(make_uniform_blade(straight), modes(4, 4, 2, 24)).assemble(0.0));
  const NaturalModes fb =
      natural_modes(BeamModel(make_uniform_blade(twisted), modes(4, 4, 2, 24)).assemble(0.0));
  const double largest_change =
      (fb.frequency_rad_s.array() / fa.frequency_rad_s.array() - 1.0).abs().maxCoeff();
  EXPECT_GT(largest_change, 1e-3);
}

TEST(BladeMatricesProperties, SymmetricMassStiffnessAndEnergyPartition) {
  // The fan blade with artificial offsets and warping coupling so that every
  // term of eqs. (14a-c) is active; all terms derive from quadratic energy
  // forms, so M and Re K are symmetric (no nonconservative terms: Coriolis
  // is neglected as in the paper).
  BladeDefinition blade = kaza_kielb_fan_blade();
  blade.sections.e = std::vector<double>(8, 0.05);
  blade.sections.eA = std::vector<double>(8, -0.03);
  blade.sections.EB2 = std::vector<double>(8, 0.02);
  BeamOptions options = modes(3, 3, 3, 16);
  options.damping_flap = 0.01;
  options.damping_torsion = 0.002;
  const BeamModel model(blade, options);
  const BladeMatrices m = model.assemble(446.8);
  const double mass_scale = m.mass.norm();
  const double stiffness_scale = m.stiffness.norm();
  EXPECT_LT((m.mass - m.mass.transpose()).norm(), 1e-14 * mass_scale);
  const Eigen::MatrixXd re_k = m.stiffness.real();
  EXPECT_LT((re_k - re_k.transpose()).norm(), 1e-14 * stiffness_scale);
  // Coupling terms are present (otherwise the symmetry check is empty).
  EXPECT_GT(std::abs(m.mass(0, 6)), 1e-6 * mass_scale);
  EXPECT_GT(std::abs(re_k(0, 6)), 1e-8 * stiffness_scale);
  // Mass is positive definite; the kinetic-energy partition adds up to it.
  Eigen::LLT<Eigen::MatrixXd> llt(m.mass);
  EXPECT_EQ(llt.info(), Eigen::Success);
  const Eigen::MatrixXd sum = m.family_mass[0] + m.family_mass[1] + m.family_mass[2];
  EXPECT_LT((sum - m.mass).norm(), 1e-13 * mass_scale);
  for (const auto& f : m.family_mass) {
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(f).eigenvalues().minCoeff(),
              -1e-12 * mass_scale);
  }
  // Damping (1 + 2 i zeta) on the direct terms only.
  for (int i = 0; i < 9; ++i) {
    const double zeta = i < 3 ? 0.01 : (i < 6 ? 0.0 : 0.002);
    EXPECT_NEAR(m.stiffness(i, i).imag(), 2.0 * zeta * m.stiffness(i, i).real(),
                1e-12 * stiffness_scale);
    for (int j = 0; j < 9; ++j) {
      if (j != i) {
        EXPECT_EQ(m.stiffness(i, j).imag(), 0.0);
      }
    }
  }
}

TEST(BladeModification, PropertyAndFrequencyScalesActAsDocumented) {
  UniformBlade u;
  u.span_m = 0.6;
  const BeamModel model(make_uniform_blade(u), modes(2, 2, 3, 16));
  const Eigen::VectorXd nominal =
      family_block_frequencies(model.assemble(0.0), ModeFamily::torsion);
  BladeModification stiffer;
  stiffer.property_scale["GJ"] = 1.21;
  const Eigen::VectorXd scaled =
      family_block_frequencies(model.assemble(0.0, stiffer), ModeFamily::torsion);
  BladeModification tuned_up;
  tuned_up.frequency_scale["torsion"] = 1.1;
  const Eigen::VectorXd frequency_scaled =
      family_block_frequencies(model.assemble(0.0, tuned_up), ModeFamily::torsion);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(scaled[j] / nominal[j], 1.1, 1e-12);
    EXPECT_NEAR(frequency_scaled[j] / nominal[j], 1.1, 1e-12);
  }
  // Mass scale lowers every frequency by 1/sqrt(scale) without rotation.
  BladeModification heavier;
  heavier.property_scale["m"] = 1.44;
  const NaturalModes a = natural_modes(model.assemble(0.0));
  const NaturalModes b = natural_modes(model.assemble(0.0, heavier));
  for (int k = 0; k < a.frequency_rad_s.size(); ++k) {
    EXPECT_NEAR(b.frequency_rad_s[k] * 1.2 / a.frequency_rad_s[k], 1.0, 1e-12);
  }
  BladeModification damped;
  damped.damping_ratio["edge"] = 0.03;
  const BladeMatrices d = model.assemble(0.0, damped);
  EXPECT_NEAR(d.stiffness(2, 2).imag() / d.stiffness(2, 2).real(), 0.06, 1e-14);
  EXPECT_EQ(d.stiffness(0, 0).imag(), 0.0);

  BladeModification unknown;
  unknown.property_scale["Izz"] = 1.1;
  EXPECT_THROW(model.assemble(0.0, unknown), astromic::ParameterError);
  BladeModification bad_family;
  bad_family.frequency_scale["bending"] = 1.1;
  EXPECT_THROW(model.assemble(0.0, bad_family), astromic::ParameterError);
  BladeModification negative;
  negative.property_scale["GJ"] = -1.0;
  EXPECT_THROW(model.assemble(0.0, negative), astromic::ParameterError);
}

}  // namespace
}  // namespace astromic::beam
