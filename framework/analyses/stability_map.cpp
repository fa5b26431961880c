#include "analyses/stability_map.hpp"

#include <algorithm>
#include <array>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <numbers>
#include <sstream>

#include "analyses/stability_map_internal.hpp"
#include "model/frequency_iteration.hpp"
#include "model/strip_flow.hpp"

namespace astromic::analyses {

using namespace map_detail;

namespace {

std::string span_text(double eta) {
  std::ostringstream os;
  os << std::setprecision(3) << eta;
  return os.str();
}

// mu_bar of a smooth function between two samples, with |mu''| <= c and a
// noise `floor` that vanishes at the samples: the extreme value of the
// linear interpolant plus the bound, on the side of zero that matters.
bool sign_certain(double fa, double fb, double h, double c, double floor) {
  if ((fa > 0.0) != (fb > 0.0)) return false;
  const double k = 0.5 * c * h * h + 4.0 * floor;  // bound of the bump, times t (1 - t)
  // Stable pair: the largest of fa + (fb - fa) t + k t (1 - t) must stay <= 0;
  // unstable pair: the smallest of fa + (fb - fa) t - k t (1 - t) must stay > 0.
  const double s = fa > 0.0 ? -1.0 : 1.0;
  const double ga = s * fa, gb = s * fb;  // now "stable-like": want max(g + k t(1-t)) < 0
  double t = k > 0.0 ? 0.5 + (gb - ga) / (2.0 * k) : (gb > ga ? 1.0 : 0.0);
  t = std::clamp(t, 0.0, 1.0);
  const double peak = ga + (gb - ga) * t + k * t * (1.0 - t);
  return peak < 0.0;
}

// |mu''| from three samples (x0, y0), (x1, y1), (x2, y2): twice the second
// divided difference, less what a sample error `floor` alone can make of
// three evenly spread samples. A lopsided triple (one gap under a quarter
// of the other, e.g. next to a root bracket) is taken at face value, since
// discounting would blind it to a narrow hump beside the bracket.
double triple_curvature(double x0, double y0, double x1, double y1, double x2, double y2,
                        double floor) {
  const double h1 = x1 - x0, h2 = x2 - x1;
  const double dd = 2.0 * ((y2 - y1) / h2 - (y1 - y0) / h1) / (h1 + h2);
  if (std::min(h1, h2) < 0.25 * std::max(h1, h2)) return std::abs(dd);
  const double noise = 8.0 * floor / (std::min(h1, h2) * (h1 + h2));
  return std::max(0.0, std::abs(dd) - noise);
}

}  // namespace

MapSample map_detail::solve_sample(const model::Study& study, const LineSpec& spec, double x,
                                   const CascadeModesSettings& all_phases,
                                   const std::vector<int>& phases) {
  CascadeModesSettings settings = all_phases;
  settings.phases = phases;
  const CascadeModesResult r = cascade_modes(study, point_at(study, spec, x), settings);
  // No mode of interest on the phases selected (a mode left the frequency
  // window there): the whole cascade decides.
  if (!phases.empty() && r.modes.empty()) return solve_sample(study, spec, x, all_phases, {});
  MapSample s;
  s.x = x;
  s.phases = phases;
  s.phase_bound = r.phase_bound;
  double worst_unconverged = -1e300;
  for (const auto& m : r.modes)
    if (!m.converged) worst_unconverged = std::max(worst_unconverged, m.summary.mu_bar);
  if (r.least_stable < 0) {
    if (worst_unconverged < -1e299)
      throw DomainError("no mode of interest found (check [flutter_boundary] families)");
    // Only unconverged modes: their last iterate is all there is.
    for (const auto& m : r.modes)
      if (m.summary.mu_bar == worst_unconverged) s.critical = m;
    s.unconverged = true;
  } else {
    s.critical = r.modes[r.least_stable];
    // An unconverged mode whose last iterate is within reach of the least
    // stable one may be the least stable: the sample's sign is not known.
    if (worst_unconverged > s.critical.summary.mu_bar - 1e-3) s.unconverged = true;
  }
  s.mu_bar = s.critical.summary.mu_bar;
  if (s.unconverged) s.unconverged_note = r.unconverged;
  std::vector<CascadeMode> sorted;
  for (const auto& m : r.modes)
    if (m.converged) sorted.push_back(m);
  std::stable_sort(sorted.begin(), sorted.end(), [](const CascadeMode& a, const CascadeMode& b) {
    return a.summary.mu_bar > b.summary.mu_bar;
  });
  if (sorted.size() > static_cast<std::size_t>(spec.tracked_modes))
    sorted.resize(static_cast<std::size_t>(spec.tracked_modes));
  s.least_stable = std::move(sorted);
  for (const auto& strip : r.strips) {
    std::ostringstream text;
    text << strip.theory << " (" << strip.rule << ")";
    s.strip_models.push_back(text.str());
    s.strip_span.push_back(strip.span_fraction);
  }
  return s;
}

LineMap map_line(const model::Study& study, const LineSpec& spec,
                 const CascadeModesSettings& settings) {
  LineMap map;
  map.fixed = spec.fixed;
  std::map<double, MapSample> samples;
  const PhaseEvaluator evaluate_phases = [&](double x, const std::vector<int>& phases) {
    return solve_sample(study, spec, x, settings, phases);
  };
  const std::function<MapSample(double)> evaluate_at = [&](double x) {
    return evaluate_phases(x, {});
  };
  int* counter = &map.counts.jump_pairs;
  auto sample = [&](double x) -> const MapSample& {
    const int before = map.evaluations;
    const MapSample& s = sample_once(samples, map.evaluations, spec, x, evaluate_at);
    *counter += map.evaluations - before;
    return s;
  };
  auto side = [&](double x) { return 0.25 * tolerance_at(spec, x); };

  // 1. Breakpoints. The transonic ones are exact. The resonances are first
  // placed with in-vacuo frequencies scaled by the aeroelastic/in-vacuo
  // ratio of the critical mode at mid-range, then each is moved to the
  // frequency of its own phase's mode where a sample near it reports one.
  const OperatingPoint mid_op = point_at(study, spec, 0.5 * (spec.lo + spec.hi));
  const BladeMatrices blade = study.structure->assemble(mid_op, BladeModification{});
  std::vector<Breakpoint> breakpoints = transonic_breakpoints(study, spec, blade);
  // The scan and the pairs straddling every jump (a strip reaching Mach 1)
  // come first: they also tell which phases are near the least stable.
  for (const auto& b : breakpoints)
    if (b.mach_limit == 1.0 && b.x > spec.lo && b.x < spec.hi)
      for (double x : {b.x - side(b.x), b.x + side(b.x)}) sample(x);
  counter = &map.counts.scan;
  for (int i = 0; i < spec.scan_points; ++i) {
    const double x = spec.lo + (spec.hi - spec.lo) * i / (spec.scan_points - 1);
    bool near_jump = false;
    for (const auto& b : breakpoints)
      near_jump = near_jump || (b.mach_limit == 1.0 && std::abs(x - b.x) < side(b.x));
    if (!near_jump) sample(x);
  }
  const double x_mid = 0.5 * (spec.lo + spec.hi);
  const MapSample* centre = nullptr;
  for (const auto& [x, s] : samples)
    if (!centre || std::abs(x - x_mid) < std::abs(centre->x - x_mid)) centre = &s;
  double ratio = 1.0;
  {
    const auto w = frequencies_of_interest(study, mid_op, settings);
    const double own = 2.0 * std::numbers::pi * centre->critical.summary.frequency_hz;
    double best = 1e300;
    for (double v : w)
      if (std::abs(v - own) < std::abs(best - own)) best = v;
    if (best < 1e299 && own > 0.0) ratio = own / best;
  }
  std::vector<Breakpoint> all_resonances =
      resonance_breakpoints(study, spec, settings, ratio, spec.lo, spec.hi, -1, 0.0);
  const int blades = static_cast<int>(model::assemble_cascade(study, mid_op).blades.size());
  // Which resonances can matter. (a) The strip: near a resonance the loads
  // grow like share / sqrt(distance), so the width of the speed interval a
  // spike of given height covers goes like the square of the strip's share
  // of the mode's aerodynamic work; strips below a tenth of the largest
  // share make spikes about 100 times narrower than the largest one's, far
  // below the rotor-speed tolerance. The share is estimated from the
  // in-vacuo modes of interest at mid-range: weight U^2 ((b alpha)^2 + h^2).
  // (b) The phase: only a mode among the vg_modes least stable at the
  // samples on either side can become the least stable in a spike that
  // reaches zero.
  std::vector<double> share(blade.strips.size(), 0.0);
  {
    const InVacuoModes modes = in_vacuo_modes(blade);
    const double omega0 = settings.reference_frequency_rad_s
                              ? *settings.reference_frequency_rad_s
                              : first_torsion_frequency(study, mid_op);
    for (Eigen::Index i = 0; i < modes.omega_rad_s.size(); ++i) {
      const std::string family = to_string(dominant_family(modes.family_fraction[i]));
      const auto& fam = settings.selection.families;
      if (std::find(fam.begin(), fam.end(), family) == fam.end()) continue;
      const double ratio_i = modes.omega_rad_s[i] / omega0;
      if (ratio_i < settings.selection.min_frequency_ratio ||
          ratio_i > settings.selection.max_frequency_ratio)
        continue;
      for (std::size_t j = 0; j < blade.strips.size(); ++j) {
        const StripStation& st = blade.strips[j];
        const double u = model::strip_flow(st, mid_op).chordwise_velocity_m_s;
        const double alpha = st.pitch_rad.dot(modes.shapes.col(i));
        const double h = st.plunge_m.dot(modes.shapes.col(i));
        share[j] =
            std::max(share[j], st.weight_m * u * u * (std::pow(st.semichord_m * alpha, 2) + h * h));
      }
    }
  }
  const double top_share = *std::max_element(share.begin(), share.end());
  auto phase_of = [&](const CascadeMode& m, int r) {
    const int q = m.summary.ibpa_index;
    return q == r || (blades % 2 == 0 && (q + blades / 2) % blades == r);
  };
  // A spike (or notch) is the mode of the resonance's phase rising (or
  // falling) by some amount over a short range: it can change the sign of
  // the least stable mu_bar only where that mode is within kSpikeReach below
  // zero and the least stable one within kSpikeReach above it, at the
  // samples on either side (the spikes seen on the paper's rotors rise by
  // 1e-3 to 2e-3).
  constexpr double kSpikeReach = 3e-3;
  auto near_least_stable = [&](const Breakpoint& b) {
    auto above = samples.lower_bound(b.x);
    std::vector<const MapSample*> around;
    if (above != samples.end()) around.push_back(&above->second);
    if (above != samples.begin()) around.push_back(&std::prev(above)->second);
    for (const MapSample* s : around)
      for (const auto& m : s->least_stable)
        if (phase_of(m, b.phase_index) && m.summary.mu_bar > -kSpikeReach &&
            s->mu_bar < kSpikeReach)
          return true;
    return false;
  };
  std::vector<Breakpoint> resonances, unplaced;
  for (const Breakpoint& b : all_resonances) {
    if (share[static_cast<std::size_t>(b.strip)] < 0.1 * top_share) continue;
    if (b.x <= spec.lo || b.x >= spec.hi || !near_least_stable(b))
      unplaced.push_back(b);
    else
      resonances.push_back(b);
  }
  for (Breakpoint& b : resonances) {
    // One correction with the frequency of the phase's own mode, when the
    // samples beside the breakpoint report it.
    const double own = phase_mode_frequency(study, spec, b.x, b.phase_index, settings);
    ++map.counts.placement_solves;
    if (own <= 0.0) {
      unplaced.push_back(b);  // where it stays is known only to the reach
      continue;
    }
    const double reach = 0.02 * std::abs(spec.hi - spec.lo);
    const auto moved = resonance_breakpoints(study, spec, settings, 1.0, b.x - reach, b.x + reach,
                                             b.phase_index, own);
    double best = 1e300;
    for (const auto& c : moved)
      if (c.strip == b.strip && std::abs(c.x - b.x) < std::abs(best - b.x)) best = c.x;
    if (best > 1e299) {
      unplaced.push_back(b);
      continue;
    }
    b.x = best;
    b.frequency_hz = own / (2.0 * std::numbers::pi);
  }
  breakpoints.insert(breakpoints.end(), resonances.begin(), resonances.end());
  std::stable_sort(breakpoints.begin(), breakpoints.end(),
                   [](const Breakpoint& a, const Breakpoint& b) { return a.x < b.x; });
  // The phase selection sees every resonance that can make a spike wider
  // than the tolerance (a strip with a tenth of the largest share, as
  // above), of any phase, kept or not, each within 2 % of the range of where
  // it was placed (the reach within which a kept one is moved above: the
  // placement uses one aeroelastic/in-vacuo frequency ratio for every
  // phase).
  PhaseSelection selection;
  const MistuningSymmetry symmetry = model::assemble_cascade(study, mid_op).symmetry;
  selection.enabled = spec.selective_samples && symmetry != MistuningSymmetry::general &&
                      !(symmetry == MistuningSymmetry::alternate && blades % 2 != 0);
  selection.paired = symmetry == MistuningSymmetry::alternate;
  for (const Breakpoint& b : all_resonances)
    if (share[static_cast<std::size_t>(b.strip)] >= 0.1 * top_share)
      selection.resonances.push_back(b);
  selection.resonances.insert(selection.resonances.end(), resonances.begin(), resonances.end());
  selection.resonance_reach = 0.02 * std::abs(spec.hi - spec.lo);
  selection.blocks_smooth = symmetry != MistuningSymmetry::general &&
                            !(symmetry == MistuningSymmetry::alternate && blades % 2 != 0);
  selection.unplaced_resonances = std::move(unplaced);
  const int used = map.evaluations;
  const MapSampleCounts before = map.counts;
  LineMap out =
      map_samples(spec, breakpoints, blades, evaluate_phases, std::move(samples), used, selection);
  out.counts.scan += before.scan;
  out.counts.jump_pairs += before.jump_pairs;
  out.counts.placement_solves += before.placement_solves;
  if (std::getenv("ASTROMIC_MAP_COUNTS")) {
    const MapSampleCounts& c = out.counts;
    std::ostringstream os;
    os << "map_counts fixed=" << spec.fixed << " samples=" << out.evaluations << " scan=" << c.scan
       << " jump_pairs=" << c.jump_pairs << " resonance_pairs=" << c.resonance_pairs
       << " root_brackets=" << c.root_brackets << "/" << c.root_bracket_samples
       << " jump_brackets=" << c.jump_brackets << "/" << c.jump_bracket_samples
       << " curvature_bisections=" << c.curvature_bisections
       << " resonance_bisections=" << c.resonance_bisections
       << " reselect_solves=" << c.reselect_solves << " placement_solves=" << c.placement_solves
       << " resonances="
       << std::count_if(breakpoints.begin(), breakpoints.end(),
                        [](const Breakpoint& b) { return b.kind == Breakpoint::Kind::resonance; })
       << "\n";
    std::cerr << os.str();
  }
  return out;
}

std::vector<int> select_phases(double x, const MapSample& a, const MapSample& b,
                               const MapSample* before_a, const MapSample* after_b, int blades,
                               const PhaseSelection& selection,
                               const std::function<bool(double, double)>& breaks_between,
                               std::vector<double>& bound_out, std::vector<double>& allowance_out) {
  const auto n = static_cast<std::size_t>(blades);
  bound_out.assign(n, std::nan(""));
  allowance_out.assign(n, 0.0);
  if (!selection.enabled || a.phase_bound.size() != n || b.phase_bound.size() != n ||
      !(a.x < x && x < b.x) || breaks_between(a.x, b.x))
    return {};
  const int block_count = selection.paired && blades % 2 == 0 ? blades / 2 : blades;
  const double h = b.x - a.x, t = (x - a.x) / h;
  // (The lower end: the a-posteriori check compares with what is solved at
  // x, and a guess above it only costs a second solve.)
  const double least_stable_guess = std::min(a.mu_bar, b.mu_bar);
  std::vector<int> solve;
  for (int q = 0; q < block_count; ++q) {
    std::vector<int> block = {q};
    if (block_count != blades) block.push_back(q + blades / 2);
    const auto u = static_cast<std::size_t>(q);
    const double ya = a.phase_bound[u], yb = b.phase_bound[u];
    bool take = false;
    double bound = -HUGE_VAL;
    if (ya == -HUGE_VAL && yb == -HUGE_VAL) {
      // No mode of interest on q at either side.
    } else if (!std::isfinite(ya) || !std::isfinite(yb)) {
      take = true;  // unconverged, or a mode entering or leaving the window
    } else {
      // A resonance of q within reach of [a, b]: q's mu_bar is not smooth
      // there, but a spike lifts it by less than kResonanceAllowance (1e-3 to
      // 2e-3 on the paper's rotors, the map's kSpikeReach): its bound
      // carries that allowance on top of the smooth one.
      bool resonant = false;
      for (const Breakpoint& bp : selection.resonances)
        resonant =
            resonant ||
            (std::find(block.begin(), block.end(), bp.phase_index) != block.end() &&
             bp.x >= a.x - selection.resonance_reach && bp.x <= b.x + selection.resonance_reach);
      // |mu_q''| from the triples of q's bounds beside [a, b] (no jump in
      // them); the bump of a function with |f''| <= c over the line through
      // its end values is at most c (x - a)(b - x) / 2.
      double c = -1.0;
      auto triple = [&](const MapSample* p0, const MapSample& p1, const MapSample* p2) {
        if (!p0 || !p2 || p0->phase_bound.size() != n || p2->phase_bound.size() != n ||
            breaks_between(p0->x, p2->x))
          return;
        const double y0 = p0->phase_bound[u], y1 = p1.phase_bound[u], y2 = p2->phase_bound[u];
        if (!std::isfinite(y0) || !std::isfinite(y2)) return;
        const double h1 = p1.x - p0->x, h2 = p2->x - p1.x;
        c = std::max(c, std::abs(2.0 * ((y2 - y1) / h2 - (y1 - y0) / h1) / (h1 + h2)));
      };
      triple(before_a, a, &b);
      triple(&a, b, after_b);
      // No triple beside [a, b] within one smooth segment: the curvature is
      // not known, and the bound carries kResonanceAllowance instead.
      bound = (1.0 - t) * ya + t * yb + (c >= 0.0 ? 0.5 * c * (x - a.x) * (b.x - x) : 0.0);
      const double allowance =
          (resonant ? kResonanceAllowance : 0.0) + (c < 0.0 ? kResonanceAllowance : 0.0);
      for (int r : block) allowance_out[static_cast<std::size_t>(r)] = allowance;
      take = bound + allowance + kSelectionSafety >= least_stable_guess;
    }
    for (int r : block) {
      if (take)
        solve.push_back(r);
      else
        bound_out[static_cast<std::size_t>(r)] = bound;
    }
  }
  std::sort(solve.begin(), solve.end());
  if (solve.size() == n) return {};
  return solve;
}

LineMap map_samples(const LineSpec& spec, const std::vector<Breakpoint>& breakpoints, int blades,
                    const std::function<MapSample(double)>& evaluate,
                    std::map<double, MapSample> samples, int evaluations) {
  return map_samples(
      spec, breakpoints, blades, [&](double x, const std::vector<int>&) { return evaluate(x); },
      std::move(samples), evaluations, PhaseSelection{});
}

LineMap map_samples(const LineSpec& spec, const std::vector<Breakpoint>& breakpoints, int blades,
                    const PhaseEvaluator& evaluate_phases, std::map<double, MapSample> samples,
                    int evaluations, const PhaseSelection& selection) {
  LineMap map;
  map.fixed = spec.fixed;
  map.breakpoints = breakpoints;
  map.evaluations = evaluations;
  // Where every phase's mu_bar may jump (a strip reaching chordwise Mach 1):
  // no selection reaches across one.
  std::vector<double> jumps;
  for (const auto& b : breakpoints)
    if (b.kind == Breakpoint::Kind::transonic && b.mach_limit == 1.0) jumps.push_back(b.x);
  const std::function<bool(double, double)> breaks_between = [&](double lo, double hi) {
    return std::any_of(jumps.begin(), jumps.end(), [&](double c) { return c > lo && c < hi; });
  };
  // The scan and the jump pairs are solved in full: they are what every
  // selection starts from.
  bool selecting = false;
  const std::function<MapSample(double)> evaluate_at = [&](double x) -> MapSample {
    const std::size_t n = static_cast<std::size_t>(blades);
    const auto above = samples.upper_bound(x);
    if (!selecting || !spec.selective_samples || !selection.enabled || above == samples.end() ||
        above == samples.begin())
      return evaluate_phases(x, {});
    const auto below = std::prev(above);
    // The curvature triples reach at least the bracket's width beyond it,
    // so the scatter of the bounds (a few 1e-5) divided by a short step does
    // not pose as curvature.
    const double h = above->first - below->first;
    const MapSample* before_a = nullptr;
    for (auto it = below; it != samples.begin();) {
      --it;
      if (it->first <= below->first - h) {
        before_a = &it->second;
        break;
      }
    }
    const MapSample* after_b = nullptr;
    for (auto it = std::next(above); it != samples.end(); ++it) {
      if (it->first >= above->first + h) {
        after_b = &it->second;
        break;
      }
    }
    std::vector<double> bound, allowance;
    std::vector<int> phases = select_phases(x, below->second, above->second, before_a, after_b,
                                            blades, selection, breaks_between, bound, allowance);
    while (!phases.empty()) {
      MapSample s = evaluate_phases(x, phases);
      if (s.phases.empty() || s.phase_bound.size() != n) return s;  // solved in full
      // A posteriori: every phase left out must stay kSelectionSafety below
      // the least stable mu_bar solved here (which is at most the true one);
      // the phases that do not are added and the sample solved again.
      std::vector<int> more;
      double highest_left_out = -HUGE_VAL;
      for (std::size_t r = 0; r < n; ++r) {
        if (std::binary_search(phases.begin(), phases.end(), static_cast<int>(r))) continue;
        const double reach = bound[r] + allowance[r];
        if (!(reach + kSelectionSafety < s.mu_bar)) more.push_back(static_cast<int>(r));
        highest_left_out = std::max(highest_left_out, reach);
      }
      if (more.empty()) {
        for (std::size_t r = 0; r < n; ++r)
          if (!std::binary_search(phases.begin(), phases.end(), static_cast<int>(r)))
            s.phase_bound[r] = bound[r];
        // V-g honesty: only the modes whose rank is certain (above every
        // bound left out) are kept as the least stable ones.
        while (!s.least_stable.empty() &&
               !(s.least_stable.back().summary.mu_bar > highest_left_out))
          s.least_stable.pop_back();
        return s;
      }
      phases.insert(phases.end(), more.begin(), more.end());
      std::sort(phases.begin(), phases.end());
      phases.erase(std::unique(phases.begin(), phases.end()), phases.end());
      ++map.counts.reselect_solves;
      if (phases.size() == n) break;
    }
    return evaluate_phases(x, {});
  };
  int uncounted = 0;
  int* counter = &uncounted;  // the category the next new sample counts in
  auto sample = [&](double x) -> const MapSample& {
    const int before = map.evaluations;
    const MapSample& s = sample_once(samples, map.evaluations, spec, x, evaluate_at);
    *counter += map.evaluations - before;
    return s;
  };
  auto side = [&](double x) { return 0.25 * tolerance_at(spec, x); };

  // 2. Initial samples: the scan, and a pair straddling every breakpoint
  // where mu_bar may jump (a resonance, a strip reaching chordwise Mach 1).
  // Every breakpoint cuts the line into smooth segments: no curvature is
  // estimated across one.
  std::vector<double> cuts, paired, resonant;
  for (const auto& b : breakpoints) {
    if (b.kind == Breakpoint::Kind::resonance && b.x > spec.lo && b.x < spec.hi)
      resonant.push_back(b.x);
    if (!(b.x > spec.lo && b.x < spec.hi)) continue;
    // A kink (a rule limit other than Mach 1) needs no cut: mu_bar is
    // continuous there and the curvature of triples across it only
    // overstates the bound.
    if (b.kind == Breakpoint::Kind::resonance || b.mach_limit == 1.0) {
      cuts.push_back(b.x);
      paired.push_back(b.x);
    }
  }
  std::sort(cuts.begin(), cuts.end());
  // (The same samples in any order: the jump pairs and the scan first, in
  // full; then the resonance pairs, which may be selective.)
  counter = &map.counts.jump_pairs;
  for (double c : jumps)
    if (c > spec.lo && c < spec.hi)
      for (double x : {c - side(c), c + side(c)})
        if (x >= spec.lo && x <= spec.hi) sample(x);
  counter = &map.counts.scan;
  for (int i = 0; i < spec.scan_points; ++i) {
    const double x = spec.lo + (spec.hi - spec.lo) * i / (spec.scan_points - 1);
    bool near_cut = false;
    for (double c : paired) near_cut = near_cut || std::abs(x - c) < side(c);
    if (!near_cut) sample(x);
  }
  selecting = true;
  counter = &map.counts.resonance_pairs;
  for (double c : paired)
    for (double x : {c - side(c), c + side(c)})
      if (x >= spec.lo && x <= spec.hi) sample(x);
  auto segment_of = [&](double x) {
    return static_cast<int>(std::lower_bound(cuts.begin(), cuts.end(), x) - cuts.begin());
  };
  // Within a few tolerances of a resonance mu_bar is not smooth (the loads
  // grow like the inverse square root of the distance): no curvature is
  // estimated from samples there, and between such a sample and the next
  // one mu_bar is taken as monotonic (the tail of the resonance on a smooth
  // background), so a same-sign pair there is certain.
  auto resonance_near = [&](double x) {  // index into resonant, or -1
    for (std::size_t i = 0; i < resonant.size(); ++i)
      if (std::abs(x - resonant[i]) < 4.0 * tolerance_at(spec, resonant[i]))
        return static_cast<int>(i);
    return -1;
  };
  auto near_resonance = [&](double x) { return resonance_near(x) >= 0; };

  // 3. Refinement, in passes over the sample pairs in ascending order. A
  // pair narrower than the tolerance is final. A sign change is bracketed by
  // TOMS 748 to the tolerance (a root or a jump). A same-sign pair is final
  // when its sign is certain in between: the linear interpolant plus the
  // bound |mu''| h^2 / 8 (|mu''| from the neighbouring triples of samples in
  // the same smooth segment) plus the sample error (mu_bar_floor) stays on
  // its side of zero; for a pair across a breakpoint where mu_bar is
  // continuous (a kink), the one-sided curvatures and the change of slope
  // across it bound it instead. Otherwise the pair is bisected.
  const double floor = spec.mu_floor;
  // An unstable pair that the least stable mu_bar cannot certify (a
  // resonance of some block near it, no triple) is still certain when one
  // block stays unstable throughout: the least stable mu_bar is the largest
  // of the blocks', and a block's own mu_bar is smooth where none of its
  // resonances is near (its aerodynamics are those of its own phases), so
  // its values at the two samples, with the curvature of its own triples,
  // bound it from below exactly as the map's error control bounds mu_bar.
  const int block_count = selection.paired && blades % 2 == 0 ? blades / 2 : blades;
  auto block_of = [&](int r) { return block_count == blades ? r : r % block_count; };
  // The block's largest exact mu_bar among a sample's ranked modes (NaN: none).
  auto block_value = [&](const MapSample& s, int q) {
    double v = std::nan("");
    for (const CascadeMode& m : s.least_stable)
      if (block_of(m.summary.ibpa_index) == q && !(m.summary.mu_bar <= v)) v = m.summary.mu_bar;
    return v;
  };
  // No resonance of block q within its placement accuracy of [lo, hi]: a
  // breakpoint's within the 4 tolerances where mu_bar is not smooth, any
  // other within resonance_reach.
  auto block_smooth_on = [&](int q, double lo, double hi) {
    if (breaks_between(lo, hi)) return false;
    for (const Breakpoint& bp : breakpoints)
      if (bp.kind == Breakpoint::Kind::resonance && block_of(bp.phase_index) == q &&
          bp.x > lo - 4.0 * tolerance_at(spec, bp.x) && bp.x < hi + 4.0 * tolerance_at(spec, bp.x))
        return false;
    for (const Breakpoint& bp : selection.unplaced_resonances)
      if (block_of(bp.phase_index) == q && bp.x > lo - selection.resonance_reach &&
          bp.x < hi + selection.resonance_reach)
        return false;
    return true;
  };
  auto held_by_smooth_block = [&](const std::vector<double>& xs, std::size_t i) {
    if (!selection.blocks_smooth) return false;
    const MapSample &sa = samples.at(xs[i]), &sb = samples.at(xs[i + 1]);
    const double h = sb.x - sa.x;
    // Triples reaching at least h beyond the pair, so that the sample error
    // over a short step does not pose as curvature.
    const MapSample* before = nullptr;
    for (std::size_t j = i; j-- > 0;)
      if (xs[j] <= sa.x - h) {
        before = &samples.at(xs[j]);
        break;
      }
    const MapSample* after = nullptr;
    for (std::size_t j = i + 2; j < xs.size(); ++j)
      if (xs[j] >= sb.x + h) {
        after = &samples.at(xs[j]);
        break;
      }
    std::vector<int> tried;
    for (const CascadeMode& m : sa.least_stable) {
      const int q = block_of(m.summary.ibpa_index);
      if (std::find(tried.begin(), tried.end(), q) != tried.end()) continue;
      tried.push_back(q);
      const double ya = block_value(sa, q), yb = block_value(sb, q);
      if (!(ya > 0.0 && yb > 0.0) || !block_smooth_on(q, sa.x, sb.x)) continue;
      double c = -1.0;
      for (const auto& [p0, p1, p2] : {std::array<const MapSample*, 3>{before, &sa, &sb},
                                       std::array<const MapSample*, 3>{&sa, &sb, after}}) {
        if (!p0 || !p2 || !block_smooth_on(q, p0->x, p2->x)) continue;
        const double y0 = block_value(*p0, q), y1 = block_value(*p1, q), y2 = block_value(*p2, q);
        if (!std::isfinite(y0) || !std::isfinite(y2)) continue;
        c = std::max(c, triple_curvature(p0->x, y0, p1->x, y1, p2->x, y2, floor));
      }
      if (c >= 0.0 && sign_certain(ya, yb, h, 2.0 * c, floor)) return true;
    }
    return false;
  };
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<double> xs;
    for (const auto& [x, s] : samples) xs.push_back(x);
    auto mu = [&](std::size_t i) { return samples.at(xs[i]).mu_bar; };
    auto same_segment = [&](std::size_t i, std::size_t j) {
      return segment_of(xs[i]) == segment_of(xs[j]) &&
             std::upper_bound(cuts.begin(), cuts.end(), xs[i]) ==
                 std::upper_bound(cuts.begin(), cuts.end(), xs[j]);
    };
    auto curvature = [&](long i) {  // |mu''| from samples i-1, i, i+1 of one segment
      if (i < 1 || i + 1 >= static_cast<long>(xs.size())) return -1.0;
      const auto u = static_cast<std::size_t>(i);
      if (!same_segment(u - 1, u + 1)) return -1.0;
      if (near_resonance(xs[u - 1]) || near_resonance(xs[u]) || near_resonance(xs[u + 1]))
        return -1.0;
      return triple_curvature(xs[u - 1], mu(u - 1), xs[u], mu(u), xs[u + 1], mu(u + 1), floor);
    };
    auto slope = [&](long i) {  // of the pair (i, i+1) inside one segment, else NaN
      if (i < 0 || i + 1 >= static_cast<long>(xs.size())) return std::nan("");
      const auto u = static_cast<std::size_t>(i);
      if (!same_segment(u, u + 1)) return std::nan("");
      return (mu(u + 1) - mu(u)) / (xs[u + 1] - xs[u]);
    };
    std::vector<double> bisect;
    std::vector<bool> bisect_near;
    for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
      const double a = xs[i], b = xs[i + 1], fa = mu(i), fb = mu(i + 1);
      const double tol = tolerance_at(spec, b);
      if (b - a <= tol) continue;
      if ((fa > 0.0) != (fb > 0.0)) {
        std::uintmax_t iterations = 60;
        auto width_ok = [&](double l, double u) { return u - l <= tolerance_at(spec, u); };
        // mu_bar = 0 counts as stable: the root finder must not stop on it.
        auto signed_mu = [](double v) { return v > 0.0 ? v : std::min(v, -1e-300); };
        const std::size_t before = samples.size();
        const bool jump = breaks_between(a, b);
        ++(jump ? map.counts.jump_brackets : map.counts.root_brackets);
        counter = jump ? &map.counts.jump_bracket_samples : &map.counts.root_bracket_samples;
        boost::math::tools::toms748_solve([&](double x) { return signed_mu(sample(x).mu_bar); }, a,
                                          b, signed_mu(fa), signed_mu(fb), width_ok, iterations);
        if (samples.size() == before) sample(0.5 * (a + b));
        changed = true;
        break;  // the sample list changed: start a new pass
      }
      const long li = static_cast<long>(i);
      double c = -1.0, kink = 0.0;
      if (same_segment(i, i + 1)) {
        c = std::max(curvature(li), curvature(li + 1));
        // The tail of a resonance decays monotonically onto a smooth
        // background, so between two stable samples next to resonances the
        // least stable mu_bar (a maximum of such tails) peaks at an end: a
        // stable pair there is certain. Between two unstable samples it can
        // dip below zero wherever the tail meets a stable background (a
        // spike next to a sustained region, two spikes, another mode's
        // spike at one end): an unstable pair is certain only when both
        // samples lie beside the same resonance with the same critical mode.
        const int ra = resonance_near(a), rb = resonance_near(b);
        const bool same_mode =
            samples.at(a).critical.summary.ibpa_index == samples.at(b).critical.summary.ibpa_index;
        const bool one_tail = same_mode && ra >= 0 && ra == rb;
        if (c < 0.0 && (ra >= 0 || rb >= 0) && (fa <= 0.0 || one_tail)) c = 0.0;
      } else if (std::count_if(cuts.begin(), cuts.end(),
                               [&](double x) { return x > a && x < b; }) == 1 &&
                 std::none_of(paired.begin(), paired.end(),
                              [&](double x) { return x > a && x < b; })) {
        const double left = curvature(li - 1), right = curvature(li + 2);
        const double sl = slope(li - 1), sr = slope(li + 1);
        if (left >= 0.0 && right >= 0.0 && std::isfinite(sl) && std::isfinite(sr)) {
          c = std::max(left, right);
          kink = std::abs(sr - sl) * (b - a);
        }
      }
      // Where the critical block changes between two unstable samples, the
      // least stable mu_bar is the upper envelope of a falling and a rising
      // block: it dips to where they cross, which the envelope's triples do
      // not bound. Only a block that stays unstable throughout, or a
      // bisection, settles such a pair.
      const bool switching = fa > 0.0 && fb > 0.0 &&
                             block_of(samples.at(a).critical.summary.ibpa_index) !=
                                 block_of(samples.at(b).critical.summary.ibpa_index);
      if (!switching && c >= 0.0 && sign_certain(fa, fb, b - a, 2.0 * c, floor + kink)) continue;
      if (fa > 0.0 && held_by_smooth_block(xs, i)) continue;
      bisect.push_back(0.5 * (a + b));
      bisect_near.push_back(near_resonance(a) || near_resonance(b));
    }
    if (changed) continue;
    for (std::size_t k = 0; k < bisect.size(); ++k) {
      const double x = bisect[k];
      counter =
          bisect_near[k] ? &map.counts.resonance_bisections : &map.counts.curvature_bisections;
      sample(x);
      changed = true;
    }
  }

  for (auto& [x, s] : samples) {
    map.samples.push_back(s);
    map.unconverged = map.unconverged || s.unconverged;
  }

  // 4. Unstable intervals.
  const auto& S = map.samples;
  auto bp_between = [&](double a, double b, Breakpoint::Kind kind) -> const Breakpoint* {
    for (const auto& bp : breakpoints)
      if (bp.kind == kind && bp.x > a && bp.x < b) return &bp;
    return nullptr;
  };
  auto phase_matches = [&](const MapSample& s, const Breakpoint& bp) {
    const int r = s.critical.summary.ibpa_index;
    return r == bp.phase_index || (blades % 2 == 0 && (r + blades / 2) % blades == bp.phase_index);
  };
  // Kind of the edge between a stable sample `out` and an unstable one `in`.
  auto edge = [&](std::size_t out, std::size_t in, std::size_t last_in, std::string& detail) {
    const double a = std::min(S[out].x, S[in].x), b = std::max(S[out].x, S[in].x);
    if (const Breakpoint* bp = bp_between(a, b, Breakpoint::Kind::transonic)) {
      std::string changed;
      const auto& lower = S[out].x < S[in].x ? S[out] : S[in];
      const auto& upper = S[out].x < S[in].x ? S[in] : S[out];
      for (std::size_t j = 0; j < lower.strip_models.size() && j < upper.strip_models.size(); ++j)
        if (lower.strip_models[j] != upper.strip_models[j])
          changed += (changed.empty() ? "" : "; ") + std::string("strip at span ") +
                     span_text(lower.strip_span[j]) + ": " + lower.strip_models[j] + " -> " +
                     upper.strip_models[j];
      std::ostringstream os;
      os << "chordwise Mach " << bp->mach_limit << " at span " << span_text(bp->span_fraction);
      if (!changed.empty()) os << "; " << changed;
      detail = os.str();
      return std::string(changed.empty() ? "onset" : "switch");
    }
    // A resonance within a few tolerances of the edge, inside the interval,
    // in the phase of the edge sample's critical mode.
    const double lo_x = std::min(S[in].x, S[last_in].x), hi_x = std::max(S[in].x, S[last_in].x);
    for (const auto& bp : breakpoints) {
      if (bp.kind != Breakpoint::Kind::resonance) continue;
      if (bp.x < lo_x - side(bp.x) || bp.x > hi_x + side(bp.x)) continue;
      // A spike's edges lie within a few tolerances of its resonance.
      if (std::abs(bp.x - S[in].x) > 4.0 * tolerance_at(spec, bp.x)) continue;
      if (!phase_matches(S[in], bp)) continue;
      std::ostringstream os;
      os << "acoustic resonance of the strip at span " << span_text(bp.span_fraction)
         << " meets IBPA " << std::setprecision(4) << bp.ibpa_deg << " deg at " << bp.x << " ("
         << std::setprecision(5) << bp.frequency_hz << " Hz)";
      detail = os.str();
      return std::string("resonance");
    }
    detail.clear();
    return std::string("onset");
  };
  for (std::size_t i = 0; i < S.size();) {
    if (!(S[i].mu_bar > 0.0)) {
      ++i;
      continue;
    }
    std::size_t k = i;
    for (;;) {
      while (k + 1 < S.size() && S[k + 1].mu_bar > 0.0) ++k;
      // Stable samples within the sample error of zero (mu_bar_floor) do not
      // end an interval that resumes after them: their sign is not known.
      std::size_t g = k + 1;
      while (g < S.size() && !(S[g].mu_bar > 0.0) && S[g].mu_bar > -spec.mu_floor) ++g;
      if (g == k + 1 || g == S.size() || !(S[g].mu_bar > 0.0)) break;
      k = g;
    }
    UnstableInterval iv;
    iv.start = S[i].x;
    iv.end = S[k].x;
    iv.width = iv.end - iv.start;
    iv.start_mu_bar = S[i].mu_bar;
    iv.start_mode = S[i].critical;
    std::size_t peak = i;
    for (std::size_t m = i; m <= k; ++m) {
      if (S[m].mu_bar > S[peak].mu_bar) peak = m;
      iv.unconverged = iv.unconverged || S[m].unconverged;
    }
    if (i > 0) iv.unconverged = iv.unconverged || S[i - 1].unconverged;
    if (k + 1 < S.size()) iv.unconverged = iv.unconverged || S[k + 1].unconverged;
    iv.peak_mu_bar = S[peak].mu_bar;
    iv.critical = S[peak].critical;
    std::string start_detail, end_detail;
    iv.start_kind = i == 0 ? "range_start" : edge(i - 1, i, k, start_detail);
    iv.end_kind = k + 1 == S.size() ? "range_end" : edge(k + 1, k, i, end_detail);
    const bool reaches_end = k + 1 == S.size();
    iv.sustained = (reaches_end || iv.width >= spec.sustained_width) && iv.width >= 0.0;
    if (iv.start_kind == "range_start" && iv.end_kind == "range_end") {
      iv.kind = "onset";
      iv.entered_from = "range";
      iv.detail = "unstable over the whole range";
    } else if (iv.start_kind == "range_start" ||
               (iv.start_kind == "onset" && iv.end_kind == "resonance")) {
      iv.kind = iv.end_kind;
      iv.entered_from = "above";
      iv.detail = end_detail;
    } else {
      iv.kind = iv.start_kind;
      iv.entered_from = "below";
      iv.detail = start_detail;
    }
    map.intervals.push_back(iv);
    i = k + 1;
  }
  for (std::size_t n = 0; n < map.intervals.size(); ++n) {
    if (map.first < 0) map.first = static_cast<int>(n);
    if (map.sustained < 0 && map.intervals[n].sustained) map.sustained = static_cast<int>(n);
  }
  return map;
}

}  // namespace astromic::analyses
