#include "analyses/mistuning_statistics_aero_table.hpp"

#include <algorithm>
#include <astromic/errors.hpp>
#include <cmath>
#include <numbers>

#include "model/parallel.hpp"
#include "model/strip_flow.hpp"

namespace astromic::analyses::statistics {

namespace {

using Complex = std::complex<double>;
using Coefficients4 = Eigen::Matrix<Complex, 4, Eigen::Dynamic>;

constexpr double kPi = std::numbers::pi;

// First-kind Chebyshev point k of n on [-1, 1] (the ends, where a piece may
// touch a resonance gap, are never sampled). The points of n are among
// those of 3 n: point k of n is point 3 k + 1 of 3 n.
double chebyshev_point(int k, int n) { return std::cos(kPi * (k + 0.5) / n); }

// Coefficients c_m of f = sum_m c_m T_m from the values at the n
// first-kind points (discrete orthogonality; c_0 halved).
Coefficients4 chebyshev_coefficients(const Coefficients4& values) {
  const int n = static_cast<int>(values.cols());
  Coefficients4 c = Coefficients4::Zero(4, n);
  for (int m = 0; m < n; ++m) {
    for (int k = 0; k < n; ++k) c.col(m) += values.col(k) * std::cos(kPi * m * (k + 0.5) / n);
    c.col(m) *= (m == 0 ? 1.0 : 2.0) / n;
  }
  return c;
}

Eigen::Matrix<Complex, 4, 1> chebyshev_sum(const Coefficients4& c, double s) {
  // Clenshaw.
  Eigen::Matrix<Complex, 4, 1> b1 = Eigen::Matrix<Complex, 4, 1>::Zero(), b2 = b1;
  for (Eigen::Index m = c.cols() - 1; m >= 1; --m) {
    const Eigen::Matrix<Complex, 4, 1> b0 = 2.0 * s * b1 - b2 + c.col(m);
    b2 = b1;
    b1 = b0;
  }
  return s * b1 - b2 + c.col(0);
}

// sum_m c_m T_m'(s), T_m' = m U_{m-1}.
Eigen::Matrix<Complex, 4, 1> chebyshev_slope(const Coefficients4& c, double s) {
  Eigen::Matrix<Complex, 4, 1> out = Eigen::Matrix<Complex, 4, 1>::Zero();
  double u_prev = 0.0, u = 1.0;  // U_{-1}, U_0
  for (Eigen::Index m = 1; m < c.cols(); ++m) {
    out += static_cast<double>(m) * u * c.col(m);
    const double next = 2.0 * s * u - u_prev;
    u_prev = u;
    u = next;
  }
  return out;
}

// omega of local variable u (CaseSeries::Piece::map).
double omega_of(const CaseSeries::Piece& p, double u) {
  switch (p.map) {
    case 1:
      return p.a + (p.b - p.a) * u * u;
    case 2:
      return p.b - (p.b - p.a) * u * u;
    case 3: {
      const double sine = std::sin(u);
      return p.a + (p.b - p.a) * sine * sine;
    }
    default:
      return u;
  }
}

double u_of(const CaseSeries::Piece& p, double omega) {
  switch (p.map) {
    case 1:
      return std::sqrt(std::max(0.0, (omega - p.a) / (p.b - p.a)));
    case 2:
      return std::sqrt(std::max(0.0, (p.b - omega) / (p.b - p.a)));
    case 3:
      return std::asin(std::sqrt(std::clamp((omega - p.a) / (p.b - p.a), 0.0, 1.0)));
    default:
      return omega;
  }
}

// d omega / d u.
double omega_slope(const CaseSeries::Piece& p, double u) {
  switch (p.map) {
    case 1:
      return 2.0 * (p.b - p.a) * u;
    case 2:
      return -2.0 * (p.b - p.a) * u;
    case 3:
      return (p.b - p.a) * std::sin(2.0 * u);
    default:
      return 1.0;
  }
}

Eigen::Matrix<Complex, 4, 1> as_vector(const AeroCoefficients& c) {
  Eigen::Matrix<Complex, 4, 1> v;
  v << c.l_hh, c.l_ha, c.l_ah, c.l_aa;
  return v;
}

// One (strip, phase) case being tabulated.
struct CaseFit {
  const model::AeroMatrixBuilder& aero;
  const model::TheoryChoice& theory;
  AeroCase base;  ///< everything but the reduced frequency
  double semichord_m = 0.0, speed_m_s = 0.0;
  double tolerance = 1e-6;
  CaseSeries& out;

  Eigen::Matrix<Complex, 4, 1> at(double omega) {
    AeroCase c = base;
    // As AeroMatrixBuilder::build computes it, so that equal frequencies
    // share the builder's cache.
    c.reduced_frequency = omega * semichord_m / speed_m_s;
    ++out.evaluations;
    return as_vector(aero.strip_coefficients(theory, c));
  }

  // Values at the n points of the piece (u from u_lo to u_hi), n = 5, 15, 45;
  // the points already known (those of n / 3) are taken from `known`.
  Coefficients4 values(const CaseSeries::Piece& p, int n, const Coefficients4* known) {
    Coefficients4 v(4, n);
    for (int k = 0; k < n; ++k) {
      if (known && k % 3 == 1) {
        v.col(k) = known->col(k / 3);
        continue;
      }
      const double s = chebyshev_point(k, n);
      // s = +1 at u_lo: the points run from the piece's low end upward.
      const double u = p.u_lo + (p.u_hi - p.u_lo) * 0.5 * (1.0 - s);
      v.col(k) = at(omega_of(p, u));
    }
    return v;
  }

  // Largest difference, relative to max(1, max |l|), between the interpolant
  // on the coarse points and the values at the fine points not among them.
  static double check(const Coefficients4& coarse, const Coefficients4& fine) {
    const Coefficients4 c = chebyshev_coefficients(coarse);
    const int n = static_cast<int>(fine.cols());
    double scale = 1.0, difference = 0.0;
    for (int k = 0; k < n; ++k) scale = std::max(scale, fine.col(k).cwiseAbs().maxCoeff());
    for (int k = 0; k < n; ++k) {
      if (k % 3 == 1) continue;
      difference =
          std::max(difference,
                   (chebyshev_sum(c, chebyshev_point(k, n)) - fine.col(k)).cwiseAbs().maxCoeff());
    }
    return difference / scale;
  }

  // Tabulates [lo, hi]; `left` / `right`: the end is (the gap edge of) the
  // resonance at that frequency, else NaN.
  void fit(double lo, double hi, double left, double right) {
    CaseSeries::Piece p;
    p.lo = lo;
    p.hi = hi;
    const bool l = std::isfinite(left), r = std::isfinite(right);
    p.a = l ? left : lo;
    p.b = r ? right : hi;
    p.map = l && r ? 3 : l ? 1 : r ? 2 : 0;
    p.u_lo = u_of(p, lo);
    p.u_hi = u_of(p, hi);
    bool accepted = false;
    try {
      const Coefficients4 v5 = values(p, 5, nullptr);
      const Coefficients4 v15 = values(p, 15, &v5);
      double error = check(v5, v15);
      Coefficients4 accepted_values;
      if (error <= tolerance) {
        accepted_values = v15;
      } else {
        const Coefficients4 v45 = values(p, 45, &v15);
        error = check(v15, v45);
        if (error <= tolerance) accepted_values = v45;
      }
      if (accepted_values.cols() > 0) {
        // The points run from s = +1 (low end) down; chebyshev_coefficients
        // assumes s_k = cos(pi (k + 1/2) / n): the same points.
        p.coefficients = chebyshev_coefficients(accepted_values);
        p.tabulated = true;
        out.error = std::max(out.error, error);
        accepted = true;
      }
    } catch (const DomainError&) {
    } catch (const ConvergenceError&) {
    }
    if (accepted) {
      out.pieces.push_back(std::move(p));
      return;
    }
    const double mid = 0.5 * (lo + hi);
    if (hi - lo < 1e-5 * mid) {
      p.tabulated = false;
      p.coefficients.resize(4, 0);
      out.pieces.push_back(std::move(p));
      return;
    }
    fit(lo, mid, left, std::nan(""));
    fit(mid, hi, std::nan(""), right);
  }
};

}  // namespace

bool CaseSeries::evaluate(double omega, Complex value[4], Complex* slope) const {
  if (pieces.empty()) return false;
  auto it = std::upper_bound(pieces.begin(), pieces.end(), omega,
                             [](double w, const Piece& p) { return w < p.hi; });
  if (it == pieces.end()) it = std::prev(pieces.end());
  const Piece& p = *it;
  if (!p.tabulated) return false;
  const double u = u_of(p, omega);
  const double s = std::clamp(1.0 - 2.0 * (u - p.u_lo) / (p.u_hi - p.u_lo), -1.0, 1.0);
  const auto v = chebyshev_sum(p.coefficients, s);
  for (int q = 0; q < 4; ++q) value[q] = v(q);
  if (slope) {
    // d/d omega = dl/ds ds/du du/d omega, ds/du = -2 / (u_hi - u_lo).
    const double ds_domega = -2.0 / ((p.u_hi - p.u_lo) * omega_slope(p, u));
    const auto d = chebyshev_slope(p.coefficients, s);
    for (int q = 0; q < 4; ++q) slope[q] = d(q) * ds_domega;
  }
  return true;
}

bool CaseSeries::tabulated_between(double a, double b) const {
  for (const Piece& p : pieces)
    if (p.hi >= a && p.lo <= b && !p.tabulated && p.map != -1) return false;
  return true;
}

AeroTable::AeroTable(const model::Study& study, const BladeMatrices& blade,
                     const OperatingPoint& op, int blade_count, double omega_lo_rad_s,
                     double omega_hi_rad_s, double tolerance, int threads, double gap_rad)
    : study_(&study),
      op_(op),
      strips_(blade.strips),
      blade_count_(blade_count),
      dofs_(blade.mass.rows()),
      lo_(std::min(omega_lo_rad_s, omega_hi_rad_s)),
      hi_(std::max(omega_lo_rad_s, omega_hi_rad_s)) {
  if (!study.aero || !(hi_ > lo_)) return;
  const model::AeroMatrixBuilder& aero = *study.aero;
  const std::size_t strips = strips_.size();
  const double pi_rho = kPi * op.air_density_kg_m3;
  for (const StripStation& s : strips_) {
    const model::StripFlow flow = model::strip_flow(s, op);
    if (!(flow.chordwise_velocity_m_s > 0.0))
      throw DomainError("strip at eta = " + std::to_string(s.span_fraction) +
                        " has no chordwise flow (rotor speed and axial Mach both zero?)");
    theories_.push_back(model::choose_theory(flow.chordwise_mach, aero.rule()));
    chordwise_speed_m_s_.push_back(flow.chordwise_velocity_m_s);
    const double b = s.semichord_m, w = pi_rho * s.weight_m;
    const Eigen::VectorXd& h = s.plunge_m;
    const Eigen::VectorXd& a = s.pitch_rad;
    shapes_.push_back({w * b * b * h * h.transpose(), w * b * b * b * h * a.transpose(),
                       w * b * b * b * a * h.transpose(), w * b * b * b * b * a * a.transpose()});
  }

  // Resonances: zeros of each case's resonance margin (in interblade phase,
  // a closed form) in omega. Sampled on a geometric grid of relative step
  // 2e-4 slightly beyond the range, each local minimum refined by golden
  // section; a minimum below 1e-9 rad is a resonance. The gap around it is
  // where the margin is below gap_rad (margin ~ slope |omega - omega_r|).
  series_.assign(strips * static_cast<std::size_t>(blade_count), CaseSeries{});
  struct Gap {
    double centre, half_width;
  };
  std::vector<std::vector<Gap>> gaps(series_.size());
  const double step = 2e-4;
  const double grid_lo = lo_ * (1.0 - 2.0 * step), grid_hi = hi_ * (1.0 + 2.0 * step);
  const int grid = static_cast<int>(std::ceil(std::log(grid_hi / grid_lo) / step)) + 1;
  auto margins = [&](int r, double omega) {
    std::vector<double> by_strip;
    aero.resonance_margin_along(blade, op, blade_count, {r}, omega, omega, &by_strip);
    return by_strip;
  };
  model::parallel_for(static_cast<std::size_t>(blade_count), threads, [&](std::size_t rr) {
    const int r = static_cast<int>(rr);
    std::vector<double> omega(static_cast<std::size_t>(grid));
    std::vector<std::vector<double>> m(static_cast<std::size_t>(grid));
    for (int i = 0; i < grid; ++i) {
      omega[i] = grid_lo * std::exp(step * i);
      m[i] = margins(r, omega[i]);
    }
    for (std::size_t j = 0; j < strips; ++j) {
      auto& found = gaps[j * blade_count + rr];
      for (int i = 1; i + 1 < grid; ++i) {
        if (!(m[i][j] < m[i - 1][j] && m[i][j] <= m[i + 1][j])) continue;
        // Golden section on [omega_{i-1}, omega_{i+1}].
        constexpr double g = 0.6180339887498949;
        double x0 = omega[i - 1], x3 = omega[i + 1];
        double x1 = x3 - g * (x3 - x0), x2 = x0 + g * (x3 - x0);
        double f1 = margins(r, x1)[j], f2 = margins(r, x2)[j];
        for (int it = 0; it < 200 && x3 - x0 > 1e-15 * x3; ++it) {
          if (f1 <= f2) {
            x3 = x2;
            x2 = x1;
            f2 = f1;
            x1 = x3 - g * (x3 - x0);
            f1 = margins(r, x1)[j];
          } else {
            x0 = x1;
            x1 = x2;
            f1 = f2;
            x2 = x0 + g * (x3 - x0);
            f2 = margins(r, x2)[j];
          }
        }
        const double centre = f1 <= f2 ? x1 : x2;
        if (std::min(f1, f2) > 1e-9) continue;
        const double h = 1e-6 * centre;
        const double slope = 0.5 * (margins(r, centre + h)[j] + margins(r, centre - h)[j]) / h;
        if (!(slope > 0.0)) continue;
        found.push_back({centre, gap_rad / slope});
      }
      std::sort(found.begin(), found.end(),
                [](const Gap& x, const Gap& y) { return x.centre < y.centre; });
    }
  });

  // Each case: pieces between the gaps.
  model::parallel_for(series_.size(), threads, [&](std::size_t index) {
    const std::size_t j = index / static_cast<std::size_t>(blade_count);
    const int r = static_cast<int>(index % static_cast<std::size_t>(blade_count));
    CaseSeries& series = series_[index];
    const StripStation& s = strips_[j];
    CaseFit fit{aero,      theories_[j], AeroCase{}, s.semichord_m, chordwise_speed_m_s_[j],
                tolerance, series};
    fit.base.gap_chord = s.gap_chord;
    fit.base.stagger_rad = s.stagger_rad;
    fit.base.ibpa_rad = 2.0 * kPi * r / blade_count;
    fit.base.pivot = s.pivot;
    double from = lo_, left = std::nan("");
    auto gap_piece = [&](double a, double b) {
      CaseSeries::Piece p;
      p.lo = a;
      p.hi = b;
      p.map = -1;  // a resonance gap
      series.pieces.push_back(std::move(p));
    };
    for (const Gap& g : gaps[index]) {
      if (g.centre + g.half_width <= lo_ || g.centre - g.half_width >= hi_) continue;
      series.resonances_rad_s.push_back(g.centre);
      const double gap_lo = std::max(lo_, g.centre - g.half_width);
      const double gap_hi = std::min(hi_, g.centre + g.half_width);
      if (gap_hi <= from) continue;  // inside the gap of the resonance before
      if (gap_lo > from) fit.fit(from, gap_lo, left, g.centre);
      gap_piece(std::max(from, gap_lo), gap_hi);
      from = gap_hi;
      left = g.centre;
    }
    if (hi_ > from) fit.fit(from, hi_, left, std::nan(""));
  });
  for (const CaseSeries& c : series_) {
    evaluations_ += c.evaluations;
    error_ = std::max(error_, c.error);
  }
}

int AeroTable::pieces() const {
  int n = 0;
  for (const CaseSeries& c : series_) n += static_cast<int>(c.pieces.size());
  return n;
}

int AeroTable::resonances() const {
  int n = 0;
  for (const CaseSeries& c : series_) n += static_cast<int>(c.resonances_rad_s.size());
  return n;
}

double AeroTable::rough_fraction() const {
  if (series_.empty() || !(hi_ > lo_)) return 1.0;
  double rough = 0.0;
  for (const CaseSeries& c : series_)
    for (const CaseSeries::Piece& p : c.pieces)
      if (!p.tabulated) rough += p.hi - p.lo;
  return rough / ((hi_ - lo_) * static_cast<double>(series_.size()));
}

bool AeroTable::smooth_between(double a, double b) const {
  if (a > b) std::swap(a, b);
  if (!(a >= lo_ && b <= hi_) || series_.empty()) return false;
  // Resonance gaps are too narrow to matter to a mode's path; unresolved
  // pieces (the tolerance not met at the smallest width) do.
  for (const CaseSeries& c : series_)
    if (!c.tabulated_between(a, b)) return false;
  return true;
}

bool AeroTable::resonance_free(double a, double b) const {
  if (a > b) std::swap(a, b);
  if (!smooth_between(a, b)) return false;
  for (const CaseSeries& c : series_)
    for (double w : c.resonances_rad_s)
      if (w >= a && w <= b) return false;
  return true;
}

void AeroTable::exact_case(int strip, int phase, double omega, Complex value[4]) const {
  const StripStation& s = strips_[static_cast<std::size_t>(strip)];
  AeroCase c;
  c.reduced_frequency =
      omega * s.semichord_m / chordwise_speed_m_s_[static_cast<std::size_t>(strip)];
  c.gap_chord = s.gap_chord;
  c.stagger_rad = s.stagger_rad;
  c.ibpa_rad = 2.0 * kPi * phase / blade_count_;
  c.pivot = s.pivot;
  const auto v =
      as_vector(study_->aero->strip_coefficients(theories_[static_cast<std::size_t>(strip)], c));
  for (int q = 0; q < 4; ++q) value[q] = v(q);
}

void AeroTable::evaluate(double omega, std::vector<Eigen::MatrixXcd>& aero,
                         std::vector<Eigen::MatrixXcd>* derivative, int* exact_cases) const {
  if (!contains(omega)) throw DomainError("internal: aero table evaluated outside its range");
  const int n = blade_count_;
  const std::size_t strips = strips_.size();
  std::vector<Eigen::MatrixXd> re(n, Eigen::MatrixXd::Zero(dofs_, dofs_)), im = re;
  std::vector<Eigen::MatrixXd> dre, dim;
  if (derivative) dre = dim = re;
  for (int r = 0; r < n; ++r) {
    for (std::size_t j = 0; j < strips; ++j) {
      Complex v[4], d[4];
      const CaseSeries& series = series_[j * static_cast<std::size_t>(n) + r];
      if (!series.evaluate(omega, v, derivative ? d : nullptr)) {
        if (exact_cases) ++*exact_cases;
        exact_case(static_cast<int>(j), r, omega, v);
        if (derivative) {
          const double h = 1e-6 * omega;
          Complex up[4], down[4];
          exact_case(static_cast<int>(j), r, omega + h, up);
          exact_case(static_cast<int>(j), r, omega - h, down);
          for (int q = 0; q < 4; ++q) d[q] = (up[q] - down[q]) / (2.0 * h);
        }
      }
      const StripShapes& sh = shapes_[j];
      const Eigen::MatrixXd* shape[4] = {&sh.hh, &sh.ha, &sh.ah, &sh.aa};
      for (int q = 0; q < 4; ++q) {
        re[r] += v[q].real() * *shape[q];
        im[r] += v[q].imag() * *shape[q];
        if (derivative) {
          dre[r] += d[q].real() * *shape[q];
          dim[r] += d[q].imag() * *shape[q];
        }
      }
    }
  }
  aero.resize(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r) {
    aero[r].resize(dofs_, dofs_);
    aero[r].real() = re[r];
    aero[r].imag() = im[r];
  }
  if (derivative) {
    derivative->resize(static_cast<std::size_t>(n));
    for (int r = 0; r < n; ++r) {
      (*derivative)[r].resize(dofs_, dofs_);
      (*derivative)[r].real() = dre[r];
      (*derivative)[r].imag() = dim[r];
    }
  }
}

}  // namespace astromic::analyses::statistics
