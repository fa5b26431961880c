#include "model/frequency_iteration.hpp"

#include <atomic>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <thread>

#include "eigen/mode_tracking.hpp"
#include "model/parallel.hpp"

namespace astromic::model {

std::vector<CascadeEigenpair> solve_cascade(const Study& study, const AssembledCascade& cascade,
                                            const OperatingPoint& op, double omega0_rad_s,
                                            double omega_aero_rad_s, CascadeProblem* problem_out,
                                            const std::vector<int>* phases,
                                            std::vector<StripAeroReport>* report, Accuracy accuracy,
                                            const std::vector<double>* strip_omega_rad_s) {
  CascadeProblem problem = make_problem(study, cascade, op, omega0_rad_s, omega_aero_rad_s, report,
                                        phases, accuracy, strip_omega_rad_s);
  std::vector<CascadeEigenpair> pairs = solve_checked(study, problem);
  if (problem_out) *problem_out = std::move(problem);
  return pairs;
}

double mode_frequency_rad_s(const CascadeEigenpair& pair, double omega0_rad_s) {
  std::complex<double> root = std::sqrt(pair.gamma);
  if (root.real() < 0) root = -root;
  return root.real() * omega0_rad_s;
}

namespace {

// Phases a mode needs: its own for a tuned cascade, its pair for alternate
// mistuning, all of them otherwise (nullopt).
std::optional<std::vector<int>> phases_of(const CascadeEigenpair& pair, MistuningSymmetry symmetry,
                                          int blades, Eigen::Index dofs) {
  if (symmetry == MistuningSymmetry::general) return std::nullopt;
  int best = 0;
  double energy = -1;
  for (int r = 0; r < blades; ++r) {
    const double e = pair.wave_coordinates.segment(r * dofs, dofs).squaredNorm();
    if (e > energy) {
      energy = e;
      best = r;
    }
  }
  if (symmetry == MistuningSymmetry::tuned) return std::vector<int>{best};
  if (blades % 2 != 0) return std::nullopt;
  const int partner = (best + blades / 2) % blades;
  return std::vector<int>{std::min(best, partner), std::max(best, partner)};
}

IteratedMode iterate_one(const Study& study, const AssembledCascade& cascade,
                         const OperatingPoint& op, double omega0, const CascadeEigenpair& start,
                         const IterationSettings& settings, const std::vector<char>& live) {
  IteratedMode mode;
  mode.pair = start;
  const Eigen::Index dofs = cascade.blades.front().mass.rows();
  const int blades = static_cast<int>(cascade.blades.size());
  const auto phases = phases_of(start, cascade.symmetry, blades, dofs);
  // Fixed point omega_a = g(omega_a), g = the mode's frequency with the aero
  // evaluated at omega_a. Substitution crawls when the aero coupling is
  // strong (low mass ratio); secant steps on g(w) - w converge in a few
  // solves. A secant step that loses the mode (low eigenvector correlation)
  // is undone and replaced by the substitution step.
  double omega_aero = mode_frequency_rad_s(start, omega0);
  double last_omega = 0.0, last_residual = 0.0, fallback = 0.0;
  bool have_last = false, secant_step = false;
  Eigen::VectorXcd previous = start.blade_coordinates;
  std::vector<double> strip_omega;
  for (int it = 1; it <= settings.max_iterations; ++it) {
    if (!live.empty()) {
      strip_omega.resize(live.size());
      for (std::size_t j = 0; j < live.size(); ++j) strip_omega[j] = live[j] ? omega_aero : omega0;
    }
    const auto pairs =
        solve_cascade(study, cascade, op, omega0, omega_aero, nullptr, phases ? &*phases : nullptr,
                      nullptr, settings.accuracy, live.empty() ? nullptr : &strip_omega);
    double best_mac = -1.0;
    std::size_t best = 0;
    for (std::size_t j = 0; j < pairs.size(); ++j) {
      const double mac = eigen::modal_assurance(previous, pairs[j].blade_coordinates);
      if (mac > best_mac) {
        best_mac = mac;
        best = j;
      }
    }
    mode.iterations = it;
    if (secant_step && best_mac < 0.9) {
      omega_aero = fallback;
      secant_step = false;
      have_last = false;
      continue;
    }
    mode.pair = pairs[best];
    mode.correlation = best_mac;
    mode.omega_aero_rad_s = omega_aero;
    previous = mode.pair.blade_coordinates;
    const double omega_new = mode_frequency_rad_s(mode.pair, omega0);
    const double residual = omega_new - omega_aero;
    if (std::abs(residual) <= settings.tolerance * std::abs(omega_aero)) {
      mode.converged = true;
      return mode;
    }
    double next = omega_new;
    secant_step = false;
    if (have_last && residual != last_residual) {
      const double secant =
          omega_aero - residual * (omega_aero - last_omega) / (residual - last_residual);
      if (std::isfinite(secant) && secant > 0 && std::abs(secant - omega_new) < 0.5 * omega_aero) {
        next = secant;
        secant_step = true;
        fallback = omega_new;
      }
    }
    last_omega = omega_aero;
    last_residual = residual;
    have_last = true;
    omega_aero = next;
  }
  return mode;
}

}  // namespace

std::vector<IteratedMode> iterate_frequencies(const Study& study, const AssembledCascade& cascade,
                                              const OperatingPoint& op, double omega0_rad_s,
                                              const std::vector<CascadeEigenpair>& start,
                                              const IterationSettings& settings,
                                              const std::vector<std::vector<char>>* live_strips) {
  if (live_strips && live_strips->size() != start.size())
    throw std::invalid_argument("iterate_frequencies: one strip mask per mode expected");
  static const std::vector<char> all_strips;
  std::vector<IteratedMode> out(start.size());
  parallel_for(start.size(), study.threads, [&](std::size_t i) {
    out[i] = iterate_one(study, cascade, op, omega0_rad_s, start[i], settings,
                         live_strips ? (*live_strips)[i] : all_strips);
  });
  return out;
}

}  // namespace astromic::model
