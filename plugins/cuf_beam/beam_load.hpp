#pragma once
/// The base of the cuf_beam loads: reduced once, at build time, to generalized forces on the beam's
/// own dofs through its interpolation (CufBeam::basis_at).
#include <string>
#include <utility>
#include <vector>

#include "core/build_context.hpp"
#include "core/model.hpp"
#include "plugins/cuf_beam/cuf_beam.hpp"

namespace peribeam::cuf {

/// A load on a CufBeam held as (body-local dof, generalized force) pairs.
class BeamLoad : public Load {
 public:
  /// Adds the generalized forces to the beam's dofs.
  void apply(ForceSink& sink) const override {
    for (const auto& [dof, v] : gen_) sink.add(*body_, dof, v);
  }
  /// Σ of the applied force (force), global frame.
  Vec3 resultant() const override { return force_; }

 protected:
  /// The cuf_beam named by parameter `body`; InputError naming `type` when it is another body.
  const CufBeam& beam(const ParamSet& p, BuildContext& ctx, const char* type) {
    body_ = dynamic_cast<const CufBeam*>(&ctx.body(p, "body"));
    if (!body_) p.fail("body", std::string(type) + " acts on cuf_beam bodies");
    return *body_;
  }
  const CufBeam* body_ = nullptr;
  Vec3 force_ = Vec3::Zero();
  std::vector<std::pair<std::size_t, double>> gen_;
};

}  // namespace peribeam::cuf
