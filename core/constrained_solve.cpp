#include "core/constrained_solve.hpp"

#include <algorithm>
#include <cmath>

namespace peribeam {

const char* to_string(ConstraintMethod m) {
  return m == ConstraintMethod::eliminate ? "eliminate" : "saddle_point";
}

namespace {

using Triplet = Eigen::Triplet<double, SparseIndex>;

/// Rewrites a solver failure in terms of the body / node / component it happened at.
[[noreturn]] void rethrow_located(const SingularMatrixError& e, const DofMap& dofs,
                                  const std::vector<std::size_t>& unknown_to_global) {
  std::string msg = e.what();
  if (e.column() >= 0 && static_cast<std::size_t>(e.column()) < unknown_to_global.size())
    msg += " at " + dofs.describe(unknown_to_global[e.column()]);
  msg += "; is every body constrained against rigid motion, and is no particle or node left unconnected?";
  throw SingularMatrixError(msg, e.column());
}

}  // namespace

ConstrainedSolution solve_constrained(const DofMap& dofs, const SparseMatrix& k, const Eigen::VectorXd& f,
                                      const std::vector<MultiPointConstraint>& mpcs, LinearSolver& solver,
                                      ConstraintMethod method) {
  const std::size_t n = dofs.free_count();
  ConstrainedSolution out;
  out.method = method;
  out.u = Eigen::VectorXd::Zero(dofs.total_dofs());
  for (std::size_t g = 0; g < dofs.total_dofs(); ++g)
    if (dofs.equation(g) < 0) out.u[g] = dofs.fixed_value(g);

  // Constraint rows in equation numbers: slave eq, (master eq, w) for free masters, constant g.
  struct Row {
    long slave;
    std::vector<std::pair<long, double>> masters;
    double g = 0;
  };
  std::vector<Row> rows;
  std::vector<long> slave_row(n, -1);
  for (const auto& c : mpcs) {
    const std::size_t gs = dofs.offset(*c.slave.body) + c.slave.dof;
    const long s = dofs.equation(gs);
    if (s < 0) throw InputError("a coupling constrains " + dofs.describe(gs) + ", which a constraint already fixes");
    if (slave_row[s] >= 0) throw InputError("two couplings constrain " + dofs.describe(gs));
    Row r{s, {}, 0.0};
    for (const auto& [m, w] : c.masters) {
      const std::size_t gm = dofs.offset(*m.body) + m.dof;
      const long em = dofs.equation(gm);
      if (em < 0) r.g += w * dofs.fixed_value(gm);
      else r.masters.emplace_back(em, w);
    }
    slave_row[s] = static_cast<long>(rows.size());
    rows.push_back(std::move(r));
  }
  for (const auto& r : rows)
    for (const auto& [m, w] : r.masters)
      if (slave_row[m] >= 0)
        throw InputError("coupling constraints chain: " + dofs.describe(dofs.global_of_equation(m)) +
                         " is both constrained and used as a master");

  Eigen::VectorXd u_free(n);
  const SparseMatrix k_full = rows.empty() ? SparseMatrix() : symmetric_full(k);
  if (rows.empty()) {
    std::vector<std::size_t> map(n);
    for (std::size_t e = 0; e < n; ++e) map[e] = dofs.global_of_equation(static_cast<long>(e));
    try {
      out.stats = solver.solve(k, Storage::upper, f, u_free);
    } catch (const SingularMatrixError& e) {
      rethrow_located(e, dofs, map);
    }
  } else if (method == ConstraintMethod::eliminate) {
    // u_free = T u_red + c.
    std::vector<long> red(n, -1);
    std::vector<std::size_t> red_to_global;
    long nr = 0;
    for (std::size_t e = 0; e < n; ++e)
      if (slave_row[e] < 0) {
        red[e] = nr++;
        red_to_global.push_back(dofs.global_of_equation(static_cast<long>(e)));
      }
    std::vector<Triplet> t;
    t.reserve(n);
    Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
    for (std::size_t e = 0; e < n; ++e)
      if (red[e] >= 0) t.emplace_back(e, red[e], 1.0);
    for (const auto& r : rows) {
      for (const auto& [m, w] : r.masters) t.emplace_back(r.slave, red[m], w);
      c[r.slave] = r.g;
    }
    SparseMatrix tm(n, nr);
    tm.setFromTriplets(t.begin(), t.end());
    SparseMatrix tt = tm.transpose();
    SparseMatrix kr_full = tt * k_full * tm;
    SparseMatrix kr = kr_full.triangularView<Eigen::Upper>();
    Eigen::VectorXd fr = tt * (f - k_full * c);
    Eigen::VectorXd ur;
    try {
      out.stats = solver.solve(kr, Storage::upper, fr, ur);
    } catch (const SingularMatrixError& e) {
      rethrow_located(e, dofs, red_to_global);
    }
    u_free = tm * ur + c;
  } else {
    if (!solver.handles_indefinite())
      throw InputError("solver '" + solver.kind() +
                       "' cannot solve the saddle-point system; use umfpack or constraints: eliminate");
    const std::size_t m = rows.size();
    std::vector<Triplet> t;
    t.reserve(k_full.nonZeros() + 4 * m);
    for (Eigen::Index col = 0; col < k_full.outerSize(); ++col)
      for (SparseMatrix::InnerIterator it(k_full, col); it; ++it) t.emplace_back(it.row(), it.col(), it.value());
    Eigen::VectorXd rhs(n + m);
    rhs.head(n) = f;
    for (std::size_t i = 0; i < m; ++i) {
      const long row = static_cast<long>(n + i);
      t.emplace_back(row, rows[i].slave, 1.0);
      t.emplace_back(rows[i].slave, row, 1.0);
      for (const auto& [mm, w] : rows[i].masters) {
        t.emplace_back(row, mm, -w);
        t.emplace_back(mm, row, -w);
      }
      rhs[row] = rows[i].g;
    }
    SparseMatrix a(n + m, n + m);
    a.setFromTriplets(t.begin(), t.end());
    Eigen::VectorXd x;
    std::vector<std::size_t> map(n + m, 0);
    for (std::size_t e = 0; e < n; ++e) map[e] = dofs.global_of_equation(static_cast<long>(e));
    try {
      out.stats = solver.solve(a, Storage::full, rhs, x);
    } catch (const SingularMatrixError& e) {
      rethrow_located(e, dofs, map);
    }
    u_free = x.head(n);
  }

  for (std::size_t e = 0; e < n; ++e) out.u[dofs.global_of_equation(static_cast<long>(e))] = u_free[e];
  if (!rows.empty()) {
    // λ from the slave rows of K u + Bᵀ λ = f (the slave appears in its own row of B only).
    Eigen::VectorXd ku = k_full * u_free;
    out.lambda.resize(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& r = rows[i];
      out.lambda[i] = f[r.slave] - ku[r.slave];
      double viol = u_free[r.slave] - r.g;
      for (const auto& [mm, w] : r.masters) viol -= w * u_free[mm];
      out.constraint_violation = std::max(out.constraint_violation, std::abs(viol));
    }
  }
  return out;
}

}  // namespace peribeam
