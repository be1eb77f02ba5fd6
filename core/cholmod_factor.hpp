#pragma once
/// A CHOLMOD supernodal Cholesky factor, shared by the direct solver, CG's bond-factor
/// preconditioner and the modal analysis' shift-invert operator. cholmod.h stays in the .cpp.
#include <memory>
#include <string>

#include "core/linear_solver.hpp"

namespace peribeam {

/// A CHOLMOD supernodal Cholesky factor of a symmetric matrix handed in as its upper triangle.
class CholmodFactor {
 public:
  CholmodFactor();
  ~CholmodFactor();
  CholmodFactor(const CholmodFactor&) = delete;
  CholmodFactor& operator=(const CholmodFactor&) = delete;

  /// Orders ("auto", "amd", "metis", "nesdis"), analyses and factors `upper` (compressed); records
  /// analysis time, flops, factor time, size, memory and rcond in st. Throws SingularMatrixError
  /// (with the failing equation) for indefinite or numerically singular matrices (rcond estimate
  /// at or below singular_rcond).
  void factor(const SparseMatrix& upper, const std::string& ordering, double singular_rcond, SolveStats& st);
  /// Numeric factorization of `upper` reusing the ordering and symbolic analysis of the last
  /// factor(): `upper` must have that matrix's size and a pattern within its pattern (a stiffness
  /// that lost entries, e.g. broken bonds). Records factor time and rcond in st; throws like factor().
  void refactor(const SparseMatrix& upper, double singular_rcond, SolveStats& st);
  /// True when factor() has run.
  bool analysed() const;
  /// x = A⁻¹ rhs with the factor.
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Eigen's preconditioner interface over a CHOLMOD factor of a matrix P ≈ A factored before the
/// iteration starts (compute() has nothing left to do): CG's bond factor, or the last factor of a
/// stiffness that has since lost entries (quasi_static_fracture).
struct CholmodPreconditioner {
  const CholmodFactor* factor = nullptr;
  template <class M>
  CholmodPreconditioner& analyzePattern(const M&) {
    return *this;
  }
  template <class M>
  CholmodPreconditioner& factorize(const M&) {
    return *this;
  }
  template <class M>
  CholmodPreconditioner& compute(const M&) {
    return *this;
  }
  /// z = P⁻¹ r.
  Eigen::VectorXd solve(const Eigen::VectorXd& r) const { return factor->solve(r); }
  Eigen::ComputationInfo info() const { return factor ? Eigen::Success : Eigen::InvalidInput; }
};

}  // namespace peribeam
