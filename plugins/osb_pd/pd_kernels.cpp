#include "plugins/osb_pd/pd_kernels.hpp"

#include <Eigen/Dense>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace peribeam::pd {

double influence(Influence kind, double r, double delta) {
  switch (kind) {
    case Influence::one: return 1.0;
    case Influence::inverse_distance: return delta / r;
    case Influence::gaussian: return std::exp(-(r * r) / (delta * delta));
  }
  return 1.0;
}

namespace {

/// Partial-volume factor of a bond of length r (1 inside δ − Δx/2, linear to 0 at δ + Δx/2).
double partial_volume(double r, double delta, double dx) {
  if (r <= delta - 0.5 * dx) return 1.0;
  return std::clamp((delta + 0.5 * dx - r) / dx, 0.0, 1.0);
}

}  // namespace

Families find_families(std::span<const Vec3> x, double delta, double spacing, bool partial_volumes) {
  const std::size_t n = x.size();
  Families f;
  f.offset.assign(n + 1, 0);
  if (n == 0) return f;
  if (n > std::numeric_limits<std::uint32_t>::max()) throw std::invalid_argument("too many particles for 32-bit ids");
  const double reach = partial_volumes ? delta + 0.5 * spacing : delta;
  const double tol = 1e-9 * spacing;
  const double reach2 = (reach + tol) * (reach + tol);
  Vec3 lo = x[0], hi = x[0];
  for (const Vec3& p : x) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  std::array<long, 3> dims{};
  for (int a = 0; a < 3; ++a) dims[a] = static_cast<long>(std::floor((hi[a] - lo[a]) / reach)) + 1;
  auto cell_of = [&](const Vec3& p) {
    std::array<long, 3> c{};
    for (int a = 0; a < 3; ++a) c[a] = std::min(dims[a] - 1, static_cast<long>(std::floor((p[a] - lo[a]) / reach)));
    return c;
  };
  const std::size_t n_cells = static_cast<std::size_t>(dims[0] * dims[1] * dims[2]);
  // Counting sort of the particles by cell.
  std::vector<std::size_t> cell_start(n_cells + 1, 0), cell_items(n);
  std::vector<std::size_t> cell_id(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto c = cell_of(x[i]);
    cell_id[i] = static_cast<std::size_t>(c[0] + dims[0] * (c[1] + dims[1] * c[2]));
    ++cell_start[cell_id[i] + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c) cell_start[c + 1] += cell_start[c];
  {
    std::vector<std::size_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_items[fill[cell_id[i]]++] = i;
  }
  // Visits the candidates of particle i (27 cells around its own).
  auto visit = [&](std::size_t i, auto&& emit) {
    const auto c = cell_of(x[i]);
    for (long dz = -1; dz <= 1; ++dz)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dxc = -1; dxc <= 1; ++dxc) {
          const long cx = c[0] + dxc, cy = c[1] + dy, cz = c[2] + dz;
          if (cx < 0 || cy < 0 || cz < 0 || cx >= dims[0] || cy >= dims[1] || cz >= dims[2]) continue;
          const std::size_t cell = static_cast<std::size_t>(cx + dims[0] * (cy + dims[1] * cz));
          for (std::size_t k = cell_start[cell]; k < cell_start[cell + 1]; ++k) {
            const std::size_t j = cell_items[k];
            if (j == i) continue;
            const double r2 = (x[j] - x[i]).squaredNorm();
            if (r2 > reach2) continue;
            const double beta = partial_volumes ? partial_volume(std::sqrt(r2), delta, spacing) : 1.0;
            if (beta <= 1e-12) continue;
            emit(j, beta);
          }
        }
  };
  const long ln = static_cast<long>(n);
#pragma omp parallel for schedule(static)
  for (long i = 0; i < ln; ++i) {
    std::size_t count = 0;
    visit(static_cast<std::size_t>(i), [&](std::size_t, double) { ++count; });
    f.offset[static_cast<std::size_t>(i) + 1] = count;
  }
  for (std::size_t i = 0; i < n; ++i) f.offset[i + 1] += f.offset[i];
  f.neighbour.resize(f.offset[n]);
  f.beta.resize(f.offset[n]);
#pragma omp parallel
  {
    std::vector<std::pair<std::uint32_t, double>> row;
#pragma omp for schedule(static)
    for (long il = 0; il < ln; ++il) {
      const std::size_t i = static_cast<std::size_t>(il);
      row.clear();
      visit(i, [&](std::size_t j, double beta) { row.emplace_back(static_cast<std::uint32_t>(j), beta); });
      std::sort(row.begin(), row.end());
      for (std::size_t k = 0; k < row.size(); ++k) {
        f.neighbour[f.offset[i] + k] = row[k].first;
        f.beta[f.offset[i] + k] = row[k].second;
      }
    }
  }
  return f;
}

Crack polygon_crack(const std::vector<Vec3>& v, std::string label) {
  if (v.size() < 3) throw std::invalid_argument(label + ": a polygon needs at least 3 vertices");
  // Newell normal: robust for any simple polygon.
  Vec3 normal = Vec3::Zero();
  double size = 0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    normal += v[k].cross(v[(k + 1) % v.size()]);
    size = std::max(size, (v[k] - v[0]).norm());
  }
  if (normal.norm() <= 1e-12 * size * size) throw std::invalid_argument(label + ": the polygon has no area");
  normal.normalize();
  for (const Vec3& p : v)
    if (std::abs(normal.dot(p - v[0])) > 1e-9 * size)
      throw std::invalid_argument(label + ": the polygon's vertices are not coplanar");
  Crack c;
  c.label = std::move(label);
  for (std::size_t k = 1; k + 1 < v.size(); ++k) c.triangles.push_back({v[0], v[k], v[k + 1]});
  return c;
}

bool segment_crosses(const Vec3& a, const Vec3& b, const std::array<Vec3, 3>& t) {
  const Vec3 e1 = t[1] - t[0], e2 = t[2] - t[0];
  const Vec3 nrm = e1.cross(e2);
  const double scale = nrm.norm();
  if (scale == 0) return false;
  const double sa = nrm.dot(a - t[0]) / scale, sb = nrm.dot(b - t[0]) / scale;
  const double len = (b - a).norm();
  const double tol = 1e-12 * len;
  // Strictly opposite sides: a bond ending on the crack plane is not cut.
  if (!((sa > tol && sb < -tol) || (sa < -tol && sb > tol))) return false;
  const Vec3 p = a + (sa / (sa - sb)) * (b - a);
  // Barycentric test on the closed triangle.
  const Vec3 w = p - t[0];
  const double d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2), w1 = w.dot(e1), w2 = w.dot(e2);
  const double det = d11 * d22 - d12 * d12;
  const double u = (d22 * w1 - d12 * w2) / det, v = (d11 * w2 - d12 * w1) / det;
  const double eps = 1e-12;
  return u >= -eps && v >= -eps && u + v <= 1 + eps;
}

std::size_t remove_cut_bonds(Families& f, std::span<const Vec3> x, std::span<const Crack> cracks) {
  if (cracks.empty()) return 0;
  struct Tri {
    std::array<Vec3, 3> t;
    Vec3 lo, hi;
  };
  std::vector<Tri> tris;
  for (const Crack& c : cracks)
    for (const auto& t : c.triangles) tris.push_back({t, t[0].cwiseMin(t[1]).cwiseMin(t[2]), t[0].cwiseMax(t[1]).cwiseMax(t[2])});
  const std::size_t n = f.particle_count();
  std::vector<char> keep(f.bond_count(), 1);
  const long ln = static_cast<long>(n);
#pragma omp parallel for schedule(dynamic, 256)
  for (long il = 0; il < ln; ++il) {
    const std::size_t i = static_cast<std::size_t>(il);
    for (std::size_t k = f.offset[i]; k < f.offset[i + 1]; ++k) {
      const std::size_t j = f.neighbour[k];
      // Decide each pair once, from its lower end, with the same segment orientation both ways.
      const std::size_t a = std::min(i, j), b = std::max(i, j);
      const Vec3 lo = x[a].cwiseMin(x[b]), hi = x[a].cwiseMax(x[b]);
      for (const Tri& t : tris) {
        if ((lo.array() > t.hi.array()).any() || (hi.array() < t.lo.array()).any()) continue;
        if (segment_crosses(x[a], x[b], t.t)) {
          keep[k] = 0;
          break;
        }
      }
    }
  }
  Families out;
  out.offset.assign(n + 1, 0);
  std::size_t removed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = f.offset[i]; k < f.offset[i + 1]; ++k)
      if (keep[k]) {
        out.neighbour.push_back(f.neighbour[k]);
        out.beta.push_back(f.beta[k]);
      } else {
        ++removed;
      }
    out.offset[i + 1] = out.neighbour.size();
  }
  f = std::move(out);
  return removed / 2;
}

void weighted_volumes(Model& model) {
  const Families& f = *model.families;
  const std::size_t n = f.particle_count();
  model.omega.resize(f.bond_count());
  model.m.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = f.offset[i]; k < f.offset[i + 1]; ++k) {
      const std::size_t j = f.neighbour[k];
      const double r = (model.x[j] - model.x[i]).norm();
      model.omega[k] = influence(model.influence, r, model.delta);
      model.m[i] += model.omega[k] * r * r * f.beta[k] * model.volume[j];
    }
}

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
  uniaxial_response(m_bulk, 15.0 * model.shear_modulus / m_bulk,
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

namespace {

/// Per-bond quantities of particle i's family shared by the energy, force and stiffness.
struct BondTerms {
  Vec3 n;
  double r, s, c;  // s = ω G^S β V_j, c = (3/m_i) ω G^D r β V_j
};

template <class Fn>
void for_bonds(const Model& model, std::size_t i, Fn&& fn) {
  const Families& f = *model.families;
  const double mi = model.m[i];
  for (std::size_t k = f.offset[i]; k < f.offset[i + 1]; ++k) {
    const std::size_t j = f.neighbour[k];
    const Vec3 xi = model.x[j] - model.x[i];
    const double r = xi.norm();
    const double gs = model.g_deviatoric.empty() ? 1.0 : model.g_deviatoric[k];
    const double gd = model.g_dilatation.empty() ? 1.0 : model.g_dilatation[k];
    const double wbv = model.omega[k] * f.beta[k] * model.volume[j];
    fn(k - f.offset[i], j, BondTerms{xi / r, r, wbv * gs, 3.0 / mi * wbv * gd * r});
  }
}

using Vec6d = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// B_j / r_j of a bond direction n (see affine_correction).
Vec6d strain_row(const Vec3& n) {
  Vec6d b;
  b << n[0] * n[0], n[1] * n[1], n[2] * n[2], n[0] * n[1], n[0] * n[2], n[1] * n[2];
  return b;
}

/// M = Σ s_j B_j B_jᵀ of family i (s without the surface factors: affine excludes them).
Mat6 strain_moment(const Model& model, std::size_t i) {
  Mat6 m = Mat6::Zero();
  for_bonds(model, i, [&](std::size_t, std::size_t, const BondTerms& b) {
    const Vec6d bj = b.r * strain_row(b.n);
    m.noalias() += b.s * bj * bj.transpose();
  });
  return m;
}

/// H = M⁻¹ D M⁻¹ − α M⁻¹ of family i: the energy is (α/2) Σ s e² + ½ yᵀ H y with y = Σ s_j B_j e_j.
Mat6 affine_h(const Model& model, std::size_t i) {
  const double kb = model.bulk_modulus, mu = model.shear_modulus, lambda = kb - 2.0 * mu / 3.0;
  Mat6 d = Mat6::Zero();
  d.topLeftCorner<3, 3>().setConstant(lambda);
  for (int k = 0; k < 3; ++k) d(k, k) += 2 * mu;
  for (int k = 3; k < 6; ++k) d(k, k) = mu;
  const Mat6 minv = strain_moment(model, i).inverse();
  return minv * d * minv - (15.0 * mu / model.m[i]) * minv;
}

bool is_affine(const Model& model, std::size_t i) { return !model.affine.empty() && model.affine[i]; }

/// Scalar extension e_ij = n·(u_j − u_i) of the bond i → j with unit direction n.
double extension(std::span<const double> u, std::size_t i, std::size_t j, const Vec3& n) {
  double e = 0;
  for (int a = 0; a < 3; ++a) e += n[a] * (u[3 * j + a] - u[3 * i + a]);
  return e;
}

/// y = Σ_j s_j B_j e_j of family i (the right-hand side of its least-squares strain, M ε̂ = y).
Vec6d strain_moments_of(const Model& model, std::size_t i, std::span<const double> u) {
  Vec6d y = Vec6d::Zero();
  for_bonds(model, i, [&](std::size_t, std::size_t j, const BondTerms& b) {
    y += (b.s * extension(u, i, j, b.n) * b.r) * strain_row(b.n);
  });
  return y;
}

}  // namespace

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

double family_energy(const Model& model, std::size_t i, std::span<const double> u) {
  const Families& f = *model.families;
  if (f.offset[i + 1] == f.offset[i]) return 0;
  const double alpha = 15.0 * model.shear_modulus / model.m[i];
  auto ext = [&](std::size_t j, const Vec3& n) { return extension(u, i, j, n); };
  if (is_affine(model, i)) {
    const Vec6d y = strain_moments_of(model, i, u);
    double see = 0;
    for_bonds(model, i, [&](std::size_t, std::size_t j, const BondTerms& b) { see += b.s * ext(j, b.n) * ext(j, b.n); });
    return model.volume[i] * (0.5 * alpha * see + 0.5 * y.dot(affine_h(model, i) * y));
  }
  double theta = 0;
  for_bonds(model, i, [&](std::size_t, std::size_t j, const BondTerms& b) { theta += b.c * ext(j, b.n); });
  double dev = 0;
  for_bonds(model, i, [&](std::size_t, std::size_t j, const BondTerms& b) {
    const double d = model.bond_based ? ext(j, b.n) : ext(j, b.n) - theta * b.r / 3.0;
    dev += b.s * d * d;
  });
  const double w = (model.bond_based ? 0.0 : 0.5 * model.bulk_modulus * theta * theta) + 0.5 * alpha * dev;
  return model.volume[i] * w;
}

bool family_strain(const Model& model, std::size_t i, std::span<const double> u, Vec6& strain) {
  const Families& f = *model.families;
  Eigen::Matrix3d k = Eigen::Matrix3d::Zero(), b = Eigen::Matrix3d::Zero();
  const Vec3 ui(u[3 * i], u[3 * i + 1], u[3 * i + 2]);
  for (std::size_t m = f.offset[i]; m < f.offset[i + 1]; ++m) {
    const std::size_t j = f.neighbour[m];
    const Vec3 xi = model.x[j] - model.x[i];
    const Vec3 eta = Vec3(u[3 * j], u[3 * j + 1], u[3 * j + 2]) - ui;
    const double w = model.omega[m] * f.beta[m] * model.volume[j];
    k += w * xi * xi.transpose();
    b += w * eta * xi.transpose();
  }
  // A family whose bonds do not span 3D has no strain of its own.
  if (!(std::abs(k.determinant()) > 1e-12 * std::pow(k.trace() / 3, 3))) return false;
  const Eigen::Matrix3d g = b * k.inverse();
  strain << g(0, 0), g(1, 1), g(2, 2), g(0, 1) + g(1, 0), g(0, 2) + g(2, 0), g(1, 2) + g(2, 1);
  return true;
}

std::vector<double> dilatations(const Model& model, std::span<const double> u) {
  const std::size_t n = model.x.size();
  std::vector<double> theta(n, 0.0);
  if (model.bond_based) return theta;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    double t = 0;
    if (is_affine(model, i)) {
      // θ = tr ε̂ of the fitted strain.
      const Vec6d eps = strain_moment(model, i).ldlt().solve(strain_moments_of(model, i, u));
      t = eps[0] + eps[1] + eps[2];
    } else {
      for_bonds(model, i, [&](std::size_t, std::size_t j, const BondTerms& b) { t += b.c * extension(u, i, j, b.n); });
    }
    theta[i] = t;
  }
  return theta;
}

void family_stiffness(const Model& model, std::size_t i, Eigen::MatrixXd& ke) {
  const Families& f = *model.families;
  const std::size_t nb = f.offset[i + 1] - f.offset[i];
  const Eigen::Index dim = static_cast<Eigen::Index>(3 * (nb + 1));
  ke.setZero(dim, dim);
  if (nb == 0) return;
  const double vi = model.volume[i];
  const double alpha = 15.0 * model.shear_modulus / model.m[i];
  Eigen::VectorXd g, h;
  if (!model.bond_based) {
    g.setZero(dim);
    h.setZero(dim);
  }
  // The bond part V_i α s_j a_j a_jᵀ of bond j (node offset o in ke), common to every energy.
  auto add_bond_part = [&](Eigen::Index o, const BondTerms& b) {
    const Eigen::Matrix3d nn = (vi * alpha * b.s) * (b.n * b.n.transpose());
    ke.block<3, 3>(0, 0) += nn;
    ke.block<3, 3>(o, o) += nn;
    ke.block<3, 3>(0, o) -= nn;
    ke.block<3, 3>(o, 0) -= nn;
  };
  if (is_affine(model, i)) {
    // K_i = V_i [α Σ s_j a_j a_jᵀ + G H Gᵀ], column k of G = Σ_j s_j B_jk a_j.
    Eigen::Matrix<double, Eigen::Dynamic, 6> gm = Eigen::Matrix<double, Eigen::Dynamic, 6>::Zero(dim, 6);
    for_bonds(model, i, [&](std::size_t k, std::size_t, const BondTerms& b) {
      const Eigen::Index o = static_cast<Eigen::Index>(3 * (k + 1));
      add_bond_part(o, b);
      const Vec6d bj = (b.s * b.r) * strain_row(b.n);
      gm.block<3, 6>(o, 0) += b.n * bj.transpose();
      gm.block<3, 6>(0, 0) -= b.n * bj.transpose();
    });
    ke.noalias() += vi * (gm * affine_h(model, i) * gm.transpose());
    return;
  }
  double q = 0;
  for_bonds(model, i, [&](std::size_t k, std::size_t, const BondTerms& b) {
    const Eigen::Index o = static_cast<Eigen::Index>(3 * (k + 1));
    add_bond_part(o, b);
    if (!model.bond_based) {
      g.segment<3>(o) += b.c * b.n;
      g.segment<3>(0) -= b.c * b.n;
      h.segment<3>(o) += (b.s * b.r / 3.0) * b.n;
      h.segment<3>(0) -= (b.s * b.r / 3.0) * b.n;
      q += b.s * b.r * b.r;
    }
  });
  if (model.bond_based) return;
  // Dense part: rank-one in g plus the symmetric g–h cross terms (h = (m/9)·g without correction).
  ke.noalias() += (vi * (model.bulk_modulus + alpha * q / 9.0)) * (g * g.transpose());
  ke.noalias() -= (vi * alpha) * (h * g.transpose() + g * h.transpose());
}

void bond_pair_stiffness(const Model& model, std::size_t i, std::size_t k, Eigen::Matrix<double, 6, 6>& ke) {
  const Families& f = *model.families;
  const std::size_t j = f.neighbour[k];
  const Vec3 xi = model.x[j] - model.x[i];
  const Vec3 n = xi.normalized();
  const double gs = model.g_deviatoric.empty() ? 1.0 : model.g_deviatoric[k];
  // Both families hold this bond with the same ω, β and G (all symmetric in i, j).
  const double kb = model.omega[k] * gs * f.beta[k] * model.volume[i] * model.volume[j] * 15.0 * model.shear_modulus *
                    (1.0 / model.m[i] + 1.0 / model.m[j]);
  const Eigen::Matrix3d nn = kb * (n * n.transpose());
  ke.block<3, 3>(0, 0) = nn;
  ke.block<3, 3>(3, 3) = nn;
  ke.block<3, 3>(0, 3) = -nn;
  ke.block<3, 3>(3, 0) = -nn;
}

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

std::vector<std::uint32_t> bond_components(const Families& f, std::size_t& count) {
  const std::size_t n = f.particle_count();
  constexpr std::uint32_t unset = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> label(n, unset);
  std::vector<std::size_t> stack;
  count = 0;
  for (std::size_t s = 0; s < n; ++s) {
    if (label[s] != unset) continue;
    const auto c = static_cast<std::uint32_t>(count++);
    label[s] = c;
    stack.assign(1, s);
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      for (std::size_t k = f.offset[i]; k < f.offset[i + 1]; ++k)
        if (label[f.neighbour[k]] == unset) {
          label[f.neighbour[k]] = c;
          stack.push_back(f.neighbour[k]);
        }
    }
  }
  return label;
}

}  // namespace peribeam::pd
