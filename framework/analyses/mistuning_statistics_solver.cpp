#include "analyses/mistuning_statistics_solver.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <astromic/errors.hpp>
#include <cmath>
#include <numbers>

#include "eigen/complex_eigen.hpp"
#include "eigen/mode_tracking.hpp"

namespace astromic::analyses::statistics {

double participation_ratio(const std::vector<double>& amplitude) {
  double s2 = 0.0, s4 = 0.0;
  for (double p : amplitude) {
    s2 += p * p;
    s4 += p * p * p * p;
  }
  if (!(s4 > 0.0)) return 0.0;
  return s2 * s2 / (static_cast<double>(amplitude.size()) * s4);
}

namespace {

struct Pencil {
  Eigen::MatrixXcd stiffness;  ///< E^-1 K E / omega0^2
  Eigen::MatrixXcd mass;       ///< E^-1 M E (aero added per frequency)
};

std::complex<double> unit_phase(long long m, int n) {
  const long long reduced = ((m % n) + n) % n;
  return std::polar(1.0, 2.0 * std::numbers::pi * static_cast<double>(reduced) / n);
}

// Kaza & Kielb eq. (15) in travelling-wave coordinates (the convention of
// astromic/solver.hpp): block (r, r') = (1/N) sum_s e^{-i 2 pi (r - r') s / N} X_s.
Pencil wave_pencil(const std::vector<BladeMatrices>& blades, double omega0) {
  const int n = static_cast<int>(blades.size());
  const Eigen::Index dof = blades.front().mass.rows();
  std::vector<Eigen::MatrixXcd> k_hat(n), m_hat(n);
  for (int d = 0; d < n; ++d) {
    Eigen::MatrixXcd k = Eigen::MatrixXcd::Zero(dof, dof), m = Eigen::MatrixXcd::Zero(dof, dof);
    for (int s = 0; s < n; ++s) {
      const std::complex<double> phase = unit_phase(-static_cast<long long>(d) * s, n);
      k += phase * blades[s].stiffness;
      m += phase * blades[s].mass.cast<std::complex<double>>();
    }
    k_hat[d] = k / (omega0 * omega0 * n);
    m_hat[d] = m / static_cast<double>(n);
  }
  Pencil p{Eigen::MatrixXcd(n * dof, n * dof), Eigen::MatrixXcd(n * dof, n * dof)};
  for (int r = 0; r < n; ++r)
    for (int rp = 0; rp < n; ++rp) {
      const int d = ((r - rp) % n + n) % n;
      p.stiffness.block(r * dof, rp * dof, dof, dof) = k_hat[d];
      p.mass.block(r * dof, rp * dof, dof, dof) = m_hat[d];
    }
  return p;
}

Eigen::MatrixXcd with_aero(const Eigen::MatrixXcd& mass,
                           const std::vector<Eigen::MatrixXcd>& aero) {
  Eigen::MatrixXcd b = mass;
  const Eigen::Index dof = aero.front().rows();
  for (std::size_t r = 0; r < aero.size(); ++r)
    b.block(static_cast<Eigen::Index>(r) * dof, static_cast<Eigen::Index>(r) * dof, dof, dof) +=
        aero[r];
  return b;
}

Eigen::VectorXcd wave_to_blade(const Eigen::VectorXcd& wave, int n, Eigen::Index dof) {
  Eigen::VectorXcd blade = Eigen::VectorXcd::Zero(wave.size());
  for (int r = 0; r < n; ++r) {
    const auto y = wave.segment(r * dof, dof);
    if (y.squaredNorm() == 0.0) continue;
    for (int s = 0; s < n; ++s) blade.segment(s * dof, dof) += unit_phase(1LL * r * s, n) * y;
  }
  return blade;
}

double frequency_of(std::complex<double> gamma, double omega0) {
  return root_of_gamma(gamma).real() * omega0;
}

// Rayleigh quotient iteration on K x = gamma B x from (x, gamma): each step
// one LU of K - gamma B. Returns false when it does not settle.
bool eigenpair_near(const Eigen::MatrixXcd& k, const Eigen::MatrixXcd& b, Eigen::VectorXcd& x,
                    std::complex<double>& gamma) {
  constexpr int kSteps = 8;
  const double scale_k = k.norm(), scale_b = b.norm();
  x.normalize();
  for (int step = 0; step < kSteps; ++step) {
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(k - gamma * b);
    Eigen::VectorXcd y = lu.solve(b * x);
    const double norm = y.norm();
    if (!std::isfinite(norm) || norm == 0.0) return false;
    x = y / norm;
    const Eigen::VectorXcd bx = b * x;
    const Eigen::VectorXcd kx = k * x;
    const std::complex<double> next = x.dot(kx) / x.dot(bx);
    const double residual = (kx - next * bx).norm() / (scale_k + std::abs(next) * scale_b);
    const double change = std::abs(next - gamma);
    gamma = next;
    if (residual < 1e-13 || change <= 1e-15 * std::abs(gamma)) return std::isfinite(gamma.real());
  }
  return false;
}

}  // namespace

SampleMode least_stable_mode(const model::Study& study, const OperatingPoint& op, double omega0,
                             const std::vector<BladeMatrices>& blades, MistuningSymmetry symmetry,
                             const AeroTable* table, const SampleSolveSettings& settings) {
  SampleMode out;
  const int n = static_cast<int>(blades.size());
  const Eigen::Index dof = blades.front().mass.rows();
  const bool use_table = table != nullptr;
  const BladeMatrices& reference_blade = blades.front();
  auto aero_at = [&](double omega, std::vector<Eigen::MatrixXcd>& aero,
                     std::vector<Eigen::MatrixXcd>* slope) {
    if (use_table && table->contains(omega)) {
      table->evaluate(omega, aero, slope, &out.exact_aero_evaluations);
      return;
    }
    out.exact_aero_evaluations += n * static_cast<int>(reference_blade.strips.size());
    aero = study.aero->build(reference_blade, op, n, omega);
    if (slope) {
      // Central difference for the ranking only (exact path).
      const double h = 1e-4 * omega;
      const auto up = study.aero->build(reference_blade, op, n, omega + h);
      const auto down = study.aero->build(reference_blade, op, n, omega - h);
      slope->resize(aero.size());
      for (std::size_t r = 0; r < aero.size(); ++r) (*slope)[r] = (up[r] - down[r]) / (2.0 * h);
    }
  };

  CascadeProblem problem;
  problem.blade_count = n;
  problem.reference_frequency_rad_s = omega0;
  problem.symmetry = symmetry;
  for (const auto& b : blades) {
    problem.mass.push_back(b.mass);
    problem.stiffness.push_back(b.stiffness);
  }
  std::vector<Eigen::MatrixXcd> slope0;
  aero_at(omega0, problem.aero, &slope0);
  const std::vector<CascadeEigenpair> pairs = study.solver->solve(problem);

  // Modes of interest at omega0.
  const auto& sel = settings.modes.selection;
  std::vector<std::size_t> chosen;
  for (std::size_t j = 0; j < pairs.size(); ++j) {
    const EigenSummary s = summarize(pairs[j], problem, blades);
    if (std::find(sel.families.begin(), sel.families.end(), to_string(s.family)) ==
        sel.families.end())
      continue;
    if (s.nu_bar < sel.min_frequency_ratio || s.nu_bar > sel.max_frequency_ratio) continue;
    chosen.push_back(j);
  }
  if (chosen.empty()) {
    out.found = false;
    return out;
  }
  out.found = true;

  const Pencil pencil = wave_pencil(blades, omega0);
  const Eigen::MatrixXcd b0 = with_aero(pencil.mass, problem.aero);

  // First-order prediction of each chosen mode's iterated eigenvalue. With
  // left eigenvectors w^H = e_c^T X^-1 B^-1 (X all right eigenvectors,
  // B = E^-1 M E + A(omega0)), gamma(omega) = gamma0 (1 - w^H (A(omega) -
  // A(omega0)) x) to first order in the aero change; with the table,
  // A(omega) itself is used (its change in frequency is far from linear
  // near an acoustic resonance), without it the slope A'(omega0).
  std::vector<std::complex<double>> slope(chosen.size(), 0.0);
  const Eigen::Index size = static_cast<Eigen::Index>(n) * dof;
  const bool predict =
      settings.modes.frequency_iteration && static_cast<Eigen::Index>(pairs.size()) == size;
  Eigen::MatrixXcd left;  // column c: w_c (w_c^H = e_c^T X^-1 B^-1)
  if (predict) {
    Eigen::MatrixXcd x(size, size);
    for (Eigen::Index j = 0; j < size; ++j)
      x.col(j) = pairs[static_cast<std::size_t>(j)].wave_coordinates;
    Eigen::MatrixXcd unit = Eigen::MatrixXcd::Zero(size, static_cast<Eigen::Index>(chosen.size()));
    for (std::size_t c = 0; c < chosen.size(); ++c)
      unit(static_cast<Eigen::Index>(chosen[c]), static_cast<Eigen::Index>(c)) = 1.0;
    left = b0.adjoint().partialPivLu().solve(x.adjoint().partialPivLu().solve(unit));
  }
  // w_c^H A x_c, A block diagonal in the phases.
  auto modal = [&](std::size_t c, const std::vector<Eigen::MatrixXcd>& a) {
    const Eigen::VectorXcd& v = pairs[chosen[c]].wave_coordinates;
    std::complex<double> sum = 0.0;
    for (int r = 0; r < n; ++r)
      sum += left.col(static_cast<Eigen::Index>(c))
                 .segment(r * dof, dof)
                 .dot(a[static_cast<std::size_t>(r)] * v.segment(r * dof, dof));
    return sum;
  };
  if (predict)
    for (std::size_t c = 0; c < chosen.size(); ++c)
      slope[c] = -pairs[chosen[c]].gamma * modal(c, slope0);
  struct Candidate {
    std::size_t pair = 0;
    double omega = 0.0;
    std::complex<double> gamma;
    double mu = 0.0;
    bool rough = false;
  };
  std::vector<Candidate> candidates;
  std::vector<Eigen::MatrixXcd> change;
  for (std::size_t c = 0; c < chosen.size(); ++c) {
    const std::complex<double> g0 = pairs[chosen[c]].gamma;
    auto predicted = [&](double omega) -> std::complex<double> {
      if (use_table && table->contains(omega)) {
        table->evaluate(omega, change, nullptr, &out.exact_aero_evaluations);
        for (int r = 0; r < n; ++r)
          change[static_cast<std::size_t>(r)] -= problem.aero[static_cast<std::size_t>(r)];
        return g0 * (1.0 - modal(c, change));
      }
      return g0 + slope[c] * (omega - omega0);
    };
    double omega = omega0;
    std::complex<double> g = g0;
    if (predict) {
      // Secant steps on omega_pred(omega) - omega from omega0.
      double last = 0.0, last_residual = 0.0;
      for (int it = 0; it < 12; ++it) {
        g = predicted(omega);
        const double next = frequency_of(g, omega0);
        if (!std::isfinite(next)) break;
        const double residual = next - omega;
        if (std::abs(residual) <= 1e-10 * omega0) break;
        double step = next;
        if (it > 0 && residual != last_residual) {
          const double secant = omega - residual * (omega - last) / (residual - last_residual);
          if (std::isfinite(secant) && std::abs(secant - next) < 0.1 * omega0) step = secant;
        }
        last = omega;
        last_residual = residual;
        omega = step;
      }
    }
    // A path through a piece the table could not resolve can change
    // mu_bar far more than the prediction says: always iterated.
    const bool rough = use_table && !table->smooth_between(std::min(omega0, omega) * 0.995,
                                                           std::max(omega0, omega) * 1.005);
    candidates.push_back({chosen[c], omega, g, -root_of_gamma(g).imag(), rough});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.mu > b.mu; });

  auto finish = [&](const CascadeEigenpair& pair, double omega_aero) {
    out.summary = summarize(pair, problem, blades);
    out.participation_ratio = participation_ratio(out.summary.blade_participation);
    out.omega_aero_rad_s = omega_aero;
  };
  if (!settings.modes.frequency_iteration) {
    finish(pairs[candidates.front().pair], omega0);
    return out;
  }

  const model::IterationSettings& iteration = settings.modes.iteration;
  // One mode to its own frequency (secant on omega_mode(omega_a) - omega_a,
  // as model::iterate_frequencies), its eigenpair at each omega_a by RQI
  // from the last one; a full solve picks it by correlation when RQI fails.
  auto iterate = [&](const Candidate& start, CascadeEigenpair& result, double& omega_aero,
                     std::string& failure) {
    Eigen::VectorXcd x = pairs[start.pair].wave_coordinates;
    std::complex<double> gamma = start.gamma;
    double omega_a = start.omega, last_omega = 0.0, last_residual = 0.0;
    bool have_last = false;
    std::vector<Eigen::MatrixXcd> aero;
    for (int it = 1; it <= iteration.max_iterations; ++it) {
      aero_at(omega_a, aero, nullptr);
      const Eigen::MatrixXcd b = with_aero(pencil.mass, aero);
      Eigen::VectorXcd trial = x;
      std::complex<double> trial_gamma = gamma;
      const bool settled = eigenpair_near(pencil.stiffness, b, trial, trial_gamma);
      if (settled && eigen::modal_assurance(x, trial) >= 0.9) {
        x = trial;
        gamma = trial_gamma;
      } else {
        CascadeProblem p = problem;
        p.aero = aero;
        const auto all = study.solver->solve(p);
        double best = -1.0;
        for (const auto& q : all) {
          const double mac = eigen::modal_assurance(x, q.wave_coordinates);
          if (mac > best) {
            best = mac;
            x = q.wave_coordinates;
            gamma = q.gamma;
          }
        }
      }
      const double omega_mode = frequency_of(gamma, omega0);
      const double residual = omega_mode - omega_a;
      if (std::abs(residual) <= iteration.tolerance * std::abs(omega_a)) {
        eigen::normalize_phase(x);
        result.gamma = gamma;
        result.wave_coordinates = x;
        result.blade_coordinates = wave_to_blade(x, n, dof);
        omega_aero = omega_a;
        return true;
      }
      double next = omega_mode;
      if (have_last && residual != last_residual) {
        const double secant =
            omega_a - residual * (omega_a - last_omega) / (residual - last_residual);
        if (std::isfinite(secant) && secant > 0 && std::abs(secant - omega_mode) < 0.5 * omega_a)
          next = secant;
      }
      last_omega = omega_a;
      last_residual = residual;
      have_last = true;
      omega_a = next;
    }
    failure = "frequency iteration did not converge in " +
              std::to_string(iteration.max_iterations) + " iterations (mode at " +
              std::to_string(omega_a / (2.0 * std::numbers::pi)) + " Hz)";
    return false;
  };

  // Least stable first; after the first two, a mode is iterated only while
  // its prediction plus twice the largest prediction error seen (plus a
  // floor) reaches the least stable iterated mu_bar.
  constexpr std::size_t kFirst = 2;
  double best_mu = -1e300, worst_error = 0.0;
  bool have_best = false;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (i >= kFirst && have_best && !candidates[i].rough &&
        candidates[i].mu + 2.0 * worst_error + settings.prediction_floor < best_mu)
      continue;
    CascadeEigenpair pair;
    double omega_aero = 0.0;
    std::string failure;
    ++out.modes_iterated;
    if (!iterate(candidates[i], pair, omega_aero, failure)) {
      if (!settings.modes.report_unconverged) throw ConvergenceError(failure);
      if (!have_best) {
        out.converged = false;
        out.failure = failure;
      }
      continue;
    }
    const double mu = -root_of_gamma(pair.gamma).imag();
    if (!candidates[i].rough) worst_error = std::max(worst_error, std::abs(mu - candidates[i].mu));
    if (!have_best || mu > best_mu) {
      best_mu = mu;
      have_best = true;
      out.converged = true;
      out.failure.clear();
      finish(pair, omega_aero);
    }
  }
  return out;
}

}  // namespace astromic::analyses::statistics
