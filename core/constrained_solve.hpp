#pragma once
/// Solving K u = f under multi-point constraints B u = g: by elimination or as a saddle point.
#include <string>
#include <vector>

#include "core/dof_map.hpp"
#include "core/linear_solver.hpp"
#include "core/model.hpp"

namespace peribeam {

/// The solution of a constrained system.
struct ConstrainedSolution {
  Eigen::VectorXd u;           ///< every global dof (fixed ones hold their prescribed values)
  std::vector<double> lambda;  ///< one multiplier per multi-point constraint (force on the slave dof)
  SolveStats stats;
  ConstraintMethod method = ConstraintMethod::eliminate;
  double constraint_violation = 0;  ///< max |B u − g|
};

/// Solves K u = f (K: upper triangle over free equations, f: free size, already lifted) subject to
/// the multi-point constraints. Throws InputError for inconsistent constraints (a slave that is fixed,
/// a master that is a slave) and NumericalError when the solver fails. `p` (same layout as K; empty =
/// none) is the auxiliary operator for solvers that want one (LinearSolver::wants_auxiliary); it is
/// reduced with K and handed to the solver (moved in, so that only one copy lives at a time).
ConstrainedSolution solve_constrained(const DofMap& dofs, const SparseMatrix& k, const Eigen::VectorXd& f,
                                      const std::vector<MultiPointConstraint>& mpcs, LinearSolver& solver,
                                      ConstraintMethod method, SparseMatrix&& p = SparseMatrix());

}  // namespace peribeam
