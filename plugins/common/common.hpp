#pragma once
/// Plugin "common": the types every scene needs whatever its bodies are — isotropic material,
/// clamp / fix constraints, point forces, and the CHOLMOD / UMFPACK / CG solvers.
#include "core/registry.hpp"

namespace peribeam::common {

/// Registers material isotropic, constraints clamp and fix, load point_force, solvers cholmod,
/// umfpack and cg.
void register_plugin(Registry& registry);

}  // namespace peribeam::common
