// Monte-Carlo statistics of random mistuning (docs/theory/mistuning.md,
// "Statistics"): per-blade random factors on one or more properties, at a
// list of spreads, N samples each, at one or more operating points, alone
// or on top of an intentional pattern; per sample the least stable mode
// after frequency iteration, per spread the probability of flutter with
// its Wilson interval and the percentiles of mu_bar.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "analyses/analysis.hpp"
#include "analyses/cascade_modes.hpp"
#include "analyses/mistuning_statistics_random.hpp"
#include "analyses/mistuning_statistics_solver.hpp"
#include "analyses/mistuning_statistics_summary.hpp"
#include "model/distributed.hpp"
#include "model/parallel.hpp"
#include "model/strip_flow.hpp"
#include "plots/gnuplot.hpp"

// OpenBLAS splits a call over its own threads only when no other call is
// running, so with samples on several threads its rounding would depend on
// timing; one OpenBLAS thread per call keeps every sample bit-reproducible.
extern "C" void openblas_set_num_threads(int);

namespace astromic::analyses {

namespace {

using statistics::FactorLaw;
using statistics::SampleMode;

ParameterSpec spec(std::string name, ParameterType type, std::string unit,
                   std::optional<ParameterValue> value, std::optional<double> lo,
                   std::optional<double> hi, std::string description) {
  ParameterSpec s;
  s.name = std::move(name);
  s.type = type;
  s.unit = std::move(unit);
  s.default_value = std::move(value);
  s.minimum = lo;
  s.maximum = hi;
  s.description = std::move(description);
  return s;
}

std::vector<ParameterSpec> statistics_parameters() {
  using T = ParameterType;
  std::vector<ParameterSpec> p = mode_settings_parameters();
  p.push_back(spec("random_properties", T::string_array, "",
                   ParameterValue{std::vector<std::string>{"GJ"}}, {}, {},
                   "structural properties given an independent random factor per blade (the "
                   "structural model's names, e.g. GJ, EIxx, EIzz, mass)"));
  p.push_back(spec("random_frequency_families", T::string_array, "",
                   ParameterValue{std::vector<std::string>{}}, {}, {},
                   "mode families (flap, edge, torsion) whose frequencies get a random factor per "
                   "blade"));
  ParameterSpec d = spec("distribution", T::string, "", ParameterValue{std::string("normal")}, {},
                         {}, "distribution of the factors, mean 1");
  d.choices = {"normal", "truncated_normal", "uniform"};
  p.push_back(d);
  p.push_back(spec("truncation", T::real, "1", ParameterValue{3.0}, 0.1, 10.0,
                   "truncated_normal: factors within 1 +- truncation * spread"));
  p.push_back(spec("spreads", T::real_array, "1", ParameterValue{std::vector<double>{0.0, 0.01}},
                   0.0, 0.5,
                   "standard deviations (normal, truncated_normal) or half-widths (uniform) of "
                   "the factors"));
  p.push_back(spec("samples", T::integer, "1", ParameterValue{std::int64_t{100}}, 1.0, 1e7,
                   "samples per spread, operating point and pattern"));
  p.push_back(spec("seed", T::integer, "1", ParameterValue{std::int64_t{1}}, 0.0, 9.0e18,
                   "Philox key (with the spread and sample index: docs/theory/mistuning.md)"));
  ParameterSpec patterns =
      spec("intentional", T::string_array, "", ParameterValue{std::vector<std::string>{"tuned"}},
           {}, {}, "intentional patterns the random factors are put on: tuned, alternate");
  p.push_back(patterns);
  p.push_back(spec("intentional_property", T::string, "", ParameterValue{std::string("GJ")}, {}, {},
                   "property the alternate pattern scales"));
  p.push_back(spec("intentional_odd_scale", T::real, "1", ParameterValue{1.1}, 1e-3, 1e3,
                   "alternate: scale of blades s = 0, 2, 4, ..."));
  p.push_back(spec("intentional_even_scale", T::real, "1", ParameterValue{0.9}, 1e-3, 1e3,
                   "alternate: scale of blades s = 1, 3, 5, ..."));
  p.push_back(spec("rotor_speeds_rad_s", T::real_array, "rad/s",
                   ParameterValue{std::vector<double>{}}, 0.0, 1e5,
                   "operating points (with axial_machs, same length); empty: [operating_point]"));
  p.push_back(spec("axial_machs", T::real_array, "1", ParameterValue{std::vector<double>{}}, 0.0,
                   0.99, "axial Mach numbers of the operating points"));
  p.push_back(spec("sample", T::integer, "1", ParameterValue{std::int64_t{-1}}, -1.0, 9.0e18,
                   ">= 0: rerun only this unit of samples.csv as a plain stability run (exact "
                   "frequency iteration of every mode of interest)"));
  p.push_back(spec("verify_samples", T::integer, "1", ParameterValue{std::int64_t{0}}, 0.0, 1e6,
                   "also solve n units (spread evenly over the units) the exact way, report the "
                   "largest mu_bar difference and write verification.csv"));
  p.push_back(spec("max_unconverged_fraction", T::real, "1",
                   ParameterValue{statistics::kDefaultMaxUnconvergedFraction}, 0.0, 1.0,
                   "samples whose frequency iteration does not converge are counted and named, "
                   "never a number (P(flutter) over the converged ones); more than this share "
                   "of any (operating point, pattern, spread) group fails the run (exit 1); 0: "
                   "every unconverged sample is fatal"));
  p.push_back(spec("aero_table", T::boolean, "", ParameterValue{true}, {}, {},
                   "tabulate the aerodynamics in frequency once per operating point (false: "
                   "exact aerodynamics at every frequency)"));
  p.push_back(spec("aero_table_frequency_ratio", T::real_array, "1",
                   ParameterValue{std::vector<double>{0.85, 1.15}}, 0.01, 100.0,
                   "[min, max] of omega / omega0 covered by the table"));
  p.push_back(spec("aero_table_tolerance", T::real, "1", ParameterValue{1e-6}, 1e-12, 1e-2,
                   "interpolation error of each (strip, phase) coefficient, relative to max(1, "
                   "max |l|) of its case, at which the table stops refining"));
  return p;
}

struct Settings {
  CascadeModesSettings modes;
  std::vector<std::string> properties, families, patterns;
  FactorLaw law;
  std::vector<double> spreads;
  std::size_t samples = 0;
  std::uint64_t seed = 1;
  std::string intentional_property;
  double odd_scale = 1.1, even_scale = 0.9;
  std::vector<OperatingPoint> points;
  bool aero_table = true;
  double table_lo = 0.85, table_hi = 1.15, table_tolerance = 1e-6;
  std::int64_t rerun = -1;
  std::size_t verify = 0;
  double max_unconverged_fraction = statistics::kDefaultMaxUnconvergedFraction;
};

Settings read_settings(const model::Study& study) {
  const ParameterSet& p = study.analysis_parameters;
  Settings s;
  s.modes = read_mode_settings(p);
  s.properties = p.get_string_array("random_properties");
  s.families = p.get_string_array("random_frequency_families");
  for (const auto& f : s.families)
    if (f != "flap" && f != "edge" && f != "torsion")
      throw ParameterError("random_frequency_families",
                           "family '" + f + "' is not one of flap, edge, torsion");
  if (s.properties.empty() && s.families.empty())
    throw ParameterError("random_properties",
                         "give at least one random property or frequency family");
  const auto names = study.structure->property_names();
  for (const auto& prop : s.properties)
    if (std::find(names.begin(), names.end(), prop) == names.end())
      throw ParameterError("random_properties",
                           "property '" + prop + "' is not one of the structural model's");
  s.law.distribution = statistics::parse_distribution(p.get_string("distribution"));
  s.law.truncation = p.get_real("truncation");
  s.spreads = p.get_real_array("spreads");
  if (s.spreads.empty()) throw ParameterError("spreads", "give at least one spread");
  if (s.law.distribution == statistics::Distribution::uniform)
    for (double w : s.spreads)
      if (w >= 1.0) throw ParameterError("spreads", "uniform half-widths must be < 1");
  s.samples = static_cast<std::size_t>(p.get_int("samples"));
  s.seed = static_cast<std::uint64_t>(p.get_int("seed"));
  s.patterns = p.get_string_array("intentional");
  if (s.patterns.empty()) throw ParameterError("intentional", "give at least one pattern");
  for (const auto& name : s.patterns)
    if (name != "tuned" && name != "alternate")
      throw ParameterError("intentional", "pattern '" + name + "' is not one of tuned, alternate");
  s.intentional_property = p.get_string("intentional_property");
  if (std::find(names.begin(), names.end(), s.intentional_property) == names.end())
    throw ParameterError("intentional_property", "property '" + s.intentional_property +
                                                     "' is not one of the structural model's");
  s.odd_scale = p.get_real("intentional_odd_scale");
  s.even_scale = p.get_real("intentional_even_scale");
  const auto speeds = p.get_real_array("rotor_speeds_rad_s");
  const auto machs = p.get_real_array("axial_machs");
  if (speeds.size() != machs.size())
    throw ParameterError("axial_machs", "rotor_speeds_rad_s and axial_machs differ in length");
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    OperatingPoint op = *study.operating_point;
    op.rotor_speed_rad_s = speeds[i];
    op.axial_mach = machs[i];
    s.points.push_back(op);
  }
  if (s.points.empty()) s.points.push_back(*study.operating_point);
  s.aero_table = p.get_bool("aero_table");
  const auto ratio = p.get_real_array("aero_table_frequency_ratio");
  if (ratio.size() != 2 || !(ratio[1] > ratio[0]))
    throw ParameterError("aero_table_frequency_ratio", "give [min, max] with max > min");
  s.table_lo = ratio[0];
  s.table_hi = ratio[1];
  s.table_tolerance = p.get_real("aero_table_tolerance");
  s.rerun = p.get_int("sample");
  s.verify = static_cast<std::size_t>(p.get_int("verify_samples"));
  s.max_unconverged_fraction = p.get_real("max_unconverged_fraction");
  return s;
}

// Unit index u = ((point * patterns + pattern) * spreads + spread) * samples + sample.
struct Unit {
  std::size_t point = 0, pattern = 0, spread = 0, sample = 0;
};

Unit unit_of(std::size_t u, const Settings& s) {
  Unit unit;
  unit.sample = u % s.samples;
  u /= s.samples;
  unit.spread = u % s.spreads.size();
  u /= s.spreads.size();
  unit.pattern = u % s.patterns.size();
  unit.point = u / s.patterns.size();
  return unit;
}

std::size_t unit_count(const Settings& s) {
  return s.points.size() * s.patterns.size() * s.spreads.size() * s.samples;
}

// Random factors: property k of blade b is draw k N + b (properties, then
// frequency families). The same (spread, sample) draws the same factors for
// every pattern and operating point: the comparison is paired.
std::vector<double> factors_of(const Unit& unit, const Settings& s, int blades) {
  FactorLaw law = s.law;
  law.spread = s.spreads[unit.spread];
  const int count = static_cast<int>(s.properties.size() + s.families.size()) * blades;
  return statistics::sample_factors(s.seed, unit.spread, unit.sample, count, law);
}

std::vector<BladeModification> modifications_of(const Unit& unit, const std::vector<double>& f,
                                                const Settings& s, int blades) {
  std::vector<BladeModification> mods(static_cast<std::size_t>(blades));
  const bool alternate = s.patterns[unit.pattern] == "alternate";
  for (int b = 0; b < blades; ++b) {
    BladeModification& m = mods[static_cast<std::size_t>(b)];
    if (alternate)
      m.property_scale[s.intentional_property] = b % 2 == 0 ? s.odd_scale : s.even_scale;
    std::size_t k = 0;
    for (const auto& prop : s.properties) {
      const double x = f[k++ * static_cast<std::size_t>(blades) + static_cast<std::size_t>(b)];
      auto [it, fresh] = m.property_scale.emplace(prop, x);
      if (!fresh) it->second *= x;
    }
    for (const auto& fam : s.families)
      m.frequency_scale[fam] =
          f[k++ * static_cast<std::size_t>(blades) + static_cast<std::size_t>(b)];
    for (const auto& [name, scale] : m.property_scale)
      if (!(scale > 0.0))
        throw DomainError("blade " + std::to_string(b) + " drew " + name + " factor " +
                          std::to_string(scale) + " <= 0; reduce the spread or truncate");
    for (const auto& [name, scale] : m.frequency_scale)
      if (!(scale > 0.0))
        throw DomainError("blade " + std::to_string(b) + " drew " + name +
                          " frequency factor <= 0; reduce the spread or truncate");
  }
  return mods;
}

MistuningSymmetry symmetry_of(const Unit& unit, const Settings& s) {
  if (s.spreads[unit.spread] > 0.0) return MistuningSymmetry::general;
  return s.patterns[unit.pattern] == "alternate" ? MistuningSymmetry::alternate
                                                 : MistuningSymmetry::tuned;
}

std::vector<BladeMatrices> assemble(const model::Study& study, const OperatingPoint& op,
                                    const std::vector<BladeModification>& mods) {
  std::vector<BladeMatrices> blades;
  blades.reserve(mods.size());
  for (const auto& m : mods) blades.push_back(study.structure->assemble(op, m));
  return blades;
}

// The exact frequency-iterated solve (every mode of interest iterated with
// the configured aerodynamics, model::iterate_frequencies): the reference
// of the fast path, and the plain stability rerun of one sample.
struct ExactSolve {
  CascadeModesResult result;
};

CascadeModesResult exact_solve(const model::Study& study, const OperatingPoint& op, double omega0,
                               std::vector<BladeMatrices> blades, MistuningSymmetry symmetry,
                               const CascadeModesSettings& settings) {
  CascadeModesResult r;
  r.omega0_rad_s = omega0;
  r.cascade.blades = std::move(blades);
  r.cascade.symmetry = symmetry;
  const auto start =
      model::solve_cascade(study, r.cascade, op, omega0, omega0, &r.problem, nullptr, &r.strips);
  std::vector<CascadeEigenpair> chosen;
  for (const auto& pair : start) {
    const EigenSummary s = summarize(pair, r.problem, r.cascade.blades);
    const auto& fam = settings.selection.families;
    if (std::find(fam.begin(), fam.end(), to_string(s.family)) == fam.end()) continue;
    if (s.nu_bar < settings.selection.min_frequency_ratio ||
        s.nu_bar > settings.selection.max_frequency_ratio)
      continue;
    chosen.push_back(pair);
  }
  if (settings.frequency_iteration) {
    const auto iterated =
        model::iterate_frequencies(study, r.cascade, op, omega0, chosen, settings.iteration);
    for (const auto& m : iterated) {
      if (!m.converged && !settings.report_unconverged)
        throw ConvergenceError("frequency iteration did not converge (exact solve)");
      CascadeMode mode;
      mode.summary = summarize(m.pair, r.problem, r.cascade.blades);
      mode.iterations = m.iterations;
      mode.converged = m.converged;
      mode.omega_aero_rad_s = m.omega_aero_rad_s;
      r.modes.push_back(std::move(mode));
    }
  } else {
    for (const auto& pair : chosen) {
      CascadeMode mode;
      mode.summary = summarize(pair, r.problem, r.cascade.blades);
      mode.omega_aero_rad_s = omega0;
      r.modes.push_back(std::move(mode));
    }
  }
  std::sort(r.modes.begin(), r.modes.end(), [](const CascadeMode& a, const CascadeMode& b) {
    if (a.summary.ibpa_index != b.summary.ibpa_index)
      return a.summary.ibpa_index < b.summary.ibpa_index;
    return a.summary.nu_bar < b.summary.nu_bar;
  });
  double worst = -1e300;
  for (std::size_t i = 0; i < r.modes.size(); ++i)
    if (r.modes[i].converged && r.modes[i].summary.mu_bar > worst) {
      worst = r.modes[i].summary.mu_bar;
      r.least_stable = static_cast<int>(i);
    }
  return r;
}

struct SampleRecord {
  std::vector<double> factors;
  bool found = false, converged = false;
  double mu_bar = 0, damping_ratio = 0, frequency_hz = 0, ibpa_deg = 0, participation = 0;
  std::string family;
  std::int64_t modes_iterated = 0, exact_aero = 0;
  std::string failure;  ///< why the sample did not converge
  double prediction_error = 0.0;
};

std::string encode(const SampleRecord& r) {
  model::ByteWriter w;
  w.reals(r.factors).integer(r.found).integer(r.converged);
  w.real(r.mu_bar)
      .real(r.damping_ratio)
      .real(r.frequency_hz)
      .real(r.ibpa_deg)
      .real(r.participation);
  w.text(r.family).integer(r.modes_iterated).integer(r.exact_aero).text(r.failure);
  w.real(r.prediction_error);
  return w.take();
}

SampleRecord decode(const std::string& bytes) {
  model::ByteReader in(bytes);
  SampleRecord r;
  r.factors = in.reals();
  r.found = in.integer() != 0;
  r.converged = in.integer() != 0;
  r.mu_bar = in.real();
  r.damping_ratio = in.real();
  r.frequency_hz = in.real();
  r.ibpa_deg = in.real();
  r.participation = in.real();
  r.family = in.text();
  r.modes_iterated = in.integer();
  r.exact_aero = in.integer();
  r.failure = in.text();
  r.prediction_error = in.real();
  return r;
}

using statistics::percentile;
using statistics::wilson;

std::string n2s(double x) { return results::format_number(x); }

struct PointSetup {
  double omega0 = 0.0;
  std::unique_ptr<statistics::AeroTable> table;
  std::vector<double> reference_mu;  ///< per pattern: nominal pattern, exact solve
  std::vector<std::string> reference_family;
};

void run_rerun(AnalysisRun& run, const Settings& s, const std::vector<PointSetup>& setups) {
  const std::size_t u = static_cast<std::size_t>(s.rerun);
  if (u >= unit_count(s))
    throw ParameterError("sample", "sample " + std::to_string(u) + " is beyond the last unit " +
                                       std::to_string(unit_count(s) - 1));
  const int blades = run.study.structure->geometry().blade_count;
  const Unit unit = unit_of(u, s);
  const OperatingPoint& op = s.points[unit.point];
  const std::vector<double> f = factors_of(unit, s, blades);
  auto r = exact_solve(run.study, op, setups[unit.point].omega0,
                       assemble(run.study, op, modifications_of(unit, f, s, blades)),
                       symmetry_of(unit, s), s.modes);
  run.out.write_text("eigenvalues.csv", eigenvalues_csv(r).to_string());
  results::Json& j = run.results;
  results::Json which = results::Json::object();
  which.set("unit", static_cast<std::int64_t>(u));
  which.set("operating_point", static_cast<std::int64_t>(unit.point));
  which.set("pattern", s.patterns[unit.pattern]);
  which.set("spread", s.spreads[unit.spread]);
  which.set("spread_index", static_cast<std::int64_t>(unit.spread));
  which.set("sample", static_cast<std::int64_t>(unit.sample));
  which.set("seed", static_cast<std::int64_t>(s.seed));
  which.set("factors", results::Json::numbers(f));
  j.set("rerun", std::move(which));
  j.set("reference_frequency_rad_s", r.omega0_rad_s);
  j.set("eigenvalues", eigenvalues_json(r));
  if (r.least_stable >= 0) {
    const auto& m = r.modes[static_cast<std::size_t>(r.least_stable)];
    results::Json worst = results::Json::object();
    worst.set("mu_bar", m.summary.mu_bar);
    worst.set("frequency_hz", m.summary.frequency_hz);
    worst.set("ibpa_deg", m.summary.ibpa_deg);
    worst.set("family", to_string(m.summary.family));
    worst.set("participation_ratio",
              statistics::participation_ratio(m.summary.blade_participation));
    j.set("least_stable", std::move(worst));
    j.set("stable", m.summary.mu_bar <= 0.0);
  }
}

void write_plots(AnalysisRun& run, const Settings& s, const std::vector<SampleRecord>& records) {
  // P(flutter) against spread, the Wilson interval as a band.
  std::ostringstream data;
  const std::size_t curves = s.points.size() * s.patterns.size();
  for (std::size_t c = 0; c < curves; ++c) {
    data << "# curve " << c << ": spread_percent p_flutter wilson_low wilson_high\n";
    for (std::size_t k = 0; k < s.spreads.size(); ++k) {
      std::size_t flutter = 0, n = 0;
      for (std::size_t i = 0; i < s.samples; ++i) {
        const auto& r = records[(c * s.spreads.size() + k) * s.samples + i];
        if (!r.found || !r.converged) continue;
        ++n;
        if (r.mu_bar > 0.0) ++flutter;
      }
      const auto [lo, hi] = wilson(flutter, n);
      data << n2s(100.0 * s.spreads[k]) << " "
           << n2s(n ? static_cast<double>(flutter) / static_cast<double>(n) : 0.0) << " " << n2s(lo)
           << " " << n2s(hi) << "\n";
    }
    data << "\n\n";
  }
  run.out.write_text("p_flutter.dat", data.str());
  static const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd"};
  auto label = [&](std::size_t c) {
    std::string l = s.patterns[c % s.patterns.size()] + " + random";
    if (s.points.size() > 1) {
      std::ostringstream o;
      o.precision(4);
      o << l << ", " << s.points[c / s.patterns.size()].rotor_speed_rad_s << " rad/s";
      l = o.str();
    }
    return l;
  };
  std::ostringstream body;
  body << "set title "
       << plots::study_title(
              "Probability of flutter (" + std::to_string(s.samples) + " samples per point)",
              run.study)
       << "\nset xlabel 'random spread (" << statistics::to_string(s.law.distribution)
       << "), % of nominal'\nset ylabel 'P(flutter) (band: 95 % Wilson interval)'\n"
       << "set yrange [-0.02:1.02]\nset grid\nset key outside right top\n"
       << "set style fill transparent solid 0.2 noborder\nplot ";
  for (std::size_t c = 0; c < curves; ++c) {
    const char* colour = colours[c % 5];
    body << (c ? ", \\\n  " : "") << "'p_flutter.dat' index " << c
         << " using 1:3:4 with filledcurves lc rgb '" << colour << "' notitle, \\\n  "
         << "'p_flutter.dat' index " << c << " using 1:2 with linespoints lw 2 pt 7 lc rgb '"
         << colour << "' title " << plots::quoted(label(c));
  }
  body << "\n";
  if (const auto plot = plots::render(run.out.path(""), "p_flutter", body.str()); !plot.rendered)
    run.progress.report(plot.message);

  // Distribution of mu_bar: every sample, and the 5/50/95 percentiles.
  std::ostringstream points, bars;
  const double width = s.spreads.size() > 1 ? 100.0 * (s.spreads.back() - s.spreads.front()) /
                                                  static_cast<double>(s.spreads.size() - 1)
                                            : 1.0;
  for (std::size_t c = 0; c < curves; ++c) {
    const double offset =
        (static_cast<double>(c) - 0.5 * static_cast<double>(curves - 1)) * 0.18 * width;
    points << "# curve " << c << ": spread_percent(offset) mu_bar\n";
    bars << "# curve " << c << ": spread_percent(offset) p05 p50 p95\n";
    for (std::size_t k = 0; k < s.spreads.size(); ++k) {
      std::vector<double> mu;
      for (std::size_t i = 0; i < s.samples; ++i) {
        const auto& r = records[(c * s.spreads.size() + k) * s.samples + i];
        if (!r.found || !r.converged) continue;
        mu.push_back(r.mu_bar);
        points << n2s(100.0 * s.spreads[k] + offset) << " " << n2s(r.mu_bar) << "\n";
      }
      std::sort(mu.begin(), mu.end());
      if (!mu.empty())
        bars << n2s(100.0 * s.spreads[k] + offset) << " " << n2s(percentile(mu, 0.05)) << " "
             << n2s(percentile(mu, 0.5)) << " " << n2s(percentile(mu, 0.95)) << "\n";
    }
    points << "\n\n";
    bars << "\n\n";
  }
  run.out.write_text("mu_samples.dat", points.str());
  run.out.write_text("mu_percentiles.dat", bars.str());
  std::ostringstream dist;
  dist << "set title " << plots::study_title("Least stable mu_bar per sample", run.study)
       << "\nset xlabel 'random spread, % of nominal'\n"
       << "set ylabel 'least stable {/Symbol m} (> 0: flutter); bars: 5/50/95 %'\n"
       << "set grid\nset key outside right top\nset xzeroaxis lw 2 lc rgb '#444444'\nplot ";
  for (std::size_t c = 0; c < curves; ++c) {
    const char* colour = colours[c % 5];
    dist << (c ? ", \\\n  " : "") << "'mu_samples.dat' index " << c
         << " using 1:2 with points pt 7 ps 0.4 lc rgb '" << colour << "' title "
         << plots::quoted(label(c)) << ", \\\n  'mu_percentiles.dat' index " << c
         << " using 1:3:2:4 with yerrorbars lw 2 pt 5 ps 1.2 lc rgb '" << colour << "' notitle";
  }
  dist << "\n";
  if (const auto plot = plots::render(run.out.path(""), "mu_distribution", dist.str());
      !plot.rendered)
    run.progress.report(plot.message);
}

void run_statistics(AnalysisRun& run) {
  const Settings s = read_settings(run.study);
  model::Study& study = run.study;
  const int blades = study.structure->geometry().blade_count;
  for (const auto& name : s.patterns)
    if (name == "alternate" && blades % 2 != 0)
      throw ParameterError("intentional", "alternate needs an even blade count");

  // Per operating point: omega0, the aero table, and each pattern's
  // nominal (no random factors) least stable mode by the exact solve.
  std::vector<PointSetup> setups(s.points.size());
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    const OperatingPoint& op = s.points[k];
    PointSetup& setup = setups[k];
    setup.omega0 = s.modes.reference_frequency_rad_s ? *s.modes.reference_frequency_rad_s
                                                     : first_torsion_frequency(study, op);
    if (s.rerun >= 0) continue;
    if (s.aero_table) {
      run.progress.report("mistuning_statistics: tabulating the aerodynamics");
      const BladeMatrices nominal = study.structure->assemble(op, BladeModification{});
      setup.table = std::make_unique<statistics::AeroTable>(
          study, nominal, op, blades, s.table_lo * setup.omega0, s.table_hi * setup.omega0,
          s.table_tolerance, study.threads);
      std::ostringstream o;
      o << "mistuning_statistics: aero table " << setup.table->cases() << " cases, "
        << setup.table->resonances() << " resonances, " << setup.table->pieces() << " pieces, "
        << setup.table->evaluations() << " evaluations, exact share "
        << setup.table->rough_fraction() << ", error estimate " << setup.table->error_estimate();
      run.progress.report(o.str());
    }
    for (std::size_t p = 0; p < s.patterns.size(); ++p) {
      Unit unit{k, p, 0, 0};
      Settings nominal = s;
      nominal.spreads = {0.0};
      const auto r = exact_solve(
          study, op, setup.omega0,
          assemble(
              study, op,
              modifications_of(unit,
                               std::vector<double>(
                                   s.properties.size() * blades + s.families.size() * blades, 1.0),
                               s, blades)),
          symmetry_of(unit, nominal), s.modes);
      setup.reference_mu.push_back(
          r.least_stable >= 0 ? r.modes[static_cast<std::size_t>(r.least_stable)].summary.mu_bar
                              : std::nan(""));
      setup.reference_family.push_back(
          r.least_stable >= 0
              ? to_string(r.modes[static_cast<std::size_t>(r.least_stable)].summary.family)
              : "");
    }
  }
  if (s.rerun >= 0) {
    run_rerun(run, s, setups);
    return;
  }

  openblas_set_num_threads(1);
  statistics::SampleSolveSettings solve_settings;
  solve_settings.modes = s.modes;
  // An unconverged sample is counted and named (max_unconverged_fraction),
  // not the end of the run.
  solve_settings.modes.report_unconverged = true;
  const std::size_t count = unit_count(s);
  run.progress.report("mistuning_statistics: " + std::to_string(count) + " samples");
  const auto started = std::chrono::steady_clock::now();
  // Progress over this process's block of the units (all of them without MPI).
  std::atomic<long> samples_done{0};
  const long share = static_cast<long>((count + model::world_size() - 1) / model::world_size());
  auto task = [&](std::size_t u) {
    const Unit unit = unit_of(u, s);
    const OperatingPoint& op = s.points[unit.point];
    SampleRecord r;
    r.factors = factors_of(unit, s, blades);
    statistics::SampleMode mode;
    try {
      mode = statistics::least_stable_mode(
          study, op, setups[unit.point].omega0,
          assemble(study, op, modifications_of(unit, r.factors, s, blades)), symmetry_of(unit, s),
          setups[unit.point].table.get(), solve_settings);
    } catch (const ConvergenceError& e) {
      mode.found = true;
      mode.converged = false;
      mode.failure = e.what();
    }
    r.found = mode.found;
    r.converged = mode.converged;
    r.failure = mode.converged ? "" : mode.failure;
    r.mu_bar = mode.summary.mu_bar;
    r.damping_ratio = mode.summary.damping_ratio;
    r.frequency_hz = mode.summary.frequency_hz;
    r.ibpa_deg = mode.summary.ibpa_deg;
    r.participation = mode.participation_ratio;
    r.family = mode.found ? to_string(mode.summary.family) : "";
    r.modes_iterated = mode.modes_iterated;
    r.exact_aero = mode.exact_aero_evaluations;
    r.prediction_error = mode.largest_prediction_error;
    run.progress.step("mistuning_statistics: samples", ++samples_done, share);
    return encode(r);
  };
  auto describe = [&](std::size_t u) {
    const Unit unit = unit_of(u, s);
    std::ostringstream o;
    o << "operating point " << unit.point << ", pattern " << s.patterns[unit.pattern] << ", spread "
      << s.spreads[unit.spread] << ", sample " << unit.sample;
    return o.str();
  };
  // Units in parallel; the aero builder's own threads stay single then.
  const auto bytes = model::distributed_for(count, study.threads, task, describe);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::vector<SampleRecord> records;
  records.reserve(bytes.size());
  for (const auto& b : bytes) records.push_back(decode(b));

  // samples.csv
  results::CsvTable samples;
  samples.columns = {"unit",
                     "operating_point",
                     "rotor_speed_rad_s",
                     "axial_mach",
                     "pattern",
                     "spread_index",
                     "spread",
                     "sample",
                     "seed",
                     "converged",
                     "mu_bar",
                     "damping_ratio",
                     "frequency_hz",
                     "ibpa_deg",
                     "family",
                     "participation_ratio"};
  for (const auto& prop : s.properties)
    for (int b = 1; b <= blades; ++b)
      samples.columns.push_back(prop + "_factor_" + std::to_string(b));
  for (const auto& fam : s.families)
    for (int b = 1; b <= blades; ++b)
      samples.columns.push_back(fam + "_frequency_factor_" + std::to_string(b));
  std::int64_t iterated = 0, exact_aero = 0;
  double prediction_error = 0.0;
  for (std::size_t u = 0; u < records.size(); ++u) {
    const Unit unit = unit_of(u, s);
    const auto& r = records[u];
    iterated += r.modes_iterated;
    exact_aero += r.exact_aero;
    prediction_error = std::max(prediction_error, r.prediction_error);
    const OperatingPoint& op = s.points[unit.point];
    // An unconverged sample is never a number (its row says converged = false).
    const bool ok = r.found && r.converged;
    std::vector<std::string> row = {std::to_string(u),
                                    std::to_string(unit.point),
                                    n2s(op.rotor_speed_rad_s),
                                    n2s(op.axial_mach),
                                    s.patterns[unit.pattern],
                                    std::to_string(unit.spread),
                                    n2s(s.spreads[unit.spread]),
                                    std::to_string(unit.sample),
                                    std::to_string(s.seed),
                                    r.found && r.converged ? "true" : "false",
                                    ok ? n2s(r.mu_bar) : "",
                                    ok ? n2s(r.damping_ratio) : "",
                                    ok ? n2s(r.frequency_hz) : "",
                                    ok ? n2s(r.ibpa_deg) : "",
                                    ok ? r.family : "",
                                    ok ? n2s(r.participation) : ""};
    for (double f : r.factors) row.push_back(n2s(f));
    samples.add_row(std::move(row));
  }
  run.out.write_text("samples.csv", samples.to_string());

  // statistics.csv and results.json
  results::CsvTable table;
  table.columns = {
      "operating_point", "rotor_speed_rad_s", "axial_mach",    "pattern",     "spread_index",
      "spread",          "samples",           "converged",     "unconverged", "flutter_count",
      "p_flutter",       "wilson_low",        "wilson_high",   "mu_bar_mean", "mu_bar_p05",
      "mu_bar_p50",      "mu_bar_p95",        "mu_bar_nominal"};
  results::Json stats = results::Json::array();
  std::vector<std::string> unconverged_lines;
  std::string fatal;
  for (std::size_t k = 0; k < s.points.size(); ++k)
    for (std::size_t p = 0; p < s.patterns.size(); ++p)
      for (std::size_t j = 0; j < s.spreads.size(); ++j) {
        std::vector<statistics::SampleOutcome> outcomes;
        std::string units;
        for (std::size_t i = 0; i < s.samples; ++i) {
          const std::size_t u =
              ((k * s.patterns.size() + p) * s.spreads.size() + j) * s.samples + i;
          const auto& r = records[u];
          if (!r.found) continue;  // no mode of interest: not a sample of the statistics
          outcomes.push_back({r.converged, r.mu_bar});
          if (!r.converged) {
            unconverged_lines.push_back("unit " + std::to_string(u) + " (" + describe(u) +
                                        "): " + r.failure);
            units += (units.empty() ? "units " : ", ") + std::to_string(u);
          }
        }
        const statistics::SampleSummary sum = statistics::summarize_samples(outcomes);
        const OperatingPoint& op = s.points[k];
        if (fatal.empty()) {
          try {
            statistics::check_unconverged(sum, s.max_unconverged_fraction,
                                          "operating point " + std::to_string(k) + ", pattern " +
                                              s.patterns[p] + ", spread " + n2s(s.spreads[j]),
                                          units);
          } catch (const ConvergenceError& e) {
            fatal = e.what();
          }
        }
        table.add_row({std::to_string(k), n2s(op.rotor_speed_rad_s), n2s(op.axial_mach),
                       s.patterns[p], std::to_string(j), n2s(s.spreads[j]),
                       std::to_string(s.samples), std::to_string(sum.converged),
                       std::to_string(sum.unconverged), std::to_string(sum.flutter),
                       n2s(sum.p_flutter), n2s(sum.wilson_low), n2s(sum.wilson_high),
                       n2s(sum.mu_mean), n2s(sum.mu_p05), n2s(sum.mu_p50), n2s(sum.mu_p95),
                       n2s(setups[k].reference_mu[p])});
        results::Json e = results::Json::object();
        e.set("operating_point", static_cast<std::int64_t>(k));
        e.set("pattern", s.patterns[p]);
        e.set("spread", s.spreads[j]);
        e.set("samples", static_cast<std::int64_t>(s.samples));
        statistics::add_counts(e, sum);
        e.set("mu_bar_mean", sum.mu_mean);
        e.set("mu_bar_percentiles_5_50_95",
              results::Json::numbers({sum.mu_p05, sum.mu_p50, sum.mu_p95}));
        e.set("mu_bar_nominal", setups[k].reference_mu[p]);
        stats.push(std::move(e));
      }
  if (!fatal.empty()) {
    for (const auto& line : unconverged_lines) run.progress.warn("mistuning_statistics: " + line);
    throw ConvergenceError(fatal);
  }
  run.out.write_text("statistics.csv", table.to_string());

  results::Json& j = run.results;
  results::Json scheme = results::Json::object();
  scheme.set("generator", "Philox4x64-10 (Random123)");
  scheme.set("key", "[seed, 0x617374726f6d6963]");
  scheme.set("counter", "[spread_index, sample, draw / 4, 0]; draw = property * N + blade");
  scheme.set("uniform", "((word >> 12) + 0.5) * 2^-52");
  scheme.set("distribution", statistics::to_string(s.law.distribution));
  scheme.set("seed", static_cast<std::int64_t>(s.seed));
  if (s.law.distribution == statistics::Distribution::truncated_normal)
    scheme.set("truncation", s.law.truncation);
  j.set("random_stream", std::move(scheme));
  results::Json points = results::Json::array();
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    results::Json pt = results::Json::object();
    pt.set("rotor_speed_rad_s", s.points[k].rotor_speed_rad_s);
    pt.set("axial_mach", s.points[k].axial_mach);
    pt.set("tip_relative_mach",
           model::tip_relative_mach(s.points[k], study.structure->geometry().tip_radius_m));
    pt.set("reference_frequency_rad_s", setups[k].omega0);
    results::Json nominal = results::Json::object();
    for (std::size_t p = 0; p < s.patterns.size(); ++p)
      nominal.set(s.patterns[p], setups[k].reference_mu[p]);
    pt.set("nominal_least_stable_mu_bar", std::move(nominal));
    if (setups[k].table) {
      results::Json t = results::Json::object();
      t.set("cases", setups[k].table->cases());
      t.set("resonances", setups[k].table->resonances());
      t.set("pieces", setups[k].table->pieces());
      t.set("aero_evaluations", setups[k].table->evaluations());
      t.set("rough_fraction", setups[k].table->rough_fraction());
      t.set("frequency_range_rad_s",
            results::Json::numbers({setups[k].table->lo(), setups[k].table->hi()}));
      t.set("error_estimate", setups[k].table->error_estimate());
      pt.set("aero_table", std::move(t));
    }
    points.push(std::move(pt));
  }
  j.set("operating_points", std::move(points));
  j.set("random_properties", results::Json::array());
  results::Json props = results::Json::array();
  for (const auto& prop : s.properties) props.push(prop);
  j.set("random_properties", std::move(props));
  results::Json fams = results::Json::array();
  for (const auto& fam : s.families) fams.push(fam);
  j.set("random_frequency_families", std::move(fams));
  j.set("units", static_cast<std::int64_t>(count));
  j.set("modes_iterated", iterated);
  j.set("aero_evaluations_outside_table", exact_aero);
  j.set("largest_prediction_error", prediction_error);
  j.set("statistics", std::move(stats));
  // results.json "converged" / "unconverged" (one line per unconverged
  // sample, also on stderr).
  record_convergence(run, unconverged_lines);

  if (s.verify > 0) {
    // The fast path against the exact frequency-iterated solve, units spread
    // evenly over patterns and spreads, solved in parallel like the samples.
    const std::size_t n = std::min(s.verify, count);
    auto verified_unit = [&](std::size_t v) { return v * count / n; };
    auto exact_task = [&](std::size_t v) {
      const std::size_t u = verified_unit(v);
      const Unit unit = unit_of(u, s);
      const OperatingPoint& op = s.points[unit.point];
      const auto r =
          exact_solve(study, op, setups[unit.point].omega0,
                      assemble(study, op, modifications_of(unit, records[u].factors, s, blades)),
                      symmetry_of(unit, s), s.modes);
      model::ByteWriter w;
      w.integer(r.least_stable >= 0);
      w.real(r.least_stable >= 0 ? r.modes[static_cast<std::size_t>(r.least_stable)].summary.mu_bar
                                 : 0.0);
      return w.take();
    };
    auto exact_describe = [&](std::size_t v) {
      return "verification of " + describe(verified_unit(v));
    };
    const auto exact = model::distributed_for(n, study.threads, exact_task, exact_describe);
    double worst = 0.0;
    std::size_t worst_unit = 0, compared = 0;
    results::CsvTable check;
    check.columns = {"unit",        "pattern",      "spread",    "sample",
                     "mu_bar_fast", "mu_bar_exact", "difference"};
    for (std::size_t v = 0; v < n; ++v) {
      const std::size_t u = verified_unit(v);
      model::ByteReader in(exact[v]);
      const bool found = in.integer() != 0;
      const double mu = in.real();
      if (!found || !records[u].found || !records[u].converged) continue;
      ++compared;
      const double d = records[u].mu_bar - mu;
      const Unit unit = unit_of(u, s);
      check.add_row({std::to_string(u), s.patterns[unit.pattern], n2s(s.spreads[unit.spread]),
                     std::to_string(unit.sample), n2s(records[u].mu_bar), n2s(mu), n2s(d)});
      if (std::abs(d) >= worst) {
        worst = std::abs(d);
        worst_unit = u;
      }
    }
    run.out.write_text("verification.csv", check.to_string());
    results::Json v = results::Json::object();
    v.set("units", static_cast<std::int64_t>(n));
    v.set("compared", static_cast<std::int64_t>(compared));
    v.set("max_abs_mu_bar_difference", worst);
    v.set("worst_unit", static_cast<std::int64_t>(worst_unit));
    j.set("verification", std::move(v));
  }
  std::ostringstream timing;
  timing << "mistuning_statistics: " << count << " samples in " << seconds << " s ("
         << static_cast<double>(count) / std::max(seconds, 1e-9) << " per second)";
  run.progress.report(timing.str());
  write_plots(run, s, records);
}

}  // namespace

AnalysisEntry mistuning_statistics_analysis() {
  AnalysisEntry entry;
  entry.definition.name = "mistuning_statistics";
  entry.definition.description =
      "Monte-Carlo random mistuning: P(flutter) and mu_bar percentiles against spread, alone or "
      "on an intentional pattern";
  entry.definition.parameters = statistics_parameters();
  entry.definition.needs_operating_point = true;
  entry.definition.needs_aero = true;
  entry.run = run_statistics;
  return entry;
}

}  // namespace astromic::analyses
