// Eigenvalue sensitivities (docs/theory/sensitivities.md) against central
// finite differences of full frequency-iterated runs in which one blade at a
// time is mistuned explicitly; and the second-order model of a tuned cascade
// against full solves under small alternate mistuning. The case is the
// paper's NASA fan at the design point (configs/nasa_fan), 28 blades, beam
// 2-2-2, Smith and Adamczyk-Goldstein strip aerodynamics.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "analyses/mistuning_design.hpp"
#include "analyses/modal.hpp"
#include "analyses/sensitivities.hpp"
#include "loader/builtin_plugins.hpp"
#include "test_support.hpp"

using namespace astromic;
using analyses::BladeParameter;

namespace {

model::Study load_design_point() {
  model::StudyOptions options;
  options.scan_plugin_directories = false;
  options.builtins = plugins::builtin_plugin_entries();
  // A tight iteration, so that the finite differences resolve the change.
  options.overrides = {"stability.iteration_tolerance=1e-12"};
  return model::load_study(
      std::string(ASTROMIC_SOURCE_DIR) + "/configs/nasa_fan/tuned_design_point.toml", options,
      analyses::analysis_definitions());
}

std::complex<double> mu_nu(std::complex<double> gamma) {
  return std::complex<double>(0.0, 1.0) * analyses::root_of_gamma(gamma);
}

// The mode that continues `start` (a converged mode of the nominal cascade)
// after the cascade's blades were changed to `mods`: one frequency iteration
// from it, followed by eigenvector correlation.
model::IteratedMode rerun(model::Study& study, const std::vector<BladeModification>& mods,
                          MistuningSymmetry symmetry, double omega0,
                          const CascadeEigenpair& start) {
  study.mistuning = std::make_shared<analyses::design::DesignPattern>(mods, symmetry);
  const OperatingPoint op = *study.operating_point;
  const model::AssembledCascade cascade = model::assemble_cascade(study, op);
  model::IterationSettings settings;
  settings.tolerance = 1e-12;
  settings.max_iterations = 40;
  const auto done = model::iterate_frequencies(study, cascade, op, omega0, {start}, settings);
  EXPECT_TRUE(done.front().converged);
  EXPECT_GT(done.front().correlation, 0.99);
  return done.front();
}

struct Check {
  double worst_mu = 0.0, worst_nu = 0.0;
};

// Central differences (step h in the blade's parameter) of full iterated runs
// against the analytic total derivatives, for each blade and parameter.
Check against_finite_differences(const std::vector<BladeModification>& base,
                                 MistuningSymmetry symmetry,
                                 const std::vector<BladeParameter>& parameters,
                                 const std::vector<int>& blades, double step, bool richardson) {
  model::Study study = load_design_point();
  study.mistuning = std::make_shared<analyses::design::DesignPattern>(base, symmetry);
  const OperatingPoint op = *study.operating_point;
  const auto settings = analyses::read_mode_settings(study.analysis_parameters);
  const auto r = analyses::cascade_modes(study, op, settings);
  const auto& mode = r.modes.at(r.least_stable);
  const analyses::BladeDerivatives derivatives(*study.structure, op, base, parameters);
  const auto s = analyses::mode_sensitivity(study, op, r.cascade, derivatives, r.omega0_rad_s,
                                            mode.pair, mode.omega_aero_rad_s, true);
  std::cout << to_string(symmetry) << ": least stable mu_bar " << mode.summary.mu_bar << " IBPA "
            << mode.summary.ibpa_deg << " deg, frequency feedback " << s.frequency_feedback << "\n";
  Check check;
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    for (int b : blades) {
      // The damping ratio is 0.002: its steps are a tenth of the others'.
      const double h = parameters[k].kind == BladeParameter::Kind::damping ? 0.1 * step : step;
      const double value = analyses::parameter_value(base[b], parameters[k]);
      auto central = [&](double dh) {
        auto plus = base, minus = base;
        analyses::set_parameter_value(plus[b], parameters[k], value + dh);
        analyses::set_parameter_value(minus[b], parameters[k], value - dh);
        const auto up = rerun(study, plus, MistuningSymmetry::general, r.omega0_rad_s, mode.pair);
        const auto down =
            rerun(study, minus, MistuningSymmetry::general, r.omega0_rad_s, mode.pair);
        return (mu_nu(up.pair.gamma) - mu_nu(down.pair.gamma)) / (2.0 * dh);
      };
      // One Richardson step removes the h^2 error of the central
      // differences: the alternately mistuned cascade's modes localised on
      // the 14 low-frequency blades are close together, and a single blade's
      // change couples them, so the eigenvalue curves strongly.
      const std::complex<double> fd =
          richardson ? (4.0 * central(0.5 * h) - central(h)) / 3.0 : central(h);
      const auto& a = s.total[k][b];
      const auto& fixed = s.fixed[k][b];
      const double err_mu = std::abs(a.mu - fd.real()) / std::abs(fd.real());
      const double err_nu = std::abs(a.nu - fd.imag()) / std::abs(fd.imag());
      std::cout << "  " << parameters[k].label() << " blade " << b << ": dmu " << a.mu << " (FD "
                << fd.real() << ", fixed-frequency " << fixed.mu << "), dnu " << a.nu << " (FD "
                << fd.imag() << "); rel. errors " << err_mu << ", " << err_nu << "\n";
      check.worst_mu = std::max(check.worst_mu, err_mu);
      check.worst_nu = std::max(check.worst_nu, err_nu);
    }
  }
  return check;
}

const std::vector<BladeParameter> kParameters = {{BladeParameter::Kind::property, "GJ"},
                                                 {BladeParameter::Kind::property, "m"},
                                                 {BladeParameter::Kind::damping, "torsion"}};

}  // namespace

TEST(Sensitivities, TunedDesignPointMatchesFiniteDifferencesOfIteratedRuns) {
  // Torsional damping 0.002 (the paper's damped case) on every blade, so
  // that the damping ratio can be varied both ways within [0, 0.5].
  std::vector<BladeModification> tuned(28);
  for (auto& m : tuned) m.damping_ratio["torsion"] = 0.002;
  const Check c = against_finite_differences(tuned, MistuningSymmetry::tuned, kParameters,
                                             {0, 5, 13}, 2e-4, true);
  EXPECT_LT(c.worst_mu, 1e-3);
  EXPECT_LT(c.worst_nu, 1e-3);
}

TEST(Sensitivities, AlternateDesignPointMatchesFiniteDifferencesOfIteratedRuns) {
  std::vector<BladeModification> alternate(28);
  for (int s = 0; s < 28; ++s) {
    alternate[s].property_scale["GJ"] = s % 2 == 0 ? 1.1 : 0.9;
    alternate[s].damping_ratio["torsion"] = 0.002;
  }
  const Check c = against_finite_differences(alternate, MistuningSymmetry::alternate, kParameters,
                                             {0, 5, 13}, 2e-4, true);
  EXPECT_LT(c.worst_mu, 1e-3);
  EXPECT_LT(c.worst_nu, 1e-3);
}

namespace {

// Full iterated change of the tuned least stable mode's (mu, nu) under the
// pattern delta (GJ), and the second-order model's prediction.
struct SecondOrderCase {
  double full_mu = 0.0, model_mu = 0.0, first_order_mu = 0.0;
};

std::vector<SecondOrderCase> second_order_cases(const std::vector<std::vector<double>>& patterns,
                                                const std::vector<MistuningSymmetry>& symmetry) {
  model::Study study = load_design_point();
  const OperatingPoint op = *study.operating_point;
  const auto r =
      analyses::cascade_modes(study, op, analyses::read_mode_settings(study.analysis_parameters));
  const auto& mode = r.modes.at(r.least_stable);
  const std::vector<BladeModification> tuned(28);
  const std::vector<BladeParameter> gj = {{BladeParameter::Kind::property, "GJ"}};
  const analyses::BladeDerivatives derivatives(*study.structure, op, tuned, gj);
  const auto model = analyses::second_order_model(study, op, r.cascade, derivatives, 0,
                                                  r.omega0_rad_s, mode.pair, mode.omega_aero_rad_s);
  const auto first = analyses::mode_sensitivity(study, op, r.cascade, derivatives, r.omega0_rad_s,
                                                mode.pair, mode.omega_aero_rad_s, true);
  const double mu0 = mu_nu(mode.pair.gamma).real();
  std::vector<SecondOrderCase> out;
  for (std::size_t k = 0; k < patterns.size(); ++k) {
    std::vector<BladeModification> mods(28);
    for (int s = 0; s < 28; ++s) mods[s].property_scale["GJ"] = 1.0 + patterns[k][s];
    const auto done = rerun(study, mods, symmetry[k], r.omega0_rad_s, mode.pair);
    SecondOrderCase c;
    c.full_mu = mu_nu(done.pair.gamma).real() - mu0;
    c.model_mu = model.change(patterns[k], true).mu;
    for (int s = 0; s < 28; ++s) c.first_order_mu += first.total[0][s].mu * patterns[k][s];
    std::cout << "pattern " << k << ": full d mu " << c.full_mu << ", second-order model "
              << c.model_mu << ", first order " << c.first_order_mu << "\n";
    out.push_back(c);
  }
  return out;
}

}  // namespace

TEST(Sensitivities, SecondOrderModelMatchesSmallAlternateMistuning) {
  std::vector<std::vector<double>> patterns;
  for (double a : {0.004, 0.008}) {
    std::vector<double> d(28);
    for (int s = 0; s < 28; ++s) d[s] = s % 2 == 0 ? a : -a;
    patterns.push_back(d);
  }
  const auto c =
      second_order_cases(patterns, {MistuningSymmetry::alternate, MistuningSymmetry::alternate});
  const double e_small = std::abs(c[0].model_mu - c[0].full_mu) / std::abs(c[0].full_mu);
  const double e_large = std::abs(c[1].model_mu - c[1].full_mu) / std::abs(c[1].full_mu);
  std::cout << "relative errors: a = 0.004: " << e_small << ", a = 0.008: " << e_large << "\n";
  // Zero mean: nothing at first order, and a quadratic change.
  EXPECT_LT(std::abs(c[0].first_order_mu), 1e-3 * std::abs(c[0].full_mu));
  EXPECT_NEAR(c[1].full_mu / c[0].full_mu, 4.0, 0.4);
  // The model is the whole second-order term: its error is third order.
  EXPECT_LT(e_small, 0.05);
  EXPECT_LT(e_small, 0.75 * e_large);
}

TEST(Sensitivities, SecondOrderModelMatchesASmallRandomZeroMeanPattern) {
  // A fixed pseudo-random zero-mean pattern of amplitude ~0.5 %: every
  // harmonic m couples the mode's wave r with r + m.
  std::vector<double> d(28);
  double mean = 0.0;
  for (int s = 0; s < 28; ++s) {
    d[s] = 0.005 * std::sin(2.3 * s * s + 0.7 * s + 1.0);
    mean += d[s] / 28;
  }
  for (auto& x : d) x -= mean;
  const auto c = second_order_cases({d}, {MistuningSymmetry::general});
  EXPECT_LT(std::abs(c[0].model_mu - c[0].full_mu), 0.05 * std::abs(c[0].full_mu));
}
