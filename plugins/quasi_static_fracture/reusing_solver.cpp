#include "plugins/quasi_static_fracture/reusing_solver.hpp"

#include <Eigen/IterativeLinearSolvers>

#include <chrono>

#include "core/single_blas_thread.hpp"
#include "core/stage_timer.hpp"

namespace peribeam::quasi_static_fracture {

ReusingSolver::ReusingSolver(Reuse reuse, long cg_bound, double tolerance)
    : reuse_(reuse), cg_bound_(cg_bound), tolerance_(tolerance) {
  if (reuse_ == Reuse::updown) updown_ = std::make_unique<UpdownFactor>();
}

void ReusingSolver::add_change(std::vector<long> unknowns, Eigen::MatrixXd delta) {
  if (reuse_ == Reuse::updown) pending_.push_back({std::move(unknowns), std::move(delta)});
}

void ReusingSolver::discard_changes() {
  pending_.clear();
  changes_lost_ = true;
}

Eigen::VectorXd ReusingSolver::solve_updown(const SparseMatrix& a, const Eigen::VectorXd& b,
                                            std::chrono::steady_clock::time_point t0) {
  if (updown_->valid() && !changes_lost_ && same_pattern(a)) {
    // The changes of broken bonds are low-rank (a few columns per changed family): the factor is
    // changed in place and the solve is direct.
    for (const Change& ch : pending_) {
      const long cols = updown_->change(ch.unknowns, ch.delta, 1e-15);
      if (cols < 0) break;  // not positive definite any more: factor A itself (it will say why)
      updown_columns_ += cols;
    }
    pending_.clear();
    if (updown_->valid()) {
      Eigen::VectorXd x;
      {
        const SingleBlasThread one_thread;
        x = updown_->solve(b);
      }
      stats_.solver = "cholmod_updown";
      stats_.residual = relative_residual(a, Storage::upper, x, b);
      stats_.backward_error = backward_error(a, Storage::upper, x, b);
      stats_.solve_seconds = seconds_since(t0);
      return x;
    }
  }
  pending_.clear();
  changes_lost_ = false;
  SolveStats st;
  updown_->factor(a, 1e-15, st);
  ++analyses_;
  ++factorizations_;
  have_factor_ = true;
  remember_pattern(a);
  const auto t1 = std::chrono::steady_clock::now();
  Eigen::VectorXd x;
  {
    const SingleBlasThread one_thread;
    x = updown_->solve(b);
  }
  record_direct(st, a, x, b, t1);
  return x;
}

void ReusingSolver::remember_pattern(const SparseMatrix& a) {
  outer_.assign(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1);
  inner_.assign(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros());
}

void ReusingSolver::record_direct(const SolveStats& st, const SparseMatrix& a, const Eigen::VectorXd& x,
                                  const Eigen::VectorXd& b, std::chrono::steady_clock::time_point t1) {
  stats_.analyze_seconds = st.analyze_seconds;
  stats_.factor_seconds = st.factor_seconds;
  stats_.factor_flops = st.factor_flops;
  stats_.factor_nnz = st.factor_nnz;
  stats_.factor_mib = st.factor_mib;
  stats_.rcond = st.rcond;
  stats_.residual = relative_residual(a, Storage::upper, x, b);
  stats_.backward_error = backward_error(a, Storage::upper, x, b);
  stats_.solve_seconds = seconds_since(t1);
}

bool ReusingSolver::same_pattern(const SparseMatrix& a) const {
  if (static_cast<std::size_t>(a.outerSize()) + 1 != outer_.size() ||
      static_cast<std::size_t>(a.nonZeros()) != inner_.size())
    return false;
  return std::equal(outer_.begin(), outer_.end(), a.outerIndexPtr()) &&
         std::equal(inner_.begin(), inner_.end(), a.innerIndexPtr());
}

Eigen::VectorXd ReusingSolver::solve(const SparseMatrix& a, const Eigen::VectorXd& b, const Eigen::VectorXd& guess) {
  if (!a.isCompressed()) throw std::logic_error("ReusingSolver::solve: the matrix must be compressed");
  const auto t0 = std::chrono::steady_clock::now();
  stats_.solver = "cholmod";
  stats_.unknowns = static_cast<std::size_t>(a.rows());
  stats_.matrix_nnz = static_cast<std::size_t>(a.nonZeros());
  stats_.iterations = 0;
  if (reuse_ == Reuse::updown) return solve_updown(a, b, t0);
  if (have_factor_ && reuse_ == Reuse::cg && same_pattern(a)) {
    // The new matrix differs from the factored one by the broken bonds' terms only (a low-rank,
    // positive semi-definite change), so CG preconditioned by the old factor needs about as many
    // iterations as bonds broke since, and far fewer when they are few.
    Eigen::ConjugateGradient<SparseMatrix, Eigen::Upper, CholmodPreconditioner> cg;
    cg.preconditioner().factor = &factor_;
    cg.setTolerance(tolerance_);
    cg.setMaxIterations(cg_bound_);
    cg.compute(a);
    const SingleBlasThread one_thread;
    Eigen::VectorXd x;
    if (guess.size() == b.size()) x = cg.solveWithGuess(b, guess);
    else x = cg.solve(b);
    cg_iterations_ += cg.iterations();
    if (cg.info() == Eigen::Success && x.allFinite()) {
      stats_.solver = "cg";
      stats_.iterations = cg.iterations();
      stats_.residual = relative_residual(a, Storage::upper, x, b);
      stats_.backward_error = backward_error(a, Storage::upper, x, b);
      stats_.solve_seconds = seconds_since(t0);
      return x;
    }
  }
  SolveStats st;
  if (have_factor_ && reuse_ != Reuse::factor && same_pattern(a)) {
    factor_.refactor(a, 1e-15, st);
  } else {
    factor_.factor(a, "auto", 1e-15, st);
    ++analyses_;
    remember_pattern(a);
  }
  have_factor_ = true;
  ++factorizations_;
  const auto t1 = std::chrono::steady_clock::now();
  Eigen::VectorXd x;
  {
    const SingleBlasThread one_thread;
    x = factor_.solve(b);
  }
  record_direct(st, a, x, b, t1);
  return x;
}

}  // namespace peribeam::quasi_static_fracture
