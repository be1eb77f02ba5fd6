// The cross-section expansions behind CufBeam (plugins/cuf_beam/expansion.hpp): what each one says
// about its terms, the pieces and nuclei it gives the elements, and its values at a point.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <numeric>

#include "plugins/cuf_beam/lagrange_expansion.hpp"
#include "plugins/cuf_beam/taylor_expansion.hpp"
#include "tests/support/meshes.hpp"

namespace peribeam::cuf {
namespace {

/// Every cell of the mesh active in each of `elements` beam elements.
std::vector<std::vector<int>> all_cells(const SectionMesh& m, int elements) {
  std::vector<int> cells(m.cells.size());
  std::iota(cells.begin(), cells.end(), 0);
  return std::vector<std::vector<int>>(static_cast<std::size_t>(elements), cells);
}

// Requirement: TE-N has (N+1)(N+2)/2 terms spanning the whole section (not nodal), its constant
// term alone moves with a rigid translation, and one piece per beam element couples every term.
TEST(Expansion, TaylorTermsAndPieces) {
  auto m = test::rectangle_mesh(-5, 5, 0, 20, 2, 3, 2);
  TaylorExpansion te(*m, 3, false);
  EXPECT_EQ(te.terms(), 10);
  EXPECT_EQ(te.degree(), 3);
  EXPECT_FALSE(te.nodal());
  EXPECT_FALSE(te.poisson_correction());
  EXPECT_TRUE(TaylorExpansion(*m, 1, true).poisson_correction());
  EXPECT_TRUE(te.translates(0));
  for (int t = 1; t < te.terms(); ++t) EXPECT_FALSE(te.translates(t));
  const std::vector<int> slot(m->cells.size(), 0);
  const auto pieces = te.pieces(all_cells(*m, 2), slot);
  ASSERT_EQ(pieces.size(), 2u);
  for (const auto& element : pieces) {
    ASSERT_EQ(element.size(), 1u);
    EXPECT_EQ(element[0].cell, -1);
    EXPECT_EQ(element[0].terms.size(), 10u);
    ASSERT_EQ(element[0].nuclei.size(), 1u);
    // S_11(0, 0) = ∫ F_0 F_0 dA with F_0 = 1: the area.
    EXPECT_NEAR((*element[0].nuclei[0].second)[4](0, 0), 200.0, 1e-10);
  }
  EXPECT_EQ(pieces[0][0].nuclei[0].second, pieces[1][0].nuclei[0].second);  // one nucleus per cell set
  nlohmann::json d;
  te.describe(d);
  EXPECT_EQ(d["expansion"], "TE-3");
  EXPECT_EQ(d["poisson_correction"], false);
}

// Requirement: LE has one term per section node, each the value at its node; one piece per active
// cell whose terms are the cell's nodes; the cell functions sum to one, so every term moves with a
// rigid translation and the nuclei's ∫ F_s F_τ add up to the area.
TEST(Expansion, LagrangeTermsAndPieces) {
  auto m = test::rectangle_mesh(-5, 5, 0, 20, 2, 3, 2);
  LagrangeExpansion le(*m);
  EXPECT_EQ(le.terms(), static_cast<int>(m->nodes.size()));
  EXPECT_EQ(le.degree(), 2);
  EXPECT_TRUE(le.nodal());
  for (int t = 0; t < le.terms(); ++t) {
    EXPECT_EQ(le.node(t), m->nodes[static_cast<std::size_t>(t)]);
    EXPECT_TRUE(le.translates(t));
  }
  std::vector<int> slot(m->cells.size(), 0);
  slot[1] = 1;
  auto active = all_cells(*m, 2);
  active[1] = {0, 2};
  const auto pieces = le.pieces(active, slot);
  ASSERT_EQ(pieces.size(), 2u);
  ASSERT_EQ(pieces[0].size(), m->cells.size());
  ASSERT_EQ(pieces[1].size(), 2u);
  EXPECT_EQ(pieces[1][1].cell, 2);
  EXPECT_EQ(pieces[1][1].terms, m->cells[2]);
  EXPECT_EQ(pieces[0][1].nuclei[0].first, 1);  // cell 1's material slot
  double area = 0;
  for (const auto& piece : pieces[0]) area += (*piece.nuclei[0].second)[4].sum();
  EXPECT_NEAR(area, 200.0, 1e-10);
  nlohmann::json d;
  le.describe(d);
  EXPECT_EQ(d["expansion"], "LE (L9)");
  EXPECT_FALSE(d.contains("poisson_correction"));
}

// Requirement: evaluate gives F and its derivatives at a section point with the term of each
// entry: LE the located cell's nodes (a partition of unity), TE every monomial (F_0 = 1).
TEST(Expansion, EvaluateAtAPoint) {
  auto m = test::rectangle_mesh(-5, 5, 0, 20, 2, 3, 3);
  const Eigen::Vector2d p(1.3, 7.9);
  const CellPoint at = locate(*m, p, 1e-9);
  ASSERT_GE(at.cell, 0);
  std::vector<int> terms;
  ExpansionValues v;
  LagrangeExpansion(*m).evaluate(at, p[0], p[1], terms, v);
  EXPECT_EQ(terms, m->cells[static_cast<std::size_t>(at.cell)]);
  EXPECT_NEAR(v.f.sum(), 1.0, 1e-12);
  EXPECT_NEAR(v.fx.sum(), 0.0, 1e-12);
  EXPECT_NEAR(v.fz.sum(), 0.0, 1e-12);
  TaylorExpansion(*m, 2, false).evaluate(at, p[0], p[1], terms, v);
  EXPECT_EQ(terms, (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_DOUBLE_EQ(v.f[0], 1.0);
  EXPECT_DOUBLE_EQ(v.fx[0], 0.0);
}

// Requirement: make_expansion builds the kind BeamOptions names.
TEST(Expansion, MadeFromBeamOptions) {
  auto m = test::rectangle_mesh(-5, 5, 0, 20, 2, 3, 1);
  BeamOptions o;
  o.expansion = ExpansionKind::taylor;
  o.taylor_order = 2;
  EXPECT_STREQ(make_expansion(*m, o)->name(), "Taylor");
  EXPECT_EQ(make_expansion(*m, o)->terms(), 6);
  o.expansion = ExpansionKind::lagrange;
  EXPECT_STREQ(make_expansion(*m, o)->name(), "Lagrange");
  EXPECT_EQ(make_expansion(*m, o)->terms(), 12);
}

}  // namespace
}  // namespace peribeam::cuf
