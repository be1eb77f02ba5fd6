#pragma once
/// Taylor expansion TE-N: F_τ are the monomials x̂^a ẑ^b, a + b ≤ N, of TaylorBasis over the whole
/// section; the section mesh only carries the section integrals.
#include <map>

#include "plugins/cuf_beam/expansion.hpp"

namespace peribeam::cuf {

/// TE-N over a section mesh: centred at the section centroid, scaled by half its larger extent.
class TaylorExpansion : public Expansion {
 public:
  /// TE-`order` on `mesh`; `poisson_correction` decouples the normal stresses (docs/cuf_beam.md).
  TaylorExpansion(const SectionMesh& mesh, int order, bool poisson_correction);

  int terms() const override { return basis_.terms(); }
  int degree() const override { return basis_.order(); }
  bool poisson_correction() const override { return poisson_correction_; }
  /// One piece per beam element over all its active cells, with every term; its nuclei are kept
  /// once per active cell set and material slot.
  std::vector<std::vector<SectionPiece>> pieces(const std::vector<std::vector<int>>& active,
                                                const std::vector<int>& cell_material) override;
  void evaluate(const CellPoint& at, double x, double z, std::vector<int>& terms, ExpansionValues& v) const override;
  bool nodal() const override { return false; }
  Eigen::Vector2d node(int) const override { return {0, 0}; }
  bool translates(int term) const override { return term == 0; }  // x̂⁰ẑ⁰ = 1
  const char* name() const override { return "Taylor"; }
  /// `expansion` "TE-N" and `poisson_correction`.
  void describe(nlohmann::json& out) const override;

 private:
  const SectionMesh& mesh_;
  TaylorBasis basis_;
  bool poisson_correction_;
  std::vector<int> all_terms_;  ///< 0 … M−1
  /// Per active cell set, one nucleus per material slot present in it.
  std::map<std::vector<int>, std::vector<std::pair<int, NineMatrices>>> by_active_;
};

}  // namespace peribeam::cuf
