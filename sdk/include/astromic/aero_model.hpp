// Aerodynamic model interface: unsteady airloads on a two-dimensional
// cascade of flat plates oscillating in plunge and pitch.
//
// Conventions (docs/theory/aero-conventions.md is the long form):
//  - time factor e^{+i omega t}; reduced frequency k = omega b / U, with b the
//    semichord and U the chordwise relative speed;
//  - x along the chord, from leading to trailing edge (flow in +x); y normal,
//    positive "up"; lift L positive up, plunge h positive DOWN (-y), pitch
//    alpha and moment M positive leading edge up, about the pivot x = a b
//    (a in semichords aft of mid-chord);
//  - blade n (any integer) has its leading edge displaced from blade 0's by
//    n s sin(stagger) along +x (downstream) and n s cos(stagger) along +y,
//    s being the gap (blade pitch); it moves as h_n = h e^{i n sigma},
//    alpha_n = alpha e^{i n sigma}. In a rotor, blade n+1 trails blade n in
//    the direction of rotation, so 0 < sigma < pi is a forward travelling
//    wave (it travels in the direction of rotation). Loads are on blade 0.
//  - normalisation (Kaza & Kielb eq. 8), per unit span:
//      L = -pi rho b^3 omega^2 [ l_hh h/b + l_ha alpha ]
//      M =  pi rho b^4 omega^2 [ l_ah h/b + l_aa alpha ]
//    For an isolated incompressible airfoil these are Theodorsen's
//    coefficients (see seed notes), e.g. l_hh = 1 - 2 i C(k)/k.
#pragma once

#include <astromic/plugin_base.hpp>
#include <complex>
#include <string>
#include <vector>

namespace astromic {

/// One cascade case (all nondimensional except angles in radians).
struct AeroCase {
  double mach = 0.0;               ///< chordwise relative Mach number
  double reduced_frequency = 0.0;  ///< k = omega b / U, b = semichord
  double gap_chord = 1.0;          ///< s / c, c = 2 b
  double stagger_rad = 0.0;        ///< chord angle from the axial direction
  double ibpa_rad = 0.0;           ///< interblade phase angle sigma
  double pivot = 0.0;              ///< a, semichords aft of mid-chord
};

enum class AeroStatus {
  ok,              ///< converged to the requested tolerance
  near_resonance,  ///< converged, but within the plugin's margin of an acoustic resonance
  resonant,  ///< at an acoustic resonance: values are the finite limit or unusable (see message)
};

ASTROMIC_SDK_API const char* to_string(AeroStatus status);

struct AeroCoefficients {
  std::complex<double> l_hh, l_ha, l_ah, l_aa;
  double error_estimate = 0.0;  ///< estimated max abs error of the four coefficients
  AeroStatus status = AeroStatus::ok;
  double resonance_margin =
      1e300;  ///< distance from the nearest acoustic resonance (plugin-defined measure, see docs)
  std::string message;  ///< empty when status == ok
};

/// Chordwise pressure jump per unit motion (optional output).
struct PressureJump {
  std::vector<double> x_over_b;  ///< chordwise stations, -1 = leading edge, +1 = trailing edge
  std::vector<std::complex<double>> per_plunge;  ///< Delta p / (rho U^2 h/b)
  std::vector<std::complex<double>> per_pitch;   ///< Delta p / (rho U^2 alpha)
};

/// Screening instance (SDK 0.3). Besides the configured instance the
/// framework makes a second one of every aero plugin, used only to rank the
/// modes before their frequency iteration (whose aerodynamics come from the
/// configured instance): a plugin that declares a boolean parameter
/// `screening` gets it set to true, and should then skip its error control
/// (values to about 1e-4 of max |l| are plenty); otherwise a real parameter
/// `tolerance` is raised to 1e-3. A plugin with neither is used as
/// configured.
class ASTROMIC_SDK_API AeroModel : public Plugin {
 public:
  ~AeroModel() override;
  PluginKind kind() const final { return PluginKind::aero_model; }

  /// Empty when the model can evaluate `c`; otherwise a message that names
  /// the violated limit (e.g. "mach = 1.2 outside [0, 1) of smith_subsonic").
  virtual std::string check(const AeroCase& c) const = 0;

  /// Thread-safe: called concurrently from several threads. Throws
  /// DomainError when check(c) is not empty, ConvergenceError when the
  /// tolerance cannot be reached.
  virtual AeroCoefficients coefficients(const AeroCase& c) const = 0;

  /// Optional; the default throws DomainError("not provided").
  virtual PressureJump pressure_jump(const AeroCase& c, int points) const;

  /// Optional (SDK 0.3): the case's AeroCoefficients::resonance_margin
  /// without computing the loads (a closed form for the built-in plugins),
  /// so that the framework can see where a frequency iteration may meet an
  /// acoustic resonance. The default returns 0 ("may be resonant").
  virtual double resonance_margin(const AeroCase& c) const;
};

}  // namespace astromic
