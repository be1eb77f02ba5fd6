#include "plugins/lm_coupler/lm_coupler.hpp"

#include <nlohmann/json.hpp>

#include "core/build_context.hpp"
#include "core/error.hpp"
#include "core/options.hpp"
#include "core/particle_set.hpp"

namespace peribeam::lm_coupler {

LagrangeMultiplierCoupling::LagrangeMultiplierCoupling(const Body& fe, const Body& particles, double tol)
    : fe_(&fe), pd_(&particles) {
  const auto* ps = dynamic_cast<const ParticleSet*>(&particles);
  if (!ps)
    throw InputError("body '" + particles.name() +
                     "' has no particles: the second body of a lagrange_multiplier coupling must be a particle (PD) body");
  const auto x = ps->particle_positions();
  double ymin = 1e300, ymax = -1e300;
  for (const Vec3& p : x) ymin = std::min(ymin, p[1]), ymax = std::max(ymax, p[1]);
  y_mid_ = 0.5 * (ymin + ymax);
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!fe.contains(x[k], tol)) continue;
    const Basis basis = fe.basis_at(x[k]);
    for (int c = 0; c < 3; ++c) {
      MultiPointConstraint m{{pd_, 3 * k + static_cast<std::size_t>(c)}, {}};
      for (const auto& t : basis[c]) m.masters.push_back({{fe_, t.dof}, t.weight});
      rows_.push_back(std::move(m));
    }
    interface_.push_back(k);
    positions_.push_back(x[k]);
  }
  if (interface_.empty())
    throw InputError("no particle of body '" + particles.name() + "' lies in the material of body '" + fe.name() +
                     "': the bodies do not overlap, so nothing ties them");
}

void LagrangeMultiplierCoupling::describe(nlohmann::json& out, const std::vector<double>& lambda) const {
  out["fe_body"] = fe_->name();
  out["particle_body"] = pd_->name();
  out["interface_particles"] = interface_.size();
  if (lambda.size() != rows_.size()) return;
  Vec3 total = Vec3::Zero(), below = Vec3::Zero(), above = Vec3::Zero();
  std::size_t n_below = 0, n_above = 0;
  for (std::size_t k = 0; k < interface_.size(); ++k) {
    // K u + Bᵀλ = f: row r acts on its slave (the particle) with −λ_r.
    const Vec3 f(-lambda[3 * k], -lambda[3 * k + 1], -lambda[3 * k + 2]);
    total += f;
    if (positions_[k][1] < y_mid_) below += f, ++n_below;
    else above += f, ++n_above;
  }
  auto vec = [](const Vec3& v) { return nlohmann::json::array({v[0], v[1], v[2]}); };
  out["force_on_particles"] = vec(total);
  out["force_on_particles_below_mid_y"] = vec(below);
  out["force_on_particles_above_mid_y"] = vec(above);
  out["interface_particles_below_mid_y"] = n_below;
  out["interface_particles_above_mid_y"] = n_above;
}

namespace {

/// `lagrange_multiplier`: the FE body and the particle body it ties, and the interface tolerance.
struct LagrangeMultiplierOptions {
  std::vector<std::string> bodies;
  double tolerance = 1e-6;
  template <class F>
  void fields(F& f) {
    f.references("bodies", bodies, "body", "[FE body, particle body]: the beam, then the PD subdomain")
        .items(2, 2)
        .require();
    f("tolerance", tolerance, "particles within this distance of the FE material join the interface")
        .with_unit("length")
        .in_range(0.0, std::nullopt);
  }
};

}  // namespace

void register_plugin(Registry& reg) {
  add_options<Coupling, LagrangeMultiplierOptions>(
      reg, Kind::coupling, "lagrange_multiplier",
      "ties the particles of a PD body that lie in an FE body's material to its displacement field",
      [](const LagrangeMultiplierOptions& o, const ParamSet& p, BuildContext& ctx) {
        Body* fe = ctx.find_body(o.bodies[0]);
        Body* pd = ctx.find_body(o.bodies[1]);
        if (!fe || !pd) p.fail("bodies", "unknown body");
        if (fe == pd) p.fail("bodies", "a body cannot be coupled to itself");
        try {
          return std::make_shared<LagrangeMultiplierCoupling>(*fe, *pd, o.tolerance);
        } catch (const InputError& e) {
          if (!e.where().file.empty()) throw;
          p.fail("bodies", e.message());
        }
      });
}

}  // namespace peribeam::lm_coupler
