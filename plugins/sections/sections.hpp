#pragma once
/// Plugin "sections": the cross-section types of scenes (rectangle, i_section, c_section, t_section,
/// l_section, box, circle, annulus, polygon, union, import). Each factory meshes its section with
/// gmsh and returns a MeshedSection (geometry/section_mesh.hpp) with its properties.
#include "core/registry.hpp"

namespace peribeam::sections {

/// Registers every section type under Kind::section.
void register_plugin(Registry& registry);

}  // namespace peribeam::sections
