#include "cascade_solver_common.hpp"

#include <algorithm>
#include <astromic/errors.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace astromic::cascade_solvers {

namespace {

template <typename Matrix>
void check_blocks(const std::vector<Matrix>& blocks, const char* key, int count, int dof) {
  if (static_cast<int>(blocks.size()) != count) {
    throw ParameterError(key, std::string("cascade problem: '") + key + "' has " +
                                  std::to_string(blocks.size()) + " matrices, expected " +
                                  std::to_string(count) + " (one per blade / phase index)");
  }
  for (int i = 0; i < count; ++i) {
    const auto& block = blocks[static_cast<std::size_t>(i)];
    if (block.rows() != dof || block.cols() != dof) {
      throw ParameterError(key, std::string("cascade problem: ") + key + "[" + std::to_string(i) +
                                    "] is " + std::to_string(block.rows()) + "x" +
                                    std::to_string(block.cols()) + ", expected " +
                                    std::to_string(dof) + "x" + std::to_string(dof));
    }
    if (!block.allFinite()) {
      throw ParameterError(key, std::string("cascade problem: ") + key + "[" + std::to_string(i) +
                                    "] contains NaN or infinite entries");
    }
  }
}

template <typename Matrix>
double relative_difference(const Matrix& a, const Matrix& reference) {
  const double scale = reference.norm();
  const double difference = (a - reference).norm();
  if (scale == 0.0) return difference == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  return difference / scale;
}

// Empty when blocks[s] equals blocks[s % period] for all s within tolerance.
template <typename Matrix>
std::string periodic_violation(const std::vector<Matrix>& blocks, const char* what, int period,
                               double tolerance) {
  for (std::size_t s = static_cast<std::size_t>(period); s < blocks.size(); ++s) {
    const std::size_t reference = s % static_cast<std::size_t>(period);
    const double difference = relative_difference(blocks[s], blocks[reference]);
    if (!(difference <= tolerance)) {
      std::ostringstream message;
      message << what << " of blade " << s << " differs from blade " << reference
              << " by a relative " << difference << " (tolerance " << tolerance << ")";
      return message.str();
    }
  }
  return {};
}

}  // namespace

int validated_dof_per_blade(const CascadeProblem& problem) {
  if (problem.blade_count < 1) {
    throw ParameterError("blade_count", "cascade problem: blade_count must be >= 1, got " +
                                            std::to_string(problem.blade_count));
  }
  if (!(problem.reference_frequency_rad_s > 0.0) ||
      !std::isfinite(problem.reference_frequency_rad_s)) {
    throw ParameterError("reference_frequency_rad_s",
                         "cascade problem: the reference frequency omega0 must be positive and "
                         "finite");
  }
  if (problem.mass.empty()) {
    throw ParameterError("mass", "cascade problem: no mass matrices");
  }
  const auto dof = static_cast<int>(problem.mass.front().rows());
  if (dof < 1) throw ParameterError("mass", "cascade problem: empty mass matrix");
  check_blocks(problem.mass, "mass", problem.blade_count, dof);
  check_blocks(problem.stiffness, "stiffness", problem.blade_count, dof);
  check_blocks(problem.aero, "aero", problem.blade_count, dof);
  return dof;
}

std::vector<bool> wanted_blocks(const CascadeProblem& problem) {
  const auto n = static_cast<std::size_t>(problem.blade_count);
  if (problem.wanted_phases.empty()) return std::vector<bool>(n, true);
  std::vector<bool> wanted(n, false);
  for (int r : problem.wanted_phases) {
    if (r < 0 || r >= problem.blade_count) {
      throw ParameterError("wanted_phases", "cascade problem: phase index " + std::to_string(r) +
                                                " outside 0.." +
                                                std::to_string(problem.blade_count - 1));
    }
    wanted[static_cast<std::size_t>(r)] = true;
  }
  return wanted;
}

std::string tuned_violation(const CascadeProblem& problem, double tolerance) {
  std::string why = periodic_violation(problem.mass, "mass", 1, tolerance);
  if (why.empty()) why = periodic_violation(problem.stiffness, "stiffness", 1, tolerance);
  return why;
}

std::string alternate_violation(const CascadeProblem& problem, double tolerance) {
  if (problem.blade_count % 2 != 0) {
    return "alternate mistuning needs an even blade_count, got " +
           std::to_string(problem.blade_count);
  }
  std::string why = periodic_violation(problem.mass, "mass", 2, tolerance);
  if (why.empty()) why = periodic_violation(problem.stiffness, "stiffness", 2, tolerance);
  return why;
}

std::complex<double> unit_phase(long long m, int blade_count) {
  const long long n = blade_count;
  const long long reduced = ((m % n) + n) % n;
  return std::polar(1.0,
                    2.0 * std::numbers::pi * static_cast<double>(reduced) / static_cast<double>(n));
}

Eigen::VectorXcd wave_to_blade(const Eigen::VectorXcd& wave, int blade_count, int dof) {
  std::vector<std::complex<double>> phase(static_cast<std::size_t>(blade_count));
  for (int m = 0; m < blade_count; ++m)
    phase[static_cast<std::size_t>(m)] = unit_phase(m, blade_count);
  Eigen::VectorXcd blade = Eigen::VectorXcd::Zero(wave.size());
  for (int r = 0; r < blade_count; ++r) {
    const auto y_r = wave.segment(static_cast<Eigen::Index>(r) * dof, dof);
    if (y_r.squaredNorm() == 0.0) continue;  // tuned/alternate waves are sparse
    for (int s = 0; s < blade_count; ++s) {
      blade.segment(static_cast<Eigen::Index>(s) * dof, dof) +=
          phase[static_cast<std::size_t>((r * s) % blade_count)] * y_r;
    }
  }
  return blade;
}

CascadeEigenpair make_eigenpair(std::complex<double> gamma, Eigen::VectorXcd wave, int blade_count,
                                int dof) {
  eigen::normalize_phase(wave);
  CascadeEigenpair pair;
  pair.gamma = gamma;
  pair.blade_coordinates = wave_to_blade(wave, blade_count, dof);
  pair.wave_coordinates = std::move(wave);
  return pair;
}

void sort_eigenpairs(std::vector<CascadeEigenpair>& pairs) {
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const CascadeEigenpair& a, const CascadeEigenpair& b) {
                     if (a.gamma.real() != b.gamma.real()) return a.gamma.real() < b.gamma.real();
                     return a.gamma.imag() < b.gamma.imag();
                   });
}

WavePencil wave_pencil(const CascadeProblem& problem, int dof) {
  const int n_blades = problem.blade_count;
  const double inverse_omega0_squared =
      1.0 / (problem.reference_frequency_rad_s * problem.reference_frequency_rad_s);
  // Block (r, r') depends on d = r - r' only:
  //   hat_d = (1/N) sum_s e^{-i 2 pi d s / N} X_s   (a DFT over the blades).
  std::vector<Eigen::MatrixXcd> stiffness_hat(static_cast<std::size_t>(n_blades));
  std::vector<Eigen::MatrixXcd> mass_hat(static_cast<std::size_t>(n_blades));
  for (int d = 0; d < n_blades; ++d) {
    Eigen::MatrixXcd k_sum = Eigen::MatrixXcd::Zero(dof, dof);
    Eigen::MatrixXcd m_sum = Eigen::MatrixXcd::Zero(dof, dof);
    for (int s = 0; s < n_blades; ++s) {
      const std::complex<double> phase = unit_phase(-static_cast<long long>(d) * s, n_blades);
      k_sum += phase * problem.stiffness[static_cast<std::size_t>(s)];
      m_sum += phase * problem.mass[static_cast<std::size_t>(s)].cast<std::complex<double>>();
    }
    stiffness_hat[static_cast<std::size_t>(d)] = k_sum * (inverse_omega0_squared / n_blades);
    mass_hat[static_cast<std::size_t>(d)] = m_sum / static_cast<double>(n_blades);
  }
  const Eigen::Index size = static_cast<Eigen::Index>(n_blades) * dof;
  WavePencil pencil{Eigen::MatrixXcd(size, size), Eigen::MatrixXcd(size, size)};
  for (int r = 0; r < n_blades; ++r) {
    for (int rp = 0; rp < n_blades; ++rp) {
      const auto d = static_cast<std::size_t>(((r - rp) % n_blades + n_blades) % n_blades);
      const Eigen::Index row = static_cast<Eigen::Index>(r) * dof;
      const Eigen::Index col = static_cast<Eigen::Index>(rp) * dof;
      pencil.stiffness.block(row, col, dof, dof) = stiffness_hat[d];
      pencil.mass.block(row, col, dof, dof) = mass_hat[d];
    }
    pencil.mass.block(static_cast<Eigen::Index>(r) * dof, static_cast<Eigen::Index>(r) * dof, dof,
                      dof) += problem.aero[static_cast<std::size_t>(r)];
  }
  return pencil;
}

std::vector<ParameterSpec> solver_parameter_specs(bool with_symmetry_tolerance) {
  std::vector<ParameterSpec> specs;
  specs.push_back(ParameterSpec{
      .name = "method",
      .type = ParameterType::string,
      .unit = "",
      .default_value = std::string("auto"),
      .minimum = std::nullopt,
      .maximum = std::nullopt,
      .choices = {"auto", "lapack_zggev", "eigen_standard", "lapack_standard"},
      .description = "generalized eigensolver: LAPACK QZ (zggev), or LU reduction to B^-1 K "
                     "followed by Eigen's complex Schur solver or by LAPACK zgeev (fastest); "
                     "auto: the zgeev reduction when B is well conditioned (reciprocal "
                     "condition above 1e-8), else QZ",
      .required = false});
  if (with_symmetry_tolerance) {
    specs.push_back(ParameterSpec{
        .name = "symmetry_tolerance",
        .type = ParameterType::real,
        .unit = "1",
        .default_value = kDefaultSymmetryTolerance,
        .minimum = 0.0,
        .maximum = 1e-3,
        .choices = {},
        .description =
            "relative Frobenius-norm difference up to which blade matrices count as identical",
        .required = false});
  }
  return specs;
}

SolverOptions read_solver_options(const ParameterSet& parameters) {
  SolverOptions options;
  if (parameters.has("method")) {
    options.method = eigen::parse_generalized_method(parameters.get_string("method"));
  }
  if (parameters.has("symmetry_tolerance")) {
    options.symmetry_tolerance = parameters.get_real("symmetry_tolerance");
    if (!(options.symmetry_tolerance >= 0.0) || !std::isfinite(options.symmetry_tolerance)) {
      throw ParameterError("symmetry_tolerance", "symmetry_tolerance must be finite and >= 0");
    }
  }
  return options;
}

}  // namespace astromic::cascade_solvers
