#include "plugins/sections/sections.hpp"

#include "plugins/sections/section_common.hpp"

namespace peribeam::sections {

void register_plugin(Registry& reg) {
  register_basic_shapes(reg);
  register_profiles(reg);
  register_outline_shapes(reg);
  register_import(reg);
}

}  // namespace peribeam::sections
