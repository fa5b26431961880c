// Fixed points of the frequency iteration near acoustic resonances: the
// typical sections of Kaza & Kielb's Fig. 4 (beam_vs_typical_section.toml)
// at phases next to a resonance, where omega_mode(omega_a) = omega_a has
// several roots. Checked against the residual sampled on a dense uniform grid
// (independent of the scan's adaptive grid) and against an independent
// computation of the Fig. 4 sections quoted in issue 19 (0.8 span, IBPA
// 218.6 deg: mu_bar -0.0156).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "loader/builtin_plugins.hpp"
#include "model/frequency_iteration.hpp"
#include "model/study.hpp"

using namespace astromic;
using namespace astromic::model;

namespace {

// The section_comparison's typical section at span eta, as a stability study.
Study section_study(double eta) {
  const std::string text = std::string(R"(
name = "fig4_section"
analysis = "stability"
[operating_point]
rotor_speed_rad_s = 446.8
axial_mach = 0.55
[structure]
plugin = "typical_section"
mode = "derived_from_blade"
beam_modes = 2
span_fraction = )") + std::to_string(eta) +
                           R"(
[structure.blade]
include = ")" + ASTROMIC_SOURCE_DIR +
                           R"(/configs/nasa_fan/blade.toml"
[aero]
transonic_rule = true
[aero.subsonic]
plugin = "smith_subsonic"
[aero.supersonic]
plugin = "adamczyk_goldstein"
[stability]
families = ["torsion"]
)";
  StudyOptions o;
  o.scan_plugin_directories = false;
  o.builtins = plugins::builtin_plugin_entries();
  o.threads = 2;
  return load_study_text(text, "fig4_section.toml", o, analyses::analysis_definitions());
}

analyses::CascadeModesSettings fig4_settings(bool scan) {
  analyses::CascadeModesSettings s;
  s.reference_frequency_rad_s = 1409.6;
  s.selection.families = {"torsion"};
  s.selection.min_frequency_ratio = 0.7;
  s.selection.max_frequency_ratio = 1.3;
  s.report_unconverged = true;
  s.iteration.scan_fixed_points = scan;
  return s;
}

const analyses::CascadeMode* mode_at_phase(const analyses::CascadeModesResult& r, int index) {
  for (const auto& m : r.modes)
    if (m.summary.ibpa_index == index) return &m;
  return nullptr;
}

// Sign changes of the residual on `points` uniform frequencies over [lo, hi].
int sign_changes(const std::vector<double>& residual) {
  int n = 0;
  for (std::size_t i = 1; i < residual.size(); ++i)
    if ((residual[i - 1] < 0.0) != (residual[i] < 0.0)) ++n;
  return n;
}

std::vector<double> uniform(double lo, double hi, int points) {
  std::vector<double> w;
  for (int i = 0; i < points; ++i) w.push_back(lo + (hi - lo) * i / (points - 1));
  return w;
}

// 0.8 span, IBPA 218.6 deg (phase index 17 of 28): three fixed points; the
// plain iteration from the solve at omega0 converges to the highest (mu_bar
// +0.0014), continuation from the structural frequency reaches the lowest,
// whose mu_bar (-0.0154) is the independent computation's -0.0156.
TEST(FixedPoints, SeveralNearAResonanceAndTheContinuationOneIsReported) {
  const Study study = section_study(0.8);
  const OperatingPoint op = *study.operating_point;
  const auto scanned = analyses::cascade_modes(study, op, fig4_settings(true));
  const auto plain = analyses::cascade_modes(study, op, fig4_settings(false));
  const analyses::CascadeMode* m = mode_at_phase(scanned, 17);
  const analyses::CascadeMode* p = mode_at_phase(plain, 17);
  ASSERT_TRUE(m && p);
  ASSERT_TRUE(m->converged && p->converged);
  EXPECT_TRUE(m->fixed_point_scan);
  EXPECT_EQ(m->fixed_points, 3);
  ASSERT_EQ(m->fixed_point_frequencies_rad_s.size(), 3u);
  EXPECT_NEAR(m->summary.mu_bar, -0.0156, 1e-3) << "independent computation: -0.0156";
  EXPECT_GT(p->summary.mu_bar, 0.0) << "the plain iteration's fixed point (+0.0014)";
  EXPECT_NEAR(p->omega_aero_rad_s, m->fixed_point_frequencies_rad_s.back(), 0.05);
  EXPECT_NEAR(m->omega_aero_rad_s, m->fixed_point_frequencies_rad_s.front(), 0.05);

  // Independent of the scan: the residual on a dense uniform grid over the
  // scanned window changes sign three times, and keeps the sign it has at the
  // structural frequency all the way to the reported fixed point.
  const double omega0 = scanned.omega0_rad_s;
  const double lo = m->fixed_point_frequencies_rad_s.front() - 15.0;
  const double hi = m->fixed_point_frequencies_rad_s.back() + 15.0;
  // Start the dense sweep from this mode's own eigenpair at its lowest frequency.
  const auto start_pairs = solve_cascade(study, scanned.cascade, op, omega0, lo, nullptr);
  const CascadeEigenpair* start = nullptr;
  double best = -1.0;
  for (const auto& pair : start_pairs) {
    const Eigen::Index n = scanned.cascade.blades.front().mass.rows();
    const double e = pair.wave_coordinates.segment(17 * n, n).squaredNorm();
    if (e > best && std::abs(mode_frequency_rad_s(pair, omega0) - lo) < 0.2 * lo) {
      best = e;
      start = &pair;
    }
  }
  ASSERT_TRUE(start);
  const auto grid = uniform(lo, hi, 161);
  const auto residual = fixed_point_residuals(study, scanned.cascade, op, omega0, *start, grid);
  EXPECT_EQ(sign_changes(residual), 3);
  const double omega_s = m->structural_frequency_rad_s;
  ASSERT_LT(omega_s, m->omega_aero_rad_s) << "the structural frequency lies below the root";
  const auto between = uniform(omega_s, m->omega_aero_rad_s - 0.05, 20);
  const auto before = fixed_point_residuals(study, scanned.cascade, op, omega0, *start, between);
  for (double r : before) EXPECT_GT(r, 0.0) << "a fixed point between omega_s and the reported one";
}

// 0.75 span, IBPA 205.7 deg (phase index 16): the plain iteration finds no
// fixed point near its frequency (the residual's minimum there is about +0.4
// rad/s); the continuation from the structural frequency goes up to the one
// above.
TEST(FixedPoints, TheModeWithoutANearbyFixedPointConvergesByContinuation) {
  const Study study = section_study(0.75);
  const OperatingPoint op = *study.operating_point;
  const auto scanned = analyses::cascade_modes(study, op, fig4_settings(true));
  const analyses::CascadeMode* m = mode_at_phase(scanned, 16);
  ASSERT_TRUE(m);
  EXPECT_TRUE(m->converged) << m->iteration_note;
  EXPECT_TRUE(m->fixed_point_scan);
  EXPECT_GE(m->fixed_points, 1);
  EXPECT_GT(m->omega_aero_rad_s, m->structural_frequency_rad_s);
  const double omega = m->summary.nu_bar * scanned.omega0_rad_s;
  EXPECT_NEAR(omega, m->omega_aero_rad_s, 1e-5 * omega) << "not a fixed point";
  const auto plain = analyses::cascade_modes(study, op, fig4_settings(false));
  const analyses::CascadeMode* p = mode_at_phase(plain, 16);
  ASSERT_TRUE(p);
  EXPECT_FALSE(p->converged) << "the plain iteration used to fail here";
}

// The scan reuses the plain iteration's last solve as its first sample and
// takes a sample that is already a fixed point to the tolerance as its
// bracket's root without refining it. So where the continuation keeps the
// plain iteration's fixed point, that very frequency is among the reported
// fixed points, and the residual there, solved afresh with every strip,
// is within the tolerance (the reuse must not accept a non-root).
TEST(FixedPoints, TheScanReusesThePlainFixedPointAndAcceptsOnlyRealRoots) {
  const Study study = section_study(0.8);
  const OperatingPoint op = *study.operating_point;
  const auto settings = fig4_settings(true);
  const auto r = analyses::cascade_modes(study, op, settings);
  int kept = 0;
  for (const auto& m : r.modes) {
    if (!m.fixed_point_scan || !m.converged || !m.iteration_note.empty()) continue;
    ++kept;
    const auto& roots = m.fixed_point_frequencies_rad_s;
    EXPECT_NE(std::find(roots.begin(), roots.end(), m.omega_aero_rad_s), roots.end())
        << "IBPA " << m.summary.ibpa_deg << " deg: the plain fixed point " << m.omega_aero_rad_s
        << " rad/s is not among the scan's";
    const auto residual =
        fixed_point_residuals(study, r.cascade, op, r.omega0_rad_s, m.pair, {m.omega_aero_rad_s});
    EXPECT_LE(std::abs(residual[0]), settings.iteration.tolerance * m.omega_aero_rad_s)
        << "IBPA " << m.summary.ibpa_deg << " deg";
  }
  EXPECT_GE(kept, 1) << "no scanned mode kept the plain iteration's fixed point";
}

}  // namespace
