#include "analyses/mode_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "plots/gnuplot.hpp"

namespace astromic::analyses {

std::vector<double> mode_shape_stations(int count) {
  std::vector<double> eta(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) eta[static_cast<std::size_t>(i)] = double(i) / (count - 1);
  return eta;
}

SpanwiseShapes spanwise_shapes(const ModeShapeBasis& basis, const Eigen::MatrixXcd& q) {
  SpanwiseShapes s;
  if (basis.empty()) return s;
  s.span_fractions = basis.span_fractions;
  s.semichord_m = basis.semichord_m;
  const Eigen::Index stations = static_cast<Eigen::Index>(basis.span_fractions.size());
  const Eigen::Index dofs = std::min<Eigen::Index>(basis.flap_m.cols(), q.rows());
  for (Eigen::Index k = 0; k < q.cols(); ++k) {
    const Eigen::VectorXcd mode = q.col(k).head(dofs);
    Eigen::VectorXcd flap = basis.flap_m.leftCols(dofs).cast<std::complex<double>>() * mode;
    Eigen::VectorXcd edge = basis.edge_m.leftCols(dofs).cast<std::complex<double>>() * mode;
    Eigen::VectorXcd torsion = basis.torsion_rad.leftCols(dofs).cast<std::complex<double>>() * mode;
    // Peak displacement: translation, or the leading edge's from pitch.
    std::complex<double> peak = 0.0;
    for (Eigen::Index i = 0; i < stations; ++i) {
      const double b = i < static_cast<Eigen::Index>(s.semichord_m.size())
                           ? s.semichord_m[static_cast<std::size_t>(i)]
                           : 1.0;
      for (std::complex<double> v : {flap[i], edge[i], b * torsion[i]}) {
        if (std::abs(v) > std::abs(peak)) peak = v;
      }
    }
    if (std::abs(peak) > 0.0) {
      const std::complex<double> scale = 1.0 / peak;
      flap *= scale;
      edge *= scale;
      torsion *= scale;
    }
    s.flap_m.push_back(std::move(flap));
    s.edge_m.push_back(std::move(edge));
    s.torsion_rad.push_back(std::move(torsion));
  }
  return s;
}

results::Json write_spanwise_mode_shapes(AnalysisRun& run, const Eigen::MatrixXcd& q,
                                         const std::vector<std::string>& labels,
                                         const std::string& stem, const std::string& title) {
  results::Json entry = results::Json::object();
  const ModeShapeBasis basis = run.study.structure->shape_basis(mode_shape_stations());
  if (basis.empty() || q.cols() == 0) {
    const std::string note =
        "spanwise mode shapes skipped: the structural plugin does not evaluate its basis "
        "(StructuralModel::shape_basis, SDK 0.5)";
    run.progress.report(note);
    entry.set("note", note);
    return entry;
  }
  const SpanwiseShapes s = spanwise_shapes(basis, q);
  results::CsvTable csv;
  csv.columns = {"mode_id",     "label",       "span_fraction", "flap_m",           "edge_m",
                 "torsion_rad", "flap_imag_m", "edge_imag_m",   "torsion_imag_rad", "semichord_m"};
  std::ostringstream data;
  for (std::size_t k = 0; k < s.flap_m.size(); ++k) {
    data << "# mode " << k + 1 << " " << (k < labels.size() ? labels[k] : "") << "\n";
    for (std::size_t i = 0; i < s.span_fractions.size(); ++i) {
      const auto e = static_cast<Eigen::Index>(i);
      const double b = s.semichord_m[i];
      csv.add_row({std::to_string(k + 1), k < labels.size() ? labels[k] : "",
                   results::format_number(s.span_fractions[i]),
                   results::format_number(s.flap_m[k][e].real()),
                   results::format_number(s.edge_m[k][e].real()),
                   results::format_number(s.torsion_rad[k][e].real()),
                   results::format_number(s.flap_m[k][e].imag()),
                   results::format_number(s.edge_m[k][e].imag()),
                   results::format_number(s.torsion_rad[k][e].imag()), results::format_number(b)});
      data << results::format_number(s.span_fractions[i]) << " "
           << results::format_number(s.flap_m[k][e].real()) << " "
           << results::format_number(s.edge_m[k][e].real()) << " "
           << results::format_number(b * s.torsion_rad[k][e].real()) << "\n";
    }
    data << "\n\n";
  }
  run.out.write_text(stem + ".csv", csv.to_string());
  run.out.write_text(stem + ".dat", data.str());

  const std::size_t modes = s.flap_m.size();
  const std::size_t columns = std::min<std::size_t>(3, modes);
  const std::size_t rows = (modes + columns - 1) / columns;
  std::ostringstream body;
  body << "set multiplot layout " << rows << "," << columns << " title "
       << plots::study_title(title + " (peak displacement 1 m; real part)", run.study) << "\n"
       << "set xlabel 'span fraction (r - R_H)/L'\nset grid\nset xrange [0:1]\n"
       << "set yrange [-1.1:1.1]\nset key bottom left font ',9'\n";
  for (std::size_t k = 0; k < modes; ++k) {
    body << "set title "
         << plots::quoted("mode " + std::to_string(k + 1) + ": " +
                          (k < labels.size() ? labels[k] : ""))
         << "\nplot '" << stem << ".dat' index " << k
         << " using 1:2 with linespoints lw 2 pt 7 ps 0.5 lc rgb '#1f77b4' title 'flap (normal to "
            "chord)', '' "
            "index "
         << k
         << " using 1:3 with linespoints lw 2 pt 5 ps 0.5 dt 2 lc rgb '#2ca02c' title 'edge (along "
            "chord)', '' "
            "index "
         << k
         << " using 1:4 with linespoints lw 2 pt 9 ps 0.5 dt 4 lc rgb '#d62728' title 'torsion x "
            "semichord'\n";
  }
  body << "unset multiplot\n";
  const auto plot =
      plots::render(run.out.path(""), stem, body.str(), 1200, static_cast<int>(380 * rows + 60));
  if (!plot.rendered) run.progress.report(plot.message);
  entry.set("file", stem + ".csv");
  entry.set("span_fractions", results::Json::numbers(s.span_fractions));
  entry.set("normalisation",
            "each mode scaled so that the largest of |flap|, |edge| and |semichord x torsion| "
            "along the span is 1 m, real and positive there");
  return entry;
}

BladeParticipation blade_participation(const Eigen::VectorXcd& blade_coordinates,
                                       const std::vector<Eigen::MatrixXd>& mass) {
  BladeParticipation p;
  const std::size_t blades = mass.size();
  if (blades == 0) return p;
  const Eigen::Index n = mass.front().rows();
  std::vector<double> energy(blades);
  std::size_t reference = 0;
  for (std::size_t b = 0; b < blades; ++b) {
    const Eigen::VectorXcd qb = blade_coordinates.segment(static_cast<Eigen::Index>(b) * n, n);
    energy[b] = std::max(0.0, (qb.adjoint() * mass[b] * qb)(0, 0).real());
    if (energy[b] > energy[reference]) reference = b;
  }
  const Eigen::VectorXcd q_ref =
      blade_coordinates.segment(static_cast<Eigen::Index>(reference) * n, n);
  std::vector<double> phase(blades);
  for (std::size_t b = 0; b < blades; ++b) {
    const Eigen::VectorXcd qb = blade_coordinates.segment(static_cast<Eigen::Index>(b) * n, n);
    // Phase of blade b's motion against the reference blade's, through the
    // (mass-weighted) projection: exact for blades moving in one shape.
    phase[b] = std::arg((q_ref.adjoint() * mass[reference] * qb)(0, 0));
    p.amplitude.push_back(energy[reference] > 0 ? std::sqrt(energy[b] / energy[reference]) : 0.0);
  }
  for (std::size_t b = 0; b < blades; ++b) {
    double deg = (phase[b] - phase[0]) * 180.0 / std::numbers::pi;
    deg = std::remainder(deg, 360.0);
    if (deg <= -180.0 + 1e-9) deg += 360.0;
    if (std::abs(deg) < 1e-9) deg = 0.0;
    p.phase_deg.push_back(deg);
  }
  return p;
}

results::Json write_blade_participation(AnalysisRun& run, const BladeParticipation& p,
                                        const std::string& stem, const std::string& title) {
  results::CsvTable csv;
  csv.columns = {"blade", "amplitude", "phase_deg"};
  std::ostringstream data;
  data << "# blade amplitude phase_deg\n";
  results::Json blades = results::Json::object();
  for (std::size_t b = 0; b < p.amplitude.size(); ++b) {
    csv.add_row({std::to_string(b + 1), results::format_number(p.amplitude[b]),
                 results::format_number(p.phase_deg[b])});
    data << b + 1 << " " << results::format_number(p.amplitude[b]) << " "
         << results::format_number(p.phase_deg[b]) << "\n";
    results::Json one = results::Json::object();
    one.set("amplitude", p.amplitude[b]);
    one.set("phase_deg", p.phase_deg[b]);
    blades.set(std::to_string(b + 1), std::move(one));
  }
  run.out.write_text(stem + ".csv", csv.to_string());
  run.out.write_text(stem + ".dat", data.str());
  std::ostringstream body;
  body << "set multiplot layout 1,2 title " << plots::study_title(title, run.study) << "\n"
       << "set title 'amplitude (most active blade = 1)'\n"
       << "set xlabel 'blade (numbered from 1)'\nset yrange [0:1.1]\n"
       << "set xrange [0:" << p.amplitude.size() + 1 << "]\n"
       << "set style fill solid 0.8\nset boxwidth 0.7\nset grid y\n"
       << "plot '" << stem << ".dat' using 1:2 with boxes lc rgb '#1f77b4' notitle\n"
       << "unset xlabel\nunset grid\nset title 'phase against blade 1 (polar: angle = phase, "
          "radius = amplitude)'\n"
       << "set polar\nset angles degrees\nset size square\nunset border\nunset xtics\n"
       << "unset ytics\nset rrange [0:1.1]\nset rtics 0.5\nset grid polar 30\n"
       << "set xrange [-1.2:1.2]\nset yrange [-1.2:1.2]\nset ttics 0,30\n"
       << "plot '" << stem << ".dat' using 3:2 with impulses lw 2 lc rgb '#1f77b4' notitle, '' "
       << "using 3:2:(sprintf('%d', $1)) with labels offset 0.8,0.4 font ',8' notitle, '' "
          "using 3:2 with points pt 7 lc rgb '#d62728' notitle\n"
       << "unset multiplot\n";
  const auto plot = plots::render(run.out.path(""), stem, body.str(), 1300, 620);
  if (!plot.rendered) run.progress.report(plot.message);
  results::Json entry = results::Json::object();
  entry.set("file", stem + ".csv");
  entry.set("blades", std::move(blades));
  entry.set("phase_reference", "blade 1; amplitude relative to the most active blade");
  return entry;
}

void write_cascade_mode_shapes(AnalysisRun& run, const CascadeModesResult& r) {
  if (r.modes.empty()) return;
  const Eigen::Index n = r.problem.mass.front().rows();
  Eigen::MatrixXcd q(n, static_cast<Eigen::Index>(r.modes.size()));
  std::vector<std::string> labels;
  results::CsvTable csv;
  csv.columns = {"mode_id", "frequency_hz", "ibpa_deg", "blade", "amplitude", "phase_deg"};
  for (std::size_t k = 0; k < r.modes.size(); ++k) {
    const EigenSummary& m = r.modes[k].summary;
    const BladeParticipation p = blade_participation(m.blade_coordinates, r.problem.mass);
    const std::size_t active = static_cast<std::size_t>(
        std::max_element(p.amplitude.begin(), p.amplitude.end()) - p.amplitude.begin());
    q.col(static_cast<Eigen::Index>(k)) =
        m.blade_coordinates.segment(static_cast<Eigen::Index>(active) * n, n);
    labels.push_back(plots::label_number(m.frequency_hz) + " Hz, IBPA " +
                     plots::label_number(m.ibpa_deg) + " deg, blade " + std::to_string(active + 1));
    for (std::size_t b = 0; b < p.amplitude.size(); ++b) {
      csv.add_row({std::to_string(k + 1), results::format_number(m.frequency_hz),
                   results::format_number(m.ibpa_deg), std::to_string(b + 1),
                   results::format_number(p.amplitude[b]), results::format_number(p.phase_deg[b])});
    }
  }
  run.out.write_text("blade_modes.csv", csv.to_string());
  run.results.set("mode_shapes", write_spanwise_mode_shapes(run, q, labels, "mode_shapes",
                                                            "Spanwise mode shapes"));
  if (r.least_stable >= 0) {
    const EigenSummary& m = r.modes[static_cast<std::size_t>(r.least_stable)].summary;
    const std::string title = "Blade participation, least stable mode " +
                              std::to_string(r.least_stable + 1) + ": " +
                              plots::label_number(m.frequency_hz) + " Hz, IBPA " +
                              plots::label_number(m.ibpa_deg) + " deg";
    results::Json entry =
        write_blade_participation(run, blade_participation(m.blade_coordinates, r.problem.mass),
                                  "blade_participation", title);
    entry.set("mode", r.least_stable + 1);
    entry.set("all_modes_file", "blade_modes.csv");
    run.results.set("blade_participation", std::move(entry));
  }
}

}  // namespace astromic::analyses
