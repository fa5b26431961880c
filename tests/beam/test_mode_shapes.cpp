// The spanwise basis the beam plugin hands to the framework for mode shapes
// (StructuralModel::shape_basis): for a uniform non-rotating cantilever the
// first bending mode must be the closed-form Euler-Bernoulli shape.
#include <gtest/gtest.h>

#include <astromic/errors.hpp>
#include <cmath>
#include <numbers>

#include "beam_galerkin/beam_plugin.hpp"
#include "beam_test_support.hpp"

namespace astromic::beam {
namespace {

using testing::make_uniform_blade;
using testing::modes;
using testing::UniformBlade;

// First root of cos(p) cosh(p) + 1 = 0 by bisection (beta L = 1.8751...).
double first_cantilever_root() {
  double lo = 1.5, hi = 2.5;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double f = std::cos(mid) * std::cosh(mid) + 1.0;
    (f > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Textbook form: cosh - cos - sigma (sinh - sin).
double euler_bernoulli_first_mode(double eta) {
  const double p = first_cantilever_root();
  const double sigma = (std::cosh(p) + std::cos(p)) / (std::sinh(p) + std::sin(p));
  return std::cosh(p * eta) - std::cos(p * eta) - sigma * (std::sinh(p * eta) - std::sin(p * eta));
}

void expect_first_mode_is_closed_form(const UniformBlade& u) {
  const BeamGalerkinModel model(make_uniform_blade(u), modes(4, 4, 4, 16));
  const NaturalModes natural = natural_modes(model.assemble({}, {}));
  std::vector<double> eta;
  for (int i = 0; i <= 20; ++i) eta.push_back(i / 20.0);
  const ModeShapeBasis basis = model.shape_basis(eta);
  ASSERT_EQ(basis.flap_m.rows(), 21);
  ASSERT_EQ(basis.flap_m.cols(), natural.shapes.rows());
  const Eigen::VectorXd q = natural.shapes.col(0);
  const Eigen::VectorXd flap = basis.flap_m * q;
  const Eigen::VectorXd edge = basis.edge_m * q;
  const Eigen::VectorXd torsion = basis.torsion_rad * q;
  const double tip = flap[20];
  const double tip_closed = euler_bernoulli_first_mode(1.0);
  for (int i = 0; i <= 20; ++i) {
    EXPECT_NEAR(flap[i] / tip, euler_bernoulli_first_mode(eta[i]) / tip_closed, 1e-9) << eta[i];
    EXPECT_NEAR(edge[i] / tip, 0.0, 1e-9);
    EXPECT_NEAR(torsion[i], 0.0, 1e-9);
  }
  EXPECT_EQ(basis.semichord_m.size(), 21u);
  EXPECT_NEAR(basis.semichord_m[7], u.semichord_m, 1e-12);
}

TEST(ShapeBasis, UniformCantileverFirstFlapModeIsEulerBernoulli) {
  UniformBlade u;
  u.span_m = 0.8;
  u.EI_edgewise_N_m2 = 4.0 * u.EI_flatwise_N_m2;  // flatwise bending is the first mode
  // Untwisted: the chord is axial, the flatwise mode is w (in the plane of rotation).
  expect_first_mode_is_closed_form(u);
  // Chord in the plane of rotation: the flatwise mode is u; still normal to the chord.
  u.constant_pretwist_deg = {90.0, 90.0};
  expect_first_mode_is_closed_form(u);
}

TEST(ShapeBasis, TorsionBasisIsTheClampedFreeSine) {
  UniformBlade u;
  const BeamGalerkinModel model(make_uniform_blade(u), modes(2, 2, 2, 8));
  const ModeShapeBasis basis = model.shape_basis({0.0, 0.5, 1.0});
  // Column 4 (first torsion function): sqrt(2) sin(pi eta / 2).
  EXPECT_NEAR(basis.torsion_rad(0, 4), 0.0, 1e-15);
  EXPECT_NEAR(basis.torsion_rad(1, 4), std::sqrt(2.0) * std::sin(std::numbers::pi / 4), 1e-14);
  EXPECT_NEAR(basis.torsion_rad(2, 4), std::sqrt(2.0), 1e-14);
  EXPECT_THROW(model.shape_basis({1.5}), astromic::ParameterError);
}

}  // namespace
}  // namespace astromic::beam
