#include "plugins/osb_pd/pd_body.hpp"

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

namespace peribeam::pd {

namespace {

std::string id_list(const std::vector<std::size_t>& ids, std::size_t show = 8) {
  std::ostringstream o;
  for (std::size_t k = 0; k < ids.size() && k < show; ++k) o << (k ? ", " : "") << ids[k];
  if (ids.size() > show) o << ", ...";
  return o.str();
}

std::string point_text(const Vec3& x) {
  std::ostringstream o;
  o << "(" << x[0] << ", " << x[1] << ", " << x[2] << ")";
  return o.str();
}

}  // namespace

long long PdBody::key(long i, long j, long k) const {
  // 21 bits per axis, offset so that negative indices fit.
  constexpr long long off = 1LL << 20;
  return ((static_cast<long long>(i) + off) << 42) | ((static_cast<long long>(j) + off) << 21) |
         (static_cast<long long>(k) + off);
}

PdBody::PdBody(std::string name, ParticleGrid grid, PdOptions options) : grid_(std::move(grid)), opt_(std::move(options)) {
  set_name(name);
  const double dx = grid_.spacing;
  const std::string who = "PD body '" + name + "'";
  if (grid_.size() == 0)
    throw PdInputError("region", who + ": the region holds no grid point at spacing " + std::to_string(dx));
  if (opt_.horizon < dx * (1 - 1e-12))
    throw PdInputError("horizon", who + ": the horizon δ = " + std::to_string(opt_.horizon) +
                                      " is smaller than the spacing Δx = " + std::to_string(dx) +
                                      ": families would hold no particle (use δ >= Δx, typically 2 to 4 Δx)");
  if (opt_.bond_based && std::abs(opt_.poisson_ratio - 0.25) > 1e-12)
    throw PdInputError("material", who + ": bond-based PD has ν = 1/4 fixed, the material has ν = " +
                                       std::to_string(opt_.poisson_ratio) + " (use type osb_pd)");
  for (std::size_t p = 0; p < grid_.size(); ++p) {
    const auto& ix = grid_.index[p];
    by_index_[key(ix[0], ix[1], ix[2])] = static_cast<std::uint32_t>(p);
  }

  if (opt_.ranks > 1) share_out();
  const auto t0 = std::chrono::steady_clock::now();
  families_ = find_families(grid_.positions, opt_.horizon, dx, opt_.partial_volumes, needed_);
  search_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<std::size_t> had_bonds(grid_.size());
  for (std::size_t i = 0; i < grid_.size(); ++i) had_bonds[i] = families_.offset[i + 1] - families_.offset[i];
  bonds_cut_ = remove_cut_bonds(families_, grid_.positions, opt_.cracks);

  // Guards: no particle may be left without bonds, or with bonds in fewer than three directions
  // (it could then move without resistance and the system would be singular).
  // Shared out, each process checks the particles it owns.
  std::vector<std::size_t> lonely, flat;
  for (std::size_t i = 0; i < grid_.size(); ++i) {
    if (opt_.ranks > 1 && node_owner(i) != opt_.rank) continue;
    const std::size_t b0 = families_.offset[i], b1 = families_.offset[i + 1];
    if (b0 == b1) {
      lonely.push_back(i);
      continue;
    }
    Eigen::Matrix3d t = Eigen::Matrix3d::Zero();
    for (std::size_t k = b0; k < b1; ++k) {
      const Vec3 n = (grid_.positions[families_.neighbour[k]] - grid_.positions[i]).normalized();
      t += n * n.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(t, Eigen::EigenvaluesOnly);
    if (es.eigenvalues()[0] <= 1e-9 * es.eigenvalues()[2]) flat.push_back(i);
  }
  if (!lonely.empty()) {
    bool by_crack = false;
    for (std::size_t i : lonely) by_crack = by_crack || had_bonds[i] > 0;
    throw PdInputError(by_crack ? "cracks" : "region",
                       who + ": " + std::to_string(lonely.size()) + " particle(s) have no bonds" +
                           (by_crack ? " once the cracks are cut" : " (isolated from the rest by more than δ)") + ": ids " +
                           id_list(lonely) + ", the first at " + point_text(grid_.positions[lonely[0]]));
  }
  if (!flat.empty())
    throw PdInputError(opt_.cracks.empty() ? "region" : "cracks",
                       who + ": " + std::to_string(flat.size()) +
                           " particle(s) have bonds in fewer than three independent directions (a sliver thinner than "
                           "the horizon allows): ids " +
                           id_list(flat) + ", the first at " + point_text(grid_.positions[flat[0]]) +
                           "; increase the horizon or refine the spacing");

  model_.x = grid_.positions;
  model_.volume = grid_.volumes;
  model_.families = &families_;
  model_.delta = opt_.horizon;
  model_.spacing = dx;
  model_.partial_volumes = opt_.partial_volumes;
  model_.influence = opt_.influence;
  model_.bond_based = opt_.bond_based;
  const double e = opt_.youngs_modulus, nu = opt_.poisson_ratio;
  model_.bulk_modulus = e / (3 * (1 - 2 * nu));
  model_.shear_modulus = e / (2 * (1 + nu));
  weighted_volumes(model_);
  if (opt_.surface_correction) correction_ = surface_correction(model_);
  if (opt_.affine_correction && !opt_.bond_based) affine_particles_ = affine_correction(model_);
  component_ = bond_components(families_, components_);
  // Bond pairs: the elements of bond-based bodies, and of the preconditioner operator P that only
  // cg/bond_factor assembles (16 bytes per pair: 15 MB on the seed's block).
  // Shared out: the pairs of two particles with families (every pair on an owned particle's row).
  for (std::size_t i = 0; i < grid_.size(); ++i)
    for (std::size_t k = families_.offset[i]; k < families_.offset[i + 1]; ++k) {
      const std::size_t j = families_.neighbour[k];
      if (j > i && node_needed(j)) pairs_.emplace_back(static_cast<std::uint32_t>(i), k);
    }
  if (can_fail()) {
    if (!(*opt_.critical_stretch > 0))
      throw PdInputError("critical_stretch", who + ": the critical stretch must be positive");
    if (opt_.affine_correction)
      throw PdInputError("surface_correction",
                         who +
                             ": bond failure is not available with surface_correction: affine (a family that loses "
                             "bonds may no longer resolve its least-squares strain); use none or energy");
    const std::size_t n = grid_.size();
    may_fail_.assign(n, 1);
    near_protected_.assign(n, 0);
    tied_.assign(n, 0);
    broken_.assign(families_.bond_count(), 0);
    bond_volume0_.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = families_.offset[i]; k < families_.offset[i + 1]; ++k)
        bond_volume0_[i] += families_.beta[k] * grid_.volumes[families_.neighbour[k]];
    for (const Region& z : opt_.no_fail)
      for (std::size_t p : particles_in(z, 1e-9 * dx)) may_fail_[p] = 0;
  }
}

void PdBody::share_out() {
  const std::size_t n = grid_.size();
  const auto r = static_cast<std::size_t>(opt_.rank), size = static_cast<std::size_t>(opt_.ranks);
  const std::size_t first = n * r / size, last = n * (r + 1) / size;
  const double reach = opt_.partial_volumes ? opt_.horizon + 0.5 * grid_.spacing : opt_.horizon;
  const double grow = 2 * reach + 1e-9 * grid_.spacing;
  Vec3 lo = Vec3::Constant(Region::inf), hi = Vec3::Constant(-Region::inf);
  for (std::size_t p = first; p < last; ++p) {
    lo = lo.cwiseMin(grid_.positions[p]);
    hi = hi.cwiseMax(grid_.positions[p]);
  }
  lo.array() -= grow;
  hi.array() += grow;
  needed_.assign(n, 0);
  for (std::size_t p = 0; p < n; ++p) {
    const Vec3& x = grid_.positions[p];
    needed_[p] = (x.array() >= lo.array()).all() && (x.array() <= hi.array()).all();
  }
}

int PdBody::node_owner(std::size_t p) const {
  if (opt_.ranks <= 1) return 0;
  // The range of rank r is [n r / R, n (r + 1) / R): p is in the last one that starts at or before it.
  const auto size = static_cast<std::size_t>(opt_.ranks);
  return static_cast<int>(((p + 1) * size - 1) / grid_.size());
}

const PdBody& PdBody::whole() const {
  if (opt_.ranks <= 1) return *this;
  if (!whole_) {
    PdOptions o = opt_;
    o.rank = 0;
    o.ranks = 1;
    whole_ = std::make_unique<const PdBody>(name(), grid_, std::move(o));
  }
  return *whole_;
}

std::pair<std::size_t, std::size_t> PdBody::bond_ends(std::size_t bond) const {
  return {pairs_[bond].first, families_.neighbour[pairs_[bond].second]};
}

void PdBody::bond_elements(std::size_t bond, std::vector<std::size_t>& elements) const {
  if (opt_.bond_based) {
    elements.assign(1, bond);
    return;
  }
  const auto [i, j] = bond_ends(bond);
  elements.assign({i, j});
}

void PdBody::protect_nodes(std::span<const std::size_t> nodes) {
  if (!can_fail()) return;
  for (std::size_t p : nodes) {
    protected_count_ += tied_[p] ? 0 : 1;
    tied_[p] = 1;
    may_fail_[p] = 0;
    near_protected_[p] = 1;
    for (std::size_t k = families_.offset[p]; k < families_.offset[p + 1]; ++k) near_protected_[families_.neighbour[k]] = 1;
  }
}

bool PdBody::near_protected(std::size_t bond) const {
  if (!can_fail()) return false;
  const auto [i, j] = bond_ends(bond);
  return near_protected_[i] || near_protected_[j];
}

std::size_t PdBody::no_fail_particles() const {
  std::size_t count = 0;
  for (std::size_t z = 0; z < opt_.no_fail.size(); ++z) count += particles_in(opt_.no_fail[z], 1e-9 * grid_.spacing).size();
  return count;
}

void PdBody::stretch_ratios(std::span<const double> u, std::vector<double>& ratio) const {
  ratio.assign(pairs_.size(), 0.0);
  if (!can_fail()) return;
  const double sc = *opt_.critical_stretch;
  const long np = static_cast<long>(pairs_.size());
#pragma omp parallel for schedule(static) if (np > 100000)
  for (long b = 0; b < np; ++b) {
    const auto [i, k] = pairs_[static_cast<std::size_t>(b)];
    const std::size_t j = families_.neighbour[k];
    if (broken_[k] || !may_fail_[i] || !may_fail_[j]) continue;
    const Vec3 xi = grid_.positions[j] - grid_.positions[i];
    const double r = xi.norm();
    double e = 0;
    for (int a = 0; a < 3; ++a) e += xi[a] / r * (u[3 * j + a] - u[3 * i + a]);
    ratio[static_cast<std::size_t>(b)] = e / (r * sc);
  }
}

double PdBody::break_bonds(std::span<const std::size_t> bonds) {
  if (!can_fail()) throw std::logic_error("break_bonds on a body without a failure criterion");
  const double sc = *opt_.critical_stretch;
  apply_ready_ = false;  // β changed: the matrix-free arrays must be prepared again
  double energy = 0;
  for (std::size_t b : bonds) {
    const auto [i, k] = pairs_[b];
    if (broken_[k]) continue;
    const std::size_t j = families_.neighbour[k];
    const double r = (grid_.positions[j] - grid_.positions[i]).norm();
    energy += 0.5 * bond_pair_modulus(model_, i, k) * (sc * r) * (sc * r);
    const std::size_t back = reverse_bond(families_, i, k);
    broken_[k] = broken_[back] = 1;
    families_.beta[k] = families_.beta[back] = 0;
    ++broken_count_;
  }
  // Pieces the broken bonds cut loose are found by check_support.
  component_ = bond_components(families_, components_, broken_);
  return energy;
}

std::vector<double> PdBody::damage() const {
  std::vector<double> phi(grid_.size(), 0.0);
  if (!can_fail()) return phi;
  for (std::size_t i = 0; i < grid_.size(); ++i) {
    double intact = 0;
    for (std::size_t k = families_.offset[i]; k < families_.offset[i + 1]; ++k)
      intact += families_.beta[k] * grid_.volumes[families_.neighbour[k]];
    phi[i] = bond_volume0_[i] > 0 ? 1.0 - intact / bond_volume0_[i] : 0.0;
  }
  return phi;
}

void PdBody::element_nodes(std::size_t e, std::vector<std::size_t>& nodes) const {
  nodes.clear();
  if (opt_.bond_based) return preconditioner_element_nodes(e, nodes);
  nodes.push_back(e);
  for (std::size_t k = families_.offset[e]; k < families_.offset[e + 1]; ++k) nodes.push_back(families_.neighbour[k]);
}

void PdBody::apply_stiffness(std::span<const double> u, std::span<double> f) const {
  if (u.size() != dof_count() || f.size() != dof_count())
    throw std::logic_error("apply_stiffness: vectors of the wrong size for body '" + name() + "'");
  if (!apply_ready_) {
    prepare_stiffness_apply(model_, apply_);
    apply_ready_ = true;
  }
  pd::apply_stiffness(model_, apply_, u, f);
}

void PdBody::element_matrix(std::size_t e, Eigen::MatrixXd& ke) const {
  if (opt_.bond_based) return preconditioner_element_matrix(e, ke);
  if (families_.offset[e + 1] == families_.offset[e]) {  // not built on this process (shared out)
    ke.setZero(3, 3);
    return;
  }
  family_stiffness(model_, e, ke);
}

void PdBody::preconditioner_element_nodes(std::size_t e, std::vector<std::size_t>& nodes) const {
  nodes.assign({pairs_[e].first, families_.neighbour[pairs_[e].second]});
}

void PdBody::preconditioner_element_matrix(std::size_t e, Eigen::MatrixXd& ke) const {
  Eigen::Matrix<double, 6, 6> k6;
  bond_pair_stiffness(model_, pairs_[e].first, pairs_[e].second, k6);
  ke = k6;
}

long PdBody::particle_at(const Vec3& x, double tol) const {
  const double dx = grid_.spacing;
  const Vec3 s = (x - grid_.origin) / dx;
  const long ci = std::lround(s[0]), cj = std::lround(s[1]), ck = std::lround(s[2]);
  long best = -1;
  double best_d = Region::inf;
  // The rounded index is the nearest grid point; its neighbours matter only for points on a cell face.
  for (long a = -1; a <= 1; ++a)
    for (long b = -1; b <= 1; ++b)
      for (long c = -1; c <= 1; ++c) {
        auto it = by_index_.find(key(ci + a, cj + b, ck + c));
        if (it == by_index_.end()) continue;
        const Vec3 d = x - grid_.positions[it->second];
        if (d.cwiseAbs().maxCoeff() > 0.5 * dx + tol) continue;
        if (d.norm() < best_d) best_d = d.norm(), best = it->second;
      }
  return best;
}

void PdBody::check_mass() const {
  if (!opt_.density)
    throw InputError("material '" + opt_.material + "' of body '" + name() +
                     "' has no density (mass/length³, t/mm³ with mm, N, MPa): a mass matrix needs one");
}

void PdBody::mass_element_matrix(std::size_t e, Eigen::MatrixXd& me) const {
  me = (*opt_.density * grid_.volumes[e]) * Eigen::MatrixXd::Identity(3, 3);
}

bool PdBody::contains(const Vec3& x, double tol) const { return particle_at(x, tol) >= 0; }

Basis PdBody::basis_at(const Vec3& x) const {
  const long p = particle_at(x, 1e-9 * grid_.spacing);
  if (p < 0) throw InputError("point " + point_text(x) + " is not in a particle cell of PD body '" + name() + "'");
  Basis b;
  for (int c = 0; c < 3; ++c) b[c].push_back({3 * static_cast<std::size_t>(p) + c, 1.0});
  return b;
}

std::vector<std::size_t> PdBody::dofs_in(const Region& region, std::array<bool, 3> comps) const {
  std::vector<std::size_t> out;
  for (std::size_t p : particles_in(region, 1e-9 * grid_.spacing))
    for (int c = 0; c < 3; ++c)
      if (comps[c]) out.push_back(3 * p + c);
  return out;
}

Sample PdBody::sample(const Vec3& x, std::span<const double> u) const {
  if (opt_.ranks > 1) return whole().sample(x, u);
  Sample s;
  Basis b = basis_at(x);
  for (int c = 0; c < 3; ++c)
    for (const auto& t : b[c]) s.displacement[c] += t.weight * u[t.dof];
  // Strain of the particle's family (least squares), stress by the local isotropic law with the
  // body's moduli: what a probe, a file or a stress-continuity check compares with the beam.
  const std::size_t p = b[0].front().dof / 3;
  Vec6 e;
  if (family_strain(model_, p, u, e)) {
    const double mu = model_.shear_modulus, lambda = model_.bulk_modulus - 2 * mu / 3;
    Vec6 sig;
    const double tr = e[0] + e[1] + e[2];
    for (int a = 0; a < 3; ++a) sig[a] = lambda * tr + 2 * mu * e[a], sig[a + 3] = mu * e[a + 3];
    s.strain = e;
    s.stress = sig;
  }
  return s;
}

void PdBody::describe(nlohmann::json& out) const {
  if (opt_.ranks > 1) return whole().describe(out);
  const std::size_t n = grid_.size();
  std::size_t fmin = static_cast<std::size_t>(-1), fmax = 0;
  double mmin = Region::inf, mmax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t s = families_.offset[i + 1] - families_.offset[i];
    fmin = std::min(fmin, s), fmax = std::max(fmax, s);
    mmin = std::min(mmin, model_.m[i]), mmax = std::max(mmax, model_.m[i]);
  }
  const char* infl[] = {"one", "inverse_distance", "gaussian"};
  out["model"] = opt_.bond_based ? "bond_based" : "ordinary_state_based";
  out["particles"] = n;
  out["bonds"] = families_.bond_count() / 2;
  out["spacing"] = grid_.spacing;
  out["horizon"] = opt_.horizon;
  out["horizon_factor"] = opt_.horizon / grid_.spacing;
  out["influence"] = infl[static_cast<int>(opt_.influence)];
  out["partial_volumes"] = opt_.partial_volumes;
  out["family_size"] = {{"min", fmin}, {"max", fmax}, {"mean", n ? double(families_.bond_count()) / double(n) : 0.0}};
  out["weighted_volume"] = {{"min", mmin}, {"max", mmax}};
  out["volume"] = n * grid_.volumes[0];
  out["pieces"] = components_;
  out["cracks"] = {{"count", opt_.cracks.size()}, {"bonds_cut", bonds_cut_}};
  out["neighbour_search_seconds"] = search_seconds_;
  out["bulk_modulus"] = model_.bulk_modulus;
  out["shear_modulus"] = model_.shear_modulus;
  if (opt_.surface_correction)
    out["surface_correction"] = {{"type", "energy"},
                                 {"particles_corrected", correction_.particles_corrected},
                                 {"dilatation_factor", {correction_.dilatation_min, correction_.dilatation_max}},
                                 {"deviatoric_factor", {correction_.deviatoric_min, correction_.deviatoric_max}}};
  else if (opt_.affine_correction)
    out["surface_correction"] = {{"type", "affine"}, {"particles_corrected", affine_particles_}};
  else out["surface_correction"] = {{"type", "none"}};
  if (can_fail()) {
    nlohmann::json& f = out["failure"];
    f["critical_stretch"] = *opt_.critical_stretch;
    if (opt_.fracture_energy) f["fracture_energy"] = *opt_.fracture_energy;
    f["no_fail_boxes"] = opt_.no_fail.size();
    f["no_fail_particles"] = no_fail_particles();
    f["protected_particles"] = protected_count_;
    f["bonds_broken"] = broken_count_;
  }
}

std::vector<std::pair<std::string, std::vector<double>>> PdBody::particle_state_fields(std::span<const double> u) const {
  if (opt_.ranks > 1) return whole().particle_state_fields(u);
  return {{"dilatation", dilatations(model_, u)}};
}

std::vector<std::pair<std::string, std::vector<double>>> PdBody::particle_fields() const {
  if (opt_.ranks > 1) return whole().particle_fields();
  std::vector<double> fam(grid_.size()), piece(grid_.size());
  for (std::size_t i = 0; i < grid_.size(); ++i) {
    fam[i] = double(families_.offset[i + 1] - families_.offset[i]);
    piece[i] = component_[i];
  }
  std::vector<std::pair<std::string, std::vector<double>>> out = {{"family_size", fam},
                                                                  {"weighted_volume", model_.m},
                                                                  {"piece", piece}};
  if (can_fail()) out.emplace_back("damage", damage());
  return out;
}

void PdBody::check_support(const std::vector<bool>& held) const {
  // Shared out, rank 0 checks the whole body (the pieces need every family).
  if (opt_.ranks > 1) {
    if (opt_.rank == 0) whole().check_support(held);
    return;
  }
  // Per bond-connected piece: the held dofs must see all six rigid motions (3 translations and 3
  // rotations about the piece's centroid); a rank-deficient 6×6 normal matrix means a free motion.
  std::vector<Vec3> centroid(components_, Vec3::Zero());
  std::vector<std::size_t> count(components_, 0);
  std::vector<Vec3> lo(components_, Vec3::Constant(Region::inf)), hi(components_, Vec3::Constant(-Region::inf));
  for (std::size_t p = 0; p < grid_.size(); ++p) {
    const auto c = component_[p];
    centroid[c] += grid_.positions[p];
    ++count[c];
    lo[c] = lo[c].cwiseMin(grid_.positions[p]);
    hi[c] = hi[c].cwiseMax(grid_.positions[p]);
  }
  std::vector<Eigen::Matrix<double, 6, 6>> normal(components_, Eigen::Matrix<double, 6, 6>::Zero());
  for (std::size_t c = 0; c < components_; ++c) centroid[c] /= double(count[c]);
  for (std::size_t d = 0; d < held.size(); ++d) {
    if (!held[d]) continue;
    const std::size_t p = d / 3;
    const int a = static_cast<int>(d % 3);
    const auto c = component_[p];
    const double size = std::max((hi[c] - lo[c]).maxCoeff(), grid_.spacing);
    const Vec3 r = (grid_.positions[p] - centroid[c]) / size;
    Eigen::Matrix<double, 6, 1> row = Eigen::Matrix<double, 6, 1>::Zero();
    row[a] = 1;
    for (int w = 0; w < 3; ++w) row[3 + w] = Vec3::Unit(w).cross(r)[a];
    normal[c] += row * row.transpose();
  }
  for (std::size_t c = 0; c < components_; ++c) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(normal[c], Eigen::EigenvaluesOnly);
    int free_modes = 0;
    for (int k = 0; k < 6; ++k) free_modes += es.eigenvalues()[k] <= 1e-10 * std::max(1.0, es.eigenvalues()[5]);
    if (free_modes == 0) continue;
    std::vector<std::size_t> ids;
    for (std::size_t p = 0; p < grid_.size() && ids.size() < 9; ++p)
      if (component_[p] == c) ids.push_back(p);
    std::ostringstream o;
    o << "PD body '" << name() << "': ";
    if (components_ > 1)
      o << "piece " << c << " of " << components_ << " (the bonds, after the cracks, split the body) with " << count[c]
        << " particles (ids " << id_list(ids) << ") in the box " << point_text(lo[c]) << "–" << point_text(hi[c]);
    else o << "the body (" << count[c] << " particles)";
    o << " is held against only " << 6 - free_modes << " of its 6 rigid-body motions: the system is singular "
      << "(fix or clamp more particles of it, or check that no crack cuts it loose)";
    throw NumericalError(o.str());
  }
}

}  // namespace peribeam::pd
