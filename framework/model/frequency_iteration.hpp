// The paper's steps 3-5: the aero matrix depends on the eigenvalue through
// the reduced frequency, so for each mode of interest the frequency at
// which the aerodynamics are evaluated is iterated until it equals the
// mode's own frequency. The mode is followed across iterations by
// eigenvector correlation (MAC), not by its position in a sorted list.
#pragma once

#include <vector>

#include "model/study.hpp"

namespace astromic::model {

struct IterationSettings {
  double tolerance = 1e-6;  ///< relative change of the frequency
  int max_iterations = 30;
  Accuracy accuracy = Accuracy::exact;  ///< of the aerodynamics the iteration evaluates
};

struct IteratedMode {
  CascadeEigenpair pair;
  double omega_aero_rad_s = 0.0;  ///< frequency the aerodynamics were evaluated at
  int iterations = 0;
  bool converged = false;
  double correlation = 1.0;  ///< MAC between the last two iterates
};

/// A mode's frequency omega = nu_bar omega0 (nu_bar = Re sqrt(gamma) >= 0).
double mode_frequency_rad_s(const CascadeEigenpair& pair, double omega0_rad_s);

/// All eigenpairs at one aero frequency (phases: see AeroMatrixBuilder::build).
std::vector<CascadeEigenpair> solve_cascade(const Study& study, const AssembledCascade& cascade,
                                            const OperatingPoint& op, double omega0_rad_s,
                                            double omega_aero_rad_s, CascadeProblem* problem_out,
                                            const std::vector<int>* phases = nullptr,
                                            std::vector<StripAeroReport>* report = nullptr,
                                            Accuracy accuracy = Accuracy::exact,
                                            const std::vector<double>* strip_omega_rad_s = nullptr);

/// Iterates each of `start` (eigenpairs of a solve at omega0) to its own
/// frequency. Independent modes run on study.threads threads; the result
/// does not depend on the thread count. With `live_strips` (one mask per
/// start mode, one entry per strip; an empty mask means all strips), only
/// the marked strips' aerodynamics follow the iterated frequency and the
/// others stay at omega0: a cheap probe of what the strips near an acoustic
/// resonance do to a mode.
std::vector<IteratedMode> iterate_frequencies(
    const Study& study, const AssembledCascade& cascade, const OperatingPoint& op,
    double omega0_rad_s, const std::vector<CascadeEigenpair>& start,
    const IterationSettings& settings, const std::vector<std::vector<char>>* live_strips = nullptr);

}  // namespace astromic::model
