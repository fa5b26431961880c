// The first-crossing search ([flutter_boundary] method = "first_crossing"):
// a regular scan brackets the first sign change of the least stable mu_bar,
// a tight pair probes each jump (a strip reaching chordwise Mach 1) inside
// that bracket, and TOMS 748 refines what remains to the tolerance.
#include "analyses/flutter_boundary_first_crossing.hpp"

#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>
#include <tuple>

#include "analyses/stability_map_internal.hpp"

namespace astromic::analyses {

namespace {

// Whether mu_bar jumps across the final bracket [a, b]: the change there is
// ten times what the slopes on either side (secants through the two samples
// nearest the bracket on that side) explain. The detail names the strips
// whose model changes inside the bracket.
std::string jump_detail(const std::map<double, MapSample>& samples, double a, double b) {
  const auto ia = samples.find(a), ib = samples.find(b);
  const MapSample& below = ia->second;
  const MapSample& above = ib->second;
  double slope = 0.0;
  if (ia != samples.begin()) {
    const auto left = std::prev(ia);
    slope = std::max(slope, std::abs((below.mu_bar - left->second.mu_bar) / (a - left->first)));
  }
  if (const auto right = std::next(ib); right != samples.end())
    slope = std::max(slope, std::abs((right->second.mu_bar - above.mu_bar) / (right->first - b)));
  if (std::abs(above.mu_bar - below.mu_bar) <= 10.0 * slope * (b - a) + 1e-7) return "";
  std::ostringstream os;
  os << "mu_bar jumps from " << results::format_number(below.mu_bar) << " to "
     << results::format_number(above.mu_bar) << " across the crossing (not a smooth root)";
  for (std::size_t j = 0; j < below.strip_models.size() && j < above.strip_models.size(); ++j) {
    if (below.strip_models[j] == above.strip_models[j]) continue;
    os << "; strip at span " << std::setprecision(3) << below.strip_span[j] << ": "
       << below.strip_models[j] << " -> " << above.strip_models[j];
  }
  return os.str();
}

}  // namespace

LineMap first_crossing_samples(const LineSpec& spec, const std::vector<Breakpoint>& jumps,
                               const std::function<MapSample(double)>& evaluate) {
  LineMap map;
  map.fixed = spec.fixed;
  map.breakpoints = jumps;
  std::map<double, MapSample> samples;
  auto mu = [&](double x) {
    return map_detail::sample_once(samples, map.evaluations, spec, x, evaluate).mu_bar;
  };
  auto finish = [&]() {
    for (const auto& [x, s] : samples) {
      map.samples.push_back(s);
      map.unconverged = map.unconverged || s.unconverged;
    }
    return map;
  };
  const int n = spec.scan_points;
  auto scan_x = [&](int i) { return spec.lo + (spec.hi - spec.lo) * i / (n - 1); };
  double a0 = scan_x(0), fa = mu(a0);
  if (fa > 0.0) return finish();  // unstable at the lower end: no crossing to find
  int i = 1;
  double b0 = scan_x(1), fb = mu(b0);
  for (; fb <= 0.0 && i + 1 < n; ++i) {
    a0 = b0;
    fa = fb;
    b0 = scan_x(i + 1);
    fb = mu(b0);
  }
  if (fb <= 0.0) return finish();  // stable over the whole range

  // A jump inside the bracket is found with a pair of samples straddling it
  // (the upper one first) instead of a bisection onto it.
  for (const Breakpoint& jump : jumps) {
    const double half_width = 0.25 * map_detail::tolerance_at(spec, jump.x);
    const double below = jump.x - half_width, above = jump.x + half_width;
    if (!(below > a0 && above < b0)) continue;
    const double f_above = mu(above);
    if (f_above <= 0.0) {
      a0 = above;
      fa = f_above;
      continue;
    }
    const double f_below = mu(below);
    if (f_below > 0.0) {
      b0 = below;
      fb = f_below;
    } else {
      a0 = below;
      fa = f_below;
      b0 = above;
      fb = f_above;
    }
    break;
  }
  auto width_ok = [&](double l, double u) { return u - l <= map_detail::tolerance_at(spec, u); };
  double a = a0, b = b0;
  if (!width_ok(a0, b0)) {
    constexpr std::uintmax_t kMaxIterations = 60;
    std::uintmax_t iterations = kMaxIterations;
    // |mu_bar| below 1e-7 is beneath what the aerodynamic tolerance resolves:
    // taken as the root, so TOMS 748 stops there instead of polishing it.
    std::tie(a, b) = boost::math::tools::toms748_solve(
        [&](double x) {
          const double v = mu(x);
          return std::abs(v) < 1e-7 ? 0.0 : v;
        },
        a0, b0, fa, fb, width_ok, iterations);
    if (iterations >= kMaxIterations) {
      std::ostringstream os;
      os << "flutter boundary (first crossing) at " << spec.fixed
         << ": the root finder did not converge in " << kMaxIterations << " iterations";
      throw ConvergenceError(os.str());
    }
  }
  mu(a);
  mu(b);  // TOMS 748 returns evaluated ends, except an exact root
  const std::string jump = jump_detail(samples, a, b);
  // A jump has no root: the first unstable sample is reported; a smooth
  // root, the end of the final bracket with the smaller |mu_bar|.
  const double x =
      jump.empty() && std::abs(samples.at(a).mu_bar) <= std::abs(samples.at(b).mu_bar) ? a : b;
  const MapSample& at = samples.at(x);
  UnstableInterval iv;
  iv.start = iv.end = x;
  iv.start_mu_bar = iv.peak_mu_bar = at.mu_bar;
  iv.start_mode = iv.critical = at.critical;
  iv.kind = "first_crossing";
  iv.start_kind = jump.empty() ? "smooth" : "jump";
  iv.end_kind = "unknown";
  iv.entered_from = "below";
  iv.detail = jump.empty() ? "smooth root of mu_bar" : jump;
  iv.sustained = true;
  for (const auto& [sx, s] : samples)
    if (sx <= x) iv.unconverged = iv.unconverged || s.unconverged;
  map.intervals.push_back(iv);
  map.first = map.sustained = 0;
  return finish();
}

LineMap first_crossing_line(const model::Study& study, const LineSpec& spec,
                            const CascadeModesSettings& settings) {
  const OperatingPoint mid = map_detail::point_at(study, spec, 0.5 * (spec.lo + spec.hi));
  const BladeMatrices blade = study.structure->assemble(mid, BladeModification{});
  std::vector<Breakpoint> jumps;
  for (const Breakpoint& b : map_detail::transonic_breakpoints(study, spec, blade))
    if (b.mach_limit == 1.0) jumps.push_back(b);
  std::stable_sort(jumps.begin(), jumps.end(),
                   [](const Breakpoint& l, const Breakpoint& r) { return l.x < r.x; });
  return first_crossing_samples(spec, jumps, [&](double x) {
    return map_detail::solve_sample(study, spec, x, settings, {});
  });
}

}  // namespace astromic::analyses
