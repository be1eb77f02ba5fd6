// CHOLMOD, UMFPACK and CG behind LinearSolver. SuiteSparse is called directly (not through Eigen's
// wrappers) because we need its statistics: factor size, memory, the failing pivot, rcond.
#include <cholmod.h>
#include <umfpack.h>

#include <Eigen/IterativeLinearSolvers>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/linear_solver.hpp"

namespace peribeam {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string sci(double v) {
  std::ostringstream o;
  o.precision(3);
  o << std::scientific << v;
  return o.str();
}

/// Normwise backward error at which a solution is as good as floating point allows (what iterative
/// refinement of a direct solve stops at).
constexpr double kRoundoffBackwardError = 1e-14;

void check_accuracy(const LinearSolver& s, const SparseMatrix& a, Storage storage, const Eigen::VectorXd& x,
                    const Eigen::VectorXd& b, SolveStats& st) {
  st.backward_error = backward_error(a, storage, x, b);
  const bool by_residual = std::string(s.tolerance_kind()) == "relative_residual";
  const double value = by_residual ? st.residual : st.backward_error;
  // An ill-conditioned system's relative residual has a floor near ε·cond that no solver goes below
  // (coupled slender beams: 1e-10 … 1e-9); at round-off backward error the solution is exact for a
  // matrix within ε of A, so a residual tolerance below that floor is not held against it.
  if (by_residual && st.backward_error <= kRoundoffBackwardError) return;
  if (!(value <= s.tolerance()))
    throw NumericalError(st.solver + ": " + (by_residual ? "relative residual " : "backward error ") + sci(value) +
                         " exceeds the tolerance " + sci(s.tolerance()) + " (relative residual " + sci(st.residual) +
                         "; singular or extremely ill-conditioned system)");
}

/// The statistics every solve starts from: solver name, size and stored nonzeros of A.
SolveStats start_stats(const LinearSolver& s, const SparseMatrix& a) {
  SolveStats st;
  st.solver = s.kind();
  st.unknowns = a.rows();
  st.matrix_nnz = a.nonZeros();
  return st;
}

/// Iterative refinement x += A⁻¹(b − A x) with the existing factor, while the residual is above the
/// tolerance (at most 3 steps). Slender beams are ill-conditioned (cond ~ (L/h)⁴): one step
/// recovers a backward-stable residual at the cost of a triangular solve. Returns the residual.
template <class Solve>
double refine(const SparseMatrix& a, Storage storage, const Eigen::VectorXd& b, Eigen::VectorXd& x, Solve&& solve,
              const LinearSolver& s, SolveStats& st) {
  double res = relative_residual(a, storage, x, b);
  // Refine while it pays: stop once the backward error is at round-off level or stalls.
  for (int step = 0; step < 3 && backward_error(a, storage, x, b) > kRoundoffBackwardError; ++step) {
    Eigen::VectorXd r = b - (storage == Storage::upper ? Eigen::VectorXd(a.selfadjointView<Eigen::Upper>() * x)
                                                        : Eigen::VectorXd(a * x));
    Eigen::VectorXd x2 = x + solve(r);
    const double res2 = relative_residual(a, storage, x2, b);
    if (!(res2 < res)) break;
    x = x2;
    res = res2;
    ++st.iterations;
  }
  return res;
}

/// Views an Eigen column-compressed matrix as a cholmod_sparse (no copy).
cholmod_sparse view(const SparseMatrix& a, int stype) {
  cholmod_sparse m{};
  m.nrow = a.rows();
  m.ncol = a.cols();
  m.nzmax = a.nonZeros();
  m.p = const_cast<SparseIndex*>(a.outerIndexPtr());
  m.i = const_cast<SparseIndex*>(a.innerIndexPtr());
  m.x = const_cast<double*>(a.valuePtr());
  m.stype = stype;
  m.itype = CHOLMOD_LONG;
  m.xtype = CHOLMOD_REAL;
  m.dtype = CHOLMOD_DOUBLE;
  m.sorted = 1;
  m.packed = 1;
  return m;
}

/// A CHOLMOD supernodal Cholesky factor of a symmetric matrix handed in as its upper triangle.
class CholmodFactor {
 public:
  CholmodFactor() {
    cholmod_l_start(&c_);
    c_.supernodal = CHOLMOD_SUPERNODAL;
    c_.print = 0;
    c_.error_handler = nullptr;
  }
  ~CholmodFactor() {
    if (l_) cholmod_l_free_factor(&l_, &c_);
    cholmod_l_finish(&c_);
  }
  CholmodFactor(const CholmodFactor&) = delete;
  CholmodFactor& operator=(const CholmodFactor&) = delete;

  /// Orders ("auto", "amd", "metis", "nesdis"), analyses and factors `upper` (compressed); records
  /// analysis time, flops, factor time, size, memory and rcond in st. Throws SingularMatrixError
  /// (with the failing equation) for indefinite or numerically singular matrices.
  void factor(const SparseMatrix& upper, const std::string& ordering, double singular_rcond, SolveStats& st) {
    if (l_) cholmod_l_free_factor(&l_, &c_);
    if (ordering != "auto") {
      // One ordering only; nested dissection pays on 3D particle grids (less fill than AMD).
      c_.nmethods = 1;
      c_.method[0].ordering = ordering == "amd" ? CHOLMOD_AMD : ordering == "metis" ? CHOLMOD_METIS : CHOLMOD_NESDIS;
      c_.postorder = 1;
    }
    cholmod_sparse m = view(upper, 1);
    auto t0 = Clock::now();
    l_ = cholmod_l_analyze(&m, &c_);
    if (!l_ || c_.status < CHOLMOD_OK) throw NumericalError("cholmod: symbolic analysis failed (out of memory?)");
    st.analyze_seconds = seconds_since(t0);
    st.factor_flops = c_.fl;
    cholmod_l_factorize(&m, l_, &c_);
    st.factor_seconds = seconds_since(t0);
    if (c_.status == CHOLMOD_NOT_POSDEF) {
      long col = static_cast<long>(l_->minor);
      long orig = l_->Perm && col < static_cast<long>(l_->n) ? static_cast<SparseIndex*>(l_->Perm)[col] : -1;
      throw SingularMatrixError("cholmod: the matrix is not positive definite (zero or negative pivot at equation " +
                                    std::to_string(orig) + ")",
                                orig);
    }
    if (c_.status < CHOLMOD_OK) throw NumericalError("cholmod: factorization failed (status " + std::to_string(c_.status) + ")");
    // CHOLMOD's estimate is (min diag L / max diag L)²: cheap and rough, reported so
    // that ill-conditioned (slender, high-order, high-contrast) models show how close they are.
    const double rcond = cholmod_l_rcond(l_, &c_);
    st.rcond = rcond;
    if (!(rcond > singular_rcond)) {
      // Locate the smallest pivot: it sits on (one of) the dofs that nothing holds.
      long where = -1;
      if (cholmod_l_change_factor(CHOLMOD_REAL, 1, 0, 1, 1, l_, &c_)) {
        const auto* lp = static_cast<const SuiteSparse_long*>(l_->p);
        const auto* lx = static_cast<const double*>(l_->x);
        const auto* perm = static_cast<const SuiteSparse_long*>(l_->Perm);
        double smallest = std::numeric_limits<double>::infinity();
        for (std::size_t j = 0; j < l_->n; ++j)
          if (std::abs(lx[lp[j]]) < smallest) {
            smallest = std::abs(lx[lp[j]]);
            where = perm ? static_cast<long>(perm[j]) : static_cast<long>(j);
          }
      }
      throw SingularMatrixError("cholmod: the matrix is numerically singular (rcond estimate " + sci(rcond) +
                                    (where >= 0 ? ", smallest pivot at equation " + std::to_string(where) : std::string()) + ")",
                                where);
    }
    st.factor_nnz = c_.lnz;
    st.factor_mib = static_cast<double>(c_.memory_usage) / (1024.0 * 1024.0);
  }

  /// x = A⁻¹ rhs with the factor.
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) {
    cholmod_dense bd{};
    bd.nrow = rhs.size();
    bd.ncol = 1;
    bd.nzmax = rhs.size();
    bd.d = rhs.size();
    bd.x = const_cast<double*>(rhs.data());
    bd.xtype = CHOLMOD_REAL;
    bd.dtype = CHOLMOD_DOUBLE;
    cholmod_dense* xd = cholmod_l_solve(CHOLMOD_A, l_, &bd, &c_);
    if (!xd) throw NumericalError("cholmod: solve failed");
    Eigen::VectorXd out = Eigen::Map<Eigen::VectorXd>(static_cast<double*>(xd->x), rhs.size());
    cholmod_l_free_dense(&xd, &c_);
    return out;
  }

 private:
  cholmod_common c_;
  cholmod_factor* l_ = nullptr;
};

class CholmodSolver : public LinearSolver {
 public:
  explicit CholmodSolver(std::string ordering) : ordering_(std::move(ordering)) {}
  bool handles_indefinite() const override { return false; }
  std::string kind() const override { return "cholmod"; }

  SolveStats solve(const SparseMatrix& a_in, Storage storage, const Eigen::VectorXd& b,
                   Eigen::VectorXd& x) override {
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

class UmfpackSolver : public LinearSolver {
 public:
  explicit UmfpackSolver(ConstraintMethod method) : method_(method) {}
  bool handles_indefinite() const override { return true; }
  ConstraintMethod constraint_method() const override { return method_; }
  std::string kind() const override { return "umfpack"; }

  SolveStats solve(const SparseMatrix& a_in, Storage storage, const Eigen::VectorXd& b,
                   Eigen::VectorXd& x) override {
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
    if (status != UMFPACK_OK) throw NumericalError("umfpack: symbolic analysis failed (status " + std::to_string(status) + ")");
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

/// Eigen preconditioner interface over a CHOLMOD factor of an auxiliary matrix P ≈ A (built before
/// the iteration starts; compute() has nothing left to do).
struct FactorPreconditioner {
  CholmodFactor* factor = nullptr;
  template <class M>
  FactorPreconditioner& analyzePattern(const M&) { return *this; }
  template <class M>
  FactorPreconditioner& factorize(const M&) { return *this; }
  template <class M>
  FactorPreconditioner& compute(const M&) { return *this; }
  Eigen::VectorXd solve(const Eigen::VectorXd& r) const { return factor->solve(r); }
  Eigen::ComputationInfo info() const { return factor ? Eigen::Success : Eigen::InvalidInput; }
};

class CgSolver : public LinearSolver {
 public:
  CgSolver(std::string preconditioner, double rel_tol, long max_iter)
      : preconditioner_(std::move(preconditioner)), rel_tol_(rel_tol), max_iter_(max_iter) {
    // The residual check must accept what the iteration was asked to reach.
    set_tolerance(10 * rel_tol_);
  }
  bool handles_indefinite() const override { return false; }
  std::string kind() const override { return "cg"; }
  const char* tolerance_kind() const override { return "relative_residual"; }
  bool wants_auxiliary() const override { return preconditioner_ == "bond_factor"; }
  void set_auxiliary(SparseMatrix p) override { auxiliary_ = std::move(p); }

  template <class Cg>
  void run(Cg& cg, const SparseMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x, SolveStats& st) {
    cg.setTolerance(rel_tol_);
    const long max_iterations = max_iter_ > 0 ? max_iter_ : 10 * static_cast<long>(a.rows());
    cg.setMaxIterations(max_iterations);
    auto t0 = Clock::now();
    cg.compute(a);
    st.factor_seconds = seconds_since(t0);
    if (cg.info() != Eigen::Success)
      throw NumericalError("cg: the preconditioner could not be built (indefinite or singular matrix?)");
    auto t1 = Clock::now();
    x = cg.solve(b);
    st.iterations = cg.iterations();
    // A residual stalled on its round-off floor is no failure (see check_accuracy).
    const bool converged = cg.info() == Eigen::Success ||
                           (x.allFinite() && backward_error(a, Storage::upper, x, b) <= kRoundoffBackwardError);
    const double estimated_error = cg.error();
    // CG updates its residual recursively; on ill-conditioned systems (slender beams, coupled
    // models) that drifts from b − A x. Restart from the true residual while it is above what
    // check_accuracy accepts and the restart still gains, within the one iteration budget.
    double res = relative_residual(a, Storage::upper, x, b);
    for (int restart = 0; restart < 3 && converged && res > tolerance() && st.iterations < max_iterations &&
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
      throw NumericalError("cg: no convergence to " + sci(rel_tol_) + " in " + std::to_string(st.iterations) +
                           " iterations (estimated error " + sci(estimated_error) +
                           "); the matrix may be singular (missing constraint?) or badly conditioned");
  }

  SolveStats solve(const SparseMatrix& a_in, Storage storage, const Eigen::VectorXd& b,
                   Eigen::VectorXd& x) override {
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
      Eigen::ConjugateGradient<SparseMatrix, Eigen::Upper, FactorPreconditioner> cg;
      SolveStats pst;
      auto t0 = Clock::now();
      auxiliary_.makeCompressed();
      // CHOLMOD's messages say "cholmod: the matrix ..."; here the matrix is P, not the system.
      auto about_p = [](const std::string& m) {
        const std::string from = "cholmod: the matrix";
        return "cg/bond_factor: the preconditioner operator P" +
               (m.rfind(from, 0) == 0 ? m.substr(from.size()) : ": " + m);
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
    } else if (preconditioner_ == "ichol") {
      Eigen::ConjugateGradient<SparseMatrix, Eigen::Upper, Eigen::IncompleteCholesky<double, Eigen::Upper, Eigen::AMDOrdering<SparseIndex>>> cg;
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
  double rel_tol_;
  long max_iter_;
  SparseMatrix auxiliary_;
};

}  // namespace

const char* to_string(ConstraintMethod m) {
  return m == ConstraintMethod::eliminate ? "eliminate" : "saddle_point";
}

double backward_error(const SparseMatrix& a, Storage storage, const Eigen::VectorXd& x, const Eigen::VectorXd& b) {
  Eigen::VectorXd colsum = Eigen::VectorXd::Zero(a.cols());
  for (Eigen::Index c = 0; c < a.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(a, c); it; ++it) {
      colsum[c] += std::abs(it.value());
      if (storage == Storage::upper && it.row() != c) colsum[it.row()] += std::abs(it.value());
    }
  // For a full matrix the ∞-norm is the largest row sum; symmetric ones equal their column sums.
  double norm_a = 0;
  if (storage == Storage::full) {
    Eigen::VectorXd rowsum = Eigen::VectorXd::Zero(a.rows());
    for (Eigen::Index c = 0; c < a.outerSize(); ++c)
      for (SparseMatrix::InnerIterator it(a, c); it; ++it) rowsum[it.row()] += std::abs(it.value());
    norm_a = rowsum.size() ? rowsum.maxCoeff() : 0.0;
  } else {
    norm_a = colsum.size() ? colsum.maxCoeff() : 0.0;
  }
  Eigen::VectorXd r = storage == Storage::upper ? Eigen::VectorXd(a.selfadjointView<Eigen::Upper>() * x)
                                                : Eigen::VectorXd(a * x);
  r -= b;
  const double den = norm_a * x.lpNorm<Eigen::Infinity>() + b.lpNorm<Eigen::Infinity>();
  return den > 0 ? r.lpNorm<Eigen::Infinity>() / den : 0.0;
}

SparseMatrix symmetric_full(const SparseMatrix& upper) {
  SparseMatrix full = upper.selfadjointView<Eigen::Upper>();
  full.makeCompressed();
  return full;
}

double relative_residual(const SparseMatrix& a, Storage storage, const Eigen::VectorXd& x,
                         const Eigen::VectorXd& b) {
  Eigen::VectorXd r = storage == Storage::upper ? Eigen::VectorXd(a.selfadjointView<Eigen::Upper>() * x)
                                                : Eigen::VectorXd(a * x);
  r -= b;
  const double nb = b.norm();
  return nb > 0 ? r.norm() / nb : r.norm();
}

std::unique_ptr<LinearSolver> make_cholmod_solver(const std::string& ordering) {
  return std::make_unique<CholmodSolver>(ordering);
}
std::unique_ptr<LinearSolver> make_umfpack_solver(ConstraintMethod method) {
  return std::make_unique<UmfpackSolver>(method);
}
std::unique_ptr<LinearSolver> make_cg_solver(const std::string& preconditioner, double rel_tolerance,
                                             long max_iterations) {
  return std::make_unique<CgSolver>(preconditioner, rel_tolerance, max_iterations);
}

}  // namespace peribeam
