#include "analyses/modal.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <astromic/errors.hpp>
#include <cmath>
#include <numbers>

#include "eigen/quadratic_form.hpp"

namespace astromic::analyses {

InVacuoModes in_vacuo_modes(const BladeMatrices& blade) {
  const Eigen::MatrixXd k = blade.stiffness.real();
  const Eigen::MatrixXd k_sym = 0.5 * (k + k.transpose());
  const Eigen::MatrixXd m_sym = 0.5 * (blade.mass + blade.mass.transpose());
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(k_sym, m_sym);
  if (solver.info() != Eigen::Success) {
    throw ConvergenceError("in-vacuo eigenproblem failed (mass matrix not positive definite?)");
  }
  InVacuoModes modes;
  const Eigen::VectorXd lambda = solver.eigenvalues();
  modes.omega_rad_s.resize(lambda.size());
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    if (lambda[i] < 0) {
      throw DomainError("the blade is unstable in vacuo (negative stiffness eigenvalue " +
                        std::to_string(lambda[i]) + "): check the rotor speed and properties");
    }
    modes.omega_rad_s[i] = std::sqrt(lambda[i]);
  }
  modes.shapes = solver.eigenvectors();
  for (Eigen::Index i = 0; i < modes.shapes.cols(); ++i) {
    // Deterministic sign: largest component positive.
    Eigen::Index big = 0;
    modes.shapes.col(i).cwiseAbs().maxCoeff(&big);
    if (modes.shapes(big, i) < 0) modes.shapes.col(i) *= -1.0;
    modes.family_fraction.push_back(
        family_fractions(blade, modes.shapes.col(i).cast<std::complex<double>>()));
  }
  return modes;
}

std::array<double, 3> family_fractions(const BladeMatrices& blade, const Eigen::VectorXcd& q) {
  std::array<double, 3> f{};
  double total = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (blade.family_mass[k].size() == 0) continue;
    f[k] = std::max(0.0, eigen::real_quadratic_form(q, blade.family_mass[k]));
    total += f[k];
  }
  if (total > 0) {
    for (auto& x : f) x /= total;
  }
  return f;
}

ModeFamily dominant_family(const std::array<double, 3>& fractions) {
  const auto it = std::max_element(fractions.begin(), fractions.end());
  return static_cast<ModeFamily>(it - fractions.begin());
}

std::vector<std::string> family_labels(const InVacuoModes& modes) {
  std::array<int, 3> count{};
  std::vector<std::string> labels;
  const char letters[] = {'F', 'E', 'T'};
  for (const auto& fractions : modes.family_fraction) {
    const int f = static_cast<int>(dominant_family(fractions));
    labels.push_back(std::to_string(++count[f]) + letters[f]);
  }
  return labels;
}

std::complex<double> root_of_gamma(std::complex<double> gamma) {
  std::complex<double> root = std::sqrt(gamma);
  if (root.real() < 0) root = -root;
  return root;
}

EigenSummary summarize(const CascadeEigenpair& pair, const CascadeProblem& problem,
                       const std::vector<BladeMatrices>& blades) {
  EigenSummary s;
  s.gamma = pair.gamma;
  const std::complex<double> root = root_of_gamma(pair.gamma);
  // i sqrt(gamma) = mu_bar + i nu_bar.
  s.mu_bar = -root.imag();
  s.nu_bar = root.real();
  s.frequency_hz = s.nu_bar * problem.reference_frequency_rad_s / (2.0 * std::numbers::pi);
  s.damping_ratio = -s.mu_bar / std::max(1e-300, std::abs(root));
  const int n_blades = problem.blade_count;
  const Eigen::Index n = problem.mass.front().rows();
  double best = -1.0;
  for (int r = 0; r < n_blades; ++r) {
    const double e = pair.wave_coordinates.segment(r * n, n).squaredNorm();
    if (e > best) {
      best = e;
      s.ibpa_index = r;
    }
  }
  s.ibpa_deg = 360.0 * s.ibpa_index / n_blades;
  s.blade_coordinates = pair.blade_coordinates;
  std::array<double, 3> energy{};
  s.blade_participation.resize(n_blades);
  double largest = 0.0;
  for (int b = 0; b < n_blades; ++b) {
    const auto q = pair.blade_coordinates.segment(b * n, n);
    const double kinetic = std::max(0.0, eigen::real_quadratic_form(q, problem.mass[b]));
    s.blade_participation[b] = std::sqrt(kinetic);
    largest = std::max(largest, s.blade_participation[b]);
    for (int k = 0; k < 3; ++k) {
      const auto& fm = blades[b].family_mass[k];
      if (fm.size() == 0) continue;
      energy[k] += std::max(0.0, eigen::real_quadratic_form(q, fm));
    }
  }
  if (largest > 0) {
    for (auto& p : s.blade_participation) p /= largest;
  }
  const double total = energy[0] + energy[1] + energy[2];
  for (int k = 0; k < 3; ++k) s.family_fraction[k] = total > 0 ? energy[k] / total : 0.0;
  s.family = dominant_family(s.family_fraction);
  return s;
}

}  // namespace astromic::analyses
