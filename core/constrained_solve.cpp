#include "core/constrained_solve.hpp"

#include <algorithm>
#include <cmath>
#include <omp.h>

namespace peribeam {

const char* to_string(ConstraintMethod m) {
  return m == ConstraintMethod::eliminate ? "eliminate" : "saddle_point";
}

namespace {

using Triplet = Eigen::Triplet<double, SparseIndex>;

/// a·b with the columns of b split among the OpenMP threads (Eigen's sparse product is serial; the
/// elimination products W^T K_SS W dominate a coupled solve with many tied particles).
SparseMatrix parallel_product(const SparseMatrix& a, const SparseMatrix& b) {
  const int threads = omp_get_max_threads();
  const Eigen::Index n = b.cols();
  if (threads < 2 || n < 2 * threads || b.nonZeros() < 100000) return SparseMatrix(a * b);
  // Chunks of about equal nonzeros of b.
  std::vector<Eigen::Index> cut{0};
  const auto* outer = b.outerIndexPtr();
  for (int t = 1; t < threads; ++t) {
    const SparseIndex target = b.nonZeros() * t / threads;
    cut.push_back(std::lower_bound(outer, outer + n, target) - outer);
  }
  cut.push_back(n);
  std::vector<SparseMatrix> part(threads);
#pragma omp parallel for schedule(static, 1)
  for (int t = 0; t < threads; ++t) part[t] = SparseMatrix(a * b.middleCols(cut[t], cut[t + 1] - cut[t]));
  SparseIndex nnz = 0;
  for (const auto& p : part) nnz += p.nonZeros();
  SparseMatrix out(a.rows(), n);
  out.resizeNonZeros(nnz);
  SparseIndex at = 0;
  for (int t = 0; t < threads; ++t) {
    SparseMatrix& p = part[t];
    p.makeCompressed();
    for (Eigen::Index c = 0; c < p.cols(); ++c) out.outerIndexPtr()[cut[t] + c] = at + p.outerIndexPtr()[c];
    std::copy(p.innerIndexPtr(), p.innerIndexPtr() + p.nonZeros(), out.innerIndexPtr() + at);
    std::copy(p.valuePtr(), p.valuePtr() + p.nonZeros(), out.valuePtr() + at);
    at += p.nonZeros();
    p = SparseMatrix();
  }
  out.outerIndexPtr()[n] = at;
  return out;
}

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
                                      ConstraintMethod method, SparseMatrix p) {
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
  const std::size_t ns = rows.size();
  if (rows.empty()) {
    std::vector<std::size_t> map(n);
    for (std::size_t e = 0; e < n; ++e) map[e] = dofs.global_of_equation(static_cast<long>(e));
    if (p.rows()) solver.set_auxiliary(std::move(p));
    try {
      out.stats = solver.solve(k, Storage::upper, f, u_free);
    } catch (const SingularMatrixError& e) {
      rethrow_located(e, dofs, map);
    }
  } else if (method == ConstraintMethod::eliminate) {
    // Unknowns split into slaves S and the rest R; u_S = W u_R + c. Then
    //   K_red = K_RR + Wᵀ K_SR + K_RS W + Wᵀ K_SS W,  f_red = f_R − K_RS c + Wᵀ (f_S − K_SS c).
    std::vector<long> red(n, -1);
    std::vector<std::size_t> red_to_global;
    long nr = 0;
    for (std::size_t e = 0; e < n; ++e)
      if (slave_row[e] < 0) {
        red[e] = nr++;
        red_to_global.push_back(dofs.global_of_equation(static_cast<long>(e)));
      }
    // One symmetric permutation to [R; S] (R keeps its order) gives every block in a single pass.
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, SparseIndex> perm(static_cast<Eigen::Index>(n));
    for (std::size_t e = 0; e < n; ++e) perm.indices()[e] = red[e] >= 0 ? red[e] : nr + slave_row[e];
    std::vector<Triplet> tw;
    Eigen::VectorXd c = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(ns));
    for (std::size_t i = 0; i < ns; ++i) {
      for (const auto& [m, w] : rows[i].masters) tw.emplace_back(i, red[m], w);
      c[static_cast<Eigen::Index>(i)] = rows[i].g;
    }
    SparseMatrix w(static_cast<Eigen::Index>(ns), nr);
    w.setFromTriplets(tw.begin(), tw.end());
    const SparseMatrix wt = w.transpose();
    // K_red (upper) of a matrix in K's layout; K_SR and K_SS are kept for the right-hand side.
    SparseMatrix ksr, kss;
    auto reduce = [&](const SparseMatrix& m, bool keep_blocks) {
      SparseMatrix mp(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
      mp = m.selfadjointView<Eigen::Upper>().twistedBy(perm);
      SparseMatrix mrr = SparseMatrix(mp.topLeftCorner(nr, nr)).triangularView<Eigen::Upper>();
      SparseMatrix msr = mp.bottomLeftCorner(static_cast<Eigen::Index>(ns), nr);
      SparseMatrix mss = mp.bottomRightCorner(static_cast<Eigen::Index>(ns), static_cast<Eigen::Index>(ns));
      mp = SparseMatrix();
      const SparseMatrix wk = parallel_product(wt, msr);
      const SparseMatrix corr =
          SparseMatrix(wk + SparseMatrix(wk.transpose())) + parallel_product(wt, parallel_product(mss, w));
      SparseMatrix out_m = mrr + SparseMatrix(corr.triangularView<Eigen::Upper>());
      if (keep_blocks) {
        ksr = std::move(msr);
        kss = std::move(mss);
      }
      return out_m;
    };
    SparseMatrix kr = reduce(k, true);
    if (p.rows()) {
      SparseMatrix pr = reduce(p, false);
      p = SparseMatrix();
      solver.set_auxiliary(std::move(pr));
    }
    Eigen::VectorXd fs(ns), fr(nr);
    for (std::size_t i = 0; i < ns; ++i) fs[i] = f[rows[i].slave];
    for (std::size_t e = 0; e < n; ++e)
      if (red[e] >= 0) fr[red[e]] = f[e];
    fr -= SparseMatrix(ksr.transpose()) * c;
    fr += wt * (fs - kss * c);
    Eigen::VectorXd ur;
    try {
      out.stats = solver.solve(kr, Storage::upper, fr, ur);
    } catch (const SingularMatrixError& e) {
      rethrow_located(e, dofs, red_to_global);
    }
    const Eigen::VectorXd us = w * ur + c;
    for (std::size_t e = 0; e < n; ++e)
      if (red[e] >= 0) u_free[e] = ur[red[e]];
    for (std::size_t i = 0; i < ns; ++i) u_free[rows[i].slave] = us[i];
  } else {
    if (!solver.handles_indefinite())
      throw InputError("solver '" + solver.kind() +
                       "' cannot solve the saddle-point system; use umfpack or constraints: eliminate");
    const SparseMatrix k_full = symmetric_full(k);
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
    out.lambda.resize(rows.size());
    const Eigen::VectorXd ku = k.selfadjointView<Eigen::Upper>() * u_free;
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
