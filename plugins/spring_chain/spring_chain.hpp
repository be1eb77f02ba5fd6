#pragma once
/// Plugin "spring_chain": a chain of two-node springs along y with a closed-form answer. A
/// verification body: it drives the whole pipeline (dofs, loads, constraints, couplings, probes)
/// with results a reader can check by hand.
#include "core/registry.hpp"

namespace peribeam::spring_chain {

/// Registers body spring_chain and coupling node_tie.
void register_plugin(Registry& registry);

}  // namespace peribeam::spring_chain
