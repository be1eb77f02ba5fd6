// Section meshing through the gmsh C++ API (OpenCASCADE kernel). The only file that includes gmsh.h.
#include "geometry/section_gmsh.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <set>
#include <sstream>
#include <unordered_map>

namespace peribeam {

namespace {

constexpr double kPi = 3.14159265358979323846;

// gmsh is one global library state: every use holds this lock from initialize to finalize, so
// meshes made from several threads (or tests) never share a half-built model.
std::mutex& gmsh_mutex() {
  static std::mutex m;
  return m;
}

class GmshSession {
 public:
  explicit GmshSession(bool verbose) : lock_(gmsh_mutex()) {
    // No argv and no config files: a user's ~/.gmshrc must not change our meshes.
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", verbose ? 1 : 0);
    // Throw (as std::string) instead of printing and carrying on.
    gmsh::option::setNumber("General.AbortOnError", 2);
    gmsh::model::add("section");
  }
  ~GmshSession() { gmsh::finalize(); }
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

 private:
  std::lock_guard<std::mutex> lock_;
};

std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

void require_positive(double v, const std::string& key, const std::string& what) {
  if (!(v > 0) || !std::isfinite(v)) throw SectionInputError(key, what + " must be positive, got " + fmt(v));
}

void require_divisions(int n, const std::string& key) {
  if (n < 1) throw SectionInputError(key, "divisions must be at least 1, got " + std::to_string(n));
}

void require_order(int order) {
  if (order < 1 || order > 3)
    throw SectionInputError("mesh.element", "cell order must be 1 (L4), 2 (L9) or 3 (L16), got " + std::to_string(order));
}

double signed_area(const std::vector<Eigen::Vector2d>& p) {
  double a = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto& u = p[k];
    const auto& v = p[(k + 1) % p.size()];
    a += u[0] * v[1] - v[0] * u[1];
  }
  return a / 2;
}

/// Reads the quads of the given surfaces out of the current gmsh model into a SectionMesh.
/// `surfaces` holds (surface tag, part index).
SectionMesh extract_mesh(int order, const std::vector<std::pair<int, int>>& surfaces,
                         std::vector<std::string> part_names, std::map<std::string, std::vector<int>> groups,
                         const std::string& error_key) {
  SectionMesh mesh;
  mesh.order = order;
  mesh.part_names = std::move(part_names);
  mesh.groups = std::move(groups);

  std::vector<std::size_t> node_tags;
  std::vector<double> coords, params;
  gmsh::model::mesh::getNodes(node_tags, coords, params, -1, -1, false, false);
  std::unordered_map<std::size_t, std::size_t> gmsh_index;  // gmsh node tag -> position in node_tags
  gmsh_index.reserve(node_tags.size());
  double scale = 0;
  for (std::size_t k = 0; k < node_tags.size(); ++k) {
    gmsh_index[node_tags[k]] = k;
    scale = std::max({scale, std::abs(coords[3 * k]), std::abs(coords[3 * k + 1])});
  }

  // Tensor-product position of each gmsh local node, from gmsh's own reference coordinates (this
  // covers its 16-node quad, whose edge and interior nodes are not in tensor order).
  // MSH element types of the complete quads (stable across gmsh versions; 4.8.4's getElementType
  // does not know the family name "Quadrilateral").
  const int quad_type = order == 1 ? 3 : order == 2 ? 10 : 36;
  std::string name;
  int dim = 0, el_order = 0, num_nodes = 0, num_primary = 0;
  std::vector<double> local;
  gmsh::model::mesh::getElementProperties(quad_type, name, dim, el_order, num_nodes, local, num_primary);
  const int n1 = order + 1;
  if (num_nodes != n1 * n1) throw std::logic_error("gmsh quad of order " + std::to_string(order) + " has " + std::to_string(num_nodes) + " nodes");
  std::vector<int> perm(num_nodes, -1);  // tensor index -> gmsh local index
  for (int a = 0; a < num_nodes; ++a) {
    const int i = static_cast<int>(std::lround((local[2 * a] + 1) * order / 2));
    const int j = static_cast<int>(std::lround((local[2 * a + 1] + 1) * order / 2));
    perm[i + n1 * j] = a;
  }
  if (std::count(perm.begin(), perm.end(), -1)) throw std::logic_error("unexpected gmsh quad node layout");

  std::unordered_map<std::size_t, int> our_id;  // gmsh node tag -> SectionMesh node id
  std::size_t other_elements = 0;
  std::vector<int> cell(num_nodes);
  for (const auto& [surface, part] : surfaces) {
    std::vector<int> types;
    std::vector<std::vector<std::size_t>> elem_tags, elem_nodes;
    gmsh::model::mesh::getElements(types, elem_tags, elem_nodes, 2, surface);
    for (std::size_t t = 0; t < types.size(); ++t) {
      if (types[t] != quad_type) {
        other_elements += elem_tags[t].size();
        continue;
      }
      const auto& en = elem_nodes[t];
      for (std::size_t e = 0; e < elem_tags[t].size(); ++e) {
        for (int k = 0; k < num_nodes; ++k) {
          const std::size_t tag = en[e * num_nodes + perm[k]];
          auto [it, inserted] = our_id.try_emplace(tag, static_cast<int>(mesh.nodes.size()));
          if (inserted) {
            const std::size_t g = gmsh_index.at(tag);
            if (std::abs(coords[3 * g + 2]) > 1e-9 * std::max(scale, 1e-300))
              throw SectionInputError(error_key, "the section geometry must lie in the plane z = 0 of its file (a node has z = " +
                                                     fmt(coords[3 * g + 2]) + ")");
            mesh.nodes.emplace_back(coords[3 * g], coords[3 * g + 1]);
          }
          cell[k] = it->second;
        }
        // Counter-clockwise cells: gmsh orients a surface's elements along its normal, which may be
        // −z after OpenCASCADE booleans; mirror ξ when the corner polygon turns the wrong way.
        const std::vector<Eigen::Vector2d> corners{mesh.nodes[cell[0]], mesh.nodes[cell[order]],
                                                   mesh.nodes[cell[n1 * n1 - 1]], mesh.nodes[cell[n1 * order]]};
        if (signed_area(corners) < 0) {
          std::vector<int> flipped(num_nodes);
          for (int j = 0; j < n1; ++j)
            for (int i = 0; i < n1; ++i) flipped[i + n1 * j] = cell[(order - i) + n1 * j];
          cell = flipped;
        }
        mesh.cells.push_back(cell);
        mesh.cell_part.push_back(part);
      }
    }
  }
  if (other_elements)
    throw SectionInputError(error_key, "gmsh left " + std::to_string(other_elements) +
                                           " non-quadrilateral cells in the section mesh; give quadrangular surfaces "
                                           "or a smaller element size");
  if (mesh.cells.empty()) throw SectionInputError(error_key, "the section mesh has no cells");
  return mesh;
}

/// Runs `f`, turning gmsh's errors (thrown as std::string) into SectionInputError at `key`.
template <class F>
auto with_gmsh_errors(const std::string& key, F&& f) {
  try {
    return f();
  } catch (const std::string& e) {
    throw SectionInputError(key, "gmsh: " + e);
  }
}

/// A layout on a tensor grid of x and z breakpoints: cell (i, j) spans [xs[i], xs[i+1]] ×
/// [zs[j], zs[j+1]] with nx[i] × nz[j] cells and belongs to part[j][i] (−1 = empty).
BlockLayout grid_layout(const std::vector<double>& xs, const std::vector<int>& nx, const std::vector<double>& zs,
                        const std::vector<int>& nz, const std::vector<std::vector<int>>& part,
                        std::vector<std::string> names, std::map<std::string, std::vector<int>> groups) {
  BlockLayout out;
  for (std::size_t j = 0; j + 1 < zs.size(); ++j)
    for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
      if (part[j][i] < 0) continue;
      SectionBlock b;
      b.corners = {Eigen::Vector2d(xs[i], zs[j]), Eigen::Vector2d(xs[i + 1], zs[j]), Eigen::Vector2d(xs[i + 1], zs[j + 1]),
                   Eigen::Vector2d(xs[i], zs[j + 1])};
      b.nu = nx[i];
      b.nv = nz[j];
      b.part = part[j][i];
      out.blocks.push_back(b);
    }
  out.part_names = std::move(names);
  out.groups = std::move(groups);
  return out;
}

}  // namespace

int divisions_for(double length, double element_size) {
  if (!(element_size > 0)) throw SectionInputError("mesh.element_size", "element size must be positive");
  return std::max(1, static_cast<int>(std::ceil(length / element_size - 1e-9)));
}

SectionMesh mesh_blocks(const BlockLayout& layout, int order, bool verbose) {
  require_order(order);
  if (layout.blocks.empty()) throw SectionInputError("", "the section has no blocks");
  double scale = 0;
  for (const auto& b : layout.blocks) {
    if (b.part < 0 || b.part >= static_cast<int>(layout.part_names.size()))
      throw SectionInputError("", "a block refers to part " + std::to_string(b.part) + ", which has no name");
    if (b.nu < 1 || b.nv < 1) throw SectionInputError("mesh.divisions", "every block needs at least one cell each way");
    for (const auto& c : b.corners) scale = std::max(scale, c.cwiseAbs().maxCoeff());
    std::vector<Eigen::Vector2d> poly(b.corners.begin(), b.corners.end());
    if (!(signed_area(poly) > 0))
      throw SectionInputError("", "a block of part '" + layout.part_names[b.part] + "' is degenerate or not counter-clockwise");
  }
  const double tol = 1e-9 * std::max(scale, 1e-300);

  return with_gmsh_errors("", [&] {
    GmshSession session(verbose);
    // Corner points are shared by coordinate, edges by their end points, so that blocks meeting
    // edge-to-edge share one OpenCASCADE curve and hence its nodes: the mesh is conforming by
    // construction, no boolean needed.
    std::vector<std::pair<Eigen::Vector2d, int>> points;
    auto point = [&](const Eigen::Vector2d& x) {
      for (const auto& [y, tag] : points)
        if ((x - y).cwiseAbs().maxCoeff() <= tol) return tag;
      const int tag = gmsh::model::occ::addPoint(x[0], x[1], 0);
      points.emplace_back(x, tag);
      return tag;
    };
    struct Curve {
      int tag, cells;
      bool arc;
    };
    std::map<std::pair<int, int>, Curve> curves;
    std::vector<std::pair<int, int>> surfaces;  // (surface tag, part)
    std::vector<std::array<int, 4>> surface_corners;
    for (const auto& b : layout.blocks) {
      std::array<int, 4> pt{};
      for (int k = 0; k < 4; ++k) pt[k] = point(b.corners[k]);
      std::vector<int> loop;
      for (int k = 0; k < 4; ++k) {
        const int a = pt[k], c = pt[(k + 1) % 4];
        if (a == c) throw SectionInputError("", "a block of part '" + layout.part_names[b.part] + "' has two equal corners");
        const int cells = (k % 2 == 0) ? b.nu : b.nv;
        const auto key = std::minmax(a, c);
        auto it = curves.find(key);
        if (it != curves.end()) {
          if (it->second.cells != cells || it->second.arc != b.edges[k].arc)
            throw SectionInputError("mesh.divisions", "two blocks share an edge but give it different divisions (" +
                                                           std::to_string(it->second.cells) + " and " +
                                                           std::to_string(cells) + ")");
          loop.push_back(it->second.tag);
          continue;
        }
        int tag;
        if (b.edges[k].arc) {
          const Eigen::Vector2d& o = b.edges[k].center;
          const Eigen::Vector2d& p0 = b.corners[k];
          const Eigen::Vector2d& p1 = b.corners[(k + 1) % 4];
          if (std::abs((p0 - o).norm() - (p1 - o).norm()) > 1e-9 * std::max(1.0, (p0 - o).norm()))
            throw SectionInputError("", "an arc's end points are not equidistant from its centre");
          tag = gmsh::model::occ::addCircleArc(a, point(o), c);
        } else {
          tag = gmsh::model::occ::addLine(a, c);
        }
        curves.emplace(key, Curve{tag, cells, b.edges[k].arc});
        loop.push_back(tag);
      }
      const int wire = gmsh::model::occ::addCurveLoop(loop);
      surfaces.emplace_back(gmsh::model::occ::addPlaneSurface({wire}), b.part);
      surface_corners.push_back(pt);
    }
    gmsh::model::occ::synchronize();
    for (const auto& [key, c] : curves) gmsh::model::mesh::setTransfiniteCurve(c.tag, c.cells + 1);
    for (std::size_t s = 0; s < surfaces.size(); ++s) {
      const auto& pt = surface_corners[s];
      gmsh::model::mesh::setTransfiniteSurface(surfaces[s].first, "Left", {pt[0], pt[1], pt[2], pt[3]});
      gmsh::model::mesh::setRecombine(2, surfaces[s].first);
    }
    gmsh::option::setNumber("Mesh.SecondOrderIncomplete", 0);  // 9- and 16-node quads, not serendipity
    gmsh::option::setNumber("Mesh.HighOrderOptimize", 0);
    gmsh::model::mesh::generate(2);
    if (order > 1) gmsh::model::mesh::setOrder(order);
    return extract_mesh(order, surfaces, layout.part_names, layout.groups, "mesh");
  });
}

// ---- shapes as block layouts ----------------------------------------------------------------------

BlockLayout rectangle_blocks(const RectangleSpec& s) {
  require_positive(s.width, "width", "the width");
  require_positive(s.height, "height", "the height");
  require_divisions(s.nx, "mesh.divisions.x");
  require_divisions(s.nz, "mesh.divisions.z");
  return grid_layout({-s.width / 2, s.width / 2}, {s.nx}, {-s.height / 2, s.height / 2}, {s.nz}, {{0}}, {"section"}, {});
}

BlockLayout i_section_blocks(const ISectionSpec& s) {
  require_positive(s.flange_width, "flange_width", "the flange width");
  require_positive(s.flange_thickness, "flange_thickness", "the flange thickness");
  require_positive(s.web_thickness, "web_thickness", "the web thickness");
  require_positive(s.height, "height", "the height");
  if (s.web_thickness >= s.flange_width)
    throw SectionInputError("web_thickness", "the web (" + fmt(s.web_thickness) + " thick) must be thinner than the flanges are wide (" +
                                                 fmt(s.flange_width) + ")");
  if (2 * s.flange_thickness >= s.height)
    throw SectionInputError("flange_thickness", "two flanges " + fmt(s.flange_thickness) + " thick leave no web in a height of " +
                                                    fmt(s.height));
  for (int n : s.flange_divisions) require_divisions(n, "mesh.divisions.flange");
  require_divisions(s.flange_thickness_divisions, "mesh.divisions.flange_thickness");
  require_divisions(s.web_divisions, "mesh.divisions.web");
  const double b = s.flange_width / 2, w = s.web_thickness / 2, h = s.height / 2, t = s.flange_thickness;
  const auto& f = s.flange_divisions;
  // Parts in the order of the brief: top flange (left, middle, right), web, bottom flange.
  return grid_layout({-b, -w, w, b}, {f[0], f[1], f[2]}, {-h, -h + t, h - t, h},
                     {s.flange_thickness_divisions, s.web_divisions, s.flange_thickness_divisions},
                     {{4, 5, 6}, {-1, 3, -1}, {0, 1, 2}},
                     {"top_flange_left", "top_flange_middle", "top_flange_right", "web", "bottom_flange_left",
                      "bottom_flange_middle", "bottom_flange_right"},
                     {{"top_flange", {0, 1, 2}}, {"bottom_flange", {4, 5, 6}}, {"flanges", {0, 1, 2, 4, 5, 6}}});
}

BlockLayout t_section_blocks(const TSectionSpec& s) {
  require_positive(s.flange_width, "flange_width", "the flange width");
  require_positive(s.flange_thickness, "flange_thickness", "the flange thickness");
  require_positive(s.web_thickness, "web_thickness", "the web thickness");
  require_positive(s.height, "height", "the height");
  if (s.web_thickness >= s.flange_width)
    throw SectionInputError("web_thickness", "the web (" + fmt(s.web_thickness) + " thick) must be thinner than the flange is wide (" +
                                                 fmt(s.flange_width) + ")");
  if (s.flange_thickness >= s.height)
    throw SectionInputError("flange_thickness", "a flange " + fmt(s.flange_thickness) + " thick leaves no web in a height of " +
                                                    fmt(s.height));
  for (int n : s.flange_divisions) require_divisions(n, "mesh.divisions.flange");
  require_divisions(s.flange_thickness_divisions, "mesh.divisions.flange_thickness");
  require_divisions(s.web_divisions, "mesh.divisions.web");
  const double b = s.flange_width / 2, w = s.web_thickness / 2;
  const auto& f = s.flange_divisions;
  return grid_layout({-b, -w, w, b}, {f[0], f[1], f[2]}, {0, s.height - s.flange_thickness, s.height},
                     {s.web_divisions, s.flange_thickness_divisions}, {{-1, 3, -1}, {0, 1, 2}},
                     {"flange_left", "flange_middle", "flange_right", "web"}, {{"flange", {0, 1, 2}}});
}

BlockLayout c_section_blocks(const CSectionSpec& s) {
  require_positive(s.flange_width, "flange_width", "the flange width");
  require_positive(s.flange_thickness, "flange_thickness", "the flange thickness");
  require_positive(s.web_thickness, "web_thickness", "the web thickness");
  require_positive(s.height, "height", "the height");
  if (s.web_thickness >= s.flange_width)
    throw SectionInputError("web_thickness", "the web (" + fmt(s.web_thickness) + " thick) must be thinner than the flanges are wide (" +
                                                 fmt(s.flange_width) + ")");
  if (2 * s.flange_thickness >= s.height)
    throw SectionInputError("flange_thickness", "two flanges " + fmt(s.flange_thickness) + " thick leave no web in a height of " +
                                                    fmt(s.height));
  require_divisions(s.flange_divisions, "mesh.divisions.flange");
  require_divisions(s.web_thickness_divisions, "mesh.divisions.web_thickness");
  require_divisions(s.flange_thickness_divisions, "mesh.divisions.flange_thickness");
  require_divisions(s.web_divisions, "mesh.divisions.web");
  const double h = s.height / 2, t = s.flange_thickness;
  return grid_layout({0, s.web_thickness, s.flange_width}, {s.web_thickness_divisions, s.flange_divisions},
                     {-h, -h + t, h - t, h}, {s.flange_thickness_divisions, s.web_divisions, s.flange_thickness_divisions},
                     {{3, 4}, {2, -1}, {0, 1}},
                     {"top_flange_corner", "top_flange_outstand", "web", "bottom_flange_corner", "bottom_flange_outstand"},
                     {{"top_flange", {0, 1}}, {"bottom_flange", {3, 4}}, {"flanges", {0, 1, 3, 4}}});
}

BlockLayout l_section_blocks(const LSectionSpec& s) {
  require_positive(s.width, "width", "the width");
  require_positive(s.height, "height", "the height");
  require_positive(s.thickness, "thickness", "the thickness");
  if (s.thickness >= s.width || s.thickness >= s.height)
    throw SectionInputError("thickness", "the legs (" + fmt(s.thickness) + " thick) must be thinner than the width (" +
                                             fmt(s.width) + ") and the height (" + fmt(s.height) + ")");
  require_divisions(s.horizontal_divisions, "mesh.divisions.horizontal_leg");
  require_divisions(s.vertical_divisions, "mesh.divisions.vertical_leg");
  require_divisions(s.thickness_divisions, "mesh.divisions.thickness");
  return grid_layout({0, s.thickness, s.width}, {s.thickness_divisions, s.horizontal_divisions}, {0, s.thickness, s.height},
                     {s.thickness_divisions, s.vertical_divisions}, {{0, 1}, {2, -1}},
                     {"corner", "horizontal_leg", "vertical_leg"}, {});
}

BlockLayout box_blocks(const BoxSpec& s) {
  require_positive(s.width, "width", "the width");
  require_positive(s.height, "height", "the height");
  require_positive(s.flange_thickness, "flange_thickness", "the flange (top and bottom wall) thickness");
  require_positive(s.web_thickness, "web_thickness", "the web (side wall) thickness");
  if (2 * s.web_thickness >= s.width)
    throw SectionInputError("web_thickness", "two webs " + fmt(s.web_thickness) + " thick leave no hollow in a width of " + fmt(s.width));
  if (2 * s.flange_thickness >= s.height)
    throw SectionInputError("flange_thickness", "two flanges " + fmt(s.flange_thickness) + " thick leave no hollow in a height of " +
                                                    fmt(s.height));
  require_divisions(s.width_divisions, "mesh.divisions.width");
  require_divisions(s.height_divisions, "mesh.divisions.height");
  require_divisions(s.flange_thickness_divisions, "mesh.divisions.flange_thickness");
  require_divisions(s.web_thickness_divisions, "mesh.divisions.web_thickness");
  const double b = s.width / 2, h = s.height / 2, tw = s.web_thickness, tf = s.flange_thickness;
  return grid_layout({-b, -b + tw, b - tw, b}, {s.web_thickness_divisions, s.width_divisions, s.web_thickness_divisions},
                     {-h, -h + tf, h - tf, h}, {s.flange_thickness_divisions, s.height_divisions, s.flange_thickness_divisions},
                     {{1, 1, 1}, {2, -1, 3}, {0, 0, 0}}, {"top_flange", "bottom_flange", "left_web", "right_web"},
                     {{"flanges", {0, 1}}, {"webs", {2, 3}}});
}

namespace {
Eigen::Vector2d polar(double r, double degrees) {
  const double a = degrees * kPi / 180;
  return {r * std::cos(a), r * std::sin(a)};
}
void require_circumferential(int n) {
  if (n < 4 || n % 4 != 0)
    throw SectionInputError("mesh.divisions.circumferential",
                            "circumferential divisions must be a positive multiple of 4, got " + std::to_string(n));
}
}  // namespace

BlockLayout circle_blocks(const CircleSpec& s) {
  require_positive(s.radius, "radius", "the radius");
  require_circumferential(s.circumferential);
  require_divisions(s.radial, "mesh.divisions.radial");
  // O-grid: a central square of half-side 0.4 R (corners at 0.57 R) keeps the sector cells close to
  // square for the usual circumferential/radial ratios, and avoids the singular centre of a polar grid.
  const double q = 0.4 * s.radius;
  const int n = s.circumferential / 4;
  BlockLayout out;
  out.part_names = {"section"};
  SectionBlock core;
  core.corners = {Eigen::Vector2d(-q, -q), Eigen::Vector2d(q, -q), Eigen::Vector2d(q, q), Eigen::Vector2d(-q, q)};
  core.nu = core.nv = n;
  out.blocks.push_back(core);
  const std::array<Eigen::Vector2d, 4> sq = core.corners;
  for (int k = 0; k < 4; ++k) {
    // Sector below square side sq[k] → sq[k+1], rim arc from 225° + 90°k to 315° + 90°k.
    SectionBlock b;
    b.corners = {polar(s.radius, 225 + 90 * k), polar(s.radius, 315 + 90 * k), sq[(k + 1) % 4], sq[k]};
    b.edges[0].arc = true;
    b.nu = n;
    b.nv = s.radial;
    out.blocks.push_back(b);
  }
  return out;
}

BlockLayout annulus_blocks(const AnnulusSpec& s) {
  require_positive(s.outer_radius, "outer_radius", "the outer radius");
  require_positive(s.inner_radius, "inner_radius", "the inner radius");
  if (s.inner_radius >= s.outer_radius)
    throw SectionInputError("inner_radius", "the inner radius (" + fmt(s.inner_radius) + ") must be smaller than the outer radius (" +
                                                fmt(s.outer_radius) + ")");
  require_circumferential(s.circumferential);
  require_divisions(s.radial, "mesh.divisions.radial");
  BlockLayout out;
  out.part_names = {"section"};
  for (int k = 0; k < 4; ++k) {
    SectionBlock b;
    const double a0 = 90.0 * k, a1 = 90.0 * (k + 1);
    b.corners = {polar(s.inner_radius, a0), polar(s.outer_radius, a0), polar(s.outer_radius, a1), polar(s.inner_radius, a1)};
    b.edges[1].arc = b.edges[3].arc = true;
    b.nu = s.radial;
    b.nv = s.circumferential / 4;
    out.blocks.push_back(b);
  }
  return out;
}

SectionMesh mesh_rectangle(const RectangleSpec& s, int order) { return mesh_blocks(rectangle_blocks(s), order); }
SectionMesh mesh_i_section(const ISectionSpec& s, int order) { return mesh_blocks(i_section_blocks(s), order); }
SectionMesh make_rectangle_section(double b, double h, int order, int nx, int nz) {
  return mesh_rectangle(RectangleSpec{b, h, nx, nz}, order);
}

// ---- unstructured --------------------------------------------------------------------------------

namespace {

/// Options for unstructured all-quad meshing. Debian's gmsh 4.8.4 segfaults with Mesh.Algorithm = 8,
/// and its default recombination leaves triangles; Frontal-Delaunay with blossom full-quad does not.
void unstructured_options(double element_size) {
  gmsh::option::setNumber("Mesh.Algorithm", 6);
  gmsh::option::setNumber("Mesh.RecombineAll", 1);
  gmsh::option::setNumber("Mesh.RecombinationAlgorithm", 3);
  gmsh::option::setNumber("Mesh.SecondOrderIncomplete", 0);
  gmsh::option::setNumber("Mesh.HighOrderOptimize", 0);
  if (element_size > 0) gmsh::option::setNumber("Mesh.MeshSizeMax", element_size);
}

std::map<std::string, std::vector<int>> group_indices(const std::map<std::string, std::vector<std::string>>& groups,
                                                      const std::vector<std::string>& names) {
  std::map<std::string, std::vector<int>> out;
  for (const auto& [g, members] : groups) {
    if (std::find(names.begin(), names.end(), g) != names.end())
      throw SectionInputError("groups", "group '" + g + "' has the name of a part");
    std::vector<int> idx;
    for (const auto& m : members) {
      auto it = std::find(names.begin(), names.end(), m);
      if (it == names.end()) throw SectionInputError("groups", "group '" + g + "' names part '" + m + "', which does not exist");
      idx.push_back(static_cast<int>(it - names.begin()));
    }
    std::sort(idx.begin(), idx.end());
    idx.erase(std::unique(idx.begin(), idx.end()), idx.end());
    out[g] = idx;
  }
  return out;
}

}  // namespace

SectionMesh mesh_outlines(const std::vector<OutlinePart>& parts, const std::map<std::string, std::vector<std::string>>& groups,
                          double element_size, int order, bool verbose) {
  require_order(order);
  require_positive(element_size, "mesh.element_size", "the element size");
  if (parts.empty()) throw SectionInputError("parts", "the section has no parts");
  std::vector<std::string> names;
  std::vector<int> part_of;  // input outline -> part index
  for (const auto& p : parts) {
    if (p.name.empty()) throw SectionInputError("parts", "every part needs a name");
    if (p.radius > 0) {
      // a circle
    } else {
      if (p.polygon.size() < 3)
        throw SectionInputError("points", "part '" + p.name + "': a polygon needs at least 3 vertices, got " + std::to_string(p.polygon.size()));
      double size = 0;
      for (const auto& v : p.polygon) size = std::max(size, v.cwiseAbs().maxCoeff());
      for (std::size_t k = 0; k < p.polygon.size(); ++k)
        if ((p.polygon[k] - p.polygon[(k + 1) % p.polygon.size()]).norm() <= 1e-12 * std::max(size, 1e-300))
          throw SectionInputError("points", "part '" + p.name + "': vertices " + std::to_string(k) + " and " +
                                                std::to_string((k + 1) % p.polygon.size()) + " coincide");
      if (std::abs(signed_area(p.polygon)) <= 1e-12 * size * size)
        throw SectionInputError("points", "part '" + p.name + "': the polygon encloses no area");
    }
    auto it = std::find(names.begin(), names.end(), p.name);
    if (it == names.end()) {
      part_of.push_back(static_cast<int>(names.size()));
      names.push_back(p.name);
    } else {
      part_of.push_back(static_cast<int>(it - names.begin()));
    }
  }
  auto group_idx = group_indices(groups, names);

  return with_gmsh_errors("parts", [&] {
    GmshSession session(verbose);
    gmsh::vectorpair inputs;
    for (const auto& p : parts) {
      if (p.radius > 0) {
        inputs.emplace_back(2, gmsh::model::occ::addDisk(p.center[0], p.center[1], 0, p.radius, p.radius));
        continue;
      }
      std::vector<int> pts, lines;
      for (const auto& v : p.polygon) pts.push_back(gmsh::model::occ::addPoint(v[0], v[1], 0));
      for (std::size_t k = 0; k < pts.size(); ++k) lines.push_back(gmsh::model::occ::addLine(pts[k], pts[(k + 1) % pts.size()]));
      inputs.emplace_back(2, gmsh::model::occ::addPlaneSurface({gmsh::model::occ::addCurveLoop(lines)}));
    }
    // The general fuse makes touching parts share their common boundary curves (a conforming mesh);
    // the map tells which input each resulting face came from.
    gmsh::vectorpair out;
    std::vector<gmsh::vectorpair> map;
    if (inputs.size() > 1) {
      const gmsh::vectorpair tools(inputs.begin() + 1, inputs.end());
      gmsh::model::occ::fragment({inputs.front()}, tools, out, map);
    } else {
      map = {inputs};  // OpenCASCADE's fuse fails without a tool; one outline needs none
    }
    gmsh::model::occ::synchronize();
    std::map<int, int> owner;  // face tag -> input index
    for (std::size_t i = 0; i < map.size() && i < parts.size(); ++i)
      for (const auto& [dim, tag] : map[i]) {
        if (dim != 2) continue;
        auto [it, inserted] = owner.emplace(tag, static_cast<int>(i));
        if (!inserted && part_of[it->second] != part_of[i])
          throw SectionInputError("parts", "parts '" + parts[it->second].name + "' and '" + parts[i].name + "' overlap");
      }
    std::vector<std::pair<int, int>> surfaces;
    for (const auto& [tag, i] : owner) surfaces.emplace_back(tag, part_of[i]);
    unstructured_options(element_size);
    gmsh::model::mesh::generate(2);
    if (order > 1) gmsh::model::mesh::setOrder(order);
    return extract_mesh(order, surfaces, names, group_idx, "parts");
  });
}

SectionMesh import_section(const std::filesystem::path& file, const ImportOptions& options) {
  require_order(options.order);
  if (options.element_size < 0) throw SectionInputError("mesh.element_size", "the element size must not be negative");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw SectionInputError("file", "section file '" + file.string() + "' does not exist");
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".geo" && ext != ".step" && ext != ".stp" && ext != ".brep")
    throw SectionInputError("file", "section file '" + file.string() + "': unsupported extension '" + ext +
                                        "' (use .geo, .step, .stp or .brep)");

  return with_gmsh_errors("file", [&] {
    GmshSession session(options.verbose);
    // Our defaults first, so that a .geo file's own Mesh.* settings (transfinite, recombination) win.
    unstructured_options(options.element_size);
    if (ext == ".geo") {
      gmsh::open(file.string());
    } else {
      gmsh::vectorpair shapes;
      gmsh::model::occ::importShapes(file.string(), shapes);
      gmsh::model::occ::synchronize();
    }
    if (options.element_size > 0) gmsh::option::setNumber("Mesh.MeshSizeMax", options.element_size);
    gmsh::vectorpair all_surfaces;
    gmsh::model::getEntities(all_surfaces, 2);
    if (all_surfaces.empty()) throw SectionInputError("file", "section file '" + file.string() + "' has no surfaces");

    std::vector<std::string> names;
    std::vector<std::pair<int, int>> surfaces;
    gmsh::vectorpair groups;
    gmsh::model::getPhysicalGroups(groups, 2);
    std::map<int, std::string> taken;  // surface -> group that claimed it
    for (const auto& [dim, gtag] : groups) {
      std::string name;
      gmsh::model::getPhysicalName(2, gtag, name);
      if (name.empty()) name = "group_" + std::to_string(gtag);
      if (std::find(names.begin(), names.end(), name) != names.end())
        throw SectionInputError("file", "section file '" + file.string() + "': two physical surfaces are named '" + name + "'");
      std::vector<int> entities;
      gmsh::model::getEntitiesForPhysicalGroup(2, gtag, entities);
      for (int s : entities) {
        auto [it, inserted] = taken.emplace(s, name);
        if (!inserted)
          throw SectionInputError("file", "section file '" + file.string() + "': surface " + std::to_string(s) + " is in both '" +
                                              it->second + "' and '" + name + "'; a surface may belong to one part only");
        surfaces.emplace_back(s, static_cast<int>(names.size()));
      }
      names.push_back(name);
    }
    if (names.empty()) {
      if (options.default_part.empty())
        throw SectionInputError("file", "section file '" + file.string() +
                                            "' has no physical surfaces: name its parts with Physical Surface(\"name\") "
                                            "(a .geo may Merge a .step/.brep file), or set default_part");
      names.push_back(options.default_part);
      for (const auto& [dim, tag] : all_surfaces) surfaces.emplace_back(tag, 0);
    }
    gmsh::model::mesh::generate(2);
    gmsh::model::mesh::setOrder(options.order);
    return extract_mesh(options.order, surfaces, names, {}, "file");
  });
}

// ---- helpers --------------------------------------------------------------------------------------

void translate(SectionMesh& mesh, double dx, double dz) {
  for (auto& x : mesh.nodes) x += Eigen::Vector2d(dx, dz);
}

std::shared_ptr<MeshedSection> make_meshed_section(SectionMesh mesh) {
  auto s = std::make_shared<MeshedSection>();
  s->properties = compute_properties(mesh);
  s->mesh = std::move(mesh);
  return s;
}

}  // namespace peribeam
