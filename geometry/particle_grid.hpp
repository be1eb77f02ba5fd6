#pragma once
/// Particle grids for peridynamic bodies: the points origin + Δx·(i, j, k) that lie inside a box, an
/// extruded section (some of its parts, over a y-range) or a closed triangle surface. Plain header:
/// CGAL stays inside particle_grid.cpp.
///
/// Boundary rule (one rule for every region kind): a grid point belongs to the region when it lies in
/// the closed region grown by 1e-9·Δx, so points exactly on a boundary are kept. Place the origin at
/// cell centres (the default: the region's lower bounding-box corner + Δx/2) so that no point sits on
/// a boundary and the volumes Δx³ sum to the region's volume.
#include <array>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "geometry/section_mesh.hpp"

namespace peribeam {

/// Regular particles with their volumes; positions[i] = origin + spacing·index[i].
struct ParticleGrid {
  double spacing = 1;          ///< Δx (length)
  Vec3 origin = Vec3::Zero();  ///< a grid point (length)
  std::vector<Vec3>
      positions;  ///< particle coordinates (length); y slowest, then z, x fastest (layers of constant y are contiguous)
  std::vector<std::array<long, 3>> index;  ///< integer grid indices (i, j, k) of each particle
  std::vector<double> volumes;             ///< V_i = Δx³ (length³)
  std::size_t size() const { return positions.size(); }
};

/// Where the grid points are: spacing Δx and, optionally, one grid point (else the default rule).
struct GridSpec {
  double spacing = 1;          ///< Δx > 0 (length)
  std::optional<Vec3> origin;  ///< a grid point; absent = lower bounding-box corner + Δx/2
};

/// Grid points of the closed box [lo, hi] for which inside(x) is true (the building block of the others).
ParticleGrid grid_in_bounds(const GridSpec& spec, const Vec3& lo, const Vec3& hi,
                            const std::function<bool(const Vec3&)>& inside);

/// Grid points in the closed box [lo, hi] (componentwise lo <= hi). Throws InputError for Δx <= 0.
ParticleGrid grid_in_box(const GridSpec& spec, const Vec3& lo, const Vec3& hi);

/// Grid points (x, y, z) with y in [y_from, y_to] and (x, z) inside a cell of `mesh` whose part is in
/// `parts` (all parts when empty). Cells are mapped by their Lagrange geometry (curved edges follow
/// the cell's nodes): (x, z) is inside when the inverse map gives |ξ|, |η| <= 1 + 1e-9.
ParticleGrid grid_in_extruded_section(const GridSpec& spec, const SectionMesh& mesh, const std::vector<int>& parts,
                                      double y_from, double y_to);

/// A closed triangle surface read from STL (ascii or binary), OFF or OBJ.
struct TriangleSurface {
  std::vector<Vec3> vertices;                 ///< duplicate points merged (length)
  std::vector<std::array<int, 3>> triangles;  ///< vertex ids, counter-clockwise seen from outside
};

/// Reads a triangle file (.stl, .off, .obj; the extension picks the format). Throws InputError when the
/// file cannot be read or holds non-triangular faces.
TriangleSurface read_triangle_surface(const std::filesystem::path& file);

/// What is wrong with a surface as the boundary of a solid, or "" when it is a valid closed,
/// non-self-intersecting, outward-oriented triangle mesh. Names the first failed check.
std::string check_closed_surface(const TriangleSurface& surface);

/// Grid points inside (or on) a closed surface; throws InputError naming `what` (e.g. the file) and the
/// failed check when check_closed_surface reports a problem.
ParticleGrid grid_in_surface(const GridSpec& spec, const TriangleSurface& surface, const std::string& what);

}  // namespace peribeam
