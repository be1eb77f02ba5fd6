#include "core/body.hpp"

#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace peribeam {

void Body::describe(nlohmann::json&) const {}

void Body::check_mass() const {
  throw InputError("body '" + name() + "' has no mass matrix: its type supports static analyses only");
}

void Body::mass_element_matrix(std::size_t, Eigen::MatrixXd&) const {
  throw std::logic_error("body '" + name() + "': mass_element_matrix without a mass matrix (check_mass first)");
}

Eigen::VectorXd Body::rigid_translation(int axis) const {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dof_count()));
  for (std::size_t n = 0; n < node_count(); ++n) r[static_cast<Eigen::Index>(3 * n + axis)] = 1;
  return r;
}

}  // namespace peribeam
