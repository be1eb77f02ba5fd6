#pragma once
/// Plugin "linear_static": the analysis K u = f (the default `analysis:`).
#include "core/registry.hpp"

namespace peribeam::linear_static {

/// Registers analysis linear_static and makes it the default analysis.
void register_plugin(Registry& registry);

}  // namespace peribeam::linear_static
