#pragma once
/// Lagrange expansion LE: F_τ are the section mesh's L4/L9/L16 cell functions, one term per section
/// node, so that the beam's dofs are nodal displacements.
#include "plugins/cuf_beam/expansion.hpp"

namespace peribeam::cuf {

/// LE over a section mesh: one piece (and one nucleus) per section cell.
class LagrangeExpansion : public Expansion {
 public:
  /// LE on `mesh`; computes the nucleus of every cell.
  explicit LagrangeExpansion(const SectionMesh& mesh);

  int terms() const override { return static_cast<int>(mesh_.nodes.size()); }
  int degree() const override { return mesh_.order; }
  /// One piece per active cell, with the cell's nodes as terms.
  std::vector<std::vector<SectionPiece>> pieces(const std::vector<std::vector<int>>& active,
                                                const std::vector<int>& cell_material) override;
  void evaluate(const CellPoint& at, double x, double z, std::vector<int>& terms, ExpansionValues& v) const override;
  bool nodal() const override { return true; }
  Eigen::Vector2d node(int term) const override { return mesh_.nodes[static_cast<std::size_t>(term)]; }
  bool translates(int) const override { return true; }  // the cell functions sum to one
  const char* name() const override { return "Lagrange"; }
  /// `expansion` "LE (L4)", "LE (L9)" or "LE (L16)".
  void describe(nlohmann::json& out) const override;

 private:
  const SectionMesh& mesh_;
  std::vector<NineMatrices> per_cell_;  ///< S_lk of each cell
};

}  // namespace peribeam::cuf
