// The families and pre-cracks of pd_kernels.hpp: neighbour search, crack surfaces, cut bonds and
// the bond graph's pieces.

#include "plugins/osb_pd/pd_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "plugins/osb_pd/pd_bond_terms.hpp"

namespace peribeam::pd {

using detail::partial_volume;

Families find_families(std::span<const Vec3> x, double delta, double spacing, bool partial_volumes,
                       std::span<const std::uint8_t> wanted) {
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
    if (!wanted.empty() && !wanted[i]) return;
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
    for (const auto& t : c.triangles)
      tris.push_back({t, t[0].cwiseMin(t[1]).cwiseMin(t[2]), t[0].cwiseMax(t[1]).cwiseMax(t[2])});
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

std::size_t reverse_bond(const Families& f, std::size_t i, std::size_t k) {
  const std::size_t j = f.neighbour[k];
  const auto first = f.neighbour.begin() + static_cast<long>(f.offset[j]);
  const auto last = f.neighbour.begin() + static_cast<long>(f.offset[j + 1]);
  const auto it = std::lower_bound(first, last, static_cast<std::uint32_t>(i));
  if (it == last || *it != i) throw std::logic_error("reverse_bond: the families are not symmetric");
  return static_cast<std::size_t>(it - f.neighbour.begin());
}

std::vector<std::uint32_t> bond_components(const Families& f, std::size_t& count, std::span<const std::uint8_t> broken) {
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
        if (label[f.neighbour[k]] == unset && (broken.empty() || !broken[k])) {
          label[f.neighbour[k]] = c;
          stack.push_back(f.neighbour[k]);
        }
    }
  }
  return label;
}

}  // namespace peribeam::pd
