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
  /// x = A⁻¹ rhs with the factor.
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace peribeam
