// The `beam_galerkin` structural plugin: BeamModel behind the SDK interface.
#pragma once

#include <astromic/parameters.hpp>
#include <astromic/plugin.hpp>
#include <astromic/structural_model.hpp>

#include "beam_galerkin/beam_model.hpp"

namespace astromic::beam {

class BeamGalerkinModel final : public astromic::StructuralModel {
 public:
  BeamGalerkinModel(const BladeDefinition& blade, const BeamOptions& options);

  astromic::BladeGeometry geometry() const override;
  std::vector<std::string> property_names() const override;
  astromic::BladeMatrices assemble(const astromic::OperatingPoint& op,
                                   const astromic::BladeModification& mod) const override;
  astromic::ModeShapeBasis shape_basis(const std::vector<double>& span_fractions) const override;
  std::string summary() const override;

  const BeamModel& model() const { return model_; }

 private:
  BeamModel model_;
};

/// Options from the plugin's validated parameters (modes.*, quadrature_points, damping.*).
BeamOptions parse_beam_options(const astromic::ParameterSet& parameters);

}  // namespace astromic::beam

/// Descriptor (name "beam_galerkin", kind structural_model) and factory.
const astromic::PluginEntry& beam_galerkin_entry();
