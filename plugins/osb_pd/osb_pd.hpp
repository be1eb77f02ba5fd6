#pragma once
/// Plugin `osb_pd`: peridynamic bodies (osb_pd, bond_pd) and the loads on particle regions
/// (body_force, distributed_force).
#include "core/registry.hpp"

namespace peribeam::osb_pd {

/// Registers the body types osb_pd and bond_pd and the loads body_force and distributed_force.
void register_plugin(Registry& registry);

}  // namespace peribeam::osb_pd
