#pragma once
/// Structured section meshes built by hand for tests that must not depend on gmsh.
#include <memory>

#include "core/kernel.hpp"
#include "geometry/section_mesh.hpp"

namespace peribeam::test {

/// Rectangle [x0, x1] × [z0, z1] in nx × nz cells of the given order (1 = L4, 2 = L9, 3 = L16),
/// one part named `part`.
std::shared_ptr<SectionMesh> rectangle_mesh(double x0, double x1, double z0, double z1, int nx, int nz, int order,
                                            const std::string& part = "all");
/// Annulus r_in ≤ r ≤ r_out in nr × nt cells (nodes on the true circles).
std::shared_ptr<SectionMesh> annulus_mesh(double r_in, double r_out, int nr, int nt, int order);

}  // namespace peribeam::test

namespace peribeam {
class Registry;
}
namespace peribeam::test {
/// Registers test-only section types built by hand (no gmsh): test_rectangle {x: [a,b], z: [a,b],
/// nx, nz, order} and test_annulus {r_in, r_out, nr, nt, order}.
void register_test_sections(Registry& registry);
/// make_kernel() plus register_test_sections().
Kernel make_test_kernel();
}  // namespace peribeam::test
