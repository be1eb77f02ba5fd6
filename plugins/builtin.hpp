#pragma once
/// The built-in plugins, registered into a kernel's registry.
#include "core/registry.hpp"

namespace peribeam {

/// Calls register_plugin of every built-in plugin.
void register_builtin_plugins(Registry& registry);

}  // namespace peribeam
