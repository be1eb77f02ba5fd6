// The surface corrections of pd_kernels.hpp: the energy-based directional factors and the
// affine-exact families.

#include "plugins/osb_pd/pd_kernels.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <limits>

#include "plugins/osb_pd/pd_bond_terms.hpp"

namespace peribeam::pd {

using namespace detail;

namespace {

/// Dilatation θ_ik and deviatoric energy W_ik of uniaxial strain along each axis, for a family given
/// by offsets ξ, weights ω β V, weighted volume m.
template <class Each>
void uniaxial_response(double m, double alpha, Each&& each_bond, std::array<double, 3>& theta, std::array<double, 3>& w) {
  for (int a = 0; a < 3; ++a) {
    double t = 0;
    each_bond([&](const Vec3& xi, double wbv) { t += wbv * xi[a] * xi[a]; });
    t *= 3.0 / m;
    double e = 0;
    each_bond([&](const Vec3& xi, double wbv) {
      const double r = xi.norm();
      const double d = xi[a] * xi[a] / r - t * r / 3.0;
      e += wbv * d * d;
    });
    theta[a] = t;
    w[a] = 0.5 * alpha * e;
  }
}

}  // namespace

CorrectionReport surface_correction(Model& model) {
  const Families& f = *model.families;
  const std::size_t n = f.particle_count();
  const double dx = model.spacing;
  // The complete family of a lattice particle: every lattice offset within reach.
  const double reach = model.partial_volumes ? model.delta + 0.5 * dx : model.delta;
  const long span = static_cast<long>(std::ceil(reach / dx)) + 1;
  std::vector<std::pair<Vec3, double>> bulk;
  const double v = dx * dx * dx;
  for (long a = -span; a <= span; ++a)
    for (long b = -span; b <= span; ++b)
      for (long c = -span; c <= span; ++c) {
        if (a == 0 && b == 0 && c == 0) continue;
        const Vec3 xi = dx * Vec3(double(a), double(b), double(c));
        const double r = xi.norm();
        if (r > reach + 1e-9 * dx) continue;
        const double beta = model.partial_volumes ? partial_volume(r, model.delta, dx) : 1.0;
        if (beta <= 1e-12) continue;
        bulk.emplace_back(xi, influence(model.influence, r, model.delta) * beta * v);
      }
  double m_bulk = 0;
  for (const auto& [xi, wbv] : bulk) m_bulk += wbv * xi.squaredNorm();
  std::array<double, 3> theta_bulk{}, w_bulk{};
  uniaxial_response(
      m_bulk, 15.0 * model.shear_modulus / m_bulk,
      [&](auto&& fn) {
        for (const auto& [xi, wbv] : bulk) fn(xi, wbv);
      },
      theta_bulk, w_bulk);
  std::vector<std::array<double, 3>> fd(n), fs(n);
  CorrectionReport rep;
  rep.dilatation_min = rep.deviatoric_min = std::numeric_limits<double>::infinity();
  rep.dilatation_max = rep.deviatoric_max = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    std::array<double, 3> th{}, w{};
    auto each = [&](auto&& fn) {
      for (std::size_t k = f.offset[i]; k < f.offset[i + 1]; ++k)
        fn(Vec3(model.x[f.neighbour[k]] - model.x[i]), model.omega[k] * f.beta[k] * model.volume[f.neighbour[k]]);
    };
    bool corrected = false;
    if (model.m[i] > 0) uniaxial_response(model.m[i], 15.0 * model.shear_modulus / model.m[i], each, th, w);
    for (int a = 0; a < 3; ++a) {
      // A family with no extent along an axis has nothing to scale: keep 1 (the body rejects such particles).
      fd[i][a] = th[a] > 1e-12 ? theta_bulk[a] / th[a] : 1.0;
      fs[i][a] = w[a] > 1e-12 * w_bulk[a] ? w_bulk[a] / w[a] : 1.0;
      corrected = corrected || std::abs(fd[i][a] - 1) > 1e-6 || std::abs(fs[i][a] - 1) > 1e-6;
      rep.dilatation_min = std::min(rep.dilatation_min, fd[i][a]);
      rep.dilatation_max = std::max(rep.dilatation_max, fd[i][a]);
      rep.deviatoric_min = std::min(rep.deviatoric_min, fs[i][a]);
      rep.deviatoric_max = std::max(rep.deviatoric_max, fs[i][a]);
    }
    if (corrected) ++rep.particles_corrected;
  }
  model.g_dilatation.resize(f.bond_count());
  model.g_deviatoric.resize(f.bond_count());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = f.offset[i]; k < f.offset[i + 1]; ++k) {
      const std::size_t j = f.neighbour[k];
      const Vec3 nrm = (model.x[j] - model.x[i]).normalized();
      double sd = 0, ss = 0;
      for (int a = 0; a < 3; ++a) {
        const double gd = 0.5 * (fd[i][a] + fd[j][a]), gs = 0.5 * (fs[i][a] + fs[j][a]);
        sd += nrm[a] * nrm[a] / (gd * gd);
        ss += nrm[a] * nrm[a] / (gs * gs);
      }
      model.g_dilatation[k] = 1.0 / std::sqrt(sd);
      model.g_deviatoric[k] = 1.0 / std::sqrt(ss);
    }
  if (n == 0) rep = CorrectionReport{};
  return rep;
}

std::size_t affine_correction(Model& model) {
  const std::size_t n = model.x.size();
  model.affine.assign(n, 0);
  std::size_t marked = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // A family whose bonds cannot resolve all six strain components keeps the OSB energy.
    const Eigen::JacobiSVD<Mat6> svd(strain_moment(model, i));
    const auto& sv = svd.singularValues();
    if (!(sv[5] > 1e-8 * sv[0])) continue;
    model.affine[i] = 1;
    ++marked;
  }
  return marked;
}

}  // namespace peribeam::pd
