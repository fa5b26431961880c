// `astromic coefficients`: the four cascade coefficients of any aero plugin,
// for one case or a sweep of one input (CSV + plot).
#include <astromic/aero_model.hpp>
#include <boost/program_options.hpp>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include "cli/commands.hpp"
#include "config/config_document.hpp"
#include "loader/create_aero_model.hpp"
#include "loader/plugin_registry.hpp"
#include "model/aero_matrices.hpp"
#include "plots/gnuplot.hpp"
#include "results/json.hpp"
#include "results/results_writer.hpp"

namespace astromic::cli {

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace {

struct Input {
  const char* option;
  const char* column;
  std::string text;
  std::vector<double> values;
};

// "x" or "start:stop:step" (stop included when on the grid).
bool parse_values(Input& input, std::string& error) {
  const std::string& t = input.text;
  std::vector<double> parts;
  std::size_t start = 0;
  try {
    while (true) {
      const auto colon = t.find(':', start);
      std::size_t used = 0;
      const std::string piece = t.substr(start, colon == std::string::npos ? colon : colon - start);
      parts.push_back(std::stod(piece, &used));
      if (used != piece.size()) throw std::invalid_argument(piece);
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
  } catch (const std::exception&) {
    error = std::string("--") + input.option + " '" + t + "' is not a number or START:STOP:STEP";
    return false;
  }
  if (parts.size() == 1) {
    input.values = parts;
    return true;
  }
  if (parts.size() != 3 || !(parts[2] > 0) || parts[1] < parts[0]) {
    error = std::string("--") + input.option +
            " sweep must be START:STOP:STEP with STEP > 0 and STOP >= START";
    return false;
  }
  const long count = std::lround(std::floor((parts[1] - parts[0]) / parts[2] + 1e-9)) + 1;
  if (count > 100000) {
    error = std::string("--") + input.option + " sweep has more than 100000 points";
    return false;
  }
  for (long i = 0; i < count; ++i) input.values.push_back(parts[0] + i * parts[2]);
  return true;
}

std::string number(double x) { return results::format_number(x); }

// What every aero case must satisfy whatever the plugin (its own domain is
// checked by AeroModel::check): finite numbers, M >= 0, k > 0, s/c > 0,
// |stagger| < 90 deg. Returns "" or the option, its value and allowed range.
std::string physical_range_error(const Input& input) {
  struct Range {
    const char* option;
    double lo, hi;
    bool lo_open, hi_open;
    const char* text;
  };
  constexpr double inf = std::numeric_limits<double>::infinity();
  static const Range ranges[] = {{"mach", 0.0, inf, false, true, "[0, inf)"},
                                 {"reduced-frequency", 0.0, inf, true, true, "(0, inf)"},
                                 {"gap-chord", 0.0, inf, true, true, "(0, inf)"},
                                 {"stagger-deg", -90.0, 90.0, true, true, "(-90, 90) deg"},
                                 {"ibpa-deg", -inf, inf, true, true, "finite numbers"},
                                 {"pivot", -inf, inf, true, true, "finite numbers"}};
  for (const Range& r : ranges) {
    if (std::string(r.option) != input.option) continue;
    for (double x : input.values) {
      const bool ok = std::isfinite(x) && (r.lo_open ? x > r.lo : x >= r.lo) &&
                      (r.hi_open ? x < r.hi : x <= r.hi);
      if (!ok) {
        std::ostringstream value;
        value << x;  // "nan", "inf" as the user wrote them
        return std::string("--") + input.option + " " + value.str() +
               " is outside the allowed range " + r.text;
      }
    }
  }
  return "";
}

}  // namespace

int command_coefficients(const std::vector<std::string>& args, const std::string& command_line) {
  std::string aero_name, output;
  std::vector<std::string> params;
  bool json = false, force = false, help = false;
  std::vector<Input> inputs = {
      {"mach", "mach", "", {}},           {"reduced-frequency", "reduced_frequency", "", {}},
      {"gap-chord", "gap_chord", "", {}}, {"stagger-deg", "stagger_deg", "0", {}},
      {"ibpa-deg", "ibpa_deg", "", {}},   {"pivot", "pivot", "0", {}}};
  po::options_description desc("astromic coefficients options");
  desc.add_options()("help", po::bool_switch(&help), "this text")(
      "aero", po::value(&aero_name)->required(),
      "aero plugin name (astromic plugins --kind aero_model)");
  for (auto& in : inputs) {
    desc.add_options()(in.option, po::value(&in.text),
                       in.text.empty() ? "value or START:STOP:STEP (required)"
                                       : "value or START:STOP:STEP (default 0)");
  }
  desc.add_options()("param", po::value(&params)->composing(),
                     "plugin parameter KEY=VALUE (TOML value), repeatable")(
      "json", po::bool_switch(&json), "print JSON instead of a table")(
      "output,o", po::value(&output), "folder for the sweep's CSV and plot")(
      "force", po::bool_switch(&force), "replace an existing output folder");
  try {
    po::variables_map vm;
    po::store(
        po::command_line_parser(args)
            .options(desc)
            .style(po::command_line_style::unix_style ^ po::command_line_style::allow_guessing)
            .run(),
        vm);
    if (vm.count("help") && vm["help"].as<bool>()) {
      std::cout << desc;
      return kExitOk;
    }
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "astromic coefficients: " << e.what() << "\n" << desc;
    return kExitUsage;
  }
  Input* sweep = nullptr;
  for (auto& in : inputs) {
    std::string error;
    if (in.text.empty()) {
      std::cerr << "astromic coefficients: --" << in.option << " is required\n";
      return kExitUsage;
    }
    if (!parse_values(in, error)) {
      std::cerr << "astromic coefficients: " << error << "\n";
      return kExitUsage;
    }
    if (const std::string range = physical_range_error(in); !range.empty()) {
      std::cerr << "astromic coefficients: " << range << "\n";
      return kExitUsage;
    }
    if (in.values.size() > 1) {
      if (sweep) {
        std::cerr << "astromic coefficients: sweep one input at a time (--" << sweep->option
                  << " and --" << in.option << " both are ranges)\n";
        return kExitUsage;
      }
      sweep = &in;
    }
  }

  plugins::PluginRegistry registry = plugins::make_registry({});
  std::shared_ptr<AeroModel> model;
  const plugins::PluginRecord* record = nullptr;
  try {
    record = &registry.require(aero_name, PluginKind::aero_model);
    std::string text;
    for (const auto& p : params) text += p + "\n";
    model = plugins::create_aero_model(registry, aero_name, text, "--param");
  } catch (const config::ConfigError& e) {
    for (const auto& issue : e.issues()) std::cerr << "error: " << format_issue(issue) << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "astromic coefficients: " << e.what() << "\n";
    return kExitUsage;
  }

  // All cases: the sweep varies one input, the others stay fixed.
  const std::size_t count = sweep ? sweep->values.size() : 1;
  std::vector<AeroCase> cases(count);
  for (std::size_t i = 0; i < count; ++i) {
    auto value = [&](int j) {
      return inputs[j].values.size() > 1 ? inputs[j].values[i] : inputs[j].values[0];
    };
    cases[i].mach = value(0);
    cases[i].reduced_frequency = value(1);
    cases[i].gap_chord = value(2);
    cases[i].stagger_rad = value(3) * std::numbers::pi / 180.0;
    cases[i].ibpa_rad = value(4) * std::numbers::pi / 180.0;
    cases[i].pivot = value(5);
  }
  // A case outside the plugin's domain is a bad input (exit 2, nothing
  // computed); a case inside it that fails to evaluate is a failure (exit 1).
  for (std::size_t i = 0; i < count; ++i) {
    if (std::string problem = model->check(cases[i]); !problem.empty()) {
      std::cerr << "astromic coefficients: " << problem;
      if (sweep) std::cerr << " (at --" << sweep->option << " " << number(sweep->values[i]) << ")";
      std::cerr << "\n";
      return kExitUsage;
    }
  }
  std::vector<AeroCoefficients> out(count);
  std::vector<std::string> failures(count);
  int failed = 0;
  for (std::size_t i = 0; i < count; ++i) {
    try {
      out[i] = model->coefficients(cases[i]);
      model::require_finite(out[i], record->descriptor.name, cases[i]);
    } catch (const std::exception& e) {
      failures[i] = e.what();
      ++failed;
    }
  }
  if (!sweep && failed) {
    std::cerr << "astromic coefficients: " << failures[0] << "\n";
    return kExitAnalysisFailed;
  }

  auto case_json = [&](std::size_t i) {
    results::Json j = results::Json::object();
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      j.set(inputs[k].column,
            inputs[k].values.size() > 1 ? inputs[k].values[i] : inputs[k].values[0]);
    }
    if (!failures[i].empty()) {
      j.set("error", failures[i]);
      return j;
    }
    auto pair = [](std::complex<double> z) { return results::Json::numbers({z.real(), z.imag()}); };
    j.set("l_hh", pair(out[i].l_hh));
    j.set("l_ha", pair(out[i].l_ha));
    j.set("l_ah", pair(out[i].l_ah));
    j.set("l_aa", pair(out[i].l_aa));
    j.set("error_estimate", out[i].error_estimate);
    j.set("status", to_string(out[i].status));
    j.set("resonance_margin", out[i].resonance_margin);
    if (!out[i].message.empty()) j.set("message", out[i].message);
    return j;
  };
  if (json) {
    results::Json doc = results::Json::object();
    doc.set("aero", record->descriptor.name);
    doc.set("version", record->descriptor.version);
    results::Json list = results::Json::array();
    for (std::size_t i = 0; i < count; ++i) list.push(case_json(i));
    doc.set("cases", std::move(list));
    std::cout << doc.dump() << "\n";
  } else {
    std::cout << std::setprecision(8);
    for (std::size_t i = 0; i < count; ++i) {
      const AeroCase& c = cases[i];
      std::cout << "M=" << c.mach << " k=" << c.reduced_frequency << " s/c=" << c.gap_chord
                << " stagger=" << c.stagger_rad * 180 / std::numbers::pi
                << " deg sigma=" << c.ibpa_rad * 180 / std::numbers::pi << " deg a=" << c.pivot;
      if (!failures[i].empty()) {
        std::cout << "\n  error: " << failures[i] << "\n";
        continue;
      }
      std::cout << "\n  l_hh = " << out[i].l_hh << "\n  l_ha = " << out[i].l_ha
                << "\n  l_ah = " << out[i].l_ah << "\n  l_aa = " << out[i].l_aa
                << "\n  error estimate " << out[i].error_estimate << ", status "
                << to_string(out[i].status) << (out[i].message.empty() ? "" : ": " + out[i].message)
                << "\n";
    }
  }
  if (!sweep) return kExitOk;

  const fs::path dir =
      output.empty() ? fs::path("results") / ("coefficients_" + aero_name + "_" + sweep->column)
                     : fs::path(output);
  try {
    results::ResultsWriter writer(dir, force);
    results::CsvTable csv;
    csv.columns = {"mach",    "reduced_frequency", "gap_chord", "stagger_deg", "ibpa_deg",
                   "pivot",   "l_hh_re",           "l_hh_im",   "l_ha_re",     "l_ha_im",
                   "l_ah_re", "l_ah_im",           "l_aa_re",   "l_aa_im",     "error_estimate",
                   "status"};
    std::ostringstream data;
    data << "# " << sweep->column
         << " l_hh_re l_hh_im l_ha_re l_ha_im l_ah_re l_ah_im l_aa_re l_aa_im\n";
    for (std::size_t i = 0; i < count; ++i) {
      std::vector<std::string> row;
      for (auto& in : inputs)
        row.push_back(number(in.values.size() > 1 ? in.values[i] : in.values[0]));
      if (!failures[i].empty()) {
        for (int k = 0; k < 9; ++k) row.push_back("");
        row.push_back("error: " + failures[i]);
        data << "\n";  // a gap in the plotted line
      } else {
        for (auto z : {out[i].l_hh, out[i].l_ha, out[i].l_ah, out[i].l_aa}) {
          row.push_back(number(z.real()));
          row.push_back(number(z.imag()));
        }
        row.push_back(number(out[i].error_estimate));
        row.push_back(to_string(out[i].status));
        data << number(sweep->values[i]);
        for (auto z : {out[i].l_hh, out[i].l_ha, out[i].l_ah, out[i].l_aa}) {
          data << " " << number(z.real()) << " " << number(z.imag());
        }
        data << "\n";
      }
      csv.add_row(std::move(row));
    }
    writer.write_text("coefficients.csv", csv.to_string());
    writer.write_text("coefficients.dat", data.str());
    results::Json doc = results::Json::object();
    doc.set("aero", record->descriptor.name);
    doc.set("version", record->descriptor.version);
    doc.set("command_line", command_line);
    results::Json list = results::Json::array();
    for (std::size_t i = 0; i < count; ++i) list.push(case_json(i));
    doc.set("cases", std::move(list));
    writer.write_text("results.json", doc.dump() + "\n");
    // Readable names for the inputs (axis label, title) and for the four
    // coefficients (docs/theory/aero-conventions.md: L = -pi rho b^3 omega^2
    // [l_hh h/b + l_ha alpha], M = pi rho b^4 omega^2 [l_ah h/b + l_aa alpha]).
    const std::map<std::string, std::pair<std::string, std::string>> input_names = {
        {"mach", {"Mach number M", "M"}},
        {"reduced_frequency", {"reduced frequency k = {/Symbol w}b/V", "k"}},
        {"gap_chord", {"gap/chord s/c", "s/c"}},
        {"stagger_deg", {"stagger angle (deg)", "stagger"}},
        {"ibpa_deg", {"interblade phase angle {/Symbol s} (deg)", "{/Symbol s}"}},
        {"pivot", {"pivot a (semichords aft of mid-chord)", "a"}}};
    std::string fixed_inputs;
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      if (&inputs[k] == sweep) continue;
      const auto name = input_names.find(inputs[k].column);
      fixed_inputs +=
          (fixed_inputs.empty() ? "" : ", ") +
          (name == input_names.end() ? std::string(inputs[k].column) : name->second.second) +
          " = " + plots::label_number(inputs[k].values[0]) +
          (std::string(inputs[k].column) == "stagger_deg" ? " deg" : "");
    }
    const auto swept = input_names.find(sweep->column);
    const std::string xlabel =
        swept == input_names.end() ? std::string(sweep->column) : swept->second.first;
    const std::string title = "Aerodynamic coefficients of " + record->descriptor.name + " " +
                              record->descriptor.version + " against " + xlabel;
    std::ostringstream body;
    body << "set multiplot layout 2,2 title " << plots::quoted(title) << ".\"\\n\"."
         << plots::quoted(fixed_inputs + "; solid: real part, dashed: imaginary part") << "\n"
         << "set grid\nunset key\nset xlabel " << plots::quoted(xlabel) << "\n"
         << "set xrange [" << sweep->values.front() << ":" << sweep->values.back() << "]\n"
         << "set xzeroaxis lt -1 lw 1\n";
    const char* names[] = {"l_{hh}: lift due to plunge", "l_{h{/Symbol a}}: lift due to pitch",
                           "l_{{/Symbol a}h}: moment due to plunge",
                           "l_{{/Symbol aa}}: moment due to pitch"};
    for (int k = 0; k < 4; ++k) {
      body << "set title " << plots::quoted(names[k]) << "\n"
           << "plot 'coefficients.dat' using 1:" << 2 + 2 * k
           << " with lines lw 2 lc rgb '#1f77b4' title 'real', '' using 1:" << 3 + 2 * k
           << " with lines lw 2 dt 2 lc rgb '#d62728' title 'imaginary'\n";
    }
    body << "unset multiplot\n";
    const plots::PlotResult plot = plots::render(writer.path(""), "coefficients", body.str());
    if (!plot.rendered) std::cerr << "astromic coefficients: " << plot.message << "\n";
    writer.commit();
    std::cerr << "sweep written to " << dir.string()
              << (failed ? " (" + std::to_string(failed) + " cases failed)" : "") << "\n";
  } catch (const std::exception& e) {
    std::cerr << "astromic coefficients: " << e.what() << "\n";
    return kExitUsage;
  }
  return failed ? kExitAnalysisFailed : kExitOk;
}

}  // namespace astromic::cli
