#include "core/run_result.hpp"

namespace peribeam {

Eigen::VectorXd RunResult::body_values(const Body& b, const Eigen::VectorXd* global) const {
  const Eigen::VectorXd& g = global ? *global : solution.u;
  return g.segment(static_cast<Eigen::Index>(dofs->offset(b)), static_cast<Eigen::Index>(b.dof_count()));
}

}  // namespace peribeam
