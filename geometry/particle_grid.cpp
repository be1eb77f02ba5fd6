// Triangle surfaces and the particles inside them: the only translation unit that includes CGAL.
#include "geometry/particle_grid.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <cctype>

#include "core/error.hpp"

namespace peribeam {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

struct Soup {
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
};

Soup to_soup(const TriangleSurface& s) {
  Soup out;
  for (const auto& v : s.vertices) out.points.emplace_back(v[0], v[1], v[2]);
  for (const auto& t : s.triangles) out.polygons.push_back({std::size_t(t[0]), std::size_t(t[1]), std::size_t(t[2])});
  return out;
}

/// Builds the mesh, or returns the reason it cannot be the boundary of a solid.
std::string build_checked_mesh(const TriangleSurface& s, Mesh& mesh) {
  if (s.triangles.empty()) return "the surface has no triangles";
  for (const auto& t : s.triangles)
    for (int v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= s.vertices.size()) return "a triangle refers to a missing vertex";
  Soup soup = to_soup(s);
  if (!PMP::is_polygon_soup_a_polygon_mesh(soup.polygons))
    return "check 'orientable manifold' failed: the triangles are not a consistently oriented 2-manifold (an edge is shared "
           "by more than two triangles, a vertex is non-manifold, or neighbouring triangles have opposite orientations)";
  PMP::polygon_soup_to_polygon_mesh(soup.points, soup.polygons, mesh);
  if (!CGAL::is_closed(mesh)) {
    std::size_t border = 0;
    for (auto h : mesh.halfedges())
      if (mesh.is_border(h)) ++border;
    return "check 'closed' failed: the surface has " + std::to_string(border) + " boundary edges (holes)";
  }
  if (PMP::does_self_intersect(mesh)) {
    std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
    PMP::self_intersections(mesh, std::back_inserter(pairs));
    std::string msg =
        "check 'not self-intersecting' failed: " + std::to_string(pairs.size()) + " pairs of triangles intersect";
    if (!pairs.empty())
      msg += " (e.g. triangles " + std::to_string(std::size_t(pairs[0].first)) + " and " +
             std::to_string(std::size_t(pairs[0].second)) + ")";
    return msg;
  }
  if (!PMP::is_outward_oriented(mesh))
    return "check 'outward oriented' failed: the triangles are oriented inward (reverse their vertex order)";
  return "";
}

}  // namespace

TriangleSurface read_triangle_surface(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".stl" && ext != ".off" && ext != ".obj")
    throw InputError("surface file '" + file.string() + "': unknown format '" + ext + "' (use .stl, .off or .obj)");
  if (!std::filesystem::exists(file)) throw InputError("surface file '" + file.string() + "' does not exist");
  Soup soup;
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_soup(file.string(), soup.points, soup.polygons, CGAL::parameters::verbose(false));
  } catch (const std::exception& e) {
    throw InputError("surface file '" + file.string() + "' cannot be read: " + e.what());
  }
  if (!ok || soup.points.empty())
    throw InputError("surface file '" + file.string() + "' cannot be read as " + ext.substr(1) + " (or holds no triangles)");
  // STL repeats every vertex per facet: merge exact duplicates so that triangles share edges.
  PMP::merge_duplicate_points_in_polygon_soup(soup.points, soup.polygons);
  TriangleSurface out;
  for (const auto& p : soup.points) out.vertices.emplace_back(p.x(), p.y(), p.z());
  for (std::size_t f = 0; f < soup.polygons.size(); ++f) {
    const auto& poly = soup.polygons[f];
    if (poly.size() != 3)
      throw InputError("surface file '" + file.string() + "': face " + std::to_string(f) + " has " +
                       std::to_string(poly.size()) + " vertices; only triangles are accepted");
    out.triangles.push_back({static_cast<int>(poly[0]), static_cast<int>(poly[1]), static_cast<int>(poly[2])});
  }
  return out;
}

std::string check_closed_surface(const TriangleSurface& surface) {
  Mesh mesh;
  return build_checked_mesh(surface, mesh);
}

ParticleGrid grid_in_surface(const GridSpec& spec, const TriangleSurface& surface, const std::string& what) {
  Mesh mesh;
  const std::string problem = build_checked_mesh(surface, mesh);
  if (!problem.empty()) throw InputError(what + ": " + problem);
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& v : surface.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  CGAL::Side_of_triangle_mesh<Mesh, Kernel> side(mesh);
  return grid_in_bounds(spec, lo, hi, [&](const Vec3& x) {
    // Closed rule: boundary points belong to the solid.
    return side(Point(x[0], x[1], x[2])) != CGAL::ON_UNBOUNDED_SIDE;
  });
}

}  // namespace peribeam
