// Out-of-line destructors and enum names: the vtables and type_info of the
// interfaces live in the SDK library, shared by host and plugins.
#include <astromic/astromic.hpp>

namespace astromic {

Plugin::~Plugin() = default;
AeroModel::~AeroModel() = default;
StructuralModel::~StructuralModel() = default;
ModeShapeBasis StructuralModel::shape_basis(const std::vector<double>&) const { return {}; }
std::string StructuralModel::summary() const { return {}; }
MistuningPattern::~MistuningPattern() = default;
CascadeSolver::~CascadeSolver() = default;

PressureJump AeroModel::pressure_jump(const AeroCase& /*c*/, int /*points*/) const {
  throw DomainError("this aero model does not provide the chordwise pressure jump");
}

double AeroModel::resonance_margin(const AeroCase& /*c*/) const { return 0.0; }

const char* to_string(PluginKind kind) {
  switch (kind) {
    case PluginKind::structural_model:
      return "structural_model";
    case PluginKind::aero_model:
      return "aero_model";
    case PluginKind::mistuning_pattern:
      return "mistuning_pattern";
    case PluginKind::solver:
      return "solver";
  }
  return "unknown";
}

const char* to_string(AeroStatus status) {
  switch (status) {
    case AeroStatus::ok:
      return "ok";
    case AeroStatus::near_resonance:
      return "near_resonance";
    case AeroStatus::resonant:
      return "resonant";
  }
  return "unknown";
}

const char* to_string(ModeFamily family) {
  switch (family) {
    case ModeFamily::flap:
      return "flap";
    case ModeFamily::edge:
      return "edge";
    case ModeFamily::torsion:
      return "torsion";
  }
  return "unknown";
}

const char* to_string(MistuningSymmetry symmetry) {
  switch (symmetry) {
    case MistuningSymmetry::tuned:
      return "tuned";
    case MistuningSymmetry::alternate:
      return "alternate";
    case MistuningSymmetry::general:
      return "general";
  }
  return "unknown";
}

}  // namespace astromic
