// Particle grids of boxes and extruded sections (no CGAL here: surfaces are in particle_grid.cpp).
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "geometry/particle_grid.hpp"
#include "geometry/quadrature.hpp"

namespace peribeam {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

ParticleGrid grid_in_bounds(const GridSpec& spec, const Vec3& lo, const Vec3& hi,
                            const std::function<bool(const Vec3&)>& inside) {
  if (!(spec.spacing > 0) || !std::isfinite(spec.spacing)) throw InputError("particle spacing must be positive");
  ParticleGrid g;
  g.spacing = spec.spacing;
  const double dx = spec.spacing;
  g.origin = spec.origin ? *spec.origin : Vec3(lo + Vec3::Constant(0.5 * dx));
  const double tol = 1e-9 * dx;
  std::array<long, 3> first{}, last{};
  for (int a = 0; a < 3; ++a) {
    if (!(hi[a] >= lo[a])) throw InputError("empty bounds for a particle grid");
    const double span = (hi[a] - lo[a]) / dx;
    if (span > 1e7) throw InputError("particle grid too large: more than 1e7 points along one axis");
    first[a] = static_cast<long>(std::ceil((lo[a] - tol - g.origin[a]) / dx));
    last[a] = static_cast<long>(std::floor((hi[a] + tol - g.origin[a]) / dx));
  }
  // y slowest, then z, then x: layers of constant y stay contiguous.
  for (long j = first[1]; j <= last[1]; ++j)
    for (long k = first[2]; k <= last[2]; ++k)
      for (long i = first[0]; i <= last[0]; ++i) {
        const Vec3 x = g.origin + dx * Vec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
        bool in = true;
        for (int a = 0; a < 3 && in; ++a) in = x[a] >= lo[a] - tol && x[a] <= hi[a] + tol;
        if (!in || !inside(x)) continue;
        g.positions.push_back(x);
        g.index.push_back({i, j, k});
      }
  g.volumes.assign(g.positions.size(), dx * dx * dx);
  return g;
}

ParticleGrid grid_in_box(const GridSpec& spec, const Vec3& lo, const Vec3& hi) {
  return grid_in_bounds(spec, lo, hi, [](const Vec3&) { return true; });
}

namespace {

/// Inverse of a Lagrange quad map by Newton's method; true when (x, z) maps inside [−1−t, 1+t]².
bool inside_cell(const SectionMesh& mesh, const std::vector<int>& cell, const Eigen::Vector2d& p, double ref_tol) {
  const int order = mesh.order;
  Eigen::VectorXd n, dxi, deta;
  Eigen::Vector2d r(0, 0);
  for (int it = 0; it < 40; ++it) {
    quad_shape(order, r[0], r[1], n, dxi, deta);
    Eigen::Vector2d x(0, 0);
    Eigen::Matrix2d jac = Eigen::Matrix2d::Zero();
    for (std::size_t a = 0; a < cell.size(); ++a) {
      const Eigen::Vector2d& xa = mesh.nodes[static_cast<std::size_t>(cell[a])];
      x += n[static_cast<Eigen::Index>(a)] * xa;
      jac.col(0) += dxi[static_cast<Eigen::Index>(a)] * xa;
      jac.col(1) += deta[static_cast<Eigen::Index>(a)] * xa;
    }
    const Eigen::Vector2d step = jac.partialPivLu().solve(p - x);
    r += step;
    // A point far outside a distorted cell can send Newton away; such a point is outside anyway.
    if (r.cwiseAbs().maxCoeff() > 10) return false;
    if (step.cwiseAbs().maxCoeff() < 1e-13) break;
  }
  return std::abs(r[0]) <= 1 + ref_tol && std::abs(r[1]) <= 1 + ref_tol;
}

}  // namespace

ParticleGrid grid_in_extruded_section(const GridSpec& spec, const SectionMesh& mesh, const std::vector<int>& parts,
                                      double y_from, double y_to) {
  if (!(y_to >= y_from)) throw InputError("extruded section: 'to' must not be below 'from'");
  std::vector<std::size_t> cells;
  for (std::size_t c = 0; c < mesh.cells.size(); ++c) {
    bool take = parts.empty();
    for (int p : parts) take = take || mesh.cell_part[c] == p;
    if (take) cells.push_back(c);
  }
  if (cells.empty()) throw InputError("extruded section: the chosen parts have no cells");
  // Bounding box of each chosen cell, and of all of them.
  std::vector<std::array<double, 4>> box(cells.size());
  Vec3 lo(kInf, y_from, kInf), hi(-kInf, y_to, -kInf);
  for (std::size_t c = 0; c < cells.size(); ++c) {
    auto& b = box[c];
    b = {kInf, -kInf, kInf, -kInf};
    for (int v : mesh.cells[cells[c]]) {
      const auto& x = mesh.nodes[static_cast<std::size_t>(v)];
      b[0] = std::min(b[0], x[0]), b[1] = std::max(b[1], x[0]);
      b[2] = std::min(b[2], x[1]), b[3] = std::max(b[3], x[1]);
    }
    lo[0] = std::min(lo[0], b[0]), hi[0] = std::max(hi[0], b[1]);
    lo[2] = std::min(lo[2], b[2]), hi[2] = std::max(hi[2], b[3]);
  }
  const double tol = 1e-9 * spec.spacing;
  // Curved edges may bulge past the nodes' box (L9/L16): grow it by a cell size before the exact test.
  auto inside = [&](const Vec3& x) {
    const Eigen::Vector2d p(x[0], x[2]);
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const auto& b = box[c];
      const double grow = 0.25 * std::max(b[1] - b[0], b[3] - b[2]) + tol;
      if (p[0] < b[0] - grow || p[0] > b[1] + grow || p[1] < b[2] - grow || p[1] > b[3] + grow) continue;
      const double size = std::max(b[1] - b[0], b[3] - b[2]);
      if (inside_cell(mesh, mesh.cells[cells[c]], p, 2 * tol / std::max(size, 1e-300))) return true;
    }
    return false;
  };
  Vec3 glo = lo, ghi = hi;
  for (int a : {0, 2}) {
    const double grow = 0.25 * (hi[a] - lo[a]);
    glo[a] -= grow;
    ghi[a] += grow;
  }
  GridSpec s = spec;
  if (!s.origin) s.origin = Vec3(lo + Vec3::Constant(0.5 * spec.spacing));
  // The 2D test is the same in every layer: cache it per (i, k).
  std::map<std::pair<long, long>, bool> cache;
  const Vec3 origin = *s.origin;
  return grid_in_bounds(s, glo, ghi, [&](const Vec3& x) {
    const long i = std::lround((x[0] - origin[0]) / spec.spacing), k = std::lround((x[2] - origin[2]) / spec.spacing);
    auto [it, fresh] = cache.try_emplace({i, k}, false);
    if (fresh) it->second = inside(x);
    return it->second;
  });
}

}  // namespace peribeam
