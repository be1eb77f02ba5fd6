#include "core/material.hpp"

namespace peribeam {

Mat6 IsotropicMaterial::stiffness() const {
  const double lambda = e_ * nu_ / ((1 + nu_) * (1 - 2 * nu_));
  const double mu = shear_modulus();
  Mat6 c = Mat6::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) c(i, j) = lambda;
    c(i, i) = lambda + 2 * mu;
    c(i + 3, i + 3) = mu;
  }
  return c;
}

}  // namespace peribeam
