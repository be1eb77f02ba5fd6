#include "plugins/builtin.hpp"

#include "plugins/common/common.hpp"
#include "plugins/spring_chain/spring_chain.hpp"

namespace peribeam {

void register_builtin_plugins(Registry& registry) {
  // One line per plugin.
  registry.set_current_plugin("common");
  common::register_plugin(registry);
  registry.set_current_plugin("spring_chain");
  spring_chain::register_plugin(registry);
  registry.set_current_plugin("");
}

}  // namespace peribeam
