// astromic SDK version. Bump ASTROMIC_SDK_ABI_VERSION whenever a type that
// crosses the host/plugin boundary changes layout or meaning; the loader
// refuses plugins built against another ABI version. The minor version
// counts additions to the contract (0.2: the parameter unit "path"; 0.3:
// the aero models' screening instance and AeroModel::resonance_margin, see
// aero_model.hpp; ABI 2 for the new virtual function; 0.4: CascadeProblem::
// wanted_phases, ABI 3 for the new member; 0.5: StructuralModel::shape_basis
// and StructuralModel::summary, ABI 4 for the new virtual functions; 0.6:
// the inline parameter_spec helper, no ABI change).
#pragma once

#define ASTROMIC_SDK_VERSION_MAJOR 0
#define ASTROMIC_SDK_VERSION_MINOR 6
#define ASTROMIC_SDK_VERSION_PATCH 0
#define ASTROMIC_SDK_VERSION_STRING "0.6.0"
#define ASTROMIC_SDK_ABI_VERSION 4

#if defined(_WIN32)
#define ASTROMIC_SDK_API __declspec(dllexport)
#else
#define ASTROMIC_SDK_API __attribute__((visibility("default")))
#endif
