#pragma once
/// Plugin "quasi_static_fracture": crack growth in the PD bodies that have a failure criterion, by
/// the sequentially linear scheme (docs/fracture.md) under load or displacement control.
#include "core/registry.hpp"

namespace peribeam::quasi_static_fracture {

/// Registers analysis quasi_static_fracture.
void register_plugin(Registry& registry);

}  // namespace peribeam::quasi_static_fracture
