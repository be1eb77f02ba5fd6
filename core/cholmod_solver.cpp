// CHOLMOD behind LinearSolver. SuiteSparse is called directly (not through Eigen's wrappers) because
// we need its statistics: factor size, memory, the failing pivot, rcond.
#include <chrono>

#include "core/cholmod_factor.hpp"
#include "core/linear_solver.hpp"
#include "core/solver_checks.hpp"
#include "core/stage_timer.hpp"

namespace peribeam {

namespace {

using Clock = std::chrono::steady_clock;

class CholmodSolver : public LinearSolver {
 public:
  explicit CholmodSolver(std::string ordering) : ordering_(std::move(ordering)) {}
  bool handles_indefinite() const override { return false; }
  std::string kind() const override { return "cholmod"; }
  SolverSettings settings() const override { return {{"ordering", ordering_}, {"tolerance", tolerance()}}; }

  SolveStats solve(const SparseMatrix& a_in, Storage storage, const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    SolveStats st = start_stats(*this, a_in);
    if (a_in.rows() == 0) {
      x.resize(0);
      return st;
    }
    // CHOLMOD needs compressed storage; the assembled K already is (copy only otherwise: K can be GBs).
    SparseMatrix compressed;
    if (!a_in.isCompressed()) {
      compressed = a_in;
      compressed.makeCompressed();
    }
    const SparseMatrix& a = a_in.isCompressed() ? a_in : compressed;
    // Upper storage: stype = 1; full symmetric: stype = 1 reads its upper part only.
    (void)storage;
    CholmodFactor factor;
    factor.factor(a, ordering_, singular_rcond_, st);
    auto t1 = Clock::now();
    auto solve_with_factor = [&](const Eigen::VectorXd& rhs) { return factor.solve(rhs); };
    x = solve_with_factor(b);
    st.residual = refine(a, Storage::upper, b, x, solve_with_factor, *this, st);
    st.solve_seconds = seconds_since(t1);
    check_accuracy(*this, a, Storage::upper, x, b, st);
    return st;
  }

  double singular_rcond_ = 1e-15;
  std::string ordering_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_cholmod_solver(const std::string& ordering) {
  return std::make_unique<CholmodSolver>(ordering);
}

}  // namespace peribeam
