#include "model/aero_matrices.hpp"

#include <algorithm>
#include <astromic/errors.hpp>
#include <cmath>
#include <numbers>
#include <sstream>
#include <thread>

namespace astromic::model {

AeroCoefficients blend_coefficients(const AeroCoefficients& a, const AeroCoefficients& b,
                                    double w) {
  AeroCoefficients out;
  const double v = 1.0 - w;
  out.l_hh = v * a.l_hh + w * b.l_hh;
  out.l_ha = v * a.l_ha + w * b.l_ha;
  out.l_ah = v * a.l_ah + w * b.l_ah;
  out.l_aa = v * a.l_aa + w * b.l_aa;
  out.error_estimate = v * a.error_estimate + w * b.error_estimate;
  out.status = static_cast<int>(a.status) >= static_cast<int>(b.status) ? a.status : b.status;
  out.resonance_margin = std::min(a.resonance_margin, b.resonance_margin);
  if (!a.message.empty()) out.message = "subsonic part: " + a.message;
  if (!b.message.empty())
    out.message += (out.message.empty() ? "" : "; ") + std::string("supersonic part: ") + b.message;
  return out;
}

AeroMatrixBuilder::AeroMatrixBuilder(AeroModels models, int threads)
    : models_(std::move(models)), threads_(std::max(1, threads)) {}

std::size_t AeroMatrixBuilder::cache_size() const {
  std::lock_guard lock(mutex_);
  return cache_.size();
}

AeroCoefficients AeroMatrixBuilder::coefficients(AeroRegime regime, const AeroCase& c,
                                                 Accuracy accuracy) const {
  const bool screening = accuracy == Accuracy::screening;
  const Key key{(regime == AeroRegime::subsonic ? 0 : 1) + (screening ? 2 : 0),
                c.mach,
                c.reduced_frequency,
                c.gap_chord,
                c.stagger_rad,
                c.ibpa_rad,
                c.pivot};
  {
    std::lock_guard lock(mutex_);
    if (auto it = cache_.find(key); it != cache_.end()) {
      ++hits_;
      return it->second;
    }
  }
  const AeroModel* model =
      regime == AeroRegime::subsonic ? models_.subsonic.get() : models_.supersonic.get();
  if (screening) {
    const AeroModel* cheap = regime == AeroRegime::subsonic ? models_.subsonic_screening.get()
                                                            : models_.supersonic_screening.get();
    if (cheap && model) model = cheap;
  }
  if (!model) {
    throw DomainError("a strip has supersonic chordwise flow (M = " + std::to_string(c.mach) +
                      ") but no supersonic aero model is configured ([aero.supersonic])");
  }
  if (std::string problem = model->check(c); !problem.empty()) throw DomainError(problem);
  AeroCoefficients result = model->coefficients(c);
  require_finite(
      result, regime == AeroRegime::subsonic ? models_.subsonic_name : models_.supersonic_name, c);
  std::lock_guard lock(mutex_);
  cache_.emplace(key, result);
  return result;
}

void require_finite(const AeroCoefficients& coefficients, const std::string& plugin,
                    const AeroCase& aero_case) {
  const std::pair<const char*, std::complex<double>> values[] = {{"l_hh", coefficients.l_hh},
                                                                 {"l_ha", coefficients.l_ha},
                                                                 {"l_ah", coefficients.l_ah},
                                                                 {"l_aa", coefficients.l_aa}};
  for (const auto& [name, z] : values) {
    if (std::isfinite(z.real()) && std::isfinite(z.imag())) continue;
    std::ostringstream os;
    os.precision(10);
    os << "aero plugin '" << plugin << "' returned " << name << " = " << z << " for the case M "
       << aero_case.mach << ", k " << aero_case.reduced_frequency << ", s/c " << aero_case.gap_chord
       << ", stagger " << aero_case.stagger_rad * 180.0 / std::numbers::pi << " deg, IBPA "
       << aero_case.ibpa_rad * 180.0 / std::numbers::pi << " deg, pivot " << aero_case.pivot;
    throw DomainError(os.str());
  }
}

AeroCoefficients AeroMatrixBuilder::strip_coefficients(const TheoryChoice& theory, AeroCase c,
                                                       Accuracy accuracy) const {
  c.mach = theory.mach_used;
  const AeroCoefficients first = coefficients(theory.regime, c, accuracy);
  if (!theory.blended()) return first;
  c.mach = theory.supersonic_mach;
  return blend_coefficients(first, coefficients(AeroRegime::supersonic, c, accuracy),
                            theory.supersonic_weight);
}

double AeroMatrixBuilder::resonance_margin_along(const BladeMatrices& blade,
                                                 const OperatingPoint& op, int blade_count,
                                                 const std::vector<int>& phases,
                                                 double omega_lo_rad_s, double omega_hi_rad_s,
                                                 std::vector<double>* by_strip,
                                                 double floor_rad) const {
  // A resonant phase sigma_m = sigma_r + 2 pi m moves about in proportion to
  // the frequency; 4 pi bounds |sigma_m| of the resonances that matter, so a
  // margin changes by at most 4 pi per unit relative frequency. Samples
  // 0.01 / (4 pi) apart let no resonance move more than 0.01 rad between
  // two; where the margin m exceeds floor_rad, the next (m - floor_rad) /
  // (4 pi) cannot bring it below floor_rad and are skipped.
  constexpr double kRate = 4.0 * std::numbers::pi;
  constexpr double kStep = 0.01 / kRate;
  const double lo = std::min(omega_lo_rad_s, omega_hi_rad_s);
  const double hi = std::max(omega_lo_rad_s, omega_hi_rad_s);
  double margin = 1e300;
  if (by_strip) by_strip->assign(blade.strips.size(), 1e300);
  for (std::size_t j = 0; j < blade.strips.size(); ++j) {
    const StripStation& s = blade.strips[j];
    const StripFlow flow = strip_flow(s, op);
    if (!(flow.chordwise_velocity_m_s > 0.0)) continue;
    const TheoryChoice theory = choose_theory(flow.chordwise_mach, models_.rule);
    // A blended strip is as close to a resonance as the nearer of its two theories.
    struct Part {
      const AeroModel* model;
      double mach;
    };
    std::vector<Part> parts;
    const AeroModel* model =
        theory.regime == AeroRegime::subsonic ? models_.subsonic.get() : models_.supersonic.get();
    if (model) parts.push_back({model, theory.mach_used});
    if (theory.blended() && models_.supersonic)
      parts.push_back({models_.supersonic.get(), theory.supersonic_mach});
    if (parts.empty()) continue;
    AeroCase c;
    c.gap_chord = s.gap_chord;
    c.stagger_rad = s.stagger_rad;
    c.pivot = s.pivot;
    for (double omega = lo;;) {
      c.reduced_frequency = omega * s.semichord_m / flow.chordwise_velocity_m_s;
      double here = 1e300;
      for (int r : phases) {
        c.ibpa_rad = 2.0 * std::numbers::pi * r / blade_count;
        for (const Part& part : parts) {
          c.mach = part.mach;
          here = std::min(here, part.model->resonance_margin(c));
        }
      }
      margin = std::min(margin, here);
      if (by_strip) (*by_strip)[j] = std::min((*by_strip)[j], here);
      if (omega >= hi) break;
      const double skip = here > floor_rad ? std::min((here - floor_rad) / kRate, 1.0) : 0.0;
      omega = std::min(hi, omega * (1.0 + std::max(kStep, skip)));
    }
  }
  return margin;
}

std::vector<Eigen::MatrixXcd> AeroMatrixBuilder::build(
    const BladeMatrices& blade, const OperatingPoint& op, int blade_count, double omega_rad_s,
    std::vector<StripAeroReport>* report, const std::vector<int>* phases, Accuracy accuracy,
    const std::vector<double>* strip_omega_rad_s) const {
  const Eigen::Index n = blade.mass.rows();
  const std::size_t strips = blade.strips.size();
  struct StripSetup {
    TheoryChoice theory;
    StripFlow flow;
    double k = 0.0;
  };
  if (strip_omega_rad_s && strip_omega_rad_s->size() != strips)
    throw DomainError("internal: one aero frequency per strip expected");
  std::vector<StripSetup> setup(strips);
  for (std::size_t j = 0; j < strips; ++j) {
    const StripStation& s = blade.strips[j];
    setup[j].flow = strip_flow(s, op);
    if (!(setup[j].flow.chordwise_velocity_m_s > 0.0)) {
      throw DomainError("strip at eta = " + std::to_string(s.span_fraction) +
                        " has no chordwise flow (rotor speed and axial Mach both zero?)");
    }
    setup[j].theory = choose_theory(setup[j].flow.chordwise_mach, models_.rule);
    const double omega = strip_omega_rad_s ? (*strip_omega_rad_s)[j] : omega_rad_s;
    setup[j].k = omega * s.semichord_m / setup[j].flow.chordwise_velocity_m_s;
  }

  // Coefficients for every (strip, phase): independent, so spread over threads;
  // the result does not depend on how the work is split.
  std::vector<int> phase_list;
  if (phases) {
    phase_list = *phases;
  } else {
    for (int r = 0; r < blade_count; ++r) phase_list.push_back(r);
  }
  const std::size_t phase_count = phase_list.size();
  const std::size_t cases = strips * phase_count;
  std::vector<AeroCoefficients> coefficients_table(cases);
  auto evaluate = [&](std::size_t begin, std::size_t end, std::exception_ptr& error) {
    try {
      for (std::size_t idx = begin; idx < end; ++idx) {
        const std::size_t j = idx / phase_count;
        const int r = phase_list[idx % phase_count];
        const StripStation& s = blade.strips[j];
        AeroCase c;
        c.reduced_frequency = setup[j].k;
        c.gap_chord = s.gap_chord;
        c.stagger_rad = s.stagger_rad;
        c.ibpa_rad = 2.0 * std::numbers::pi * r / blade_count;
        c.pivot = s.pivot;
        coefficients_table[idx] = strip_coefficients(setup[j].theory, c, accuracy);
      }
    } catch (...) {
      error = std::current_exception();
    }
  };
  // Threads pay off only for whole-row builds; one phase is cheaper alone.
  const int workers = cases >= 32 ? static_cast<int>(std::min<std::size_t>(threads_, cases)) : 1;
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(std::max(workers, 1)));
  if (workers <= 1) {
    evaluate(0, cases, errors[0]);
  } else {
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w) {
      const std::size_t begin = cases * w / workers, end = cases * (w + 1) / workers;
      pool.emplace_back(evaluate, begin, end, std::ref(errors[w]));
    }
    for (auto& t : pool) t.join();
  }
  for (auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }

  const double pi_rho = std::numbers::pi * op.air_density_kg_m3;
  std::vector<Eigen::MatrixXcd> matrices(static_cast<std::size_t>(blade_count),
                                         Eigen::MatrixXcd::Zero(n, n));
  for (std::size_t j = 0; j < strips; ++j) {
    const StripStation& s = blade.strips[j];
    const double b = s.semichord_m;
    const Eigen::VectorXd& h = s.plunge_m;
    const Eigen::VectorXd& a = s.pitch_rad;
    const Eigen::MatrixXd hh = h * h.transpose(), ha = h * a.transpose(), ah = a * h.transpose(),
                          aa = a * a.transpose();
    const double w = pi_rho * s.weight_m;
    for (std::size_t p = 0; p < phase_count; ++p) {
      const AeroCoefficients& c = coefficients_table[j * phase_count + p];
      matrices[phase_list[p]] += w * (b * b * c.l_hh * hh + b * b * b * c.l_ha * ha +
                                      b * b * b * c.l_ah * ah + b * b * b * b * c.l_aa * aa);
    }
  }

  if (report) {
    report->clear();
    for (std::size_t j = 0; j < strips; ++j) {
      const StripStation& s = blade.strips[j];
      StripAeroReport line;
      line.span_fraction = s.span_fraction;
      line.radius_m = s.radius_m;
      line.chordwise_mach = setup[j].flow.chordwise_mach;
      line.mach_used = setup[j].theory.mach_used;
      line.reduced_frequency = setup[j].k;
      line.gap_chord = s.gap_chord;
      line.stagger_deg = s.stagger_rad * 180.0 / std::numbers::pi;
      line.theory = setup[j].theory.regime == AeroRegime::subsonic ? models_.subsonic_name
                                                                   : models_.supersonic_name;
      if (setup[j].theory.blended()) line.theory += " + " + models_.supersonic_name;
      line.rule = setup[j].theory.rule;
      line.supersonic_weight = setup[j].theory.supersonic_weight;
      line.supersonic_mach_used = setup[j].theory.supersonic_mach;
      AeroStatus worst = AeroStatus::ok;
      double margin = 1e300;
      line.resonance_margin_by_phase.assign(static_cast<std::size_t>(blade_count), 1e300);
      for (std::size_t p = 0; p < phase_count; ++p) {
        const AeroCoefficients& c = coefficients_table[j * phase_count + p];
        if (static_cast<int>(c.status) > static_cast<int>(worst)) worst = c.status;
        margin = std::min(margin, c.resonance_margin);
        line.resonance_margin_by_phase[static_cast<std::size_t>(phase_list[p])] =
            c.resonance_margin;
      }
      line.worst_status = to_string(worst);
      line.min_resonance_margin = margin;
      report->push_back(line);
    }
  }
  return matrices;
}

}  // namespace astromic::model
