#pragma once
/// Kernels of linearized, static ordinary state-based peridynamics (docs/pd.md) as free functions
/// over arrays: neighbour search, pre-cracks, weighted volumes, surface-correction factors, the
/// family stiffness and the internal force. No scene, registry or file in here. One .cpp per job:
/// pd_families.cpp (families, pre-cracks, bond components), pd_corrections.cpp (surface
/// corrections), pd_energy.cpp (influence, weighted volumes, energy, strain, dilatation,
/// stiffness) and pd_force_flux.cpp (internal force, force across a plane).
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/body_cost.hpp"
#include "core/types.hpp"

namespace peribeam::pd {

/// Influence function ω(r) of a bond of length r in a horizon δ.
enum class Influence {
  one,               ///< ω = 1
  inverse_distance,  ///< ω = δ / r
  gaussian,          ///< ω = exp(−r²/δ²) (smooth)
};
/// ω(r) for horizon δ.
double influence(Influence kind, double r, double delta);

/// Families in CSR form, both directions stored: the bonds of particle i are k in
/// [offset[i], offset[i+1]), joining i to neighbour[k] (the family is sorted by neighbour id).
struct Families {
  std::vector<std::size_t> offset;  ///< size n + 1
  std::vector<std::uint32_t> neighbour;
  std::vector<double> beta;  ///< partial-volume factor β_ij of each bond, in [0, 1]; 0 also once the bond broke
  std::size_t particle_count() const { return offset.empty() ? 0 : offset.size() - 1; }
  std::size_t bond_count() const { return neighbour.size(); }  ///< directed bonds (twice the pairs)
};

/// Neighbour search by cell binning (cells of edge R, 27 cells per query, OpenMP over particles).
/// Without partial volumes the family is every j ≠ i with |x_j − x_i| <= δ (β = 1); with them it is
/// |ξ| <= δ + Δx/2 and β = 1 for r <= δ − Δx/2, β = (δ + Δx/2 − r)/Δx in between. Distances are
/// compared with a tolerance of 1e-9·Δx so that lattice points exactly at δ are in. With `wanted`
/// (one flag per particle) only the wanted particles get families (their neighbours may be any
/// particle); the others get none.
Families find_families(std::span<const Vec3> x, double delta, double spacing, bool partial_volumes,
                       std::span<const std::uint8_t> wanted = {});

/// A pre-crack surface: a planar polygon (vertices in order) or a set of triangles.
struct Crack {
  std::vector<std::array<Vec3, 3>> triangles;  ///< the surface as triangles (a polygon is fanned)
  std::string label;                           ///< for messages ("crack 0")
};
/// A planar convex-or-not polygon split into a triangle fan from its first vertex; throws
/// std::invalid_argument when the vertices are fewer than 3 or not coplanar (relative 1e-9).
Crack polygon_crack(const std::vector<Vec3>& vertices, std::string label);

/// True when the open segment (a, b) crosses triangle t: a and b strictly on opposite sides of its
/// plane and the crossing point inside the closed triangle. Bonds that merely touch the crack plane
/// at a particle are kept.
bool segment_crosses(const Vec3& a, const Vec3& b, const std::array<Vec3, 3>& t);

/// Removes every bond whose segment crosses a crack; returns the number of bond pairs removed.
std::size_t remove_cut_bonds(Families& f, std::span<const Vec3> x, std::span<const Crack> cracks);

/// Material and discretization of a linearized OSB-PD body: everything the kernels below read.
struct Model {
  std::span<const Vec3> x;         ///< positions (length), n
  std::span<const double> volume;  ///< V_i (length³), n
  const Families* families = nullptr;
  double delta = 1;              ///< horizon δ (length)
  double spacing = 1;            ///< grid spacing Δx (length)
  bool partial_volumes = false;  ///< the families carry partial-volume factors (see find_families)
  Influence influence = Influence::one;
  double bulk_modulus = 1;    ///< K_b = E / (3(1 − 2ν))
  double shear_modulus = 1;   ///< μ = E / (2(1 + ν))
  bool bond_based = false;    ///< drop the dilatation part (bond-based PD, ν = 1/4)
  std::vector<double> omega;  ///< ω of each directed bond
  std::vector<double> m;      ///< weighted volume m_i = Σ_j ω r² β V_j, n
  /// Surface-correction factors of each directed bond for the dilatation (G^D) and the deviatoric
  /// part (G^S); empty = 1 (no correction).
  std::vector<double> g_dilatation, g_deviatoric;
  /// Particles whose family takes the affine-exact energy (see affine_correction); empty = none.
  std::vector<std::uint8_t> affine;
};

/// Fills model.omega and model.m from the positions, volumes and families.
void weighted_volumes(Model& model);

/// Surface-correction statistics.
struct CorrectionReport {
  std::size_t particles_corrected = 0;  ///< particles with a factor off 1 by more than 1e-6
  double dilatation_min = 1, dilatation_max = 1, deviatoric_min = 1, deviatoric_max = 1;  ///< per-particle factors
};

/// Energy-based directional surface correction. For each particle i and axis k the uniaxial strain
/// u = x_k e_k gives a dilatation θ_ik and a deviatoric energy W_ik; the factors D_ik = 1/θ_ik and
/// S_ik = W_∞/W_ik (W_∞ of a complete lattice family) restore the bulk values. A bond takes the
/// ellipsoidal mean G = (Σ_k (n_k/ḡ_k)²)^(−1/2) of ḡ_k = (F_ik + F_jk)/2 for F = D and F = S, so the
/// corrected energy stays a sum of squares (K symmetric, positive semi-definite).
CorrectionReport surface_correction(Model& model);

/// Affine-exact families (surface_correction: affine). With the scalar extensions e_j of family i,
/// B_j = r_j (n_x², n_y², n_z², n_x n_y, n_x n_z, n_y n_z) (so that B_j·ε = r_j n·ε·n for
/// engineering-Voigt ε) and s_j = ω β V_j, the least-squares strain is ε̂ = M⁻¹ Σ s_j B_j e_j,
/// M = Σ s_j B_j B_jᵀ, and the family energy becomes
///   W_i = ½ ε̂ᵀ D ε̂ + (α/2) Σ_j s_j (e_j − B_j·ε̂)²,  α = 15μ/m_i, D the isotropic Voigt matrix:
/// the continuum energy of its strain plus the OSB deviatoric penalty on what is not affine. For an
/// isotropic (continuum) family this is exactly the OSB energy; on a lattice, and above all in the
/// truncated families near faces and cracks, OSB's sums misstate the energy of affine fields and
/// this does not. Forces stay along the bonds (W depends on the scalar extensions only); W is a sum
/// of squares (K symmetric, positive semi-definite, zero only for rigid motions of the family).
/// Marks every particle whose M is well conditioned (bonds resolving all six strain components);
/// the others keep the OSB energy. Returns how many were marked.
std::size_t affine_correction(Model& model);

/// Energy of particle i's family, V_i W_i, for body displacements u (3n, node-major):
///   W_i = (K_b/2) θ_i² + (15μ/(2 m_i)) Σ_j ω G^S β V_j (e_ij − θ_i r/3)²,
///   θ_i = (3/m_i) Σ_j ω G^D r β V_j e_ij,  e_ij = n·(u_j − u_i).
/// The bond-based variant keeps only (15μ/(2 m_i)) Σ_j ω G^S β V_j e_ij².
double family_energy(const Model& model, std::size_t i, std::span<const double> u);

/// Strain of particle i's family by least squares over its bonds (the correspondence deformation
/// gradient F − I = (Σ_j ω β V_j η ⊗ ξ)(Σ_j ω β V_j ξ ⊗ ξ)⁻¹, exact for affine fields; cut bonds are
/// absent, so a crack does not smear it), Voigt with engineering shear. False when the family's
/// bonds do not span 3D.
bool family_strain(const Model& model, std::size_t i, std::span<const double> u, Vec6& strain);

/// Dilatation θ_i = (3/m_i) Σ_j ω G^D r β V_j e_ij of every particle for displacements u (3n);
/// zeros for bond-based models.
std::vector<double> dilatations(const Model& model, std::span<const double> u);

/// Hessian of family_energy(i) in the node order {i, family(i)...}: a dense 3(n_f+1) square block,
///   K_i = V_i [ α Σ_j s_j a_j a_jᵀ + (K_b + α q/9) g gᵀ − α (h gᵀ + g hᵀ) ],
/// α = 15μ/m_i, s_j = ω G^S β V_j, q = Σ s_j r_j², g = Σ c_j a_j with c_j = (3/m_i) ω G^D r_j β V_j,
/// h = Σ (s_j r_j/3) a_j, a_j = ∂e_ij/∂u (n at j, −n at i). Thread-safe (no shared state).
void family_stiffness(const Model& model, std::size_t i, Eigen::MatrixXd& ke);

/// Bond-based stiffness of the bond pair (i, j) (6 × 6, nodes {i, j}): both families' terms,
/// k = ω G^S β V_i V_j (α_i + α_j) on [n; −n][n; −n]ᵀ. bond_index is the bond k of i pointing at j.
void bond_pair_stiffness(const Model& model, std::size_t i, std::size_t bond_index, Eigen::Matrix<double, 6, 6>& ke);

/// Internal force f = ∂(Σ_i V_i W_i)/∂u by force states (bond by bond, no matrix), f of size 3n.
void internal_force(const Model& model, std::span<const double> u, std::span<double> f);

/// One bond's contribution to the force carried across a plane: where the bond crosses it, and the
/// force (N) of the bond's force state on the bond's end on the positive side.
struct CutForce {
  Vec3 at;     ///< crossing point of the bond segment with the plane (length)
  Vec3 force;  ///< t·n (or −t·n) on the positive-side end; see forces_across_plane
};

/// The peridynamic force flux through the plane x[axis] = value: every bond term (of either end's
/// family) joining a particle with x[axis] > value to one with x[axis] <= value, placed where the
/// bond crosses the plane. Their sum F is the internal force K·u on the positive part, so for a body
/// in equilibrium F equals the external force on that part (loads, reactions, coupling forces) —
/// the traction ∫σ·n dA with n = +e_axis. Bond forces are parallel to the bond, so moments taken at
/// the crossing points are exact too. Per unit area this is the PD (force-state) stress on the plane.
std::vector<CutForce> forces_across_plane(const Model& model, std::span<const double> u, int axis, double value);

/// Connected components of the bond graph: label of each particle (0, 1, ...) and their count.
/// `broken` (one flag per directed bond, empty = none) leaves broken bonds out.
std::vector<std::uint32_t> bond_components(const Families& f, std::size_t& count, std::span<const std::uint8_t> broken = {});

/// Index of the bond j → i given the bond k of i pointing at j (families are sorted by neighbour).
std::size_t reverse_bond(const Families& f, std::size_t i, std::size_t k);

/// Stiffness k_b of the bond pair (i, j) along its direction: ω G^S β V_i V_j 15μ (1/m_i + 1/m_j)
/// (force/length; bond_pair_stiffness is k_b [n; −n][n; −n]ᵀ). Its energy at extension e is ½ k_b e².
double bond_pair_modulus(const Model& model, std::size_t i, std::size_t bond_index);

/// Critical stretch s_c (dimensionless) for fracture energy G_c (energy/length²) of the bond energy
/// ½ k_b e² in the continuum limit (docs/fracture.md): breaking every bond across a plane, each at
/// s_c, releases G = π ∫₀^δ g(r) r³ dr per unit area with g = 15 μ ω(r) r² s²/m, m = 4π ∫₀^δ ω r⁴ dr, so
///   s_c = sqrt(4 G_c I₄ / (15 μ I₅)),  I_k = ∫₀^δ ω(r) r^k dr;
/// ω = 1: s_c = sqrt(8 G_c/(25 μ δ)); ω = δ/r: s_c = sqrt(G_c/(3 μ δ)), Silling & Askari (2005)'s
/// sqrt(5 G_c/(9 κ δ)) at ν = 1/4.
double critical_stretch_from_fracture_energy(Influence influence, double delta, double shear_modulus,
                                             double fracture_energy);

/// The same relation on the body's own lattice (what `fracture_energy` uses, docs/fracture.md): in
/// an unbounded cubic lattice of spacing Δx (volumes Δx³, the families of find_families), breaking
/// every bond across a lattice plane at s_c releases per unit area
///   G = Σ_{ξ in the family, ξ_y > 0} (ξ_y / Δx³) · ½ k_b r² s_c²,  k_b = 2 · 15 μ ω β Δx⁶ / m,
/// m = Σ ω r² β Δx³ (every bond vector ξ = Δx·(a, b, c) within the horizon), so s_c = sqrt(G_c / (G/s_c²)).
/// It tends to critical_stretch_from_fracture_energy as δ/Δx grows.
double lattice_critical_stretch(Influence kind, double delta, double spacing, bool partial_volumes, double shear_modulus,
                                double fracture_energy);

/// Where a PD body's lattice points are, for lattice_cost: one of a box, an extrusion along y, or a
/// count.
struct LatticeShape {
  /// Lattice points per axis of a box (n_x, n_y, n_z); for an extrusion n_y is its layers, and for
  /// a count a box of about the body's proportions (for the factor's fill model).
  std::array<double, 3> extent{0, 0, 0};
  std::vector<std::array<long, 2>> section;  ///< an extrusion's points (i, k) in one layer; else empty
  double particles = 0;                      ///< > 0: a body of this many particles of unknown shape
};

/// Sizes of a PD body on a lattice, predicted without building it (core/body_cost.hpp): the family
/// offsets k ≠ 0 of find_families on the unbounded lattice (|k|Δx within δ, or δ + Δx/2 with partial
/// volumes), and the stiffness pattern they give — K couples the particles of each family (offsets
/// a − b of two family members: range 2δ; a bond-based body only its bonds), the bond part P only
/// bonded pairs. An offset k pairs Π max(0, n_a − |k_a|) points of a box, the in-layer pairs times
/// n_y − |k_y| layers of an extrusion (both exact without cracks), and every particle of a counted
/// body (interior families: an upper bound).
BodyCost lattice_cost(const LatticeShape& shape, double delta, double spacing, bool partial_volumes, bool bond_based);

}  // namespace peribeam::pd
