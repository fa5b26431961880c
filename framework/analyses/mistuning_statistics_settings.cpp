// The mistuning_statistics section: its parameter table and the settings
// read from it, checked beyond the table (names of properties and
// families, patterns, spreads, operating points).
#include <algorithm>

#include "analyses/mistuning_statistics_run.hpp"

namespace astromic::analyses::statistics_run {

std::vector<ParameterSpec> statistics_parameters() {
  using T = ParameterType;
  std::vector<ParameterSpec> p = mode_settings_parameters();
  p.push_back(
      parameter_spec("random_properties", T::string_array, "",
                     ParameterValue{std::vector<std::string>{"GJ"}}, {}, {},
                     "structural properties given an independent random factor per blade (the "
                     "structural model's names, e.g. GJ, EIxx, EIzz, mass)"));
  p.push_back(parameter_spec(
      "random_frequency_families", T::string_array, "", ParameterValue{std::vector<std::string>{}},
      {}, {},
      "mode families (flap, edge, torsion) whose frequencies get a random factor per "
      "blade"));
  ParameterSpec d =
      parameter_spec("distribution", T::string, "", ParameterValue{std::string("normal")}, {}, {},
                     "distribution of the factors, mean 1");
  d.choices = {"normal", "truncated_normal", "uniform"};
  p.push_back(d);
  p.push_back(parameter_spec("truncation", T::real, "1", ParameterValue{3.0}, 0.1, 10.0,
                             "truncated_normal: factors within 1 +- truncation * spread"));
  p.push_back(parameter_spec(
      "spreads", T::real_array, "1", ParameterValue{std::vector<double>{0.0, 0.01}}, 0.0, 0.5,
      "standard deviations (normal, truncated_normal) or half-widths (uniform) of "
      "the factors"));
  p.push_back(parameter_spec("samples", T::integer, "1", ParameterValue{std::int64_t{100}}, 1.0,
                             1e7, "samples per spread, operating point and pattern"));
  p.push_back(
      parameter_spec("seed", T::integer, "1", ParameterValue{std::int64_t{1}}, 0.0, 9.0e18,
                     "Philox key (with the spread and sample index: docs/theory/mistuning.md)"));
  ParameterSpec patterns = parameter_spec(
      "intentional", T::string_array, "", ParameterValue{std::vector<std::string>{"tuned"}}, {}, {},
      "intentional patterns the random factors are put on: tuned, alternate");
  p.push_back(patterns);
  p.push_back(parameter_spec("intentional_property", T::string, "",
                             ParameterValue{std::string("GJ")}, {}, {},
                             "property the alternate pattern scales"));
  p.push_back(parameter_spec("intentional_odd_scale", T::real, "1", ParameterValue{1.1}, 1e-3, 1e3,
                             "alternate: scale of blades s = 0, 2, 4, ..."));
  p.push_back(parameter_spec("intentional_even_scale", T::real, "1", ParameterValue{0.9}, 1e-3, 1e3,
                             "alternate: scale of blades s = 1, 3, 5, ..."));
  p.push_back(parameter_spec(
      "rotor_speeds_rad_s", T::real_array, "rad/s", ParameterValue{std::vector<double>{}}, 0.0, 1e5,
      "operating points (with axial_machs, same length); empty: [operating_point]"));
  p.push_back(parameter_spec("axial_machs", T::real_array, "1",
                             ParameterValue{std::vector<double>{}}, 0.0, 0.99,
                             "axial Mach numbers of the operating points"));
  p.push_back(
      parameter_spec("sample", T::integer, "1", ParameterValue{std::int64_t{-1}}, -1.0, 9.0e18,
                     ">= 0: rerun only this unit of samples.csv as a plain stability run (exact "
                     "frequency iteration of every mode of interest)"));
  p.push_back(
      parameter_spec("verify_samples", T::integer, "1", ParameterValue{std::int64_t{0}}, 0.0, 1e6,
                     "also solve n units (spread evenly over the units) the exact way, report the "
                     "largest mu_bar difference and write verification.csv"));
  p.push_back(
      parameter_spec("max_unconverged_fraction", T::real, "1",
                     ParameterValue{statistics::kDefaultMaxUnconvergedFraction}, 0.0, 1.0,
                     "samples whose frequency iteration does not converge are counted and named, "
                     "never a number (P(flutter) over the converged ones); more than this share "
                     "of any (operating point, pattern, spread) group fails the run (exit 1); 0: "
                     "every unconverged sample is fatal"));
  p.push_back(
      parameter_spec("aero_table", T::boolean, "", ParameterValue{true}, {}, {},
                     "tabulate the aerodynamics in frequency once per operating point (false: "
                     "exact aerodynamics at every frequency)"));
  p.push_back(parameter_spec("aero_table_frequency_ratio", T::real_array, "1",
                             ParameterValue{std::vector<double>{0.85, 1.15}}, 0.01, 100.0,
                             "[min, max] of omega / omega0 covered by the table"));
  p.push_back(
      parameter_spec("aero_table_tolerance", T::real, "1", ParameterValue{1e-6}, 1e-12, 1e-2,
                     "interpolation error of each (strip, phase) coefficient, relative to max(1, "
                     "max |l|) of its case, at which the table stops refining"));
  return p;
}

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

}  // namespace astromic::analyses::statistics_run
