// UMFPACK behind LinearSolver (general and saddle-point systems), with its statistics.
#include <umfpack.h>

#include <chrono>

#include "core/linear_solver.hpp"
#include "core/solver_checks.hpp"
#include "core/stage_timer.hpp"

namespace peribeam {

namespace {

using Clock = std::chrono::steady_clock;

class UmfpackSolver : public LinearSolver {
 public:
  explicit UmfpackSolver(ConstraintMethod method) : method_(method) {}
  bool handles_indefinite() const override { return true; }
  ConstraintMethod constraint_method() const override { return method_; }
  std::string kind() const override { return "umfpack"; }
  SolverSettings settings() const override { return {{"constraints", to_string(method_)}, {"tolerance", tolerance()}}; }

  SolveStats solve(const SparseMatrix& a_in, Storage storage, const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    SolveStats st = start_stats(*this, a_in);
    if (a_in.rows() == 0) {
      x.resize(0);
      return st;
    }
    SparseMatrix a = storage == Storage::upper ? symmetric_full(a_in) : a_in;
    a.makeCompressed();
    const SuiteSparse_long n = a.rows();
    double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
    umfpack_dl_defaults(control);
    void* symbolic = nullptr;
    void* numeric = nullptr;
    struct Free {
      void** s;
      void** n;
      ~Free() {
        if (*s) umfpack_dl_free_symbolic(s);
        if (*n) umfpack_dl_free_numeric(n);
      }
    } guard{&symbolic, &numeric};
    const SuiteSparse_long* ap = a.outerIndexPtr();
    const SuiteSparse_long* ai = a.innerIndexPtr();
    const double* ax = a.valuePtr();
    auto t0 = Clock::now();
    int status = umfpack_dl_symbolic(n, n, ap, ai, ax, &symbolic, control, info);
    if (status != UMFPACK_OK)
      throw NumericalError("umfpack: symbolic analysis failed (status " + std::to_string(status) + ")");
    status = umfpack_dl_numeric(ap, ai, ax, symbolic, &numeric, control, info);
    st.factor_seconds = seconds_since(t0);
    if (status == UMFPACK_WARNING_singular_matrix)
      throw SingularMatrixError("umfpack: the matrix is singular (a zero pivot)", -1);
    if (status != UMFPACK_OK) throw NumericalError("umfpack: factorization failed (status " + std::to_string(status) + ")");
    const double rcond = info[UMFPACK_RCOND];
    st.rcond = rcond;
    if (!(rcond > singular_rcond_))
      throw SingularMatrixError("umfpack: the matrix is numerically singular (rcond estimate " + sci(rcond) + ")", -1);
    st.factor_nnz = info[UMFPACK_LNZ] + info[UMFPACK_UNZ];
    st.factor_mib = info[UMFPACK_NUMERIC_SIZE] * info[UMFPACK_SIZE_OF_UNIT] / (1024.0 * 1024.0);
    auto t1 = Clock::now();
    auto solve_with_factor = [&](const Eigen::VectorXd& rhs) {
      Eigen::VectorXd out(n);
      const int s2 = umfpack_dl_solve(UMFPACK_A, ap, ai, ax, out.data(), rhs.data(), numeric, control, info);
      if (s2 != UMFPACK_OK) throw NumericalError("umfpack: solve failed (status " + std::to_string(s2) + ")");
      return out;
    };
    x = solve_with_factor(b);
    st.residual = refine(a, Storage::full, b, x, solve_with_factor, *this, st);
    st.solve_seconds = seconds_since(t1);
    check_accuracy(*this, a, Storage::full, x, b, st);
    return st;
  }

  double singular_rcond_ = 1e-15;
  ConstraintMethod method_;
};

}  // namespace

std::unique_ptr<LinearSolver> make_umfpack_solver(ConstraintMethod method) {
  return std::make_unique<UmfpackSolver>(method);
}

}  // namespace peribeam
