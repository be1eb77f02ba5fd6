// Preconditioned conjugate gradients (Eigen) behind LinearSolver: Jacobi, incomplete Cholesky, or the
// CHOLMOD factor of an auxiliary operator (bond_factor).
#include <Eigen/IterativeLinearSolvers>

#include <chrono>

#include "core/cholmod_factor.hpp"
#include "core/linear_solver.hpp"
#include "core/single_blas_thread.hpp"
#include "core/solver_checks.hpp"
#include "core/stage_timer.hpp"

namespace peribeam {

namespace {

using Clock = std::chrono::steady_clock;

class CgSolver : public LinearSolver {
 public:
  CgSolver(std::string preconditioner, double rel_tol, long max_iter)
      : preconditioner_(std::move(preconditioner)), max_iter_(max_iter) {
    set_tolerance(rel_tol);
  }
  /// Eigen's CG stops on its recursively updated residual, which drifts from b − A x on
  /// ill-conditioned systems; the check accepts a true residual up to 10× the target.
  double accepted_error() const override { return 10 * tolerance(); }
  SolverSettings settings() const override {
    return {{"preconditioner", preconditioner_},
            {"tolerance", tolerance()},
            {"max_iterations", static_cast<double>(used_max_iterations_)}};
  }
  bool handles_indefinite() const override { return false; }
  std::string kind() const override { return "cg"; }
  const char* tolerance_kind() const override { return "relative_residual"; }
  bool wants_auxiliary() const override { return preconditioner_ == "bond_factor"; }
  void set_auxiliary(SparseMatrix&& p) override {
    auxiliary_ = SparseMatrix();
    auxiliary_.swap(p);  // SparseMatrix has no move assignment in Eigen 3.4
  }

  template <class Cg>
  void run(Cg& cg, const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x, SolveStats& st) {
    cg.setTolerance(tolerance());
    const long max_iterations = max_iter_ > 0 ? max_iter_ : 10 * static_cast<long>(a.rows());
    used_max_iterations_ = max_iterations;
    cg.setMaxIterations(max_iterations);
    auto t0 = Clock::now();
    cg.compute(a);
    st.factor_seconds = seconds_since(t0);
    if (cg.info() != Eigen::Success)
      throw NumericalError("cg: the preconditioner could not be built (indefinite or singular matrix?)");
    auto t1 = Clock::now();
    // The iterations' BLAS calls are the factor's triangular solves with one right-hand side.
    const SingleBlasThread one_thread;
    x = cg.solve(b);
    st.iterations = cg.iterations();
    // A residual stalled on its round-off floor is no failure (see check_accuracy).
    const bool converged =
        cg.info() == Eigen::Success || (x.allFinite() && backward_error(a, Storage::upper, x, b) <= kRoundoffBackwardError);
    const double estimated_error = cg.error();
    // CG updates its residual recursively; on ill-conditioned systems (slender beams, coupled
    // models) that drifts from b − A x. Restart from the true residual while it is above what
    // check_accuracy accepts and the restart still gains, within the one iteration budget.
    double res = relative_residual(a, Storage::upper, x, b);
    for (int restart = 0; restart < 3 && converged && res > accepted_error() && st.iterations < max_iterations &&
                          backward_error(a, Storage::upper, x, b) > kRoundoffBackwardError;
         ++restart) {
      cg.setMaxIterations(max_iterations - st.iterations);
      Eigen::VectorXd x2 = cg.solveWithGuess(b, x);
      st.iterations += cg.iterations();
      const double res2 = relative_residual(a, Storage::upper, x2, b);
      if (!(res2 < res)) break;
      x = std::move(x2);
      res = res2;
    }
    st.solve_seconds = seconds_since(t1);
    if (!converged || !x.allFinite())
      throw NumericalError("cg: no convergence to " + sci(tolerance()) + " in " + std::to_string(st.iterations) +
                           " iterations (estimated error " + sci(estimated_error) +
                           "); the matrix may be singular (missing constraint?) or badly conditioned");
  }

  SolveStats solve(const SparseMatrix& a_in, Storage storage, const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    SolveStats st = start_stats(*this, a_in);
    if (a_in.rows() == 0) {
      x.resize(0);
      return st;
    }
    // Eigen's CG reads one triangle; hand it the upper one.
    SparseMatrix upper_copy;
    const SparseMatrix* a = &a_in;
    if (storage == Storage::full) {
      upper_copy = a_in.triangularView<Eigen::Upper>();
      a = &upper_copy;
    }
    if (a->diagonal().minCoeff() <= 0)
      throw NumericalError("cg: the matrix has a zero or negative diagonal entry (unconstrained dof?)");
    if (preconditioner_ == "bond_factor") {
      if (auxiliary_.rows() != a->rows())
        throw std::logic_error("cg/bond_factor: no preconditioner matrix of the system's size was set");
      CholmodFactor factor;  // before cg, which points at it
      Eigen::ConjugateGradient<SparseMatrix, Eigen::Upper, CholmodPreconditioner> cg;
      SolveStats pst;
      auto t0 = Clock::now();
      auxiliary_.makeCompressed();
      // CHOLMOD's messages say "cholmod: the matrix ..."; here the matrix is P, not the system.
      auto about_p = [](const std::string& m) {
        const std::string from = "cholmod: the matrix";
        return "cg/bond_factor: the preconditioner operator P" + (m.rfind(from, 0) == 0 ? m.substr(from.size()) : ": " + m);
      };
      try {
        factor.factor(auxiliary_, "auto", 1e-15, pst);
      } catch (const SingularMatrixError& e) {
        throw SingularMatrixError(about_p(e.what()), e.column());
      } catch (const NumericalError& e) {
        throw NumericalError(about_p(e.what()));
      }
      auxiliary_ = SparseMatrix();  // CHOLMOD holds what it needs; free the memory for the iteration
      const double setup = seconds_since(t0);
      cg.preconditioner().factor = &factor;
      run(cg, *a, b, x, st);
      st.factor_seconds += setup;
      st.analyze_seconds = pst.analyze_seconds;
      st.factor_flops = pst.factor_flops;
      st.factor_nnz = pst.factor_nnz;
      st.factor_mib = pst.factor_mib;
      st.rcond = pst.rcond;
      st.ordering = pst.ordering;
      st.ordering_vertices = pst.ordering_vertices;
    } else if (preconditioner_ == "ichol") {
      Eigen::ConjugateGradient<SparseMatrix, Eigen::Upper,
                               Eigen::IncompleteCholesky<double, Eigen::Upper, Eigen::AMDOrdering<SparseIndex>>>
          cg;
      run(cg, *a, b, x, st);
      st.factor_mib = static_cast<double>(a->nonZeros()) * 16 / (1024.0 * 1024.0);
    } else {
      Eigen::ConjugateGradient<SparseMatrix, Eigen::Upper, Eigen::DiagonalPreconditioner<double>> cg;
      run(cg, *a, b, x, st);
      st.factor_mib = static_cast<double>(a->rows()) * 8 / (1024.0 * 1024.0);
    }
    st.residual = relative_residual(*a, Storage::upper, x, b);
    check_accuracy(*this, *a, Storage::upper, x, b, st);
    return st;
  }

 private:
  std::string preconditioner_;
  long max_iter_;
  long used_max_iterations_ = 0;  ///< the limit of the last solve (max_iter_, or 10 × unknowns)
  SparseMatrix auxiliary_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_cg_solver(const std::string& preconditioner, double rel_tolerance, long max_iterations) {
  return std::make_unique<CgSolver>(preconditioner, rel_tolerance, max_iterations);
}

}  // namespace peribeam
