#include "plugins/cuf_beam/lagrange_expansion.hpp"

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>

#include "geometry/quadrature.hpp"

namespace peribeam::cuf {

namespace {

/// Cell functions of `cell` and their x/z derivatives at reference point (ξ, η).
void cell_values(const SectionMesh& mesh, int cell, double xi, double eta, ExpansionValues& v) {
  Eigen::VectorXd dxi, deta;
  quad_shape(mesh.order, xi, eta, v.f, dxi, deta);
  const auto& ids = mesh.cells[cell];
  Eigen::Matrix2d j = Eigen::Matrix2d::Zero();  // [∂x/∂ξ ∂x/∂η; ∂z/∂ξ ∂z/∂η]
  for (std::size_t k = 0; k < ids.size(); ++k) {
    j.col(0) += dxi[k] * mesh.nodes[ids[k]];
    j.col(1) += deta[k] * mesh.nodes[ids[k]];
  }
  const Eigen::Matrix2d jit = j.inverse().transpose();  // (∂/∂x, ∂/∂z) = J⁻ᵀ (∂/∂ξ, ∂/∂η)
  v.fx = jit(0, 0) * dxi + jit(0, 1) * deta;
  v.fz = jit(1, 0) * dxi + jit(1, 1) * deta;
}

}  // namespace

LagrangeExpansion::LagrangeExpansion(const SectionMesh& mesh) : mesh_(mesh) {
  const SectionMesh& m = mesh_;
  const GaussRule g = gauss_legendre(m.order + 2);
  ExpansionValues v;
  per_cell_.reserve(m.cells.size());
  for (int c = 0; c < static_cast<int>(m.cells.size()); ++c) {
    NineMatrices s = zero_nine(m.nodes_per_cell());
    for (std::size_t a = 0; a < g.x.size(); ++a)
      for (std::size_t b = 0; b < g.x.size(); ++b) {
        cell_values(m, c, g.x[a], g.x[b], v);
        accumulate_section(v, g.w[a] * g.w[b] * cell_jacobian(m, c, g.x[a], g.x[b]), s);
      }
    per_cell_.push_back(std::move(s));
  }
}

std::vector<std::vector<SectionPiece>> LagrangeExpansion::pieces(const std::vector<std::vector<int>>& active,
                                                                 const std::vector<int>& cell_material) {
  std::vector<std::vector<SectionPiece>> out(active.size());
  for (std::size_t e = 0; e < active.size(); ++e)
    for (int c : active[e]) out[e].push_back({c, mesh_.cells[c], {{cell_material[c], &per_cell_[c]}}});
  return out;
}

void LagrangeExpansion::evaluate(const CellPoint& at, double, double, std::vector<int>& terms, ExpansionValues& v) const {
  cell_values(mesh_, at.cell, at.xi, at.eta, v);
  terms = mesh_.cells[at.cell];
}

void LagrangeExpansion::describe(nlohmann::json& out) const {
  static const char* cell[] = {"", "L4", "L9", "L16"};
  out["expansion"] = std::string("LE (") + cell[mesh_.order] + ")";
}

}  // namespace peribeam::cuf
