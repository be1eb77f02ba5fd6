// Requirement: the sparse assembly equals a dense assembly of the same element matrices,
// fixed dofs are eliminated (not penalized) and their prescribed values lifted into the rhs, and the
// constrained solve by elimination and by saddle point agree.
#include <gtest/gtest.h>

#include <random>

#include "core/assembly.hpp"
#include "core/constrained_solve.hpp"

using namespace peribeam;

namespace {

/// A body whose elements join random node subsets with random SPD matrices.
class RandomBody : public Body {
 public:
  RandomBody(std::size_t nodes, std::size_t elements, unsigned seed) : n_(nodes) {
    std::mt19937 gen(seed);
    std::uniform_int_distribution<std::size_t> pick(0, nodes - 1);
    std::uniform_real_distribution<double> val(-1, 1);
    for (std::size_t e = 0; e < elements; ++e) {
      std::vector<std::size_t> en{e % nodes};  // every node belongs to an element
      while (en.size() < 4) {
        std::size_t k = pick(gen);
        if (std::find(en.begin(), en.end(), k) == en.end()) en.push_back(k);
      }
      Eigen::MatrixXd g(12, 12);
      for (int i = 0; i < 12; ++i)
        for (int j = 0; j < 12; ++j) g(i, j) = val(gen);
      nodes_.push_back(en);
      mats_.push_back(g * g.transpose() + Eigen::MatrixXd::Identity(12, 12));
    }
  }
  std::size_t node_count() const override { return n_; }
  std::size_t element_count() const override { return nodes_.size(); }
  void element_nodes(std::size_t e, std::vector<std::size_t>& n) const override { n = nodes_[e]; }
  void element_matrix(std::size_t e, Eigen::MatrixXd& ke) const override { ke = mats_[e]; }
  bool contains(const Vec3&, double) const override { return false; }
  Basis basis_at(const Vec3&) const override { return {}; }
  std::vector<std::size_t> dofs_in(const Region&, std::array<bool, 3>) const override { return {}; }
  Sample sample(const Vec3&, std::span<const double>) const override { return {}; }

  Eigen::MatrixXd dense() const {
    Eigen::MatrixXd k = Eigen::MatrixXd::Zero(3 * n_, 3 * n_);
    for (std::size_t e = 0; e < nodes_.size(); ++e)
      for (std::size_t a = 0; a < 4; ++a)
        for (std::size_t b = 0; b < 4; ++b)
          k.block<3, 3>(3 * nodes_[e][a], 3 * nodes_[e][b]) += mats_[e].block<3, 3>(3 * a, 3 * b);
    return k;
  }

 private:
  std::size_t n_;
  std::vector<std::vector<std::size_t>> nodes_;
  std::vector<Eigen::MatrixXd> mats_;
};

}  // namespace

TEST(Assembly, MatchesDenseAssemblyWithFixedDofsAndLifting) {
  RandomBody a(40, 30, 11), b(25, 20, 12);
  a.set_name("a");
  b.set_name("b");
  DofMap dofs({&a, &b});
  // Fix a few dofs, some with nonzero values.
  const std::vector<std::pair<std::size_t, double>> fixed_a{{0, 0.0}, {1, 0.5}, {17, -0.25}, {119, 0.0}};
  for (auto [d, v] : fixed_a) dofs.fix(a, d, v);
  dofs.fix(b, 4, 1.0);
  dofs.finalize();
  EXPECT_EQ(dofs.free_count(), 3 * 65 - 5u);

  SystemAssembler asmb(dofs);
  asmb.build_pattern();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(dofs.free_count());
  asmb.fill(rhs);
  const SparseMatrix& k = asmb.matrix();
  // Upper triangle only.
  for (Eigen::Index c = 0; c < k.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(k, c); it; ++it) ASSERT_LE(it.row(), it.col());

  Eigen::MatrixXd full = Eigen::MatrixXd::Zero(dofs.total_dofs(), dofs.total_dofs());
  full.topLeftCorner(120, 120) = a.dense();
  full.bottomRightCorner(75, 75) = b.dense();
  Eigen::VectorXd u_fixed = Eigen::VectorXd::Zero(dofs.total_dofs());
  for (std::size_t g = 0; g < dofs.total_dofs(); ++g) u_fixed[g] = dofs.fixed_value(g);
  const Eigen::VectorXd lift = -(full * u_fixed);

  Eigen::MatrixXd kd = SparseMatrix(k.selfadjointView<Eigen::Upper>()).toDense();
  for (std::size_t i = 0; i < dofs.free_count(); ++i) {
    const std::size_t gi = dofs.global_of_equation(static_cast<long>(i));
    EXPECT_NEAR(rhs[i], lift[gi], 1e-12);
    for (std::size_t j = 0; j < dofs.free_count(); ++j)
      ASSERT_NEAR(kd(i, j), full(gi, dofs.global_of_equation(static_cast<long>(j))), 1e-12) << i << "," << j;
  }
  // Refilling gives the same matrix (the pattern is reused, values reset).
  Eigen::VectorXd rhs2 = Eigen::VectorXd::Zero(dofs.free_count());
  asmb.fill(rhs2);
  EXPECT_LT((SparseMatrix(asmb.matrix()) - k).norm(), 1e-12);
}

TEST(Assembly, ConflictingFixedValuesAreAnInputError) {
  RandomBody a(5, 3, 1);
  a.set_name("a");
  DofMap dofs({&a});
  dofs.fix(a, 2, 0.0);
  EXPECT_NO_THROW(dofs.fix(a, 2, 0.0));  // redundant but consistent
  try {
    dofs.fix(a, 2, 1.0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("body 'a' node 0 component uz"), std::string::npos) << e.what();
  }
}

TEST(ConstrainedSolve, EliminationAndSaddlePointAgree) {
  RandomBody a(30, 35, 5), b(20, 25, 6);
  a.set_name("a");
  b.set_name("b");
  DofMap dofs({&a, &b});
  dofs.fix(a, 3, 0.2);
  dofs.finalize();
  SystemAssembler asmb(dofs);
  asmb.build_pattern();
  Eigen::VectorXd f = Eigen::VectorXd::LinSpaced(dofs.free_count(), -1, 1);
  asmb.fill(f);
  // Tie dofs of b to combinations of a's dofs (one master fixed, to exercise the constant part).
  std::vector<MultiPointConstraint> mpcs;
  for (std::size_t k = 0; k < 6; ++k)
    mpcs.push_back({{&b, 7 * k}, {{{&a, 5 * k + 1}, 0.5}, {{&a, 3}, 0.25}, {{&a, 2 * k + 40}, -0.3}}});
  auto s1 = make_cholmod_solver();
  auto s2 = make_umfpack_solver();
  ConstrainedSolution e = solve_constrained(dofs, asmb.matrix(), f, mpcs, *s1, ConstraintMethod::eliminate);
  ConstrainedSolution p = solve_constrained(dofs, asmb.matrix(), f, mpcs, *s2, ConstraintMethod::saddle_point);
  EXPECT_LT((e.u - p.u).norm() / p.u.norm(), 1e-8);
  ASSERT_EQ(e.lambda.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(e.lambda[k], p.lambda[k], 1e-8 * (1 + std::abs(p.lambda[k])));
  EXPECT_LT(e.constraint_violation, 1e-12);
  EXPECT_LT(p.constraint_violation, 1e-10);
  EXPECT_DOUBLE_EQ(e.u[3], 0.2);
  // Saddle point needs an indefinite-capable solver.
  EXPECT_THROW(solve_constrained(dofs, asmb.matrix(), f, mpcs, *s1, ConstraintMethod::saddle_point), InputError);
  // A constraint on a fixed dof is refused.
  std::vector<MultiPointConstraint> bad{{{&a, 3}, {{{&b, 0}, 1.0}}}};
  EXPECT_THROW(solve_constrained(dofs, asmb.matrix(), f, bad, *s1, ConstraintMethod::eliminate), InputError);
}
