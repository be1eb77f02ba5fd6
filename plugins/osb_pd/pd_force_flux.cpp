// The force flux of pd_kernels.hpp: the internal force and the force carried across a plane, both
// from the bonds' force states.

#include "plugins/osb_pd/pd_kernels.hpp"

#include <algorithm>

#include "plugins/osb_pd/pd_bond_terms.hpp"

namespace peribeam::pd {

using namespace detail;

namespace {

/// Scalar force state of every bond of family i: calls fn(j, t, n) with the force t·n that family i
/// puts on j (and −t·n on i), t = ∂(V_i W_i)/∂e_ij.
template <class Fn>
void for_force_states(const Model& model, std::size_t i, std::span<const double> u, Fn&& fn) {
  const Families& f = *model.families;
  if (f.offset[i + 1] == f.offset[i]) return;
  const double vi = model.volume[i];
  const double alpha = 15.0 * model.shear_modulus / model.m[i];
  auto ext = [&](std::size_t j, const Vec3& n) { return extension(u, i, j, n); };
  if (is_affine(model, i)) {
    // t_j = V_i s_j (α e_j + B_j·H y), y = Σ s_k B_k e_k.
    const Vec6d hy = affine_h(model, i) * strain_moments_of(model, i, u);
    for_bonds(model, i, [&](std::size_t, std::size_t j, const BondTerms& b) {
      fn(j, vi * b.s * (alpha * ext(j, b.n) + b.r * strain_row(b.n).dot(hy)), b.n);
    });
    return;
  }
  double theta = 0, p = 0;
  if (!model.bond_based) {
    for_bonds(model, i, [&](std::size_t, std::size_t j, const BondTerms& b) { theta += b.c * ext(j, b.n); });
    for_bonds(model, i, [&](std::size_t, std::size_t j, const BondTerms& b) {
      p += b.s * (ext(j, b.n) - theta * b.r / 3.0) * b.r / 3.0;
    });
  }
  for_bonds(model, i, [&](std::size_t, std::size_t j, const BondTerms& b) {
    const double e = ext(j, b.n);
    const double t = model.bond_based
                         ? vi * alpha * b.s * e
                         : vi * ((model.bulk_modulus * theta - alpha * p) * b.c + alpha * b.s * (e - theta * b.r / 3.0));
    fn(j, t, b.n);
  });
}

}  // namespace

void internal_force(const Model& model, std::span<const double> u, std::span<double> f_out) {
  std::fill(f_out.begin(), f_out.end(), 0.0);
  for (std::size_t i = 0; i < model.families->particle_count(); ++i)
    for_force_states(model, i, u, [&](std::size_t j, double t, const Vec3& n) {
      for (int a = 0; a < 3; ++a) {
        f_out[3 * j + a] += t * n[a];
        f_out[3 * i + a] -= t * n[a];
      }
    });
}

std::vector<CutForce> forces_across_plane(const Model& model, std::span<const double> u, int axis, double value) {
  std::vector<CutForce> out;
  const std::size_t n = model.families->particle_count();
  for (std::size_t i = 0; i < n; ++i) {
    const double si = model.x[i][axis] - value;
    for_force_states(model, i, u, [&](std::size_t j, double t, const Vec3& dir) {
      const double sj = model.x[j][axis] - value;
      // Bonds with exactly one end on the positive side; ends on the plane count as negative.
      if ((si > 0) == (sj > 0)) return;
      const Vec3 at = model.x[i] + (si / (si - sj)) * (model.x[j] - model.x[i]);
      // Internal force on the positive-side end: +t·n on j, −t·n on i.
      out.push_back({at, sj > 0 ? Vec3(t * dir) : Vec3(-t * dir)});
    });
  }
  return out;
}

}  // namespace peribeam::pd
