// The compiled half of the Python package `astromic` (python/astromic/ is
// the other half): loading and checking configs, running analyses into a
// results folder, and vectorised aero coefficients. Everything here calls
// the same framework code as the `astromic` command, so a study gives the
// same files from Python as from the CLI.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <astromic/aero_model.hpp>
#include <astromic/version.hpp>
#include <numbers>
#include <optional>

#include "analyses/run_study.hpp"
#include "build_info.hpp"
#include "config/config_document.hpp"
#include "eigen/blas_threads.hpp"
#include "loader/create_aero_model.hpp"
#include "loader/plugin_registry.hpp"
#include "model/parallel.hpp"
#include "model/study.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace astromic::python {

namespace {

// The Python exception classes (defined in python/astromic/_errors.py, so
// that they carry file/line/column/key attributes and can be caught by
// users without importing the compiled module).
struct ErrorTypes {
  py::object config_error, convergence_error, domain_error, plugin_error, results_exist_error,
      results_destination_error;
};

ErrorTypes& error_types() {
  static ErrorTypes types;
  return types;
}

py::dict issue_dict(const config::ConfigIssue& issue) {
  py::dict d;
  d["file"] = issue.where.file;
  d["line"] = issue.where.line;
  d["column"] = issue.where.column;
  d["key"] = issue.key;
  d["message"] = issue.message;
  return d;
}

[[noreturn]] void raise_config_error(const config::ConfigError& e) {
  py::list issues;
  for (const auto& issue : e.issues()) issues.append(issue_dict(issue));
  py::object error = error_types().config_error(py::str(e.what()), issues);
  PyErr_SetObject(error_types().config_error.ptr(), error.ptr());
  throw py::error_already_set();
}

// Runs `body`, translating astromic's C++ exceptions into the package's
// Python exceptions (the GIL is held when it throws).
template <class Body>
auto translated(Body&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const config::ConfigError& e) {
    raise_config_error(e);
  } catch (const ParameterError& e) {
    config::IssueList issues;
    issues.add(config::SourceLocation{"parameters", 0, 0}, e.key(), e.what());
    raise_config_error(config::ConfigError(issues.issues()));
  } catch (const results::ResultsExistError& e) {
    PyErr_SetString(error_types().results_exist_error.ptr(), e.what());
    throw py::error_already_set();
  } catch (const results::ResultsDestinationError& e) {
    PyErr_SetString(error_types().results_destination_error.ptr(), e.what());
    throw py::error_already_set();
  } catch (const ConvergenceError& e) {
    PyErr_SetString(error_types().convergence_error.ptr(), e.what());
    throw py::error_already_set();
  } catch (const DomainError& e) {
    PyErr_SetString(error_types().domain_error.ptr(), e.what());
    throw py::error_already_set();
  } catch (const plugins::PluginError& e) {
    PyErr_SetString(error_types().plugin_error.ptr(), e.what());
    throw py::error_already_set();
  }
}

py::dict plugin_dict(const plugins::PluginRecord& r) {
  py::dict d;
  d["name"] = r.descriptor.name;
  d["kind"] = to_string(r.descriptor.kind);
  d["version"] = r.descriptor.version;
  d["description"] = r.descriptor.description;
  d["file"] = r.file;
  return d;
}

py::object parameter_value(const std::optional<ParameterValue>& v) {
  if (!v) return py::none();
  return py::str(to_string(*v));
}

py::list plugins_list(const std::optional<std::string>& kind_name) {
  const plugins::PluginRegistry registry = plugins::make_registry({});
  std::optional<PluginKind> kind;
  if (kind_name) {
    for (PluginKind k : {PluginKind::structural_model, PluginKind::aero_model,
                         PluginKind::mistuning_pattern, PluginKind::solver}) {
      if (*kind_name == to_string(k)) kind = k;
    }
    if (!kind)
      throw py::value_error(
          "kind must be one of structural_model, aero_model, "
          "mistuning_pattern, solver; got '" +
          *kind_name + "'");
  }
  py::list out;
  for (const auto* r : registry.list(kind)) out.append(plugin_dict(*r));
  return out;
}

py::dict describe(const std::string& name) {
  const plugins::PluginRegistry registry = plugins::make_registry({});
  const plugins::PluginRecord* r = registry.find(name);
  if (!r) {
    std::vector<std::string> names;
    for (const auto* p : registry.list()) names.push_back(p->descriptor.name);
    const std::string hint = config::did_you_mean(name, names);
    PyErr_SetString(error_types().plugin_error.ptr(),
                    ("no plugin named '" + name + "'" +
                     (hint.empty() ? std::string() : " (did you mean '" + hint + "'?)"))
                        .c_str());
    throw py::error_already_set();
  }
  py::dict d = plugin_dict(*r);
  py::list parameters;
  for (const auto& p : r->descriptor.parameters) {
    py::dict item;
    item["name"] = p.name;
    item["type"] = to_string(p.type);
    item["unit"] = p.unit;
    item["default"] = parameter_value(p.default_value);
    item["required"] = p.required;
    item["minimum"] = p.minimum ? py::cast(*p.minimum) : py::none();
    item["maximum"] = p.maximum ? py::cast(*p.maximum) : py::none();
    item["choices"] = p.choices;
    item["description"] = p.description;
    parameters.append(item);
  }
  d["parameters"] = parameters;
  return d;
}

/// A loaded, validated config with its plugins created.
class PyStudy {
 public:
  PyStudy(model::Study study, fs::path config_file)
      : study_(std::move(study)), config_file_(std::move(config_file)) {}

  const std::string& name() const { return study_.name; }
  const std::string& analysis() const { return study_.analysis; }
  int threads() const { return study_.threads; }
  std::string resolved_toml() const { return study_.resolved_toml(); }
  fs::path config_file() const { return config_file_; }

  py::list plugins() const {
    py::list out;
    for (const auto& use : study_.uses) {
      py::dict d = plugin_dict(*use.record);
      d["section"] = use.section;
      out.append(d);
    }
    return out;
  }

  void run(const fs::path& output_dir, bool force, bool progress, const std::string& command_line) {
    analyses::RunRequest request;
    request.output_dir = output_dir;
    request.force = force;
    request.progress = progress;
    request.command_line = command_line;
    request.config_file = config_file_;
    translated([&] {
      py::gil_scoped_release release;
      analyses::run_study(study_, request);
    });
  }

 private:
  model::Study study_;
  fs::path config_file_;
};

model::StudyOptions study_options(const std::vector<std::string>& overrides, int threads) {
  if (threads < 0) throw py::value_error("threads must be >= 1 (0 or None: the default)");
  model::StudyOptions options;
  options.overrides = overrides;
  options.threads = threads;
  return options;
}

PyStudy load(const fs::path& file, const std::vector<std::string>& overrides, int threads) {
  return translated([&] {
    return PyStudy(model::load_study(file, study_options(overrides, threads),
                                     analyses::analysis_definitions()),
                   file);
  });
}

PyStudy loads(const std::string& text, const std::string& name,
              const std::vector<std::string>& overrides, int threads) {
  return translated([&] {
    return PyStudy(model::load_study_text(text, name, study_options(overrides, threads),
                                          analyses::analysis_definitions()),
                   fs::path());
  });
}

/// The aero plugin `name` created with `parameter_lines` (TOML key = value
/// lines), validated against its parameter table as a config section is.
// Flat, already broadcast inputs (the Python side broadcasts); cases run on
// `threads` threads with the GIL released.
py::tuple coefficients(const std::string& aero, py::array_t<double, py::array::c_style> mach,
                       py::array_t<double, py::array::c_style> reduced_frequency,
                       py::array_t<double, py::array::c_style> gap_chord,
                       py::array_t<double, py::array::c_style> stagger_deg,
                       py::array_t<double, py::array::c_style> ibpa_deg,
                       py::array_t<double, py::array::c_style> pivot,
                       const std::string& parameter_lines, int threads, bool raise_on_error) {
  const py::ssize_t n = mach.size();
  for (const auto* a : {&reduced_frequency, &gap_chord, &stagger_deg, &ibpa_deg, &pivot}) {
    if (a->size() != n) throw py::value_error("coefficient inputs must have the same size");
  }
  if (threads < 1) throw py::value_error("threads must be >= 1");
  plugins::PluginRegistry registry = plugins::make_registry({});
  const std::shared_ptr<AeroModel> model = translated(
      [&] { return plugins::create_aero_model(registry, aero, parameter_lines, "<parameters>"); });

  std::vector<AeroCase> cases(static_cast<std::size_t>(n));
  constexpr double kRadPerDeg = std::numbers::pi / 180.0;
  for (py::ssize_t i = 0; i < n; ++i) {
    AeroCase& c = cases[static_cast<std::size_t>(i)];
    c.mach = mach.data()[i];
    c.reduced_frequency = reduced_frequency.data()[i];
    c.gap_chord = gap_chord.data()[i];
    c.stagger_rad = stagger_deg.data()[i] * kRadPerDeg;
    c.ibpa_rad = ibpa_deg.data()[i] * kRadPerDeg;
    c.pivot = pivot.data()[i];
  }
  std::vector<AeroCoefficients> out(cases.size());
  std::vector<std::string> failure(cases.size());
  std::vector<char> domain_failure(cases.size(), 0);
  {
    py::gil_scoped_release release;
    model::parallel_for(cases.size(), threads, [&](std::size_t i) {
      try {
        if (std::string problem = model->check(cases[i]); !problem.empty())
          throw DomainError(problem);
        out[i] = model->coefficients(cases[i]);
      } catch (const DomainError& e) {
        failure[i] = e.what();
        domain_failure[i] = 1;
      } catch (const std::exception& e) {
        failure[i] = e.what();
      }
    });
  }
  py::array_t<std::complex<double>> loads({n, py::ssize_t{2}, py::ssize_t{2}});
  py::array_t<double> error_estimate(n), margin(n);
  py::list status, message;
  auto* l = loads.mutable_data();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    if (!failure[i].empty()) {
      if (raise_on_error) {
        const std::string what = "case " + std::to_string(i) + ": " + failure[i];
        PyErr_SetString(domain_failure[i] ? error_types().domain_error.ptr()
                                          : error_types().convergence_error.ptr(),
                        what.c_str());
        throw py::error_already_set();
      }
      for (int k = 0; k < 4; ++k) l[4 * i + k] = {nan, nan};
      error_estimate.mutable_data()[i] = nan;
      margin.mutable_data()[i] = nan;
      status.append("error");
      message.append(failure[i]);
      continue;
    }
    const AeroCoefficients& c = out[i];
    l[4 * i + 0] = c.l_hh;
    l[4 * i + 1] = c.l_ha;
    l[4 * i + 2] = c.l_ah;
    l[4 * i + 3] = c.l_aa;
    error_estimate.mutable_data()[i] = c.error_estimate;
    margin.mutable_data()[i] = c.resonance_margin;
    status.append(to_string(c.status));
    message.append(c.message);
  }
  return py::make_tuple(loads, error_estimate, margin, status, message);
}

}  // namespace

}  // namespace astromic::python

PYBIND11_MODULE(_astromic, m) {
  using namespace astromic::python;
  m.doc() = "astromic's compiled core; use the `astromic` package, not this module.";
  m.attr("__version__") = ASTROMIC_VERSION;
  m.attr("git_commit") = ASTROMIC_GIT_COMMIT;
  m.attr("sdk_abi_version") = ASTROMIC_SDK_ABI_VERSION;
  // The core runs its own threads; an OpenBLAS pool would oversubscribe.
  astromic::eigen::keep_blas_single_threaded();

  m.def(
      "_set_error_types",
      [](py::object config, py::object convergence, py::object domain, py::object plugin,
         py::object exists, py::object destination) {
        error_types() = {config, convergence, domain, plugin, exists, destination};
      },
      "Called once by the package with its exception classes.");
  m.def("plugins", &plugins_list, py::arg("kind") = py::none());
  m.def("describe", &describe, py::arg("name"));

  py::class_<PyStudy>(m, "Study")
      .def_property_readonly("name", &PyStudy::name)
      .def_property_readonly("analysis", &PyStudy::analysis)
      .def_property_readonly("threads", &PyStudy::threads)
      .def_property_readonly("config_file", &PyStudy::config_file)
      .def_property_readonly("plugins", &PyStudy::plugins)
      .def("resolved_toml", &PyStudy::resolved_toml)
      .def("run", &PyStudy::run, py::arg("output_dir"), py::arg("force"), py::arg("progress"),
           py::arg("command_line"));
  m.def("load", &load, py::arg("file"), py::arg("overrides"), py::arg("threads"));
  m.def("loads", &loads, py::arg("text"), py::arg("name"), py::arg("overrides"),
        py::arg("threads"));
  m.def("coefficients", &coefficients, py::arg("aero"), py::arg("mach"),
        py::arg("reduced_frequency"), py::arg("gap_chord"), py::arg("stagger_deg"),
        py::arg("ibpa_deg"), py::arg("pivot"), py::arg("parameter_lines"), py::arg("threads"),
        py::arg("raise_on_error"));
}
