#include "beam_galerkin/span_interpolation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace astromic::beam {

namespace {

// P_n(x) by the three-term recurrence and its derivative P_n'(x).
struct LegendreValue {
  double p, dp;
};
LegendreValue legendre(int n, double x) {
  double p0 = 1.0;
  double p1 = x;
  for (int k = 2; k <= n; ++k) {
    const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  return {p1, n * (x * p1 - p0) / (x * x - 1.0)};
}

}  // namespace

QuadratureRule gauss_legendre_unit(int point_count) {
  if (point_count < 1) throw std::invalid_argument("Gauss-Legendre rule needs at least one point");
  const int n = point_count;
  QuadratureRule rule;
  rule.nodes.resize(n);
  rule.weights.resize(n);
  for (int i = 0; i < (n + 1) / 2; ++i) {
    // Tricomi's estimate of the i-th largest root; Newton converges in a few steps.
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    for (int iteration = 0; iteration < 100; ++iteration) {
      const LegendreValue v = legendre(n, x);
      const double step = v.p / v.dp;
      x -= step;
      if (std::abs(step) < 1e-16) break;
    }
    // The derivative at the converged root for the weight.
    const double dp = legendre(n, x).dp;
    const double weight = 2.0 / ((1.0 - x * x) * dp * dp);
    // Root x on [-1, 1] maps to (1 + x) / 2; weights halve.
    rule.nodes[n - 1 - i] = 0.5 * (1.0 + x);
    rule.nodes[i] = 0.5 * (1.0 - x);
    rule.weights[n - 1 - i] = 0.5 * weight;
    rule.weights[i] = 0.5 * weight;
  }
  return rule;
}

bool are_gauss_legendre_nodes(const std::vector<double>& stations, double tolerance) {
  if (stations.empty()) return false;
  const QuadratureRule rule = gauss_legendre_unit(static_cast<int>(stations.size()));
  for (std::size_t i = 0; i < stations.size(); ++i) {
    if (std::abs(stations[i] - rule.nodes[i]) > tolerance) return false;
  }
  return true;
}

SpanInterpolant::SpanInterpolant(std::vector<double> stations, std::vector<double> values,
                                 InterpolationKind kind)
    : stations_(std::move(stations)), values_(std::move(values)), kind_(kind) {
  if (stations_.empty() || stations_.size() != values_.size()) {
    throw std::invalid_argument("interpolant needs one value per station");
  }
  for (std::size_t i = 1; i < stations_.size(); ++i) {
    if (!(stations_[i] > stations_[i - 1])) {
      throw std::invalid_argument("interpolation stations must increase strictly");
    }
  }
  const std::size_t n = stations_.size();
  if (kind_ == InterpolationKind::lagrange) {
    barycentric_weights_.assign(n, 1.0);
    for (std::size_t j = 0; j < n; ++j) {
      for (std::size_t k = 0; k < n; ++k) {
        if (k != j) barycentric_weights_[j] /= (stations_[j] - stations_[k]);
      }
    }
    return;
  }
  // Fritsch-Carlson slopes: harmonic mean of adjacent secants where they
  // agree in sign, zero at extrema, so the interpolant never overshoots.
  slopes_.assign(n, 0.0);
  if (n == 1) return;
  std::vector<double> h(n - 1);
  std::vector<double> secant(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = stations_[i + 1] - stations_[i];
    secant[i] = (values_[i + 1] - values_[i]) / h[i];
  }
  if (n == 2) {
    slopes_[0] = slopes_[1] = secant[0];
    return;
  }
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (secant[i - 1] * secant[i] > 0.0) {
      const double w1 = 2.0 * h[i] + h[i - 1];
      const double w2 = h[i] + 2.0 * h[i - 1];
      slopes_[i] = (w1 + w2) / (w1 / secant[i - 1] + w2 / secant[i]);
    }
  }
  // Non-centred three-point end slopes, limited to keep monotonicity.
  auto end_slope = [](double h0, double h1, double s0, double s1) {
    double d = ((2.0 * h0 + h1) * s0 - h0 * s1) / (h0 + h1);
    if (d * s0 <= 0.0) {
      d = 0.0;
    } else if (s0 * s1 <= 0.0 && std::abs(d) > std::abs(3.0 * s0)) {
      d = 3.0 * s0;
    }
    return d;
  };
  slopes_[0] = end_slope(h[0], h[1], secant[0], secant[1]);
  slopes_[n - 1] = end_slope(h[n - 2], h[n - 3], secant[n - 2], secant[n - 3]);
}

double SpanInterpolant::value(double eta) const {
  return kind_ == InterpolationKind::lagrange ? lagrange_value(eta) : pchip_value(eta);
}

double SpanInterpolant::derivative(double eta) const {
  return kind_ == InterpolationKind::lagrange ? lagrange_derivative(eta) : pchip_derivative(eta);
}

double SpanInterpolant::lagrange_value(double eta) const {
  double numerator = 0.0;
  double denominator = 0.0;
  for (std::size_t j = 0; j < stations_.size(); ++j) {
    const double dx = eta - stations_[j];
    if (dx == 0.0) return values_[j];
    const double a = barycentric_weights_[j] / dx;
    numerator += a * values_[j];
    denominator += a;
  }
  return numerator / denominator;
}

double SpanInterpolant::lagrange_derivative(double eta) const {
  const std::size_t n = stations_.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (eta == stations_[k]) {
      // Row k of the barycentric differentiation matrix.
      double result = 0.0;
      for (std::size_t j = 0; j < n; ++j) {
        if (j == k) continue;
        const double d_kj =
            (barycentric_weights_[j] / barycentric_weights_[k]) / (stations_[k] - stations_[j]);
        result += d_kj * (values_[j] - values_[k]);
      }
      return result;
    }
  }
  const double p = lagrange_value(eta);
  double numerator = 0.0;
  double denominator = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double dx = eta - stations_[j];
    const double a = barycentric_weights_[j] / dx;
    numerator += a * (p - values_[j]) / dx;
    denominator += a;
  }
  return numerator / denominator;
}

int SpanInterpolant::pchip_interval(double eta) const {
  const auto upper = std::upper_bound(stations_.begin(), stations_.end(), eta);
  int i = static_cast<int>(upper - stations_.begin()) - 1;
  return std::clamp(i, 0, static_cast<int>(stations_.size()) - 2);
}

double SpanInterpolant::pchip_value(double eta) const {
  if (stations_.size() == 1 || eta <= stations_.front()) return values_.front();
  if (eta >= stations_.back()) return values_.back();
  const int i = pchip_interval(eta);
  const double h = stations_[i + 1] - stations_[i];
  const double t = (eta - stations_[i]) / h;
  const double h00 = (1.0 + 2.0 * t) * (1.0 - t) * (1.0 - t);
  const double h10 = t * (1.0 - t) * (1.0 - t);
  const double h01 = t * t * (3.0 - 2.0 * t);
  const double h11 = t * t * (t - 1.0);
  return h00 * values_[i] + h10 * h * slopes_[i] + h01 * values_[i + 1] + h11 * h * slopes_[i + 1];
}

double SpanInterpolant::pchip_derivative(double eta) const {
  if (stations_.size() == 1 || eta < stations_.front() || eta > stations_.back()) return 0.0;
  const int i = pchip_interval(eta);
  const double h = stations_[i + 1] - stations_[i];
  const double t = (eta - stations_[i]) / h;
  const double d00 = 6.0 * t * (t - 1.0);
  const double d10 = (1.0 - t) * (1.0 - 3.0 * t);
  const double d01 = -d00;
  const double d11 = t * (3.0 * t - 2.0);
  return (d00 * values_[i] + d01 * values_[i + 1]) / h + d10 * slopes_[i] + d11 * slopes_[i + 1];
}

double SpanInterpolant::integral_times_linear(double lower, double upper, double c0,
                                              double c1) const {
  if (upper <= lower) return lower == upper ? 0.0 : -integral_times_linear(upper, lower, c0, c1);
  auto integrate_piece = [&](double a, double b, int points) {
    const QuadratureRule rule = gauss_legendre_unit(points);
    double sum = 0.0;
    for (std::size_t k = 0; k < rule.nodes.size(); ++k) {
      const double s = a + (b - a) * rule.nodes[k];
      sum += rule.weights[k] * value(s) * (c0 + c1 * s);
    }
    return sum * (b - a);
  };
  if (kind_ == InterpolationKind::lagrange) {
    // Degree (n - 1) + 1 = n: exact with ceil((n + 1) / 2) points.
    const int points = static_cast<int>(stations_.size()) / 2 + 1;
    return integrate_piece(lower, upper, points);
  }
  // Break points: the stations; every piece is a cubic (or a constant beyond
  // the ends) times a linear factor, exact with 3 points.
  std::vector<double> breaks{lower};
  for (double s : stations_) {
    if (s > lower && s < upper) breaks.push_back(s);
  }
  breaks.push_back(upper);
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i)
    sum += integrate_piece(breaks[i], breaks[i + 1], 3);
  return sum;
}

}  // namespace astromic::beam
