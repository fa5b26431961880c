// The `mistuning_design` analysis' parameter table (docs/theory/
// sensitivities.md, section 7; the run is in mistuning_design.cpp).
#include "analyses/mistuning_design.hpp"
#include "analyses/mistuning_statistics_summary.hpp"

namespace astromic::analyses {

AnalysisEntry mistuning_design_analysis() {
  AnalysisEntry entry;
  entry.definition.name = "mistuning_design";
  entry.definition.description =
      "intentional mistuning by gradient-based nonlinear programming (NLopt) with the "
      "eigenvalue sensitivities: max_margin (A) or min_mistuning (B, Crawley & Hall)";
  entry.definition.parameters = mode_settings_parameters();
  auto add = [&](ParameterSpec spec) { entry.definition.parameters.push_back(std::move(spec)); };
  add({"problem",
       ParameterType::string,
       "",
       ParameterValue{std::string("max_margin")},
       {},
       {},
       {"max_margin", "min_mistuning"},
       "max_margin: maximise min(-mu_bar) subject to |delta_b| <= delta_max; min_mistuning: "
       "minimise the size of delta subject to mu_bar <= -margin"});
  add({"parameter",
       ParameterType::string,
       "",
       ParameterValue{std::string("GJ")},
       {},
       {},
       {},
       "the per-blade quantity: a structural property (scale) or frequency:FAMILY"});
  add({"delta_max",
       ParameterType::real_array,
       "1",
       ParameterValue{std::vector<double>{0.05}},
       0.0,
       0.5,
       {},
       "bound on |delta_b| (relative change of the property); one design per value"});
  add({"zero_mean",
       ParameterType::boolean,
       "",
       ParameterValue{false},
       {},
       {},
       {},
       "constrain the mean of delta to zero"});
  add({"margin",
       ParameterType::real,
       "1",
       ParameterValue{0.0},
       -1.0,
       1.0,
       {},
       "min_mistuning: required -mu_bar of every mode of interest"});
  add({"size",
       ParameterType::string,
       "",
       ParameterValue{std::string("max")},
       {},
       {},
       {"max", "rms"},
       "min_mistuning: the size minimised, max |delta_b| or rms"});
  add({"algorithm",
       ParameterType::string,
       "",
       ParameterValue{std::string("LD_SLSQP")},
       {},
       {},
       {"LD_SLSQP", "LD_MMA"},
       "NLopt algorithm (gradient-based)"});
  add({"max_evaluations",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{30}},
       1.0,
       10000.0,
       {},
       "full frequency-iterated evaluations per start"});
  add({"random_starts",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{1}},
       0.0,
       100.0,
       {},
       "random start patterns besides the alternate one(s)"});
  add({"blade_types",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{0}},
       0.0,
       9.0,
       {},
       "k > 0 (problem A): also the best design with k blade types (each blade one of k values): "
       "assignments enumerated and screened, the values of the best optimised, verified by a "
       "full run; 0: continuous only"});
  add({"type_period_max",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{8}},
       1.0,
       1000.0,
       {},
       "blade_types: assignments periodic with a period dividing the blade count up to this"});
  add({"type_candidates",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{3}},
       1.0,
       100.0,
       {},
       "blade_types: best screened assignments whose values are optimised"});
  add({"boundary_speed_range_rad_s",
       ParameterType::real_array,
       "rad/s",
       ParameterValue{std::vector<double>{}},
       0.0,
       1e5,
       {},
       "[min, max]: the sustained flutter boundary in rotor speed at the design axial Mach of the "
       "unmistuned cascade, each optimum and the alternate pattern of its size; empty: not done"});
  add({"boundary_scan_points",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{6}},
       2.0,
       1000.0,
       {},
       "boundary: initial samples of the speed line (as flutter_boundary's scan_points)"});
  add({"boundary_tolerance",
       ParameterType::real,
       "1",
       ParameterValue{1e-3},
       1e-10,
       0.1,
       {},
       "boundary: relative width of a final bracket (as flutter_boundary's tolerance)"});
  add({"boundary_sustained_width",
       ParameterType::real,
       "1",
       ParameterValue{0.04},
       0.0,
       1.0,
       {},
       "boundary: fraction of the range an unstable interval needs to be sustained"});
  add({"boundary_least_stable_only",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{4}},
       0.0,
       1000.0,
       {},
       "boundary: least stable modes iterated at a time per sample (0: all)"});
  add({"robustness_spreads",
       ParameterType::real_array,
       "1",
       ParameterValue{std::vector<double>{}},
       0.0,
       0.2,
       {},
       "standard deviations of a random normal factor on robustness_property per blade, on top "
       "of each optimum and the alternate pattern of its size; empty: not done"});
  add({"robustness_samples",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{20}},
       1.0,
       1e6,
       {},
       "robustness: samples per pattern and spread"});
  add({"robustness_property",
       ParameterType::string,
       "",
       ParameterValue{std::string("")},
       {},
       {},
       {},
       "robustness: the structural property scattered (empty: the design parameter, else GJ)"});
  add({"robustness_seed",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{1}},
       0.0,
       9.0e18,
       {},
       "robustness: Philox key (as mistuning_statistics' seed)"});
  add({"robustness_max_unconverged_fraction",
       ParameterType::real,
       "1",
       ParameterValue{statistics::kDefaultMaxUnconvergedFraction},
       0.0,
       1.0,
       {},
       "robustness: unconverged samples are counted (never a number); more than this share of "
       "any pattern and spread fails the run (as mistuning_statistics' max_unconverged_fraction)"});
  add({"modes_per_point",
       ParameterType::integer,
       "1",
       ParameterValue{std::int64_t{4}},
       1.0,
       100.0,
       {},
       "least stable modes per operating point that enter as constraints"});
  add({"extra_operating_points",
       ParameterType::real_array,
       "",
       ParameterValue{std::vector<double>{}},
       {},
       {},
       {},
       "further operating points [rotor_speed_rad_s, axial_mach, ...] (pairs)"});
  entry.definition.needs_operating_point = true;
  entry.definition.needs_aero = true;
  entry.run = design::run_mistuning_design;
  return entry;
}

}  // namespace astromic::analyses
