#include "plugins/cuf_beam/line_load.hpp"

#include <algorithm>

#include "geometry/quadrature.hpp"

namespace peribeam::cuf {

LineLoad::LineLoad(const LineLoadOptions& o, const ParamSet& p, BuildContext& ctx) {
  beam(p, ctx, "line_load");
  const auto& xz = o.at;
  const double y0 = o.from, y1 = o.to;
  if (!(y1 > y0)) p.fail("to", "'to' must be greater than 'from'");
  const Vec3 qv(o.force_per_length[0], o.force_per_length[1], o.force_per_length[2]);
  force_ = qv * (y1 - y0);
  const BeamOptions& bo = body_->options();
  const AxialMesh& axis = body_->axis();
  const GaussRule g = gauss_legendre(bo.element_order + 2);
  for (int e = 0; e < axis.elements(); ++e) {
    const double a = std::max(y0, axis.start(e));
    const double b = std::min(y1, axis.uniform() ? bo.from + (e + 1) * axis.length(e) : axis.end(e));
    if (b <= a) continue;
    for (std::size_t k = 0; k < g.x.size(); ++k) {
      const Vec3 x(xz[0], (a + b) / 2 + (b - a) / 2 * g.x[k], xz[1]);
      if (!body_->contains(x, 1e-9 * (1 + x.norm())))
        p.fail("at", "the line load leaves beam '" + body_->name() + "' at " + point_text(x));
      const Basis basis = body_->basis_at(x);
      for (int c = 0; c < 3; ++c)
        for (const auto& t : basis[c]) gen_.emplace_back(t.dof, t.weight * g.w[k] * (b - a) / 2 * qv[c]);
    }
  }
}

}  // namespace peribeam::cuf
