#include "geometry/section_mesh.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>

#include "geometry/quadrature.hpp"

namespace peribeam {

std::vector<int> SectionMesh::parts_named(const std::string& name) const {
  for (std::size_t k = 0; k < part_names.size(); ++k)
    if (part_names[k] == name) return {static_cast<int>(k)};
  auto it = groups.find(name);
  return it == groups.end() ? std::vector<int>{} : it->second;
}

SectionProperties compute_properties(const SectionMesh& mesh) {
  SectionProperties p;
  const GaussRule g = gauss_legendre(mesh.order + 2);
  Eigen::VectorXd n, dxi, deta;
  double sx = 0, sz = 0, sxx = 0, szz = 0, sxz = 0;
  for (const auto& cell : mesh.cells) {
    for (std::size_t a = 0; a < g.x.size(); ++a)
      for (std::size_t b = 0; b < g.x.size(); ++b) {
        quad_shape(mesh.order, g.x[a], g.x[b], n, dxi, deta);
        Eigen::Vector2d x = Eigen::Vector2d::Zero(), tx = Eigen::Vector2d::Zero(), te = Eigen::Vector2d::Zero();
        for (std::size_t k = 0; k < cell.size(); ++k) {
          x += n[k] * mesh.nodes[cell[k]];
          tx += dxi[k] * mesh.nodes[cell[k]];
          te += deta[k] * mesh.nodes[cell[k]];
        }
        const double det = tx[0] * te[1] - tx[1] * te[0];
        if (det <= 0) throw std::runtime_error("section mesh: a cell has a non-positive Jacobian");
        const double w = g.w[a] * g.w[b] * det;
        p.area += w;
        sx += w * x[0];
        sz += w * x[1];
        sxx += w * x[0] * x[0];
        szz += w * x[1] * x[1];
        sxz += w * x[0] * x[1];
      }
  }
  if (p.area <= 0) return p;
  p.centroid = {sx / p.area, sz / p.area};
  p.izz = sxx - p.area * p.centroid[0] * p.centroid[0];
  p.ixx = szz - p.area * p.centroid[1] * p.centroid[1];
  p.ixz = sxz - p.area * p.centroid[0] * p.centroid[1];
  return p;
}

Eigen::Vector2d cell_point(const SectionMesh& mesh, int cell, double xi, double eta) {
  Eigen::VectorXd n, dxi, deta;
  quad_shape(mesh.order, xi, eta, n, dxi, deta);
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  const auto& c = mesh.cells[cell];
  for (std::size_t k = 0; k < c.size(); ++k) x += n[k] * mesh.nodes[c[k]];
  return x;
}

CellPoint locate(const SectionMesh& mesh, const Eigen::Vector2d& p, double tol, const std::vector<int>& cells) {
  const std::size_t count = cells.empty() ? mesh.cells.size() : cells.size();
  Eigen::VectorXd n, dxi, deta;
  CellPoint best;
  double best_excess = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < count; ++k) {
    const int c = cells.empty() ? static_cast<int>(k) : cells[k];
    const auto& ids = mesh.cells[c];
    Eigen::Vector2d lo = mesh.nodes[ids[0]], hi = lo;
    for (int id : ids) {
      lo = lo.cwiseMin(mesh.nodes[id]);
      hi = hi.cwiseMax(mesh.nodes[id]);
    }
    // Curved cells may bulge past their nodes' box: grow it by a fraction of its size.
    const Eigen::Vector2d grow = Eigen::Vector2d::Constant(tol) + 0.1 * (hi - lo) * (mesh.order > 1 ? 1.0 : 0.0);
    if ((p.array() < (lo - grow).array()).any() || (p.array() > (hi + grow).array()).any()) continue;
    // Newton on x(ξ, η) = p from the cell centre.
    double xi = 0, eta = 0;
    for (int it = 0; it < 30; ++it) {
      quad_shape(mesh.order, xi, eta, n, dxi, deta);
      Eigen::Vector2d x = Eigen::Vector2d::Zero(), tx = Eigen::Vector2d::Zero(), te = Eigen::Vector2d::Zero();
      for (std::size_t m = 0; m < ids.size(); ++m) {
        x += n[m] * mesh.nodes[ids[m]];
        tx += dxi[m] * mesh.nodes[ids[m]];
        te += deta[m] * mesh.nodes[ids[m]];
      }
      Eigen::Matrix2d j;
      j << tx, te;
      const Eigen::Vector2d r = p - x;
      const Eigen::Vector2d d = j.inverse() * r;
      xi += d[0];
      eta += d[1];
      xi = std::clamp(xi, -2.0, 2.0);
      eta = std::clamp(eta, -2.0, 2.0);
      if (d.norm() < 1e-14) break;
    }
    // Accept points inside the reference square, or outside by less than tol in physical length.
    const double ex = std::max({std::abs(xi) - 1, std::abs(eta) - 1, 0.0});
    if (ex == 0) return {c, xi, eta};
    const Eigen::Vector2d cx =
        std::clamp(xi, -1.0, 1.0) * Eigen::Vector2d(1, 0) + std::clamp(eta, -1.0, 1.0) * Eigen::Vector2d(0, 1);
    const double dist = (cell_point(mesh, c, cx[0], cx[1]) - p).norm();
    if (dist <= tol && dist < best_excess) {
      best_excess = dist;
      best = {c, std::clamp(xi, -1.0, 1.0), std::clamp(eta, -1.0, 1.0)};
    }
  }
  return best;
}

}  // namespace peribeam
