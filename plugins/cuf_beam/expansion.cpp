#include "plugins/cuf_beam/expansion.hpp"

#include "geometry/quadrature.hpp"
#include "plugins/cuf_beam/lagrange_expansion.hpp"
#include "plugins/cuf_beam/taylor_expansion.hpp"

namespace peribeam::cuf {

std::unique_ptr<Expansion> make_expansion(const SectionMesh& mesh, const BeamOptions& options) {
  if (options.expansion == ExpansionKind::taylor)
    return std::make_unique<TaylorExpansion>(mesh, options.taylor_order, options.poisson_correction);
  return std::make_unique<LagrangeExpansion>(mesh);
}

double cell_jacobian(const SectionMesh& mesh, int cell, double xi, double eta) {
  Eigen::VectorXd n, dxi, deta;
  quad_shape(mesh.order, xi, eta, n, dxi, deta);
  Eigen::Vector2d tx = Eigen::Vector2d::Zero(), te = Eigen::Vector2d::Zero();
  const auto& ids = mesh.cells[cell];
  for (std::size_t k = 0; k < ids.size(); ++k) tx += dxi[k] * mesh.nodes[ids[k]], te += deta[k] * mesh.nodes[ids[k]];
  return tx[0] * te[1] - tx[1] * te[0];
}

}  // namespace peribeam::cuf
