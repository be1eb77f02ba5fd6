#include "core/elimination.hpp"

#include <omp.h>
#include <algorithm>

#include "core/error.hpp"

namespace peribeam {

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

}  // namespace

std::vector<ConstraintRow> constraint_rows(const DofMap& dofs, const std::vector<MultiPointConstraint>& mpcs) {
  std::vector<ConstraintRow> rows;
  std::vector<long> slave_row(dofs.free_count(), -1);
  for (const auto& c : mpcs) {
    const std::size_t gs = dofs.offset(*c.slave.body) + c.slave.dof;
    const long s = dofs.equation(gs);
    if (s < 0) throw InputError("a coupling constrains " + dofs.describe(gs) + ", which a constraint already fixes");
    if (slave_row[s] >= 0) throw InputError("two couplings constrain " + dofs.describe(gs));
    ConstraintRow r{s, {}, 0.0};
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
  return rows;
}

Elimination::Elimination(std::size_t n, const std::vector<ConstraintRow>& rows)
    : n_(n), red_(n, -1), perm_(static_cast<Eigen::Index>(n)) {
  std::vector<long> slave_row(n, -1);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    slave_row[rows[i].slave] = static_cast<long>(i);
    slaves_.push_back(rows[i].slave);
  }
  for (std::size_t e = 0; e < n; ++e)
    if (slave_row[e] < 0) {
      red_[e] = nr_++;
      retained_.push_back(static_cast<long>(e));
    }
  // One symmetric permutation to [R; S] (R keeps its order) gives every block in a single pass.
  for (std::size_t e = 0; e < n; ++e) perm_.indices()[e] = red_[e] >= 0 ? red_[e] : nr_ + slave_row[e];
  const auto ns = static_cast<Eigen::Index>(rows.size());
  std::vector<Triplet> tw;
  c_ = Eigen::VectorXd::Zero(ns);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (const auto& [m, w] : rows[i].masters) tw.emplace_back(i, red_[m], w);
    c_[static_cast<Eigen::Index>(i)] = rows[i].g;
  }
  w_ = SparseMatrix(ns, nr_);
  w_.setFromTriplets(tw.begin(), tw.end());
  wt_ = w_.transpose();
}

Elimination::Reduced Elimination::reduce(const SparseMatrix& upper, bool keep_blocks) const {
  const auto n = static_cast<Eigen::Index>(n_);
  const auto ns = static_cast<Eigen::Index>(slaves_.size());
  SparseMatrix mp(n, n);
  mp = upper.selfadjointView<Eigen::Upper>().twistedBy(perm_);
  SparseMatrix mrr = SparseMatrix(mp.topLeftCorner(nr_, nr_)).triangularView<Eigen::Upper>();
  SparseMatrix msr = mp.bottomLeftCorner(ns, nr_);
  SparseMatrix mss = mp.bottomRightCorner(ns, ns);
  mp = SparseMatrix();
  const SparseMatrix wk = parallel_product(wt_, msr);
  const SparseMatrix corr =
      SparseMatrix(wk + SparseMatrix(wk.transpose())) + parallel_product(wt_, parallel_product(mss, w_));
  Reduced out;
  out.upper = mrr + SparseMatrix(corr.triangularView<Eigen::Upper>());
  if (keep_blocks) {
    out.a_sr = std::move(msr);
    out.a_ss = std::move(mss);
  }
  return out;
}

Eigen::VectorXd Elimination::reduce_rhs(const Eigen::VectorXd& f, const Reduced& k) const {
  const auto ns = static_cast<Eigen::Index>(slaves_.size());
  Eigen::VectorXd fs(ns), fr(nr_);
  for (Eigen::Index i = 0; i < ns; ++i) fs[i] = f[slaves_[static_cast<std::size_t>(i)]];
  for (std::size_t e = 0; e < n_; ++e)
    if (red_[e] >= 0) fr[red_[e]] = f[static_cast<Eigen::Index>(e)];
  fr -= SparseMatrix(k.a_sr.transpose()) * c_;
  fr += wt_ * (fs - k.a_ss * c_);
  return fr;
}

Eigen::VectorXd Elimination::expand(const Eigen::VectorXd& ur, bool homogeneous) const {
  Eigen::VectorXd u(static_cast<Eigen::Index>(n_));
  const Eigen::VectorXd us = homogeneous ? Eigen::VectorXd(w_ * ur) : Eigen::VectorXd(w_ * ur + c_);
  for (std::size_t e = 0; e < n_; ++e)
    if (red_[e] >= 0) u[static_cast<Eigen::Index>(e)] = ur[red_[e]];
  for (std::size_t i = 0; i < slaves_.size(); ++i) u[slaves_[i]] = us[static_cast<Eigen::Index>(i)];
  return u;
}

}  // namespace peribeam
