// The far upstream images of the supersonic cascade as one contour
// integral (docs/theory/adamczyk-goldstein.md, section 2, "Far images"):
// cascade poles, the contour's shape and Gauss panels, the pole corrections
// that let every phase of a strip share one contour, the phase weights and
// the exponential tables of the far kernel's samples.
#include <algorithm>
#include <limits>

#include "cascade_internal.hpp"

namespace astromic::supersonic::detail {

// ---------------------------------------------------------------------------
// Far upstream images by a contour integral (docs/theory/adamczyk-goldstein.md,
// section 2, "Far images"). Sheet -q's downwash on blade 0 is the inverse
// Laplace transform of abar(s) e^{-beta q d S(s)} e^{s q e}, with the sheet's
// whole downwash (blade and wake) abar = beta S pbar / (s + i k) in terms of
// its blade pressure p. Summed over q > Q0 the images form the geometric
// series z^{Q0+1} / (1 - z), z = e^{-i sigma + s e - beta d S}. Outside the
// band |Im s + nu| < omega* the Bromwich line can be moved to Re s -> -inf
// (no singularities there; the integrand decays like
// e^{Re s ((Q0+1) delta_minus + x - xi)}), so the contour is a short vertical
// segment right of the band's singularities plus two horizontal rays.
// S(s) = sqrt((s + i nu)^2 + lambda^2), the branch ~ s + i nu for Re s -> +inf,
// cuts running left from s = i(-nu +- lambda) (clear of the contour).
Complex root_s(const CascadeGeometry& g, Complex s) {
  const Complex a = s + Complex(0.0, g.nu);
  return principal_sqrt(a + Complex(0.0, g.lambda)) * principal_sqrt(a - Complex(0.0, g.lambda));
}

// z^n, n >= 1, by binary powering.
inline Complex integer_power(Complex z, int n) {
  Complex result(1.0, 0.0);
  for (; n > 0; n >>= 1, z *= z)
    if (n & 1) result *= z;
  return result;
}

// Geometric grading toward both ends of [a, b] (near-singular corners).
void graded_panels(double a, double b, int levels, bool grade_a, bool grade_b,
                   std::vector<std::pair<double, double>>& out) {
  std::vector<double> cuts = {0.0, 1.0};
  double f = 0.5;
  for (int l = 0; l < levels; ++l, f *= 0.5) {
    if (grade_a) cuts.push_back(f * (grade_b ? 0.5 : 1.0));
    if (grade_b) cuts.push_back(1.0 - f * (grade_a ? 0.5 : 1.0));
  }
  if (grade_a && grade_b) cuts.push_back(0.5);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
    out.push_back({a + (b - a) * cuts[i], a + (b - a) * cuts[i + 1]});
}

// Q0 + 1: the first upstream image left to the contour, the smallest with
// (Q0 + 1)(e - beta d) >= 2 + far_decay (its Mach lines strike upstream of the LE).
int first_far_image(const CascadeGeometry& g, const Resolution& res) {
  return std::max(1, static_cast<int>(std::ceil((2.0 + res.far_decay) / g.delta_minus - 1e-12)));
}

// Samples of the far kernel on r in [-2, 2]: enough for its oscillation
// (wavenumbers up to nu + omega*) over the length 4 and for its nearest
// singularity, at distance `rate` beyond r = -2 (Bernstein ellipse).
int far_kernel_points(const CascadeGeometry& g, const Resolution& res) {
  const double rate = first_far_image(g, res) * g.delta_minus - 2.0;
  const double root = std::sqrt(g.e * g.e - g.beta * g.beta * g.d * g.d);
  const double w_max = g.nu + g.lambda * g.e / root;
  const double bernstein = 1.0 + 0.5 * rate + std::sqrt(rate + 0.25 * rate * rate);
  return std::clamp(static_cast<int>(std::ceil(2.0 * w_max + 36.0 / std::log(bernstein))), 12, 96);
}

// Cascade poles z = 1 near the band, for the phase g.sigma: they solve
// beta d S = s e - i sigma_m, sigma_m = sigma + 2 pi m; squared,
// A s^2 + B s + C = 0. Those inside the band either sit on the axis (cut-on;
// the radiation condition puts them left of the contour) or at Re s > 0
// (cut-off; right of it).
std::vector<Complex> cascade_poles(const CascadeGeometry& g) {
  const double root = std::sqrt(g.e * g.e - g.beta * g.beta * g.d * g.d);
  const double omega_star = g.lambda * g.e / root;
  const double eps_max = g.lambda * g.beta * g.d / root;
  const double lo_band = -g.nu - omega_star, hi_band = -g.nu + omega_star;
  const Complex minus_i_sigma(0.0, -g.sigma);
  std::vector<Complex> poles;
  const double bd2 = g.beta * g.beta * g.d * g.d;
  const double a = bd2 - g.e * g.e;
  const double lo_w = lo_band - 2.0 * eps_max, hi_w = hi_band + 2.0 * eps_max;
  // Im s of a root lies between 0 and 2 (nu bd2 + e sigma_m) / |a|, so only
  // sigma_m up to about |a| (|lo_w| + |hi_w|) / e matter.
  const double span = (std::abs(a) * (std::abs(lo_w) + std::abs(hi_w)) + g.nu * bd2) / g.e;
  const int m_hi = static_cast<int>(std::ceil((span + std::abs(g.sigma)) / (2.0 * kPi))) + 3;
  for (int m = -m_hi; m <= m_hi; ++m) {
    const double sm = g.sigma + 2.0 * kPi * m;
    const Complex b(0.0, 2.0 * (g.nu * bd2 + g.e * sm));
    const double c = sm * sm - g.d * g.d * g.k * g.k * g.mach * g.mach;
    const Complex disc = std::sqrt(b * b - 4.0 * a * c);
    for (double sign : {-1.0, 1.0}) {
      const Complex root_m = (-b + sign * disc) / (2.0 * a);
      if (root_m.imag() < lo_w || root_m.imag() > hi_w) continue;
      const Complex log_z = minus_i_sigma + root_m * g.e - g.beta * g.d * root_s(g, root_m);
      if (std::abs(std::exp(log_z) - 1.0) > 1e-6) continue;  // root of the other branch
      poles.push_back(root_m);
    }
  }
  return poles;
}

ContourShape contour_shape(const CascadeGeometry& g, const std::vector<Complex>& poles,
                           double eps_fraction) {
  const double root = std::sqrt(g.e * g.e - g.beta * g.beta * g.d * g.d);
  const double omega_star = g.lambda * g.e / root;
  const double eps_max = g.lambda * g.beta * g.d / root;
  const double lo_band = -g.nu - omega_star, hi_band = -g.nu + omega_star;
  ContourShape shape;
  // Right-type poles (Re s > 0) inside the central region must stay right of
  // the vertical segment: it runs halfway between them and the axis (at most
  // eps_max / 2, where |z| = 1 at the band's centre).
  double eps = eps_fraction * eps_max;
  for (int pass = 0; pass < 4; ++pass)
    for (Complex pl : poles) {
      const double x = pl.real(), y = pl.imag();
      if (x > 1e-9 && x < y - lo_band + 1e-12 && x < hi_band - y + 1e-12)
        eps = std::min(eps, 0.5 * x);
    }
  shape.eps = eps;
  // Corner crossings. Near a resonance two poles approach each corner
  // s* = i omega_+-; the contour must pass between them, the right-type one
  // (Re s > 0, or on the axis outside the band) to its right. It crosses at
  // their midpoint, perpendicular to the line joining them; with no such
  // pair close by, at s* at 45 degrees.
  auto crossing = [&](double w0, bool upper, Complex& centre, Complex& dir) {
    centre = Complex(0.0, w0);
    dir = upper ? Complex(-1.0, 1.0) / std::sqrt(2.0) : Complex(1.0, 1.0) / std::sqrt(2.0);
    const Complex* right = nullptr;
    const Complex* left = nullptr;
    double dr = 1e300, dl = 1e300;
    for (const Complex& pl : poles) {
      const double dist = std::abs(pl - centre);
      if (dist > 2.0 * eps) continue;
      const bool outside = upper ? pl.imag() > w0 : pl.imag() < w0;
      const bool right_type = pl.real() > 1e-9 || (std::abs(pl.real()) <= 1e-9 && outside);
      if (right_type && dist < dr) dr = dist, right = &pl;
      if (!right_type && dist < dl) dl = dist, left = &pl;
    }
    if (right == nullptr || left == nullptr) return;
    // Travel direction with `right` on the right: sep rotated by +90 degrees.
    // It must still head away from the band (left at the upper corner, right
    // at the lower); otherwise keep the 45-degree crossing through s*.
    const Complex sep = *right - *left;
    const Complex through = Complex(0.0, 1.0) * sep / std::abs(sep);
    if (upper ? through.real() >= 0.0 : through.real() <= 0.0) return;
    centre = 0.5 * (*right + *left);
    dir = through;
  };
  crossing(lo_band, false, shape.c_lo, shape.d_lo);
  crossing(hi_band, true, shape.c_hi, shape.d_hi);
  return shape;
}

FarContour far_contour(const CascadeGeometry& g, const Resolution& res,
                       const std::vector<Complex>& poles, double eps_fraction) {
  FarContour out;
  const double dm = g.delta_minus;
  out.first_far = first_far_image(g, res);
  const double rate = out.first_far * dm - 2.0;  // slowest decay along the rays
  const double root = std::sqrt(g.e * g.e - g.beta * g.beta * g.d * g.d);
  const double omega_star = g.lambda * g.e / root;
  const double lo_band = -g.nu - omega_star, hi_band = -g.nu + omega_star;
  out.shape = contour_shape(g, poles, eps_fraction);
  const double eps = out.shape.eps;

  // Points near which the integrand is nearly singular: branch points,
  // vortical pole, cascade poles.
  std::vector<Complex> singular = {Complex(0.0, -g.nu - g.lambda), Complex(0.0, -g.k),
                                   Complex(0.0, -g.nu + g.lambda)};
  singular.insert(singular.end(), poles.begin(), poles.end());

  const GaussRule& rule = gauss(res.contour_nodes);
  const int n = res.contour_nodes;
  const Complex inv_2pi_i = 1.0 / Complex(0.0, 2.0 * kPi);
  auto add_panel = [&](Complex a, Complex b, int kind) {
    const Complex half = 0.5 * (b - a), mid = 0.5 * (a + b);
    out.panel_mid.push_back(mid);
    out.panel_half.push_back(half);
    out.panel_reach.push_back(kRho * std::abs(half));
    for (int m = 0; m < n; ++m) {
      const Complex s = mid + half * rule.t[m];
      const Complex big_s = root_s(g, s);
      const Complex log_zeta = s * g.e - g.beta * g.d * big_s;
      out.s.push_back(s);
      out.ds.push_back(half * rule.w[m]);
      const Complex zeta = exp_finite(log_zeta);
      out.zeta.push_back(zeta);
      out.weight.push_back(inv_2pi_i * half * rule.w[m] * g.beta * big_s / (s + Complex(0.0, g.k)) *
                           integer_power(zeta, out.first_far));
      out.kind.push_back(kind);
    }
  };
  // A straight piece a -> b, split where singular points project onto it and
  // graded geometrically toward each split down to the point's distance.
  auto add_segment = [&](Complex a, Complex b, int kind) {
    const double len = std::abs(b - a);
    if (len <= 1e-14) return;
    const Complex dir = (b - a) / len;
    std::vector<std::pair<double, double>> cuts = {{0.0, 1e300}, {len, 1e300}};
    for (Complex p : singular) {
      const Complex rel = (p - a) * std::conj(dir);
      double u = rel.real(), dist = std::abs(rel.imag());
      if (u < 0.0) {
        dist = std::abs(p - a);
        u = 0.0;
      } else if (u > len) {
        dist = std::abs(p - b);
        u = len;
      }
      if (dist < len) cuts.push_back({u, std::max(dist, 1e-6 * len)});
    }
    std::sort(cuts.begin(), cuts.end());
    // Merge coincident cuts, keeping the smaller scale.
    std::vector<std::pair<double, double>> merged;
    for (auto c : cuts) {
      if (!merged.empty() && c.first - merged.back().first < 1e-12 * len)
        merged.back().second = std::min(merged.back().second, c.second);
      else
        merged.push_back(c);
    }
    for (std::size_t i = 0; i + 1 < merged.size(); ++i) {
      const double ua = merged[i].first, ub = merged[i + 1].first, mid = 0.5 * (ua + ub);
      const double hl = 0.5 * (ub - ua);
      auto depth = [&](double scale) {
        return scale >= 1e299
                   ? 0
                   : std::clamp(static_cast<int>(std::ceil(std::log2(hl / scale))), 0, 40);
      };
      std::vector<std::pair<double, double>> sub;
      const int la = depth(merged[i].second), lb = depth(merged[i + 1].second);
      graded_panels(ua, mid, la, la > 0, false, sub);
      graded_panels(mid, ub, lb, false, lb > 0, sub);
      // e^{s r}, |r| <= 2, turns by 2 |ds| along a panel: long panels are
      // split so that it turns by at most kMaxContourTurn (a contour with few
      // singular points to split it, like the shared one of a near-sonic
      // strip at high k, has segments tens of units long).
      for (auto [x0, x1] : sub) {
        const int pieces =
            std::max(1, static_cast<int>(std::ceil(2.0 * (x1 - x0) / kMaxContourTurn)));
        for (int q = 0; q < pieces; ++q)
          add_panel(a + (x0 + (x1 - x0) * q / pieces) * dir,
                    a + (x0 + (x1 - x0) * (q + 1) / pieces) * dir, kind);
      }
    }
  };
  const ContourShape& sh = out.shape;
  const Complex v0(eps, lo_band + eps), v1(eps, hi_band - eps);
  const Complex l0(-eps, lo_band - eps), u0(-eps, hi_band + eps);
  // Lower ray (-inf -> l0), lower crossing, vertical, upper crossing, upper ray (u0 -> -inf).
  const double big_t = 1.0 / rate;
  auto add_ray = [&](Complex start, bool leftward) {
    // Geometric panels from t = big_t until e^{-rate t} is negligible.
    if (leftward) {
      add_segment(start, start - big_t, 1);
      for (double a = big_t; a * rate < 38.0; a *= 2.0) add_panel(start - a, start - 2.0 * a, 1);
    } else {
      for (double a = big_t; a * rate < 38.0; a *= 2.0) add_panel(start - 2.0 * a, start - a, 2);
      add_segment(start - big_t, start, 2);
    }
  };
  add_ray(l0, false);
  add_segment(l0, sh.c_lo - eps * sh.d_lo, 3);
  add_segment(sh.c_lo - eps * sh.d_lo, sh.c_lo + eps * sh.d_lo, 3);
  add_segment(sh.c_lo + eps * sh.d_lo, v0, 3);
  add_segment(v0, v1, 0);
  add_segment(v1, sh.c_hi - eps * sh.d_hi, 3);
  add_segment(sh.c_hi - eps * sh.d_hi, sh.c_hi + eps * sh.d_hi, 3);
  add_segment(sh.c_hi + eps * sh.d_hi, u0, 3);
  add_ray(u0, true);
  return out;
}

// Corners of the contour of `shape`, the rays cut off at Re s = -far.
std::vector<Complex> contour_corners(const CascadeGeometry& g, const ContourShape& shape,
                                     double far) {
  const double root = std::sqrt(g.e * g.e - g.beta * g.beta * g.d * g.d);
  const double omega_star = g.lambda * g.e / root;
  const double lo_band = -g.nu - omega_star, hi_band = -g.nu + omega_star;
  const double eps = shape.eps;
  return {Complex(-far, lo_band - eps),  Complex(-eps, lo_band - eps),
          shape.c_lo - eps * shape.d_lo, shape.c_lo + eps * shape.d_lo,
          Complex(eps, lo_band + eps),   Complex(eps, hi_band - eps),
          shape.c_hi - eps * shape.d_hi, shape.c_hi + eps * shape.d_hi,
          Complex(-eps, hi_band + eps),  Complex(-far, hi_band + eps)};
}

// Winding number of the closed polygon `loop` about p.
int winding_number(const std::vector<Complex>& loop, Complex p) {
  double turn = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i)
    turn += std::arg((loop[(i + 1) % loop.size()] - p) / (loop[i] - p));
  return static_cast<int>(std::lround(turn / (2.0 * kPi)));
}

// Whether a pole lies between the contours of shapes `a` and `b`: the
// winding number about it of the closed polygon a, then b reversed.
bool pole_between(const CascadeGeometry& g, const ContourShape& a, const ContourShape& b,
                  const std::vector<Complex>& poles) {
  if (a == b) return false;
  double far = 1.0;
  for (const Complex& p : poles) far = std::max(far, 2.0 * std::abs(p));
  std::vector<Complex> loop = contour_corners(g, a, far);
  const std::vector<Complex> back = contour_corners(g, b, far);
  loop.insert(loop.end(), back.rbegin(), back.rend());
  for (const Complex& p : poles)
    if (winding_number(loop, p) != 0) return true;
  return false;
}

// Whether the phase-free contour (built without any cascade pole) serves a
// phase whose poles are `poles`: no pole lies between it and the contour
// built for that phase (the integrals are then equal, by Cauchy), and every
// pole is outside each Gauss panel's Bernstein ellipse of parameter 4. (With
// 3, the first rungs of the ladder differed from the phase's own graded
// contour by up to 1.2e-6 on a grid of 4000 cases; with 4, by 5e-9.)
bool generic_contour_serves(const CascadeGeometry& g, const FarContour& generic,
                            const std::vector<Complex>& poles) {
  if (poles.empty()) return true;
  const ContourShape own = contour_shape(g, poles);
  if (pole_between(g, generic.shape, own, poles)) return false;
  for (std::size_t i = 0; i < generic.panel_mid.size(); ++i) {
    const Complex mid = generic.panel_mid[i], half = generic.panel_half[i];
    const double reach = generic.panel_reach[i];
    for (const Complex& p : poles) {
      const Complex d = p - mid;
      if (std::abs(d.real()) >= reach || std::abs(d.imag()) >= reach) continue;
      const Complex t = d / half;
      const Complex r = std::sqrt(t - 1.0) * std::sqrt(t + 1.0);
      if (std::abs(t + r) < kRho && std::abs(t - r) < kRho) return false;
    }
  }
  return true;
}

// A phase whose cascade poles keep the pole-free contour from serving it
// (generic_contour_serves) can still use it and its exponentials, with one
// correction term per pole p: K_own(r) = K_generic(r) + sum_p D_p e^{p r}.
// Near p the integrand is A_p e^{s r} / (s - p), with
//   A_p = (1 / 2 pi i) beta S / (s + i k) / (-(e - beta d S'(p))),  S' = (s + i nu) / S
// (at the pole e^{-i sigma} zeta = 1, so the phase factors are 1). Subtracting
// A_p e^{p r} / (s - p) leaves an integrand the Gauss panels integrate as
// well as if p were far away; the subtracted part is integrated exactly,
// panel by panel (log((b - p)/(a - p))), minus what the panels' Gauss rule
// makes of it. False (build the phase's own contour) when a pole lies
// between the two contours (its residue can dwarf the integral), on a panel,
// or close to another pole (near resonance, where they meet in a branch
// point), or when the shared segment runs right of the phase's own.

bool pole_corrections(const CascadeGeometry& g, const FarContour& generic,
                      const std::vector<Complex>& poles, std::vector<Complex>& coefficient) {
  coefficient.assign(poles.size(), Complex(0.0, 0.0));
  const ContourShape own = contour_shape(g, poles);
  // The integrand grows like e^{Re s (Q0 e + r)} to the right: a shared
  // segment right of the phase's own would lose the digits the phase's
  // poles made it keep (near-sonic strips at high k: K_far wrong by 1e6).
  if (generic.shape.eps > own.eps) return false;
  // A pole between the two contours would need its residue, which can be
  // far larger than the integral (e^{2 Re p} with Re p = 13 on a near-sonic
  // strip): the phase's own contour is used instead.
  if (pole_between(g, generic.shape, own, poles)) return false;
  const Complex two_pi_i(0.0, 2.0 * kPi);
  const std::size_t per_panel = generic.s.size() / generic.panel_mid.size();
  for (std::size_t q = 0; q < poles.size(); ++q) {
    const Complex p = poles[q];
    Complex bracket(0.0, 0.0);
    bool near = false;
    for (std::size_t i = 0; i < generic.panel_mid.size(); ++i) {
      const Complex mid = generic.panel_mid[i], half = generic.panel_half[i];
      const Complex t = (p - mid) / half;  // the pole in the panel's [-1, 1] coordinate
      // Outside the Bernstein ellipse of parameter 8 the Gauss rule's error
      // is below 1e-14: no correction (which would be rounding noise times
      // e^{p r}).
      if (std::abs(t.real()) > 8.0 || std::abs(t.imag()) > 8.0) continue;
      const Complex r = std::sqrt(t - 1.0) * std::sqrt(t + 1.0);
      if (std::abs(t + r) >= 8.0 && std::abs(t - r) >= 8.0) continue;
      if (std::abs(t.imag()) < 1e-9 && std::abs(t.real()) <= 1.0) return false;
      Complex quadrature(0.0, 0.0);
      for (std::size_t n = i * per_panel; n < (i + 1) * per_panel; ++n)
        quadrature += generic.ds[n] / (generic.s[n] - p);
      bracket += std::log((t - 1.0) / (t + 1.0)) - quadrature;
      near = true;
    }
    if (!near) continue;
    for (std::size_t o = 0; o < q; ++o)
      if (std::abs(poles[o] - p) < 1e-3 * std::max(1.0, std::abs(p))) return false;
    // The term is A_p e^{p r}; a pole near a panel lies within a few panel
    // lengths of the contour, where e^{s r} is of the integrand's size.
    const Complex big_s = root_s(g, p);
    const Complex slope = g.e - g.beta * g.d * (p + Complex(0.0, g.nu)) / big_s;
    const Complex a_p = g.beta * big_s / (p + Complex(0.0, g.k)) / (-slope) / two_pi_i;
    coefficient[q] = a_p * bracket;
  }
  return true;
}

// Kernel weights of the contour nodes at phase sigma.
void phase_weights(const FarContour& contour, double sigma, std::vector<Complex>& out) {
  const Complex turn = unit_phase(-sigma);
  const Complex lead = unit_phase(-static_cast<double>(contour.first_far) * sigma);
  out.resize(contour.s.size());
  for (std::size_t i = 0; i < contour.s.size(); ++i)
    out[i] = lead * contour.weight[i] / (1.0 - turn * contour.zeta[i]);
}

// e^{s_n r_c} for every node n and sample point r_c (rows c). The sample
// points come in pairs r, -r (c and nc - 1 - c): e^{-s r} is the reciprocal.
// Node m of a panel is s = mid + half t_m with Gauss nodes t_{n-1-m} = -t_m,
// so e^{s r} = e^{mid r} e^{+-half t_m r}: per panel and sample pair one
// exponential of mid and one of each half t_m (m < n/2) give all 4n entries
// by a multiplication each (and the reciprocals). On the vertical segment
// Re s is the same for all nodes and half is imaginary (the factors are
// phases), on a ray Im s is the same and half is real (the factors are real
// exponentials). Each entry carries the rounding of two factors and one
// product, a few ulp.
Eigen::MatrixXcd exponential_table(const FarContour& contour, const std::vector<double>& rc) {
  const int nc = static_cast<int>(rc.size());
  const int half_nc = (nc + 1) / 2;
  const Eigen::Index nodes = static_cast<Eigen::Index>(contour.s.size());
  const int panels = static_cast<int>(contour.panel_mid.size());
  const int per_panel = static_cast<int>(nodes) / panels;
  const GaussRule& rule = gauss(per_panel);
  const int pairs = per_panel / 2;  // node m < pairs pairs with node per_panel - 1 - m
  Eigen::MatrixXcd table(nc, nodes);
  // Per sample c < half_nc (split real and imaginary parts, so that the
  // loops over samples are vector loops): e^{eps r} and its reciprocal;
  // e^{+-mid r}; the local factor e^{half t_m r} (its reciprocal is its
  // conjugate on the vertical segment, 1 / it on a ray).
  const std::size_t lanes = static_cast<std::size_t>(half_nc);
  std::vector<double> vertical_grow(lanes), vertical_shrink(lanes), ray_re(lanes), ray_im(lanes);
  std::vector<double> centre_re(lanes), centre_im(lanes), inv_re(lanes), inv_im(lanes);
  std::vector<double> local_re(lanes), local_im(lanes), local_inv_re(lanes), local_inv_im(lanes);
  std::vector<double> grow(lanes);
  for (int c = 0; c < half_nc; ++c) {
    vertical_grow[c] = std::exp(contour.shape.eps * rc[c]);
    vertical_shrink[c] = 1.0 / vertical_grow[c];
  }
  double ray_at = std::numeric_limits<double>::quiet_NaN();
  const double* r = rc.data();
  // Column n, rows c (ascending) and nc - 1 - c (descending), of
  // (a_re + i a_im)(b_re + i b_im) and (inv_re + i inv_im)(binv_re + i binv_im).
  auto write_pair = [&](Eigen::Index n, const double* b_re, const double* b_im,
                        const double* binv_re, const double* binv_im) {
    Complex* column = table.data() + n * nc;
    for (int c = 0; c < half_nc; ++c)
      column[c] = Complex(centre_re[c] * b_re[c] - centre_im[c] * b_im[c],
                          centre_re[c] * b_im[c] + centre_im[c] * b_re[c]);
    // Second, so that the middle sample of an odd nc (r = 0 to rounding)
    // holds e^{-s r}, as the mirror of every other.
    for (int c = 0; c < half_nc; ++c)
      column[nc - 1 - c] = Complex(inv_re[c] * binv_re[c] - inv_im[c] * binv_im[c],
                                   inv_re[c] * binv_im[c] + inv_im[c] * binv_re[c]);
  };
  for (int p = 0; p < panels; ++p) {
    const Complex mid = contour.panel_mid[p], half = contour.panel_half[p];
    const int first = p * per_panel;
    const int kind = contour.kind[first];
    if (kind == 0) {
      for (int c = 0; c < half_nc; ++c) {
        double tr, ti;
        unit_phase_parts(mid.imag() * r[c], tr, ti);
        centre_re[c] = vertical_grow[c] * tr;
        centre_im[c] = vertical_grow[c] * ti;
        inv_re[c] = vertical_shrink[c] * tr;
        inv_im[c] = -(vertical_shrink[c] * ti);
      }
    } else {
      if (kind != 3 && mid.imag() != ray_at) {
        ray_at = mid.imag();
        for (int c = 0; c < half_nc; ++c) unit_phase_parts(ray_at * r[c], ray_re[c], ray_im[c]);
      }
      // The library exponentials first, the rest in vector loops.
      for (int c = 0; c < half_nc; ++c) grow[c] = std::exp(mid.real() * r[c]);
      for (int c = 0; c < half_nc; ++c) {
        const double shrink = 1.0 / grow[c];
        double tr, ti;
        if (kind == 3) {
          unit_phase_parts(mid.imag() * r[c], tr, ti);
        } else {
          tr = ray_re[c];
          ti = ray_im[c];
        }
        centre_re[c] = grow[c] * tr;
        centre_im[c] = grow[c] * ti;
        inv_re[c] = shrink * tr;
        inv_im[c] = -(shrink * ti);
      }
    }
    for (int m = 0; m < pairs; ++m) {
      const Eigen::Index lo = first + m, hi = first + per_panel - 1 - m;
      if (kind == 0) {
        const double a = half.imag() * rule.t[m];
        for (int c = 0; c < half_nc; ++c) {
          unit_phase_parts(a * r[c], local_re[c], local_im[c]);
          local_inv_im[c] = -local_im[c];
        }
        write_pair(lo, local_re.data(), local_im.data(), local_re.data(), local_inv_im.data());
        write_pair(hi, local_re.data(), local_inv_im.data(), local_re.data(), local_im.data());
      } else {
        const Complex a = half * rule.t[m];
        for (int c = 0; c < half_nc; ++c) grow[c] = std::exp(a.real() * r[c]);
        for (int c = 0; c < half_nc; ++c) {
          const double shrink = 1.0 / grow[c];
          double tr = 1.0, ti = 0.0;
          if (kind == 3) unit_phase_parts(a.imag() * r[c], tr, ti);
          local_re[c] = grow[c] * tr;
          local_im[c] = grow[c] * ti;
          local_inv_re[c] = shrink * tr;
          local_inv_im[c] = -(shrink * ti);
        }
        write_pair(lo, local_re.data(), local_im.data(), local_inv_re.data(), local_inv_im.data());
        write_pair(hi, local_inv_re.data(), local_inv_im.data(), local_re.data(), local_im.data());
      }
    }
    if (per_panel % 2 == 1) {
      // The middle node, t = 0 (Newton's root of the odd P_n, |t| < 1e-16).
      std::fill(local_re.begin(), local_re.end(), 1.0);
      std::fill(local_im.begin(), local_im.end(), 0.0);
      write_pair(first + pairs, local_re.data(), local_im.data(), local_re.data(), local_im.data());
    }
  }
  return table;
}

// K_far(r_c) = sum_n weight_n e^{s_n r_c} for a contour used once, by the
// same factors as exponential_table: per panel and sample pair
// e^{+-mid r} (sum_m weight_m e^{+-half t_m r}).
Eigen::VectorXcd exponential_sums(const FarContour& contour, const std::vector<Complex>& weight,
                                  const std::vector<double>& rc) {
  const int nc = static_cast<int>(rc.size());
  const int panels = static_cast<int>(contour.panel_mid.size());
  const int per_panel = static_cast<int>(contour.s.size()) / panels;
  const GaussRule& rule = gauss(per_panel);
  const int pairs = per_panel / 2;
  Eigen::VectorXcd kc = Eigen::VectorXcd::Zero(nc);
  for (int c = 0; c < (nc + 1) / 2; ++c) {
    const int mirror = nc - 1 - c;
    const double r = rc[c];
    const double vertical_grow = std::exp(contour.shape.eps * r);
    const double vertical_shrink = 1.0 / vertical_grow;
    Complex plus(0.0, 0.0), minus(0.0, 0.0);
    for (int p = 0; p < panels; ++p) {
      const Complex mid = contour.panel_mid[p], half = contour.panel_half[p];
      const int first = p * per_panel;
      const int kind = contour.kind[first];
      const Complex turn = unit_phase(mid.imag() * r);
      Complex centre, centre_inv;
      if (kind == 0) {
        centre = vertical_grow * turn;
        centre_inv = vertical_shrink * std::conj(turn);
      } else {
        const double grow = std::exp(mid.real() * r);
        centre = grow * turn;
        centre_inv = std::conj(turn) * (1.0 / grow);
      }
      Complex sum_plus(0.0, 0.0), sum_minus(0.0, 0.0);
      for (int m = 0; m < pairs; ++m) {
        const double tr = rule.t[m] * r;
        Complex forward, backward;
        if (kind == 0) {
          forward = unit_phase(half.imag() * tr);
          backward = std::conj(forward);
        } else if (kind == 3) {
          const double grow = std::exp(half.real() * tr);
          const Complex local = unit_phase(half.imag() * tr);
          forward = grow * local;
          backward = std::conj(local) * (1.0 / grow);
        } else {
          const double grow = std::exp(half.real() * tr);
          forward = grow;
          backward = 1.0 / grow;
        }
        const Complex w_lo = weight[first + m], w_hi = weight[first + per_panel - 1 - m];
        sum_plus += w_lo * forward + w_hi * backward;
        sum_minus += w_lo * backward + w_hi * forward;
      }
      if (per_panel % 2 == 1) {
        sum_plus += weight[first + pairs];
        sum_minus += weight[first + pairs];
      }
      plus += centre * sum_plus;
      minus += centre_inv * sum_minus;
    }
    kc[c] = plus;
    if (mirror != c) kc[mirror] = minus;
  }
  return kc;
}
}  // namespace astromic::supersonic::detail
