#include "analyses/sensitivities.hpp"

#include <Eigen/LU>
#include <cmath>
#include <numbers>

#include "analyses/modal.hpp"
#include "model/frequency_iteration.hpp"

namespace astromic::analyses {

namespace {

using cd = std::complex<double>;
constexpr cd kI{0.0, 1.0};

bool same_modification(const BladeModification& a, const BladeModification& b) {
  return a.property_scale == b.property_scale && a.frequency_scale == b.frequency_scale &&
         a.damping_ratio == b.damping_ratio;
}

double strip_difference(const BladeMatrices& a, const BladeMatrices& b) {
  if (a.strips.size() != b.strips.size()) return 1e300;
  double worst = 0.0;
  for (std::size_t j = 0; j < a.strips.size(); ++j) {
    const auto& x = a.strips[j];
    const auto& y = b.strips[j];
    const double scale = 1e-300 + x.plunge_m.norm() + x.pitch_rad.norm();
    worst =
        std::max(worst, ((x.plunge_m - y.plunge_m).norm() + (x.pitch_rad - y.pitch_rad).norm() +
                         std::abs(x.semichord_m - y.semichord_m) + std::abs(x.pivot - y.pivot)) /
                            scale);
  }
  return worst;
}

// The null vector of `matrix` (singular up to the shift the caller put into
// it) by inverse iteration: a few solves with one LU.
Eigen::VectorXcd inverse_iteration(const Eigen::MatrixXcd& matrix, Eigen::VectorXcd x) {
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(matrix);
  for (int it = 0; it < 3; ++it) {
    x = lu.solve(x);
    const double norm = x.norm();
    if (!std::isfinite(norm) || norm == 0.0)
      throw ConvergenceError("eigenvalue sensitivity: inverse iteration for an eigenvector failed");
    x /= norm;
  }
  return x;
}

// Blade coordinates q_s = sum_j e^{i beta_{J_j} s} Y_j of a vector on `phases`.
Eigen::VectorXcd to_blades(const Eigen::VectorXcd& y, const std::vector<int>& phases, int blades,
                           Eigen::Index n) {
  Eigen::VectorXcd q = Eigen::VectorXcd::Zero(blades * n);
  for (int s = 0; s < blades; ++s) {
    for (std::size_t j = 0; j < phases.size(); ++j) {
      const double beta = 2.0 * std::numbers::pi * phases[j] / blades;
      q.segment(s * n, n) +=
          std::polar(1.0, beta * s) * y.segment(static_cast<Eigen::Index>(j) * n, n);
    }
  }
  return q;
}

Eigen::MatrixXcd block_diagonal(const std::vector<Eigen::MatrixXcd>& aero,
                                const std::vector<int>& phases, Eigen::Index n) {
  const Eigen::Index size = static_cast<Eigen::Index>(phases.size()) * n;
  Eigen::MatrixXcd out = Eigen::MatrixXcd::Zero(size, size);
  for (std::size_t j = 0; j < phases.size(); ++j)
    out.block(static_cast<Eigen::Index>(j) * n, static_cast<Eigen::Index>(j) * n, n, n) =
        aero[phases[j]];
  return out;
}

std::vector<Eigen::MatrixXcd> aero_at(const model::Study& study, const OperatingPoint& op,
                                      const model::AssembledCascade& cascade, double omega_rad_s,
                                      const std::vector<int>* phases) {
  const int blades = static_cast<int>(cascade.blades.size());
  const Eigen::Index n = cascade.blades.front().mass.rows();
  if (!study.aero) return std::vector<Eigen::MatrixXcd>(blades, Eigen::MatrixXcd::Zero(n, n));
  return study.aero->build(cascade.blades.front(), op, blades, omega_rad_s, nullptr, phases,
                           model::Accuracy::exact);
}

// d gamma / d omega_aero = -gamma w^H (dA/d omega) Y / D, dA by central
// differences of the aerodynamics at omega (1 +- step).
cd gamma_frequency_derivative(const model::Study& study, const OperatingPoint& op,
                              const model::AssembledCascade& cascade, const ModePencil& pencil,
                              double omega_aero, double step) {
  if (!study.aero) return 0.0;
  const Eigen::Index n = cascade.blades.front().mass.rows();
  const double h = step * omega_aero;
  const auto plus = aero_at(study, op, cascade, omega_aero + h, &pencil.phases);
  const auto minus = aero_at(study, op, cascade, omega_aero - h, &pencil.phases);
  const Eigen::MatrixXcd da =
      (block_diagonal(plus, pencil.phases, n) - block_diagonal(minus, pencil.phases, n)) /
      (2.0 * h);
  return -pencil.gamma * pencil.left.dot(da * pencil.right) / pencil.denominator;
}

}  // namespace

std::string BladeParameter::label() const {
  switch (kind) {
    case Kind::property:
      return name;
    case Kind::frequency:
      return "frequency:" + name;
    case Kind::damping:
      return "damping:" + name;
  }
  return name;
}

BladeParameter parse_blade_parameter(const std::string& text, const std::string& key) {
  BladeParameter p;
  const auto colon = text.find(':');
  if (colon == std::string::npos) {
    p.kind = BladeParameter::Kind::property;
    p.name = text;
  } else {
    const std::string kind = text.substr(0, colon);
    p.name = text.substr(colon + 1);
    if (kind == "frequency") {
      p.kind = BladeParameter::Kind::frequency;
    } else if (kind == "damping") {
      p.kind = BladeParameter::Kind::damping;
    } else {
      throw ParameterError(key,
                           "'" + text + "': expected NAME, frequency:FAMILY or damping:FAMILY");
    }
    if (p.name != "flap" && p.name != "edge" && p.name != "torsion")
      throw ParameterError(key, "'" + text + "': family must be flap, edge or torsion");
  }
  if (p.name.empty()) throw ParameterError(key, "an empty parameter name");
  return p;
}

double parameter_value(const BladeModification& mod, const BladeParameter& p) {
  const std::map<std::string, double>& map =
      p.kind == BladeParameter::Kind::property    ? mod.property_scale
      : p.kind == BladeParameter::Kind::frequency ? mod.frequency_scale
                                                  : mod.damping_ratio;
  const auto it = map.find(p.name);
  if (it != map.end()) return it->second;
  return p.kind == BladeParameter::Kind::damping ? 0.0 : 1.0;
}

void set_parameter_value(BladeModification& mod, const BladeParameter& p, double value) {
  switch (p.kind) {
    case BladeParameter::Kind::property:
      mod.property_scale[p.name] = value;
      break;
    case BladeParameter::Kind::frequency:
      mod.frequency_scale[p.name] = value;
      break;
    case BladeParameter::Kind::damping:
      mod.damping_ratio[p.name] = value;
      break;
  }
}

BladeDerivatives::BladeDerivatives(const StructuralModel& structure, const OperatingPoint& op,
                                   const std::vector<BladeModification>& mods,
                                   const std::vector<BladeParameter>& parameters,
                                   double relative_step) {
  derivative_.resize(parameters.size());
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    const BladeParameter& p = parameters[k];
    derivative_[k].resize(mods.size());
    for (std::size_t b = 0; b < mods.size(); ++b) {
      bool reused = false;
      for (std::size_t c = 0; c < b && !reused; ++c) {
        if (same_modification(mods[c], mods[b])) {
          derivative_[k][b] = derivative_[k][c];
          reused = true;
        }
      }
      if (reused) continue;
      // A damping ratio not set by the modification is the plugin's own (not
      // known here); K is linear in zeta, so the difference is taken about
      // a value of our choosing, with zeta >= 0.
      const bool damping = p.kind == BladeParameter::Kind::damping;
      double value = parameter_value(mods[b], p);
      const double h = damping ? 1e-3 : relative_step * std::max(1.0, std::abs(value));
      if (damping && !mods[b].damping_ratio.count(p.name)) value = h;
      if (damping) value = std::max(value, h);
      BladeModification plus = mods[b], minus = mods[b];
      set_parameter_value(plus, p, value + h);
      set_parameter_value(minus, p, value - h);
      const BladeMatrices mid = structure.assemble(op, mods[b]);
      const BladeMatrices up = structure.assemble(op, plus);
      const BladeMatrices down = structure.assemble(op, minus);
      if (std::max(strip_difference(mid, up), strip_difference(mid, down)) > 1e-12) {
        throw DomainError("sensitivities: '" + p.label() +
                          "' changes the blade's strip kinematics (mode-shape plunge and pitch), "
                          "which the perturbation formula holds fixed; choose a stiffness, mass or "
                          "damping property");
      }
      BladeMatrixDerivative& d = derivative_[k][b];
      d.mass = (up.mass - down.mass) / (2.0 * h);
      d.stiffness = (up.stiffness - down.stiffness) / (2.0 * h);
      if (damping) {  // linear: the second derivative is zero by construction
        d.mass2 = Eigen::MatrixXd::Zero(mid.mass.rows(), mid.mass.cols());
        d.stiffness2 = Eigen::MatrixXcd::Zero(mid.mass.rows(), mid.mass.cols());
      } else {
        d.mass2 = (up.mass - 2.0 * mid.mass + down.mass) / (h * h);
        d.stiffness2 = (up.stiffness - 2.0 * mid.stiffness + down.stiffness) / (h * h);
      }
    }
  }
}

MuNu mu_nu_change(cd gamma, cd dgamma) {
  const cd d = kI * dgamma / (2.0 * root_of_gamma(gamma));
  return {d.real(), d.imag()};
}

std::vector<int> mode_phases(const CascadeEigenpair& pair, MistuningSymmetry symmetry, int blades,
                             Eigen::Index dofs) {
  if (auto phases = model::phases_needed(pair, symmetry, blades, dofs)) return *phases;
  std::vector<int> all(blades);
  for (int r = 0; r < blades; ++r) all[r] = r;
  return all;
}

ModePencil mode_pencil(const model::Study& study, const OperatingPoint& op,
                       const model::AssembledCascade& cascade, double omega0_rad_s,
                       const CascadeEigenpair& pair, double omega_aero_rad_s) {
  const int blades = static_cast<int>(cascade.blades.size());
  const Eigen::Index n = cascade.blades.front().mass.rows();
  ModePencil pencil;
  pencil.phases = mode_phases(pair, cascade.symmetry, blades, n);
  const auto& phases = pencil.phases;
  const Eigen::Index m = static_cast<Eigen::Index>(phases.size());
  // Khat_d = (1/N) sum_s e^{-i 2 pi d s / N} K_s (eq. 4 of eigenproblem.md),
  // for the differences d the restricted pencil needs.
  std::map<int, std::pair<Eigen::MatrixXcd, Eigen::MatrixXcd>> hat;
  auto transform = [&](int d) -> const std::pair<Eigen::MatrixXcd, Eigen::MatrixXcd>& {
    auto it = hat.find(d);
    if (it != hat.end()) return it->second;
    Eigen::MatrixXcd k = Eigen::MatrixXcd::Zero(n, n), mm = Eigen::MatrixXcd::Zero(n, n);
    for (int s = 0; s < blades; ++s) {
      const cd phase = std::polar(1.0 / blades, -2.0 * std::numbers::pi * d * s / blades);
      k += phase * cascade.blades[s].stiffness;
      mm += phase * cascade.blades[s].mass.cast<cd>();
    }
    return hat.emplace(d, std::make_pair(std::move(k), std::move(mm))).first->second;
  };
  pencil.stiffness.resize(m * n, m * n);
  pencil.mass.resize(m * n, m * n);
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = 0; j < m; ++j) {
      const int d = ((phases[i] - phases[j]) % blades + blades) % blades;
      const auto& [k, mm] = transform(d);
      pencil.stiffness.block(i * n, j * n, n, n) = k / (omega0_rad_s * omega0_rad_s);
      pencil.mass.block(i * n, j * n, n, n) = mm;
    }
  }
  pencil.aero = block_diagonal(aero_at(study, op, cascade, omega_aero_rad_s, &phases), phases, n);
  const Eigen::MatrixXcd b = pencil.mass + pencil.aero;
  // Inverse iteration with a shift just off the eigenvalue: the LU stays
  // regular and one solve gains about ten digits.
  const cd shift = pair.gamma * cd(1.0 + 1e-11, 1e-11);
  const Eigen::MatrixXcd shifted = pencil.stiffness - shift * b;
  Eigen::VectorXcd start(m * n);
  for (Eigen::Index i = 0; i < m; ++i)
    start.segment(i * n, n) = pair.wave_coordinates.segment(phases[i] * n, n);
  pencil.right = inverse_iteration(shifted, start);
  // The left start must not be orthogonal to the left eigenvector: the right
  // one plus a fixed, generic vector.
  Eigen::VectorXcd left_start = pencil.right;
  for (Eigen::Index i = 0; i < left_start.size(); ++i)
    left_start[i] += 0.1 * std::polar(1.0, 0.7 * static_cast<double>(i) + 0.3);
  pencil.left = inverse_iteration(shifted.adjoint(), left_start);
  pencil.denominator = pencil.left.dot(b * pencil.right);
  if (std::abs(pencil.denominator) < 1e-12 * b.norm()) {
    throw ConvergenceError(
        "eigenvalue sensitivity: left and right eigenvectors are (nearly) orthogonal: the "
        "eigenvalue is defective or not simple, and has no derivative");
  }
  // Generalized Rayleigh quotient: consistent with the two vectors.
  pencil.gamma = pencil.left.dot(pencil.stiffness * pencil.right) / pencil.denominator;
  pencil.right_blades = to_blades(pencil.right, phases, blades, n);
  pencil.left_blades = to_blades(pencil.left, phases, blades, n);
  return pencil;
}

ModeSensitivity mode_sensitivity(const model::Study& study, const OperatingPoint& op,
                                 const model::AssembledCascade& cascade,
                                 const BladeDerivatives& derivatives, double omega0_rad_s,
                                 const CascadeEigenpair& pair, double omega_aero_rad_s,
                                 bool frequency_iteration, double frequency_step) {
  const ModePencil pencil = mode_pencil(study, op, cascade, omega0_rad_s, pair, omega_aero_rad_s);
  const int blades = static_cast<int>(cascade.blades.size());
  const Eigen::Index n = cascade.blades.front().mass.rows();
  ModeSensitivity out;
  out.gamma = pencil.gamma;
  const cd root = kI * root_of_gamma(pencil.gamma);
  out.mu_bar = root.real();
  out.nu_bar = root.imag();
  out.omega_aero_rad_s = omega_aero_rad_s;
  if (frequency_iteration && study.aero) {
    out.dgamma_domega_aero =
        gamma_frequency_derivative(study, op, cascade, pencil, omega_aero_rad_s, frequency_step);
    out.frequency_feedback =
        1.0 - omega0_rad_s * mu_nu_change(out.gamma, out.dgamma_domega_aero).nu;
  }
  const double w2 = omega0_rad_s * omega0_rad_s;
  const std::size_t count = derivatives.parameter_count();
  out.dgamma_fixed.assign(count, std::vector<cd>(blades));
  out.dgamma_total.assign(count, std::vector<cd>(blades));
  out.fixed.assign(count, std::vector<MuNu>(blades));
  out.total.assign(count, std::vector<MuNu>(blades));
  for (std::size_t k = 0; k < count; ++k) {
    for (int s = 0; s < blades; ++s) {
      const BladeMatrixDerivative& d = derivatives.at(k, static_cast<std::size_t>(s));
      const Eigen::VectorXcd q = pencil.right_blades.segment(s * n, n);
      const Eigen::VectorXcd p = pencil.left_blades.segment(s * n, n);
      // w^H E^-1 dK E Y = (E w)^H dK (E Y) / N, E^-1 = E^H / N.
      const cd numerator = p.dot((d.stiffness / w2 - pencil.gamma * d.mass.cast<cd>()) * q) /
                           static_cast<double>(blades);
      const cd dgamma = numerator / pencil.denominator;
      out.dgamma_fixed[k][s] = dgamma;
      out.fixed[k][s] = mu_nu_change(out.gamma, dgamma);
      cd total = dgamma;
      if (frequency_iteration && study.aero) {
        const double domega = omega0_rad_s * out.fixed[k][s].nu / out.frequency_feedback;
        total += out.dgamma_domega_aero * domega;
      }
      out.dgamma_total[k][s] = total;
      out.total[k][s] = mu_nu_change(out.gamma, total);
    }
  }
  return out;
}

cd SecondOrderModel::dgamma_fixed(const std::vector<double>& delta) const {
  const int blades = static_cast<int>(delta.size());
  cd result = 0.0;
  double mean_square = 0.0;
  for (int m = 0; m < blades; ++m) {
    cd dhat = 0.0;
    for (int s = 0; s < blades; ++s)
      dhat += std::polar(delta[s] / blades, -2.0 * std::numbers::pi * m * s / blades);
    if (m == 0) result += g1 * dhat;
    result += c[m] * std::norm(dhat);
  }
  for (double d : delta) mean_square += d * d / blades;
  return result + c_sq * mean_square;
}

MuNu SecondOrderModel::change(const std::vector<double>& delta, bool with_iteration) const {
  cd dgamma = dgamma_fixed(delta);
  if (with_iteration) {
    const double dnu = mu_nu_change(gamma, dgamma).nu;
    dgamma += dgamma_domega_aero * omega0_rad_s * dnu / frequency_feedback;
  }
  const cd before = kI * root_of_gamma(gamma), after = kI * root_of_gamma(gamma + dgamma);
  return {after.real() - before.real(), after.imag() - before.imag()};
}

SecondOrderModel second_order_model(const model::Study& study, const OperatingPoint& op,
                                    const model::AssembledCascade& cascade,
                                    const BladeDerivatives& derivatives, std::size_t parameter,
                                    double omega0_rad_s, const CascadeEigenpair& pair,
                                    double omega_aero_rad_s, double frequency_step) {
  if (cascade.symmetry != MistuningSymmetry::tuned)
    throw DomainError("second-order mistuning model: the cascade must be tuned");
  const int blades = static_cast<int>(cascade.blades.size());
  const Eigen::Index n = cascade.blades.front().mass.rows();
  const ModePencil pencil = mode_pencil(study, op, cascade, omega0_rad_s, pair, omega_aero_rad_s);
  SecondOrderModel out;
  out.gamma = pencil.gamma;
  out.phase = pencil.phases.front();
  out.omega0_rad_s = omega0_rad_s;
  if (study.aero) {
    out.dgamma_domega_aero =
        gamma_frequency_derivative(study, op, cascade, pencil, omega_aero_rad_s, frequency_step);
    out.frequency_feedback =
        1.0 - omega0_rad_s * mu_nu_change(out.gamma, out.dgamma_domega_aero).nu;
  }
  const auto aero = aero_at(study, op, cascade, omega_aero_rad_s, nullptr);
  const double w2 = omega0_rad_s * omega0_rad_s;
  const BladeMatrixDerivative& d = derivatives.at(parameter, 0);
  const Eigen::MatrixXcd mass0 = cascade.blades.front().mass.cast<cd>();
  const Eigen::MatrixXcd k0 = cascade.blades.front().stiffness / w2;
  const cd gamma = pencil.gamma;
  const Eigen::MatrixXcd g = d.stiffness / w2 - gamma * d.mass.cast<cd>();
  const Eigen::MatrixXcd g2 = d.stiffness2 / w2 - gamma * d.mass2.cast<cd>();
  const Eigen::VectorXcd& yr = pencil.right;
  const Eigen::VectorXcd& yl = pencil.left;
  const cd den = pencil.denominator;
  out.g1 = yl.dot(g * yr) / den;
  out.c_sq = 0.5 * yl.dot(g2 * yr) / den;
  out.c.assign(blades, 0.0);
  for (int m = 1; m < blades; ++m) {
    // Wave r + m, driven by dhat_m G y_r: its response -T^-1 G y_r couples
    // back through dhat_-m G.
    const int r = (out.phase + m) % blades;
    const Eigen::MatrixXcd t = k0 - gamma * (mass0 + aero[r]);
    const Eigen::VectorXcd x = Eigen::PartialPivLU<Eigen::MatrixXcd>(t).solve(g * yr);
    out.c[m] = -yl.dot(g * x) / den;
  }
  // The mean (m = 0) couples the mode with the other modes of its own wave:
  // T_r is singular there, so the response is the bordered solve with
  // y_l^H B_r x = 0 (any multiple of y_r adds nothing).
  const Eigen::MatrixXcd br = mass0 + aero[out.phase];
  const Eigen::MatrixXcd tr = k0 - gamma * br;
  Eigen::MatrixXcd bordered = Eigen::MatrixXcd::Zero(n + 1, n + 1);
  bordered.topLeftCorner(n, n) = tr;
  bordered.topRightCorner(n, 1) = br * yr;
  bordered.bottomLeftCorner(1, n) = yl.adjoint() * br;
  Eigen::VectorXcd rhs = Eigen::VectorXcd::Zero(n + 1);
  const Eigen::MatrixXcd g_reduced = g - out.g1 * br;
  rhs.head(n) = g_reduced * yr;
  const Eigen::VectorXcd x0 = Eigen::PartialPivLU<Eigen::MatrixXcd>(bordered).solve(rhs);
  out.c[0] = -(yl.dot(g_reduced * x0.head(n)) + out.g1 * yl.dot(d.mass.cast<cd>() * yr)) / den;
  return out;
}

}  // namespace astromic::analyses
