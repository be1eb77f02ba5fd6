#pragma once
/// Plugin "lm_coupler": ties a particle body (PD) to a finite-element body (CUF beam) with Lagrange
/// multipliers (docs/coupling.md). The interface zone is the set of particles that lie in the FE
/// body's material; each gives three rows u_k^PD − Σ F_τ(x_k, z_k) N_i(y_k) u_τi = 0. It sees both
/// bodies only through core interfaces (Body, ParticleSet).
#include <vector>

#include "core/model.hpp"
#include "core/registry.hpp"

namespace peribeam::lm_coupler {

/// The interface rows of one (FE body, particle body) pair.
class LagrangeMultiplierCoupling : public Coupling {
 public:
  /// Particles of `particles` within `tol` of the material of `fe` form the interface.
  LagrangeMultiplierCoupling(const Body& fe, const Body& particles, double tol);
  std::vector<MultiPointConstraint> constraints() const override { return rows_; }
  /// Interface particle count, and the resultant forces the FE body exerts on the particle body
  /// (−λ summed), in total and on each side of the particle body's mid-plane in y.
  void describe(nlohmann::json& out, const std::vector<double>& lambda) const override;
  /// Particle ids of the interface zone.
  const std::vector<std::size_t>& interface_particles() const { return interface_; }

 private:
  const Body* fe_;
  const Body* pd_;
  std::vector<std::size_t> interface_;
  std::vector<Vec3> positions_;
  double y_mid_ = 0;
  std::vector<MultiPointConstraint> rows_;
};

/// Registers coupling lagrange_multiplier.
void register_plugin(Registry& registry);

}  // namespace peribeam::lm_coupler
