#pragma once
/// Output types of the scene's `outputs:` list (vtu, axis_csv, figure) and `peribeam render`.
/// Bodies are reached through core interfaces only (Body::output_mesh, Body::sample, ParticleSet),
/// so no plugin header appears here; VTK stays in figures.cpp and vtu_writer.cpp.
#include <filesystem>
#include <string>
#include <vector>

#include "core/kernel.hpp"
#include "tools/figures.hpp"
#include "tools/vtu_writer.hpp"

namespace peribeam {

/// Registers output types vtu, axis_csv and figure (plugin name "outputs").
void register_outputs(Registry& registry);

/// The grid of run.bodies[k] with its fields: a solid (Body::output_mesh) with point arrays
/// displacement, displacement_magnitude, strain and stress (3×3 tensors, 9 components), von_mises;
/// or a particle set as vertices with displacement, displacement_magnitude, volume, the body's
/// particle_fields, interface (1 for particles in a coupling's constraints), and strain, stress,
/// von_mises from the nonlocal deformation gradient over the horizon (when the material is
/// isotropic). Empty when the body shows nothing.
VtuGrid body_grid(const RunResult& run, std::size_t k, int axial_cells);

/// Line data along a body's axis: y and u_x, u_y, u_z at Body::output_mesh's axis points (NaN
/// where a point lies outside the material).
struct AxisLine {
  std::string body;
  std::vector<double> y, ux, uy, uz;
};
/// Axis lines of every body that has an axis.
std::vector<AxisLine> axis_lines(const RunResult& run);

/// What `peribeam render` does: for one folder, re-renders the figure outputs of its
/// scene.resolved.yaml (or a deformed view when it lists none) from the written .vtu and CSV
/// files; for several folders, also a line plot of u_z along the axis with one curve per run.
/// Returns the paths written.
std::vector<std::filesystem::path> render_results(const Kernel& kernel, const std::vector<std::filesystem::path>& dirs,
                                                  const std::filesystem::path& out_dir);

}  // namespace peribeam
