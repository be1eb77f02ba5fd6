#pragma once
/// Plugin "modal": natural frequencies and mode shapes, K φ = ω² M φ, under the scene's constraints
/// and couplings (eliminated like the static solve), by shift-invert Lanczos (Spectra) on a CHOLMOD
/// factor.
#include "core/registry.hpp"

namespace peribeam::modal {

/// Registers analysis modal.
void register_plugin(Registry& registry);

}  // namespace peribeam::modal
