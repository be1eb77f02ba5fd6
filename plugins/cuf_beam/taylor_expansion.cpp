#include "plugins/cuf_beam/taylor_expansion.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>

#include "geometry/quadrature.hpp"

namespace peribeam::cuf {

namespace {

/// The basis centred at the section centroid and scaled by half the larger bounding-box side.
TaylorBasis centred_basis(const SectionMesh& m, int order) {
  Eigen::Vector2d lo = m.nodes[0], hi = lo;
  for (const auto& n : m.nodes) lo = lo.cwiseMin(n), hi = hi.cwiseMax(n);
  const SectionProperties props = compute_properties(m);
  const double scale = 0.5 * std::max(hi[0] - lo[0], hi[1] - lo[1]);
  return TaylorBasis(order, props.centroid[0], props.centroid[1], scale);
}

}  // namespace

TaylorExpansion::TaylorExpansion(const SectionMesh& mesh, int order, bool poisson_correction)
    : mesh_(mesh), basis_(centred_basis(mesh, order)), poisson_correction_(poisson_correction), all_terms_(basis_.terms()) {
  std::iota(all_terms_.begin(), all_terms_.end(), 0);
}

std::vector<std::vector<SectionPiece>> TaylorExpansion::pieces(const std::vector<std::vector<int>>& active,
                                                               const std::vector<int>& cell_material) {
  const SectionMesh& m = mesh_;
  const int terms = basis_.terms();
  // Products of order-N monomials on order-p cells: N + p + 1 points per direction integrate
  // them exactly on straight-sided cells.
  const GaussRule g = gauss_legendre(basis_.order() + m.order + 1);
  std::vector<NineMatrices> per_cell;
  per_cell.reserve(m.cells.size());
  ExpansionValues v;
  for (int c = 0; c < static_cast<int>(m.cells.size()); ++c) {
    NineMatrices s = zero_nine(terms);
    for (std::size_t a = 0; a < g.x.size(); ++a)
      for (std::size_t b = 0; b < g.x.size(); ++b) {
        const Eigen::Vector2d x = cell_point(m, c, g.x[a], g.x[b]);
        basis_.eval(x[0], x[1], v);
        accumulate_section(v, g.w[a] * g.w[b] * cell_jacobian(m, c, g.x[a], g.x[b]), s);
      }
    per_cell.push_back(std::move(s));
  }
  std::vector<std::vector<SectionPiece>> out(active.size());
  for (std::size_t e = 0; e < active.size(); ++e) {
    if (active[e].empty()) continue;
    auto it = by_active_.find(active[e]);
    if (it == by_active_.end()) {
      std::vector<std::pair<int, NineMatrices>> by_material;
      for (int c : active[e]) {
        auto bm =
            std::find_if(by_material.begin(), by_material.end(), [&](const auto& x) { return x.first == cell_material[c]; });
        if (bm == by_material.end()) bm = by_material.insert(by_material.end(), {cell_material[c], zero_nine(terms)});
        for (int k = 0; k < 9; ++k) bm->second[k] += per_cell[c][k];
      }
      it = by_active_.emplace(active[e], std::move(by_material)).first;
    }
    SectionPiece piece{-1, all_terms_, {}};
    for (const auto& [slot, nucleus] : it->second) piece.nuclei.emplace_back(slot, &nucleus);
    out[e].push_back(std::move(piece));
  }
  return out;
}

void TaylorExpansion::evaluate(const CellPoint&, double x, double z, std::vector<int>& terms, ExpansionValues& v) const {
  basis_.eval(x, z, v);
  terms = all_terms_;
}

void TaylorExpansion::describe(nlohmann::json& out) const {
  out["expansion"] = "TE-" + std::to_string(basis_.order());
  out["poisson_correction"] = poisson_correction_;
}

}  // namespace peribeam::cuf
