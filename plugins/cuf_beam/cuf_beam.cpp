#include "plugins/cuf_beam/cuf_beam.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/build_context.hpp"
#include "core/error.hpp"
#include "core/model.hpp"
#include "geometry/quadrature.hpp"

namespace peribeam::cuf {

namespace {

std::string point_text(const Vec3& x) {
  std::ostringstream o;
  o << "(" << x[0] << ", " << x[1] << ", " << x[2] << ")";
  return o.str();
}

/// Lagrange cell functions and their x/z derivatives at reference point (ξ, η).
void cell_values(const SectionMesh& mesh, int cell, double xi, double eta, ExpansionValues& v) {
  Eigen::VectorXd dxi, deta;
  quad_shape(mesh.order, xi, eta, v.f, dxi, deta);
  const auto& ids = mesh.cells[cell];
  Eigen::Matrix2d j = Eigen::Matrix2d::Zero();  // [∂x/∂ξ ∂x/∂η; ∂z/∂ξ ∂z/∂η]
  for (std::size_t k = 0; k < ids.size(); ++k) {
    j.col(0) += dxi[k] * mesh.nodes[ids[k]];
    j.col(1) += deta[k] * mesh.nodes[ids[k]];
  }
  const Eigen::Matrix2d jit = j.inverse().transpose();  // (∂/∂x, ∂/∂z) = J⁻ᵀ (∂/∂ξ, ∂/∂η)
  v.fx = jit(0, 0) * dxi + jit(0, 1) * deta;
  v.fz = jit(1, 0) * dxi + jit(1, 1) * deta;
}

double cell_jacobian(const SectionMesh& mesh, int cell, double xi, double eta) {
  Eigen::VectorXd n, dxi, deta;
  quad_shape(mesh.order, xi, eta, n, dxi, deta);
  Eigen::Vector2d tx = Eigen::Vector2d::Zero(), te = Eigen::Vector2d::Zero();
  const auto& ids = mesh.cells[cell];
  for (std::size_t k = 0; k < ids.size(); ++k) tx += dxi[k] * mesh.nodes[ids[k]], te += deta[k] * mesh.nodes[ids[k]];
  return tx[0] * te[1] - tx[1] * te[0];
}

}  // namespace

CufBeam::CufBeam(std::shared_ptr<const SectionMesh> mesh, const Material& material, BeamOptions options)
    : mesh_(std::move(mesh)), opt_(std::move(options)) {
  const SectionMesh& m = *mesh_;
  if (m.cells.empty()) throw InputError("the section has no cells");
  if (!(opt_.to > opt_.from)) throw InputError("the beam axis needs to > from");
  if (opt_.elements < 1) throw InputError("the beam needs at least one element");
  if (opt_.element_order < 1 || opt_.element_order > 3) throw InputError("beam elements are B2, B3 or B4");
  const int p = opt_.element_order;
  const double le = (opt_.to - opt_.from) / opt_.elements;

  // Material slots: 0 = the body's material, then one per distinct part material.
  std::vector<const Material*> slots{&material};
  cell_material_.assign(m.cells.size(), 0);
  for (std::size_t c = 0; c < m.cells.size(); ++c) {
    const auto part = static_cast<std::size_t>(m.cell_part[c]);
    const Material* pm = part < opt_.part_material.size() ? opt_.part_material[part] : nullptr;
    if (!pm) continue;
    auto it = std::find(slots.begin(), slots.end(), pm);
    if (it == slots.end()) it = slots.insert(slots.end(), pm);
    cell_material_[c] = static_cast<int>(it - slots.begin());
  }
  materials_ = slots;
  for (const Material* mat : slots) {
    Mat6 c = mat->stiffness();
    if (opt_.expansion == ExpansionKind::taylor && opt_.poisson_correction) {
      // Normal stresses decoupled (σ_ii = E ε_ii): the axial stress no longer feels the transverse
      // normal strains that a low-order expansion cannot make vary over the section.
      const double e = mat->youngs_modulus();
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) c(i, j) = i == j ? e : 0.0;
    }
    c_.push_back(c);
    q_.push_back(constitutive_blocks(c));
  }

  // Expansion.
  if (opt_.expansion == ExpansionKind::taylor) {
    Eigen::Vector2d lo = m.nodes[0], hi = lo;
    for (const auto& n : m.nodes) lo = lo.cwiseMin(n), hi = hi.cwiseMax(n);
    const SectionProperties props = compute_properties(m);
    const double scale = 0.5 * std::max(hi[0] - lo[0], hi[1] - lo[1]);
    taylor_ = std::make_unique<TaylorBasis>(opt_.taylor_order, props.centroid[0], props.centroid[1], scale);
    terms_ = taylor_->terms();
  } else {
    terms_ = static_cast<int>(m.nodes.size());
  }

  // Active cells per element (variable section).
  active_.assign(opt_.elements, {});
  for (auto& a : active_)
    for (int c = 0; c < static_cast<int>(m.cells.size()); ++c) a.push_back(c);
  const double tol = 1e-9 * (std::abs(opt_.from) + std::abs(opt_.to) + le);
  auto on_boundary = [&](double y) {
    const double s = (y - opt_.from) / le;
    return std::abs(s - std::round(s)) * le <= tol && s > -0.5 && s < opt_.elements + 0.5;
  };
  for (const Removal& r : opt_.removals) {
    if (!(r.to > r.from)) throw InputError("a removed span needs to > from");
    if (!on_boundary(r.from) || !on_boundary(r.to)) {
      std::ostringstream o;
      o << "the removed span [" << r.from << ", " << r.to << "] must start and end on element boundaries (every "
        << le << " from y = " << opt_.from << ")";
      throw InputError(o.str());
    }
    const int e0 = static_cast<int>(std::lround((r.from - opt_.from) / le));
    const int e1 = static_cast<int>(std::lround((r.to - opt_.from) / le));
    for (int e = e0; e < e1; ++e) {
      auto& a = active_[e];
      a.erase(std::remove_if(a.begin(), a.end(),
                             [&](int c) {
                               return std::find(r.parts.begin(), r.parts.end(), m.cell_part[c]) != r.parts.end();
                             }),
              a.end());
    }
  }

  kinematic_only_.assign(opt_.elements, 0);
  for (const auto& [from, to] : opt_.kinematic_only) {
    if (!(to > from) || !on_boundary(from) || !on_boundary(to)) {
      std::ostringstream o;
      o << "the kinematic_only span [" << from << ", " << to << "] must be non-empty and start and end on element "
        << "boundaries (every " << le << " from y = " << opt_.from << ")";
      throw InputError(o.str());
    }
    for (long e = std::lround((from - opt_.from) / le); e < std::lround((to - opt_.from) / le); ++e) kinematic_only_[e] = 1;
  }

  // Body nodes: the (beam node, term) pairs some kept element uses.
  const int n_beam_nodes = opt_.elements * p + 1;
  node_of_pair_.assign(static_cast<std::size_t>(n_beam_nodes) * terms_, -1);
  std::vector<char> used(node_of_pair_.size(), 0);
  for (int e = 0; e < opt_.elements; ++e) {
    if (active_[e].empty()) continue;
    for (int jl = 0; jl <= p; ++jl) {
      const int i = e * p + jl;
      if (opt_.expansion == ExpansionKind::taylor) {
        for (int t = 0; t < terms_; ++t) used[static_cast<std::size_t>(i) * terms_ + t] = 1;
      } else {
        for (int c : active_[e])
          for (int t : m.cells[c]) used[static_cast<std::size_t>(i) * terms_ + t] = 1;
      }
    }
  }
  for (std::size_t k = 0; k < used.size(); ++k)
    if (used[k]) {
      node_of_pair_[k] = static_cast<long>(node_pairs_.size());
      node_pairs_.emplace_back(static_cast<int>(k / terms_), static_cast<int>(k % terms_));
    }
  if (node_pairs_.empty()) throw InputError("every element of the beam has all its section parts removed");

  // Section nuclei, computed once: per cell (LE), per active cell set (TE).
  axial_ = axial_integrals(p, le, opt_.integration);
  axial_mass_ = axial_integrals(p, le, AxialIntegration::full)[0];  // kind 0: N_j N_i
  ExpansionValues v;
  if (opt_.expansion == ExpansionKind::lagrange) {
    const GaussRule g = gauss_legendre(m.order + 2);
    le_section_.reserve(m.cells.size());
    for (int c = 0; c < static_cast<int>(m.cells.size()); ++c) {
      NineMatrices s = zero_nine(m.nodes_per_cell());
      for (std::size_t a = 0; a < g.x.size(); ++a)
        for (std::size_t b = 0; b < g.x.size(); ++b) {
          cell_values(m, c, g.x[a], g.x[b], v);
          accumulate_section(v, g.w[a] * g.w[b] * cell_jacobian(m, c, g.x[a], g.x[b]), s);
        }
      le_section_.push_back(std::move(s));
    }
  } else {
    // Products of order-N monomials on order-p cells: N + p + 1 points per direction integrate
    // them exactly on straight-sided cells.
    const GaussRule g = gauss_legendre(opt_.taylor_order + m.order + 1);
    std::vector<NineMatrices> per_cell;
    per_cell.reserve(m.cells.size());
    for (int c = 0; c < static_cast<int>(m.cells.size()); ++c) {
      NineMatrices s = zero_nine(terms_);
      for (std::size_t a = 0; a < g.x.size(); ++a)
        for (std::size_t b = 0; b < g.x.size(); ++b) {
          const Eigen::Vector2d x = cell_point(m, c, g.x[a], g.x[b]);
          taylor_->eval(x[0], x[1], v);
          accumulate_section(v, g.w[a] * g.w[b] * cell_jacobian(m, c, g.x[a], g.x[b]), s);
        }
      per_cell.push_back(std::move(s));
    }
    for (int e = 0; e < opt_.elements; ++e) {
      if (active_[e].empty() || te_section_.count(active_[e])) continue;
      std::vector<std::pair<int, NineMatrices>> by_material;
      for (int c : active_[e]) {
        auto it = std::find_if(by_material.begin(), by_material.end(),
                               [&](const auto& bm) { return bm.first == cell_material_[c]; });
        if (it == by_material.end()) it = by_material.insert(by_material.end(), {cell_material_[c], zero_nine(terms_)});
        for (int k = 0; k < 9; ++k) it->second[k] += per_cell[c][k];
      }
      te_section_.emplace(active_[e], std::move(by_material));
    }
  }

  // Elements.
  for (int e = 0; e < opt_.elements; ++e) {
    if (active_[e].empty()) continue;
    if (opt_.expansion == ExpansionKind::taylor) {
      Element el{e, -1, {}, {}};
      for (const auto& [slot, nucleus] : te_section_.at(active_[e])) el.sections.emplace_back(slot, &nucleus);
      for (int jl = 0; jl <= p; ++jl)
        for (int t = 0; t < terms_; ++t) el.nodes.push_back(static_cast<std::size_t>(pair_node(e * p + jl, t)));
      elements_.push_back(std::move(el));
    } else {
      for (int c : active_[e]) {
        Element el{e, c, {}, {{cell_material_[c], &le_section_[c]}}};
        for (int jl = 0; jl <= p; ++jl)
          for (int t : m.cells[c]) el.nodes.push_back(static_cast<std::size_t>(pair_node(e * p + jl, t)));
        elements_.push_back(std::move(el));
      }
    }
  }
}

double CufBeam::node_y(int i) const {
  return opt_.from + (opt_.to - opt_.from) * i / (static_cast<double>(opt_.elements) * opt_.element_order);
}

int CufBeam::kept_elements() const {
  int n = 0;
  for (const auto& a : active_) n += a.empty() ? 0 : 1;
  return n;
}

void CufBeam::element_nodes(std::size_t e, std::vector<std::size_t>& nodes) const { nodes = elements_[e].nodes; }

void CufBeam::check_support(const std::vector<bool>& held) const {
  std::vector<char> stiff(node_pairs_.size(), 0);
  for (const Element& el : elements_)
    if (!kinematic_only_[el.beam_element])
      for (std::size_t n : el.nodes) stiff[n] = 1;
  std::size_t loose = 0, first = 0;
  for (std::size_t n = 0; n < stiff.size(); ++n)
    if (!stiff[n] && !(held[3 * n] && held[3 * n + 1] && held[3 * n + 2]) && loose++ == 0) first = n;
  if (loose)
    throw NumericalError("body '" + name() + "': " + std::to_string(loose) +
                         " node(s) lie only in kinematic_only spans (no beam stiffness there) and are neither fixed "
                         "nor tied by a coupling, the first at y = " + std::to_string(node_y(node_pairs_[first].first)) +
                         "; couple a PD block that covers the whole section over the span, or drop kinematic_only");
}

void CufBeam::element_matrix(std::size_t e, Eigen::MatrixXd& ke) const {
  const auto& sections = elements_[e].sections;
  cuf::element_matrix(q_[sections[0].first], *sections[0].second, axial_, ke);
  if (sections.size() > 1) {
    Eigen::MatrixXd part;
    for (std::size_t k = 1; k < sections.size(); ++k) {
      cuf::element_matrix(q_[sections[k].first], *sections[k].second, axial_, part);
      ke += part;
    }
  }
  if (kinematic_only_[elements_[e].beam_element]) ke.setZero();
}

void CufBeam::check_mass() const {
  for (const Material* m : materials_)
    if (!m->density())
      throw InputError("material '" + m->name() + "' of body '" + name() +
                       "' has no density (mass/length³, t/mm³ with mm, N, MPa): a mass matrix needs one");
}

void CufBeam::mass_element_matrix(std::size_t e, Eigen::MatrixXd& me) const {
  const Element& el = elements_[e];
  const Eigen::Index nb = axial_mass_.rows();
  const Eigen::Index m = static_cast<Eigen::Index>(el.nodes.size()) / nb;
  me.setZero(3 * nb * m, 3 * nb * m);
  if (kinematic_only_[el.beam_element]) return;
  // ∫ F_s F_τ dA is the section integral of kind (1, 1) (D_1 F = F) that the stiffness uses too.
  for (const auto& [slot, nucleus] : el.sections) {
    const double rho = *materials_[static_cast<std::size_t>(slot)]->density();
    const Eigen::MatrixXd& ff = (*nucleus)[4];
    for (Eigen::Index j = 0; j < nb; ++j)
      for (Eigen::Index i = 0; i < nb; ++i)
        for (Eigen::Index sr = 0; sr < m; ++sr)
          for (Eigen::Index tau = 0; tau < m; ++tau) {
            const double v = rho * ff(sr, tau) * axial_mass_(j, i);
            for (int c = 0; c < 3; ++c) me(3 * (j * m + sr) + c, 3 * (i * m + tau) + c) += v;
          }
  }
}

Eigen::VectorXd CufBeam::rigid_translation(int axis) const {
  if (opt_.expansion == ExpansionKind::lagrange) return Body::rigid_translation(axis);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dof_count()));
  for (std::size_t k = 0; k < node_pairs_.size(); ++k)
    if (node_pairs_[k].second == 0) r[static_cast<Eigen::Index>(3 * k + axis)] = 1;  // term 0: x̂⁰ẑ⁰ = 1
  return r;
}

bool CufBeam::evaluate(int e, double x, double z, double tol, Evaluated& out) const {
  const CellPoint cp = locate(*mesh_, Eigen::Vector2d(x, z), tol, active_[e]);
  if (cp.cell < 0) return false;
  out.cell = cp.cell;
  if (opt_.expansion == ExpansionKind::taylor) {
    taylor_->eval(x, z, out.v);
    out.terms.resize(terms_);
    for (int t = 0; t < terms_; ++t) out.terms[t] = t;
  } else {
    cell_values(*mesh_, cp.cell, cp.xi, cp.eta, out.v);
    out.terms = mesh_->cells[cp.cell];
  }
  return true;
}

int CufBeam::element_of(double y, double x, double z, double tol) const {
  const double le = (opt_.to - opt_.from) / opt_.elements;
  if (y < opt_.from - tol || y > opt_.to + tol) return -1;
  const int guess = std::clamp(static_cast<int>(std::floor((y - opt_.from) / le)), 0, opt_.elements - 1);
  Evaluated scratch;
  for (int e : {guess, guess - 1, guess + 1}) {
    if (e < 0 || e >= opt_.elements || active_[e].empty()) continue;
    const double y0 = opt_.from + e * le;
    if (y < y0 - tol || y > y0 + le + tol) continue;
    if (locate(*mesh_, Eigen::Vector2d(x, z), tol, active_[e]).cell >= 0) return e;
  }
  return -1;
}

bool CufBeam::contains(const Vec3& x, double tol) const { return element_of(x[1], x[0], x[2], tol) >= 0; }

CufBeam::AxialPoint CufBeam::axial_point(const Vec3& x) const {
  const double tol = 1e-9 * (1 + x.norm());
  AxialPoint a;
  a.element = element_of(x[1], x[0], x[2], tol);
  if (a.element < 0) throw InputError("point " + point_text(x) + " is outside beam '" + name() + "'");
  evaluate(a.element, x[0], x[2], tol, a.section);
  const double le = (opt_.to - opt_.from) / opt_.elements;
  const double xi = std::clamp(2 * (x[1] - (opt_.from + a.element * le)) / le - 1, -1.0, 1.0);
  lagrange_1d(opt_.element_order, xi, a.n, a.dn);
  for (int j = 0; j <= opt_.element_order; ++j) a.dn[j] *= 2 / le;  // d/dy
  return a;
}

Basis CufBeam::basis_at(const Vec3& x) const {
  const AxialPoint a = axial_point(x);
  const int p = opt_.element_order;
  Basis b;
  for (int jl = 0; jl <= p; ++jl)
    for (std::size_t k = 0; k < a.section.terms.size(); ++k) {
      const double w = a.n[jl] * a.section.v.f[static_cast<Eigen::Index>(k)];
      if (w == 0) continue;
      const long node = pair_node(a.element * p + jl, a.section.terms[k]);
      for (int c = 0; c < 3; ++c) b[c].push_back({static_cast<std::size_t>(3 * node + c), w});
    }
  return b;
}

Sample CufBeam::sample(const Vec3& x, std::span<const double> u) const {
  const AxialPoint a = axial_point(x);
  const int p = opt_.element_order;
  const ExpansionValues& v = a.section.v;
  Sample s;
  Vec6 eps = Vec6::Zero();
  const Eigen::Matrix<double, 6, 3> p0 = selector(0), p1 = selector(1), p2 = selector(2);
  for (int jl = 0; jl <= p; ++jl)
    for (std::size_t k = 0; k < a.section.terms.size(); ++k) {
      const Eigen::Index kk = static_cast<Eigen::Index>(k);
      const long node = pair_node(a.element * p + jl, a.section.terms[k]);
      const Eigen::Vector3d un(u[3 * node], u[3 * node + 1], u[3 * node + 2]);
      s.displacement += a.n[jl] * v.f[kk] * un;
      eps += p0 * (v.fx[kk] * a.n[jl] * un) + p1 * (v.f[kk] * a.dn[jl] * un) + p2 * (v.fz[kk] * a.n[jl] * un);
    }
  s.strain = eps;
  s.stress = c_[a.section.cell >= 0 ? cell_material_[a.section.cell] : 0] * eps;
  return s;
}

std::vector<std::size_t> CufBeam::dofs_in(const Region& region, std::array<bool, 3> comps) const {
  const bool section_bounded = std::isfinite(region.bounds[0][0]) || std::isfinite(region.bounds[0][1]) ||
                               std::isfinite(region.bounds[2][0]) || std::isfinite(region.bounds[2][1]);
  if (section_bounded && opt_.expansion == ExpansionKind::taylor)
    throw InputError("beam '" + name() +
                     "' has a Taylor expansion, whose terms belong to whole sections: select by y only");
  const double tol = 1e-9 * (1 + std::abs(opt_.from) + std::abs(opt_.to));
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < node_pairs_.size(); ++k) {
    const auto [i, t] = node_pairs_[k];
    Vec3 x(0, node_y(i), 0);
    if (opt_.expansion == ExpansionKind::lagrange) x = Vec3(mesh_->nodes[t][0], node_y(i), mesh_->nodes[t][1]);
    Region r = region;
    if (!section_bounded) r.bounds[0] = r.bounds[2] = {-Region::inf, Region::inf};
    if (!r.contains(x, tol)) continue;
    for (int c = 0; c < 3; ++c)
      if (comps[c]) out.push_back(3 * k + c);
  }
  return out;
}

OutputMesh CufBeam::output_mesh(int axial_cells) const {
  OutputMesh out;
  const SectionMesh& m = *mesh_;
  const bool quadratic = m.order == 2;
  const int a_cells = std::max(axial_cells, 1);
  const int per_element = quadratic ? 2 * a_cells : a_cells;  // axial point intervals per element
  const double le = (opt_.to - opt_.from) / opt_.elements;
  const std::size_t axial_points = static_cast<std::size_t>(opt_.elements) * per_element + 1;
  std::vector<long> id(m.nodes.size() * axial_points, -1);
  // A point is shared by every cell that meets it, so the solid is conforming where the beam is.
  auto point = [&](int node, int a) {
    long& k = id[static_cast<std::size_t>(node) * axial_points + a];
    if (k < 0) {
      k = static_cast<long>(out.points.size());
      out.points.emplace_back(m.nodes[node][0], opt_.from + a * le / per_element, m.nodes[node][1]);
    }
    return k;
  };
  // Reference axes (r, s, t) = (ξ, axial, η) map to (x, y, z) with a positive Jacobian, since the
  // section cells are counter-clockwise in (x, z).
  static constexpr int quad_order[27][3] = {
      {0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {0, 0, 2}, {2, 0, 2}, {2, 2, 2}, {0, 2, 2},  // corners
      {1, 0, 0}, {2, 1, 0}, {1, 2, 0}, {0, 1, 0}, {1, 0, 2}, {2, 1, 2}, {1, 2, 2}, {0, 1, 2},  // edges
      {0, 0, 1}, {2, 0, 1}, {2, 2, 1}, {0, 2, 1},
      {0, 1, 1}, {2, 1, 1}, {1, 0, 1}, {1, 2, 1}, {1, 1, 0}, {1, 1, 2},  // faces −r, +r, −s, +s, −t, +t
      {1, 1, 1}};
  static constexpr int lin_order[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                          {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int n1 = m.order + 1;
  for (int e = 0; e < opt_.elements; ++e)
    for (int c : active_[e]) {
      const auto& cell = m.cells[c];
      if (quadratic) {
        for (int ac = 0; ac < a_cells; ++ac) {
          std::vector<long> ids(27);
          for (int q = 0; q < 27; ++q)
            ids[q] = point(cell[quad_order[q][0] + 3 * quad_order[q][2]], e * per_element + 2 * ac + quad_order[q][1]);
          out.cell_types.push_back(OutputMesh::triquadratic_hexahedron);
          out.cells.push_back(std::move(ids));
        }
        continue;
      }
      for (int j = 0; j < m.order; ++j)
        for (int i = 0; i < m.order; ++i)
          for (int k = 0; k < per_element; ++k) {
            std::vector<long> ids(8);
            for (int q = 0; q < 8; ++q)
              ids[q] = point(cell[(i + lin_order[q][0]) + n1 * (j + lin_order[q][2])], e * per_element + k + lin_order[q][1]);
            out.cell_types.push_back(OutputMesh::hexahedron);
            out.cells.push_back(std::move(ids));
          }
    }
  const SectionProperties props = compute_properties(m);
  for (int i = 0; i <= opt_.elements * opt_.element_order; ++i)
    out.axis.emplace_back(props.centroid[0], node_y(i), props.centroid[1]);
  return out;
}

void CufBeam::describe(nlohmann::json& out) const {
  static const char* elem[] = {"", "B2", "B3", "B4"};
  static const char* cell[] = {"", "L4", "L9", "L16"};
  static const char* integ[] = {"full", "selective", "reduced"};
  if (opt_.expansion == ExpansionKind::taylor) {
    out["expansion"] = "TE-" + std::to_string(opt_.taylor_order);
    out["poisson_correction"] = opt_.poisson_correction;
  } else {
    out["expansion"] = std::string("LE (") + cell[mesh_->order] + ")";
  }
  out["expansion_terms"] = terms_;
  out["beam_element"] = elem[opt_.element_order];
  out["beam_elements"] = opt_.elements;
  out["kinematic_only_elements"] = std::count(kinematic_only_.begin(), kinematic_only_.end(), 1);
  out["beam_elements_kept"] = kept_elements();
  out["axial_integration"] = integ[static_cast<int>(opt_.integration)];
  out["section_nodes"] = mesh_->nodes.size();
  out["section_cells"] = mesh_->cells.size();
}

// ---------------------------------------------------------------------------------------------
// Loads.

namespace {

/// A beam load reduced once, at build time, to generalized forces on body-local dofs.
class GeneralizedLoad : public Load {
 public:
  void apply(ForceSink& sink) const override {
    for (const auto& [dof, v] : gen_) sink.add(*body_, dof, v);
  }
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

/// Uniform traction over a rectangular patch of a section plane y = const (the whole section when no
/// patch is given), integrated with the body's own interpolation.
class SurfaceTraction : public GeneralizedLoad {
 public:
  SurfaceTraction(const ParamSet& p, BuildContext& ctx) {
    beam(p, ctx, "surface_traction");
    const double y = p.real("y");
    const SectionMesh& m = body_->mesh();
    Eigen::Vector2d lo = m.nodes[0], hi = lo;
    for (const auto& n : m.nodes) lo = lo.cwiseMin(n), hi = hi.cwiseMax(n);
    std::array<double, 2> xr{lo[0], hi[0]}, zr{lo[1], hi[1]};
    if (p.has("patch")) {
      const ParamSet& patch = p.object("patch");
      if (patch.has("x")) xr = patch.interval("x");
      if (patch.has("z")) zr = patch.interval("z");
      if (xr[0] == xr[1] || zr[0] == zr[1]) p.fail("patch", "the patch has no area");
    }
    // Split the patch at the node coordinates inside it so that (on structured meshes) every
    // sub-rectangle lies in one cell and Gauss quadrature is exact there.
    auto cuts = [](double a, double b, const std::vector<double>& coords) {
      std::set<double> s{a, b};
      for (double c : coords)
        if (c > a && c < b) s.insert(c);
      return std::vector<double>(s.begin(), s.end());
    };
    std::vector<double> xs, zs;
    for (const auto& n : m.nodes) xs.push_back(n[0]), zs.push_back(n[1]);
    const auto cx = cuts(xr[0], xr[1], xs), cz = cuts(zr[0], zr[1], zs);
    const int order = body_->options().expansion == ExpansionKind::taylor ? body_->options().taylor_order : m.order;
    const GaussRule g = gauss_legendre(order + 2);
    double area = 0;
    std::vector<std::pair<Basis, double>> points;
    for (std::size_t a = 0; a + 1 < cx.size(); ++a)
      for (std::size_t b = 0; b + 1 < cz.size(); ++b) {
        const double hx = (cx[a + 1] - cx[a]) / 2, hz = (cz[b + 1] - cz[b]) / 2;
        for (std::size_t qa = 0; qa < g.x.size(); ++qa)
          for (std::size_t qb = 0; qb < g.x.size(); ++qb) {
            const Vec3 x(cx[a] + hx * (1 + g.x[qa]), y, cz[b] + hz * (1 + g.x[qb]));
            if (!body_->contains(x, 0.0)) continue;
            const double w = g.w[qa] * g.w[qb] * hx * hz;
            area += w;
            points.emplace_back(body_->basis_at(x), w);
          }
      }
    if (area <= 0) p.fail("patch", "the patch does not meet the section of beam '" + body_->name() + "' at y = " + std::to_string(y));
    auto f = p.vec3("total_force");
    force_ = Vec3(f[0], f[1], f[2]);
    const Vec3 t = force_ / area;
    for (const auto& [basis, w] : points)
      for (int c = 0; c < 3; ++c)
        for (const auto& term : basis[c]) gen_.emplace_back(term.dof, term.weight * w * t[c]);
  }
};

/// A force per unit length along y at a section point (x, z), over [from, to].
class LineLoad : public GeneralizedLoad {
 public:
  LineLoad(const ParamSet& p, BuildContext& ctx) {
    beam(p, ctx, "line_load");
    const auto xz = p.reals("at");
    const double y0 = p.real("from"), y1 = p.real("to");
    if (!(y1 > y0)) p.fail("to", "'to' must be greater than 'from'");
    auto q = p.vec3("force_per_length");
    const Vec3 qv(q[0], q[1], q[2]);
    force_ = qv * (y1 - y0);
    const auto& o = body_->options();
    const double le = (o.to - o.from) / o.elements;
    const GaussRule g = gauss_legendre(o.element_order + 2);
    for (int e = 0; e < o.elements; ++e) {
      const double a = std::max(y0, o.from + e * le), b = std::min(y1, o.from + (e + 1) * le);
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
};

}  // namespace

void register_plugin(Registry& reg) {
  {
    Schema s;
    s.required("section", ParamType::reference, "cross-section (a meshed section)").ref_kind = "section";
    s.required("material", ParamType::reference, "material").ref_kind = "material";
    auto& ex = s.add("expansion", ParamType::variant, "cross-section expansion: taylor (TE-N) or lagrange (LE, the section mesh's cells)");
    ex.required = true;
    auto te = std::make_shared<Schema>();
    te->optional("order", ParamType::integer, 1L, "order N of the Taylor expansion (TE-N: (N+1)(N+2)/2 terms)").in_range(1.0, 20.0);
    te->optional("poisson_correction", ParamType::choice, std::string("auto"),
                 "decoupled normal stresses against Poisson locking (auto: on for TE-1 only)")
        .choices = {"auto", "on", "off"};
    ex.variants["taylor"] = te;
    ex.variants["lagrange"] = std::make_shared<Schema>();
    auto& axis = s.add("axis", ParamType::object, "the beam axis along y and its elements");
    axis.required = true;
    axis.nested = std::make_shared<Schema>();
    axis.nested->required("from", ParamType::real, "y of the first end").with_unit("length");
    axis.nested->required("to", ParamType::real, "y of the second end").with_unit("length");
    axis.nested->optional("elements", ParamType::integer, 10L, "number of beam elements (equal lengths)").in_range(1.0, 1e6);
    axis.nested->optional("element", ParamType::choice, std::string("B4"), "beam element: B2 (linear), B3 (quadratic), B4 (cubic)")
        .choices = {"B2", "B3", "B4"};
    axis.nested->optional("integration", ParamType::choice, std::string("full"),
                          "axial integration: full, selective (reduced for all but ∫N'N'; cures shear locking of slender B2/B3) or reduced")
        .choices = {"full", "selective", "reduced"};
    auto& rm = s.optional("remove", ParamType::objects, std::vector<std::shared_ptr<ParamSet>>{},
                          "spans where section parts are absent (variable section, e.g. where a PD subdomain lies)");
    rm.nested = std::make_shared<Schema>();
    rm.nested->required("parts", ParamType::strings, "section parts or groups removed").items(1, 1000);
    rm.nested->required("from", ParamType::real, "start of the span (an element boundary)").with_unit("length");
    rm.nested->required("to", ParamType::real, "end of the span (an element boundary)").with_unit("length");
    auto& pmat = s.optional("part_materials", ParamType::objects, std::vector<std::shared_ptr<ParamSet>>{},
                            "materials of some section parts (the rest take `material`), e.g. a stiff web: "
                            "[{parts: [web], material: steel}]; later entries win");
    pmat.nested = std::make_shared<Schema>();
    pmat.nested->required("parts", ParamType::strings, "section parts or groups").items(1, 1000);
    pmat.nested->required("material", ParamType::reference, "isotropic material of those parts").ref_kind = "material";
    auto& ko = s.optional("kinematic_only", ParamType::objects, std::vector<std::shared_ptr<ParamSet>>{},
                          "spans where the beam keeps its dofs but adds no stiffness: a coupled PD block covering the "
                          "whole section there carries the load, and the beam only the coupling's kinematics (no "
                          "stiffness counted twice where beam and block overlap)");
    ko.nested = std::make_shared<Schema>();
    ko.nested->required("from", ParamType::real, "start of the span (an element boundary)").with_unit("length");
    ko.nested->required("to", ParamType::real, "end of the span (an element boundary)").with_unit("length");
    reg.add_type<Body>(
        Kind::body, "cuf_beam", "refined 1D beam (Carrera Unified Formulation) with Taylor or Lagrange expansions", s,
        [](const ParamSet& p, BuildContext& ctx) {
          auto sec = ctx.section<MeshedSection>(p, "section", "meshed section");
          const ParamSet& ex = p.object("expansion");
          const ParamSet& ax = p.object("axis");
          BeamOptions o;
          o.expansion = ex.type == "lagrange" ? ExpansionKind::lagrange : ExpansionKind::taylor;
          if (o.expansion == ExpansionKind::taylor) {
            o.taylor_order = static_cast<int>(ex.integer("order"));
            const std::string& pc = ex.string("poisson_correction");
            o.poisson_correction = pc == "on" || (pc == "auto" && o.taylor_order == 1);
          }
          o.from = ax.real("from");
          o.to = ax.real("to");
          if (!(o.to > o.from)) ax.fail("to", "'to' must be greater than 'from'");
          o.elements = static_cast<int>(ax.integer("elements"));
          const std::string& el = ax.string("element");
          o.element_order = el == "B2" ? 1 : el == "B3" ? 2 : 3;
          const std::string& in = ax.string("integration");
          o.integration = in == "selective" ? AxialIntegration::selective
                          : in == "reduced" ? AxialIntegration::reduced
                                            : AxialIntegration::full;
          for (const auto& r : p.objects("remove")) {
            Removal rem;
            for (const auto& part : r->strings("parts")) {
              auto ids = sec->mesh.parts_named(part);
              if (ids.empty()) {
                std::string all;
                for (const auto& n : sec->mesh.part_names) all += " " + n;
                for (const auto& [g, ids2] : sec->mesh.groups) all += " " + g;
                r->fail("parts", "section '" + p.string("section") + "' has no part '" + part + "' (parts:" + all + ")");
              }
              rem.parts.insert(rem.parts.end(), ids.begin(), ids.end());
            }
            rem.from = r->real("from");
            rem.to = r->real("to");
            o.removals.push_back(rem);
          }
          for (const auto& r : p.objects("kinematic_only")) o.kinematic_only.emplace_back(r->real("from"), r->real("to"));
          for (const auto& r : p.objects("part_materials")) {
            const Material& mat = ctx.material(*r, "material");
            for (const auto& part : r->strings("parts")) {
              auto ids = sec->mesh.parts_named(part);
              if (ids.empty()) r->fail("parts", "section '" + p.string("section") + "' has no part or group '" + part + "'");
              for (int id : ids) {
                if (o.part_material.size() <= static_cast<std::size_t>(id)) o.part_material.resize(id + 1, nullptr);
                o.part_material[id] = &mat;
              }
            }
          }
          auto mesh = std::shared_ptr<const SectionMesh>(sec, &sec->mesh);
          try {
            return std::make_shared<CufBeam>(mesh, ctx.material(p, "material"), o);
          } catch (const InputError& e) {
            if (!e.where().file.empty()) throw;
            p.fail("", "body '" + p.name + "': " + e.message());
          }
        });
  }
  {
    Schema s;
    s.required("body", ParamType::reference, "the beam").ref_kind = "body";
    s.required("y", ParamType::real, "the section plane y = const carrying the traction").with_unit("length");
    auto& patch = s.add("patch", ParamType::object, "rectangle of the plane: x and z ranges (absent: the whole section)");
    patch.nested = std::make_shared<Schema>();
    patch.nested->add("x", ParamType::interval, "x range [min, max]").with_unit("length");
    patch.nested->add("z", ParamType::interval, "z range [min, max]").with_unit("length");
    s.required("total_force", ParamType::vec3, "resultant force, spread uniformly over the patch area").with_unit("force");
    reg.add_type<Load>(Kind::load, "surface_traction", "uniform traction over a patch of a beam section plane", s,
                       [](const ParamSet& p, BuildContext& c) { return std::make_shared<SurfaceTraction>(p, c); });
  }
  {
    Schema s;
    s.required("body", ParamType::reference, "the beam").ref_kind = "body";
    s.required("at", ParamType::reals, "section point [x, z] of the load line").with_unit("length").items(2, 2);
    s.required("from", ParamType::real, "start of the loaded span").with_unit("length");
    s.required("to", ParamType::real, "end of the loaded span").with_unit("length");
    s.required("force_per_length", ParamType::vec3, "force per unit length").with_unit("force/length");
    reg.add_type<Load>(Kind::load, "line_load", "distributed force along the beam axis at a section point", s,
                       [](const ParamSet& p, BuildContext& c) { return std::make_shared<LineLoad>(p, c); });
  }
}

}  // namespace peribeam::cuf
