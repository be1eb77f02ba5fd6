#pragma once
/// Global stiffness assembly: the sparsity pattern is built once from element connectivity, then
/// element matrices are added into it in parallel.
#include <span>

#include "core/dof_map.hpp"
#include "core/progress.hpp"
#include "core/types.hpp"

namespace peribeam {

/// Which element-wise operator a SystemAssembler assembles.
enum class AssembledOperator {
  stiffness,       ///< K: Body::element_matrix
  preconditioner,  ///< P ≈ K: Body::preconditioner_element_matrix (see Body)
  mass,            ///< M: Body::mass_element_matrix
};

/// Assembles K — or the preconditioner operator P (AssembledOperator) — as an upper triangle over the
/// free equations, and the lifting of prescribed values.
class SystemAssembler {
 public:
  explicit SystemAssembler(const DofMap& dofs, AssembledOperator op = AssembledOperator::stiffness);
  /// Builds the sparsity pattern from every body's element connectivity (values zero).
  void build_pattern(bool show_progress = false);
  /// Fills K from the element matrices; adds −K_fc·u_c (prescribed values) to `rhs` (free size).
  void fill(Eigen::VectorXd& rhs, bool show_progress = false);
  /// Fills the matrix without a right-hand side (operators other than the stiffness).
  void fill(bool show_progress = false);
  /// Adds sign × the stiffness of the given elements of `body` (body-local element numbers) to the
  /// filled matrix and their lifting to `rhs`: K changes where a body's elements changed (broken
  /// bonds) without a full fill — subtract the old matrices, change the body, add the new ones.
  void update(const Body& body, std::span<const std::size_t> elements, double sign, Eigen::VectorXd& rhs);
  /// The assembled matrix: upper triangle, free_count() × free_count().
  const SparseMatrix& matrix() const { return k_; }
  /// Hands the matrix over into `out` (a swap: Eigen 3.4's SparseMatrix has no move operations, so
  /// std::move would copy it), leaving the assembler empty.
  void take_matrix(SparseMatrix& out) {
    out = SparseMatrix();
    out.swap(k_);
  }
  /// Number of elements over all bodies.
  std::size_t element_count() const { return elem_body_.size(); }

 private:
  const DofMap& dofs_;
  AssembledOperator op_;
  // Element connectivity in global node numbers (CSR), cached from the bodies.
  std::vector<std::size_t> elem_ptr_, elem_nodes_;
  std::vector<std::pair<const Body*, std::size_t>> elem_body_;
  SparseMatrix k_;
  /// Adds scale × ke of element e (global element number) into k_ and, when lift, −scale·K_fc u_c to rhs.
  void add_element(std::size_t e, const Eigen::MatrixXd& ke, double scale, Eigen::VectorXd& rhs, bool lift);
};

/// Internal force f_int = K u of one body for body-local dofs u (all dofs, fixed ones included).
Eigen::VectorXd internal_force(const Body& body, const Eigen::VectorXd& u);

}  // namespace peribeam
