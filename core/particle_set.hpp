#pragma once
/// What a particle body (peridynamics) offers besides Body: its particles. Couplings, loads and
/// outputs reach it by dynamic_cast<const ParticleSet*>(&body), so they never include a PD plugin.
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/body.hpp"

namespace peribeam {

/// Particles of a body; particle p owns the body-local dofs 3p, 3p+1, 3p+2 (x, y, z).
class ParticleSet {
 public:
  virtual ~ParticleSet() = default;
  /// Reference positions x_p (length), one per particle.
  virtual std::span<const Vec3> particle_positions() const = 0;
  /// Volumes V_p (length³), one per particle.
  virtual std::span<const double> particle_volumes() const = 0;
  /// Grid spacing Δx (length).
  virtual double particle_spacing() const = 0;
  /// Named per-particle values for output files (e.g. family size, piece), one value per particle.
  virtual std::vector<std::pair<std::string, std::vector<double>>> particle_fields() const { return {}; }
  /// Named per-particle values that depend on the displacements u (body-local, 3 per particle), e.g.
  /// the dilatation θ; for output files.
  virtual std::vector<std::pair<std::string, std::vector<double>>> particle_state_fields(std::span<const double> u) const {
    return {};
  }
  /// Ids of the particles whose position lies in the region grown by tol (length), ascending.
  std::vector<std::size_t> particles_in(const Region& region, double tol) const {
    std::vector<std::size_t> out;
    const auto x = particle_positions();
    for (std::size_t p = 0; p < x.size(); ++p)
      if (region.contains(x[p], tol)) out.push_back(p);
    return out;
  }
};

}  // namespace peribeam
