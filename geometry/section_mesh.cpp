#include "geometry/section_mesh.hpp"

#include <stdexcept>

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

}  // namespace peribeam
