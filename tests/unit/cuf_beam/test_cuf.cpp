// Requirements: the separable nucleus is consistent — axial integrals integrate the
// Lagrange polynomials exactly, element matrices are symmetric and free of energy under rigid
// motion, a uniform-strain field is in equilibrium (patch test); DOF counts follow the expansion
// (TE-1 with 10 B4 = 279); variable sections drop what they remove. The Taylor and Lagrange
// expansions (plugins/cuf_beam/expansion.hpp) report their terms, pieces, nuclei and point values.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>

#include "core/assembly.hpp"
#include "plugins/cuf_beam/cuf_beam.hpp"
#include "plugins/cuf_beam/lagrange_expansion.hpp"
#include "plugins/cuf_beam/taylor_expansion.hpp"
#include "tests/support/meshes.hpp"

using namespace peribeam;
using namespace peribeam::cuf;

namespace {

IsotropicMaterial kSteel(210000, 0.3);

std::shared_ptr<CufBeam> make_beam(std::shared_ptr<SectionMesh> mesh, ExpansionKind kind, int order, int elements,
                                   int element_order = 3, std::vector<Removal> removals = {}) {
  BeamOptions o;
  o.expansion = kind;
  o.taylor_order = order;
  o.from = 0;
  o.to = 100;
  o.elements = elements;
  o.element_order = element_order;
  o.removals = std::move(removals);
  auto b = std::make_shared<CufBeam>(mesh, kSteel, o);
  b->set_name("beam");
  return b;
}

/// K u over the whole body (all dofs free) by element loops.
Eigen::VectorXd apply_k(const Body& b, const Eigen::VectorXd& u) { return internal_force(b, u); }

/// Nodal values of a displacement field for an LE beam (its dofs are nodal values).
Eigen::VectorXd nodal_field(const CufBeam& b, const std::function<Vec3(const Vec3&)>& field) {
  Eigen::VectorXd u(b.dof_count());
  // Recover node positions by sampling the basis: an LE node (i, τ) sits at (x_τ, y_i, z_τ).
  for (std::size_t k = 0; k < b.node_count(); ++k) u.segment<3>(3 * k).setZero();
  const SectionMesh& m = b.mesh();
  const int nbn = b.options().elements * b.options().element_order + 1;
  for (int i = 0; i < nbn; ++i)
    for (std::size_t t = 0; t < m.nodes.size(); ++t) {
      const Vec3 x(m.nodes[t][0], b.node_y(i), m.nodes[t][1]);
      Region r;
      r.bounds = {{{x[0], x[0]}, {x[1], x[1]}, {x[2], x[2]}}};
      auto dofs = b.dofs_in(r, {true, true, true});
      if (dofs.size() != 3) continue;
      const Vec3 v = field(x);
      for (int c = 0; c < 3; ++c) u[dofs[c]] = v[c];
    }
  return u;
}

}  // namespace

TEST(CufKernels, AxialIntegralsAreExact) {
  for (int p = 1; p <= 3; ++p) {
    const double l = 7.5;
    NineMatrices a = axial_integrals(p, l, AxialIntegration::full);
    EXPECT_NEAR(a[0].sum(), l, 1e-12);                     // ∫ (Σ N)(Σ N) = L
    EXPECT_NEAR(a[4].rowwise().sum().norm(), 0.0, 1e-12);  // Σ_i N_i' = 0
    EXPECT_NEAR(a[3].sum(), 0.0, 1e-12);                   // ∫ N' N summed = 0
    EXPECT_LT((a[0] - a[0].transpose()).norm(), 1e-14);
    EXPECT_LT((a[1] - a[3].transpose()).norm(), 1e-14);  // A_01 = A_10ᵀ
    // ∫ y N_j' against the nodal y: Σ_j y_j N_j' = 1, so Σ_ij y_j A_11(j,i) y_i = ∫ 1 = L.
    Eigen::VectorXd y(p + 1);
    for (int j = 0; j <= p; ++j) y[j] = l * j / p;
    EXPECT_NEAR(y.dot(a[4] * y), l, 1e-11);
  }
}

TEST(CufKernels, TaylorDerivativesMatchFiniteDifferences) {
  TaylorBasis t(4, 1.0, -2.0, 3.0);
  EXPECT_EQ(t.terms(), 15);
  ExpansionValues v, vp, vm;
  const double x = 0.7, z = 1.3, h = 1e-6;
  t.eval(x, z, v);
  t.eval(x + h, z, vp);
  t.eval(x - h, z, vm);
  EXPECT_LT((v.fx - (vp.f - vm.f) / (2 * h)).norm(), 1e-8);
  t.eval(x, z + h, vp);
  t.eval(x, z - h, vm);
  EXPECT_LT((v.fz - (vp.f - vm.f) / (2 * h)).norm(), 1e-8);
  EXPECT_DOUBLE_EQ(v.f[0], 1.0);
}

TEST(CufBeam, DofCountsFollowTheExpansion) {
  auto rect = test::rectangle_mesh(-5, 5, -10, 10, 2, 3, 2);
  // TE-N: (N+1)(N+2)/2 terms at each of the 31 nodes of 10 B4 elements.
  EXPECT_EQ(make_beam(rect, ExpansionKind::taylor, 1, 10)->dof_count(), 279u);
  EXPECT_EQ(make_beam(rect, ExpansionKind::taylor, 4, 10)->dof_count(), 3u * 15 * 31);
  // LE: every section node at every beam node: (2·2+1)(2·3+1) = 35 nodes.
  EXPECT_EQ(make_beam(rect, ExpansionKind::lagrange, 0, 10)->dof_count(), 3u * 35 * 31);
  EXPECT_EQ(make_beam(rect, ExpansionKind::lagrange, 0, 4, 1)->dof_count(), 3u * 35 * 5);
}

TEST(CufBeam, ElementMatricesAreSymmetricAndRigidMotionsCostNothing) {
  auto rect = test::rectangle_mesh(-5, 5, -10, 10, 2, 2, 2);
  for (ExpansionKind kind : {ExpansionKind::lagrange, ExpansionKind::taylor}) {
    auto b = make_beam(rect, kind, 3, 3);
    Eigen::MatrixXd ke;
    for (std::size_t e = 0; e < b->element_count(); ++e) {
      b->element_matrix(e, ke);
      EXPECT_LT((ke - ke.transpose()).norm(), 1e-9 * ke.norm());
    }
  }
  auto le = make_beam(rect, ExpansionKind::lagrange, 0, 3);
  const std::vector<std::function<Vec3(const Vec3&)>> rigid{
      [](const Vec3&) { return Vec3(1, 0, 0); },          [](const Vec3&) { return Vec3(0, 1, 0); },
      [](const Vec3&) { return Vec3(0, 0, 1); },          [](const Vec3& x) { return Vec3(-x[1], x[0], 0); },
      [](const Vec3& x) { return Vec3(0, -x[2], x[1]); }, [](const Vec3& x) { return Vec3(x[2], 0, -x[0]); }};
  Eigen::MatrixXd ke;
  le->element_matrix(0, ke);
  for (const auto& f : rigid) {
    Eigen::VectorXd u = nodal_field(*le, f);
    EXPECT_LT(apply_k(*le, u).norm(), 1e-7 * ke.norm() * u.norm()) << "rigid motion stores energy";
  }
}

TEST(CufBeam, UniformStrainPatchTest) {
  // u = (−ν ε x, ε y, −ν ε z) is uniaxial stress σyy = E ε: interior nodes carry no force, and the
  // end forces add up to σyy·A.
  auto rect = test::rectangle_mesh(-5, 5, -10, 10, 2, 2, 2);
  auto le = make_beam(rect, ExpansionKind::lagrange, 0, 3);
  const double eps = 1e-3, nu = 0.3;
  Eigen::VectorXd u = nodal_field(*le, [&](const Vec3& x) { return Vec3(-nu * eps * x[0], eps * x[1], -nu * eps * x[2]); });
  Eigen::VectorXd f = apply_k(*le, u);
  double end_force = 0;
  Region tip;
  tip.bounds[1] = {100, 100};
  auto tip_dofs = le->dofs_in(tip, {false, true, false});
  Region root;
  root.bounds[1] = {0, 0};
  auto root_dofs = le->dofs_in(root, {true, true, true});
  std::vector<char> is_end(le->dof_count(), 0);
  for (auto d : le->dofs_in(tip, {true, true, true})) is_end[d] = 1;
  for (auto d : root_dofs) is_end[d] = 1;
  for (std::size_t d = 0; d < le->dof_count(); ++d)
    if (!is_end[d]) {
      EXPECT_NEAR(f[d], 0.0, 1e-8 * 210000 * eps * 200) << "dof " << d;
    }
  for (auto d : tip_dofs) end_force += f[d];
  EXPECT_NEAR(end_force, 210000 * eps * 200, 1e-8 * 210000 * eps * 200);  // σyy·A, A = 10·20
}

TEST(CufBeam, VariableSectionDropsRemovedParts) {
  // Two parts: left (x < 0) and right, stacked as one mesh with a part per cell column.
  auto m = test::rectangle_mesh(-2, 2, 0, 1, 2, 1, 2);
  m->part_names = {"left", "right"};
  m->cell_part = {0, 1};
  // Remove the left part over elements 2..3 of 5 (y in [40, 80]).
  auto le = make_beam(m, ExpansionKind::lagrange, 0, 5, 3, {{{0}, 40, 80}});
  auto full = make_beam(m, ExpansionKind::lagrange, 0, 5, 3);
  // Interior beam nodes of the two thinned elements (5 of them: 2 + shared + 2) lose the left
  // cell's own 6 nodes (3 columns x 3 rows minus the shared column... L9: 2 columns of 3).
  EXPECT_EQ(full->dof_count() - le->dof_count(), 3u * 5 * 6);
  EXPECT_EQ(le->element_count(), 8u);  // 5 elements x 2 cells, minus 2 removed cells
  // TE keeps every term (the section integrals shrink instead).
  auto te = make_beam(m, ExpansionKind::taylor, 1, 5, 3, {{{0}, 40, 80}});
  EXPECT_EQ(te->dof_count(), 279u / 31 * 16);
  // A point in the removed part is outside the beam there, inside elsewhere.
  EXPECT_FALSE(le->contains(Vec3(-1, 60, 0.5), 1e-9));
  EXPECT_TRUE(le->contains(Vec3(-1, 20, 0.5), 1e-9));
  EXPECT_TRUE(le->contains(Vec3(1, 60, 0.5), 1e-9));
  // Removing every part of an element drops it.
  auto cut = make_beam(m, ExpansionKind::lagrange, 0, 5, 3, {{{0, 1}, 80, 100}});
  EXPECT_EQ(cut->kept_elements(), 4);
  // Removal spans must fall on element boundaries.
  EXPECT_THROW(make_beam(m, ExpansionKind::lagrange, 0, 5, 3, {{{0}, 30, 80}}), InputError);
}

TEST(CufBeam, BasisIsAPartitionOfUnityForLagrange) {
  auto m = test::rectangle_mesh(-2, 2, 0, 1, 2, 1, 3);
  auto le = make_beam(m, ExpansionKind::lagrange, 0, 4, 2);
  Basis b = le->basis_at(Vec3(0.3, 37.0, 0.8));
  for (int c = 0; c < 3; ++c) {
    double s = 0;
    for (const auto& t : b[c]) s += t.weight;
    EXPECT_NEAR(s, 1.0, 1e-12);
  }
  EXPECT_THROW(le->basis_at(Vec3(3, 10, 0.5)), InputError);
  auto te = make_beam(m, ExpansionKind::taylor, 2, 4);
  Region r;
  r.bounds[0] = {0, 1};
  EXPECT_THROW(te->dofs_in(r, {true, true, true}), InputError);
}

namespace {

/// Every cell of the mesh active in each of `elements` beam elements.
std::vector<std::vector<int>> all_cells(const SectionMesh& m, int elements) {
  std::vector<int> cells(m.cells.size());
  std::iota(cells.begin(), cells.end(), 0);
  return std::vector<std::vector<int>>(static_cast<std::size_t>(elements), cells);
}

}  // namespace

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
