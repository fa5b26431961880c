#include "analyses/mistuning_statistics_solver.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <astromic/errors.hpp>
#include <cmath>
#include <functional>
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
  const Eigen::Index size = static_cast<Eigen::Index>(n) * dof;
  const Eigen::Index m = static_cast<Eigen::Index>(chosen.size());

  auto finish = [&](const CascadeEigenpair& pair, double omega_aero) {
    out.summary = summarize(pair, problem, blades);
    out.participation_ratio = participation_ratio(out.summary.blade_participation);
    out.omega_aero_rad_s = omega_aero;
  };
  if (!settings.modes.frequency_iteration) {
    std::size_t best = chosen.front();
    for (std::size_t j : chosen)
      if (-root_of_gamma(pairs[j].gamma).imag() > -root_of_gamma(pairs[best].gamma).imag())
        best = j;
    finish(pairs[best], omega0);
    return out;
  }

  // Reduced model on the modes of interest at omega0 (docs/theory/mistuning.md,
  // "Statistics: cost"): x = X c with X their right eigenvectors, tested with
  // their left eigenvectors W (w_c^H = e_c^T X_all^-1 B0^-1, so W^H B0 X = I
  // and W^H K X = diag(gamma)). At any aero frequency the modes of interest
  // mix among themselves through W^H (A(omega) - A(omega0)) X: the reduced
  // pencil keeps that mixing exactly (it is what a first-order prediction
  // per mode misses when modes are close in frequency, as in the two
  // families of alternate mistuning), and leaves out only the coupling to
  // the other families, far away in frequency; each candidate is finished on
  // the full pencil.
  Eigen::MatrixXcd x_basis(size, m), w_basis(size, m);
  for (Eigen::Index c = 0; c < m; ++c)
    x_basis.col(c) = pairs[chosen[static_cast<std::size_t>(c)]].wave_coordinates;
  if (static_cast<Eigen::Index>(pairs.size()) == size) {
    Eigen::MatrixXcd x(size, size);
    for (Eigen::Index j = 0; j < size; ++j)
      x.col(j) = pairs[static_cast<std::size_t>(j)].wave_coordinates;
    Eigen::MatrixXcd unit = Eigen::MatrixXcd::Zero(size, m);
    for (Eigen::Index c = 0; c < m; ++c) unit(static_cast<Eigen::Index>(chosen[c]), c) = 1.0;
    w_basis = b0.adjoint().partialPivLu().solve(x.adjoint().partialPivLu().solve(unit));
  } else {
    w_basis = x_basis;  // Galerkin: the solver did not return every eigenpair
  }
  const Eigen::MatrixXcd gram = x_basis.adjoint() * x_basis;
  const Eigen::MatrixXcd k_reduced = w_basis.adjoint() * pencil.stiffness * x_basis;
  const Eigen::MatrixXcd m_reduced = w_basis.adjoint() * pencil.mass * x_basis;
  // W^H blockdiag(a_r) X.
  auto project = [&](const std::vector<Eigen::MatrixXcd>& a) {
    Eigen::MatrixXcd p = Eigen::MatrixXcd::Zero(m, m);
    for (int r = 0; r < n; ++r)
      p.noalias() += w_basis.middleRows(r * dof, dof).adjoint() *
                     (a[static_cast<std::size_t>(r)] * x_basis.middleRows(r * dof, dof));
    return p;
  };
  // MAC of X c1 and X c2.
  auto mac = [&](const Eigen::VectorXcd& c1, const Eigen::VectorXcd& c2) {
    const double d = std::abs(c1.dot(gram * c2));
    return d * d / ((c1.dot(gram * c1)).real() * (c2.dot(gram * c2)).real());
  };

  struct ReducedPairs {
    Eigen::VectorXcd gamma;
    Eigen::MatrixXcd right, left;  ///< columns; left.col(i)^H B right.col(i) = 1
  };
  auto reduced_pairs = [&](const Eigen::MatrixXcd& b) {
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(b);
    const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> eig(lu.solve(k_reduced));
    if (eig.info() != Eigen::Success) throw ConvergenceError("reduced eigen-solve failed");
    ReducedPairs r{eig.eigenvalues(), eig.eigenvectors(), {}};
    // L^H = C^-1 B^-1
    r.left = lu.solve(Eigen::MatrixXcd::Identity(m, m)).adjoint() *
             r.right.partialPivLu().inverse().adjoint();
    return r;
  };

  // A mode of the reduced pencil at the frequency `center`, and its
  // first-order continuation in the aero frequency about there:
  // gamma(omega) = gamma_c (1 - u^H (A(omega) - A(center)) v).
  struct Track {
    double center = 0.0;
    std::complex<double> gamma;
    Eigen::VectorXcd c;     ///< reduced right vector
    Eigen::VectorXcd u, v;  ///< full left and right vectors (u^H B v = 1)
    std::vector<Eigen::MatrixXcd> aero_center;
    /// Where the aerodynamics are smooth about the center, the change
    /// u^H (A(omega) - A(center)) v is interpolated by the parabola through
    /// center - h, center, center + h (the modes of a cluster share these
    /// three table evaluations), used within 2 h of the center.
    bool parabola = false;
    double h = 0.0;
    std::complex<double> f_minus, f_plus;
  };
  std::vector<Eigen::MatrixXcd> scratch;
  // The aerodynamics of the predictions: the table's, or without it (or
  // outside its range) a linear model from the slope at omega0.
  auto predicted_aero = [&](double omega, std::vector<Eigen::MatrixXcd>& aero) {
    if (use_table && table->contains(omega)) {
      table->evaluate(omega, aero, nullptr, &out.exact_aero_evaluations);
      return;
    }
    aero.resize(problem.aero.size());
    for (std::size_t r = 0; r < aero.size(); ++r)
      aero[r] = problem.aero[r] + slope0[r] * (omega - omega0);
  };
  auto aero_change = [&](const Track& t, double omega) {
    if (t.parabola && std::abs(omega - t.center) <= 2.0 * t.h) {
      const double x = (omega - t.center) / t.h;
      return t.gamma *
             (1.0 - (0.5 * x * (t.f_plus - t.f_minus) + 0.5 * x * x * (t.f_plus + t.f_minus)));
    }
    predicted_aero(omega, scratch);
    std::complex<double> sum = 0.0;
    for (int r = 0; r < n; ++r) {
      const auto rr = static_cast<std::size_t>(r);
      sum += t.u.segment(r * dof, dof)
                 .dot((scratch[rr] - t.aero_center[rr]) * t.v.segment(r * dof, dof));
    }
    return t.gamma * (1.0 - sum);
  };
  // Secant steps on omega_mode(omega) - omega, gamma(omega) = model(omega).
  auto fixed_point = [&](double omega, const std::function<std::complex<double>(double)>& model,
                         std::complex<double>& g) {
    double last = 0.0, last_residual = 0.0;
    bool ok = false;
    for (int it = 0; it < 20; ++it) {
      g = model(omega);
      const double next = frequency_of(g, omega0);
      if (!std::isfinite(next)) break;
      const double residual = next - omega;
      if (std::abs(residual) <= 1e-10 * omega0) {
        ok = true;
        break;
      }
      double step = next;
      if (it > 0 && residual != last_residual) {
        const double secant = omega - residual * (omega - last) / (residual - last_residual);
        if (std::isfinite(secant) && std::abs(secant - next) < 0.1 * omega0) step = secant;
      }
      last = omega;
      last_residual = residual;
      omega = step;
    }
    return ok ? omega : std::nan("");
  };

  const Eigen::MatrixXcd a0_reduced = project(problem.aero);
  const ReducedPairs at0 = reduced_pairs(m_reduced + a0_reduced);
  // The reduced pencil is solved again at the center of each cluster of
  // modes within 2 kCluster of each other in frequency, and each mode,
  // picked there by MAC, is continued from that center to its fixed point.
  constexpr double kCluster = 0.004;
  auto make_track = [&](double center, const ReducedPairs& rp, Eigen::Index i,
                        const std::vector<Eigen::MatrixXcd>& aero_center) {
    Track t;
    t.center = center;
    t.gamma = rp.gamma(i);
    t.c = rp.right.col(i);
    t.v = x_basis * t.c;
    t.u = w_basis * rp.left.col(i);
    t.aero_center = aero_center;
    return t;
  };
  // Where each mode settles is near its frequency at omega0 (the
  // aerodynamics move a mode's frequency little): the clusters are formed
  // on those frequencies.
  std::vector<double> first_omega(static_cast<std::size_t>(m));
  for (Eigen::Index i = 0; i < m; ++i)
    first_omega[static_cast<std::size_t>(i)] = frequency_of(at0.gamma(i), omega0);
  std::vector<Eigen::Index> order(static_cast<std::size_t>(m));
  for (Eigen::Index i = 0; i < m; ++i) order[static_cast<std::size_t>(i)] = i;
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return first_omega[static_cast<std::size_t>(a)] < first_omega[static_cast<std::size_t>(b)];
  });
  struct Candidate {
    Track track;
    double omega = 0.0;
    std::complex<double> gamma;
    double mu = 0.0;
    bool rough = false;
  };
  std::vector<Candidate> candidates;
  for (std::size_t begin = 0; begin < order.size();) {
    std::size_t end = begin + 1;
    const double lo = first_omega[static_cast<std::size_t>(order[begin])];
    while (end < order.size() &&
           first_omega[static_cast<std::size_t>(order[end])] <= lo * (1.0 + 2.0 * kCluster))
      ++end;
    const double hi = first_omega[static_cast<std::size_t>(order[end - 1])];
    const double center = 0.5 * (lo + hi);
    std::vector<Eigen::MatrixXcd> aero_center;
    predicted_aero(center, aero_center);
    const ReducedPairs rp = reduced_pairs(m_reduced + project(aero_center));
    const double h = std::max(0.75 * (hi - lo), 0.003 * center);
    // No resonance within 4 h of the center: near one the coefficients
    // have a square-root branch point, which a parabola does not follow.
    const bool parabola = use_table && table->resonance_free(center - 4.0 * h, center + 4.0 * h);
    std::vector<Eigen::MatrixXcd> aero_minus, aero_plus;
    if (parabola) {
      predicted_aero(center - h, aero_minus);
      predicted_aero(center + h, aero_plus);
      for (int r = 0; r < n; ++r) {
        aero_minus[static_cast<std::size_t>(r)] -= aero_center[static_cast<std::size_t>(r)];
        aero_plus[static_cast<std::size_t>(r)] -= aero_center[static_cast<std::size_t>(r)];
      }
    }
    auto modal = [&](const Track& t, const std::vector<Eigen::MatrixXcd>& a) {
      std::complex<double> sum = 0.0;
      for (int r = 0; r < n; ++r)
        sum += t.u.segment(r * dof, dof)
                   .dot(a[static_cast<std::size_t>(r)] * t.v.segment(r * dof, dof));
      return sum;
    };
    std::vector<char> taken(static_cast<std::size_t>(m), 0);
    for (std::size_t k = begin; k < end; ++k) {
      // The mode at the center most like this omega0 mode (as the exact
      // iteration follows a mode by MAC from omega0).
      const Eigen::VectorXcd c0 = at0.right.col(order[k]);
      Eigen::Index best = 0;
      double best_mac = -1.0;
      for (Eigen::Index i = 0; i < m; ++i) {
        const double value = mac(c0, rp.right.col(i));
        if (value > best_mac) {
          best_mac = value;
          best = i;
        }
      }
      if (taken[static_cast<std::size_t>(best)]) continue;  // same mode, already a candidate
      taken[static_cast<std::size_t>(best)] = 1;
      Candidate cand{make_track(center, rp, best, aero_center), 0.0, {}, 0.0, false};
      if (parabola) {
        cand.track.parabola = true;
        cand.track.h = h;
        cand.track.f_minus = modal(cand.track, aero_minus);
        cand.track.f_plus = modal(cand.track, aero_plus);
      }
      std::complex<double> g;
      double w = fixed_point(
          center, [&](double omega) { return aero_change(cand.track, omega); }, g);
      if (!std::isfinite(w)) {
        w = center;
        g = cand.track.gamma;
        cand.rough = true;
      }
      cand.omega = w;
      cand.gamma = g;
      cand.mu = -root_of_gamma(g).imag();
      // A path through a piece the table could not resolve can change
      // mu_bar more than the continuation says: always finished.
      cand.rough = cand.rough || (use_table && !table->smooth_between(std::min(center, w) * 0.995,
                                                                      std::max(center, w) * 1.005));
      candidates.push_back(std::move(cand));
    }
    begin = end;
  }
  // Near an acoustic resonance the aerodynamics change fast enough that the
  // first-order continuation from a cluster's center is off by up to a few
  // 1e-4 in mu_bar. Every candidate that could be the least stable (within
  // kRefineMargin of the least stable prediction) is therefore re-centered:
  // the reduced pencil solved again at its predicted frequency, the mode
  // picked by MAC, and continued from there, until the fixed point is
  // within kRecentered of the center (a reduced-pencil frequency iteration).
  constexpr double kRefineMargin = 1e-3, kRecentered = 2e-4;
  auto refine = [&](Candidate& cand) {
    for (int pass = 0; pass < 6; ++pass) {
      if (std::abs(cand.omega - cand.track.center) <= kRecentered * cand.track.center) return;
      const double center = cand.omega;
      std::vector<Eigen::MatrixXcd> aero_center;
      predicted_aero(center, aero_center);
      const ReducedPairs rp = reduced_pairs(m_reduced + project(aero_center));
      Eigen::Index best = 0;
      double best_mac = -1.0;
      for (Eigen::Index i = 0; i < m; ++i) {
        const double value = mac(cand.track.c, rp.right.col(i));
        if (value > best_mac) {
          best_mac = value;
          best = i;
        }
      }
      cand.track = make_track(center, rp, best, aero_center);
      std::complex<double> g;
      const double w = fixed_point(
          center, [&](double omega) { return aero_change(cand.track, omega); }, g);
      if (!std::isfinite(w)) {
        cand.omega = center;
        cand.gamma = cand.track.gamma;
        cand.rough = true;
      } else {
        cand.omega = w;
        cand.gamma = g;
      }
      cand.mu = -root_of_gamma(cand.gamma).imag();
    }
  };
  double top = -1e300;
  for (const auto& c : candidates) top = std::max(top, c.mu);
  for (auto& c : candidates)
    if (c.mu >= top - kRefineMargin) refine(c);
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.mu > b.mu; });

  const model::IterationSettings& iteration = settings.modes.iteration;
  // A candidate finished on the full pencil: at its predicted frequency the
  // eigenpair by Rayleigh quotient iteration from the reduced one; the
  // difference to the prediction, held fixed, corrects the continuation for
  // the next frequency (secant on the corrected model), until the full
  // eigenpair's frequency equals the aero frequency.
  auto iterate = [&](const Candidate& start, CascadeEigenpair& result, double& omega_aero,
                     std::string& failure) {
    Eigen::VectorXcd x = start.track.v;
    std::complex<double> gamma = start.gamma;
    double omega_a = start.omega;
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
        const Eigen::VectorXcd reference = x;
        for (const auto& q : all) {
          const double value = eigen::modal_assurance(reference, q.wave_coordinates);
          if (value > best) {
            best = value;
            x = q.wave_coordinates;
            gamma = q.gamma;
          }
        }
      }
      const double omega_mode = frequency_of(gamma, omega0);
      if (std::abs(omega_mode - omega_a) <= iteration.tolerance * std::abs(omega_a)) {
        eigen::normalize_phase(x);
        result.gamma = gamma;
        result.wave_coordinates = x;
        result.blade_coordinates = wave_to_blade(x, n, dof);
        omega_aero = omega_a;
        return true;
      }
      const std::complex<double> correction = gamma - aero_change(start.track, omega_a);
      std::complex<double> g;
      double next = fixed_point(
          omega_a, [&](double omega) { return aero_change(start.track, omega) + correction; }, g);
      if (!std::isfinite(next) || next <= 0.0) next = omega_mode;
      omega_a = next;
    }
    failure = "frequency iteration did not converge in " +
              std::to_string(iteration.max_iterations) + " iterations (mode at " +
              std::to_string(omega_a / (2.0 * std::numbers::pi)) + " Hz)";
    return false;
  };

  // Least stable first; after the first, a mode is finished only while
  // its prediction plus twice the largest correction seen (plus a floor)
  // reaches the least stable finished mu_bar.
  constexpr std::size_t kFirst = 1;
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
    out.largest_prediction_error =
        std::max(out.largest_prediction_error, std::abs(mu - candidates[i].mu));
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
