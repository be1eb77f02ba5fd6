#pragma once
/// The peridynamic body (types `osb_pd` and `bond_pd`): a particle grid, its families after
/// pre-cracks, and the linearized stiffness of docs/pd.md, seen through Body and ParticleSet.
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/body.hpp"
#include "core/breakable_bonds.hpp"
#include "core/error.hpp"
#include "core/particle_set.hpp"
#include "core/process_ranks.hpp"
#include "core/stiffness_apply.hpp"
#include "geometry/particle_grid.hpp"
#include "plugins/osb_pd/pd_kernels.hpp"
#include "plugins/osb_pd/pd_stiffness_apply.hpp"

namespace peribeam::pd {

/// Everything a PD body needs besides its grid; all lengths in scene units.
struct PdOptions {
  double youngs_modulus = 1;      ///< E (stress)
  double poisson_ratio = 0.25;    ///< ν; bond-based bodies require 1/4
  std::optional<double> density;  ///< ρ (mass/length³), for the lumped mass matrix
  std::string material;           ///< name of the material, for messages
  double horizon = 3;             ///< δ (length), >= Δx
  Influence influence = Influence::one;
  bool partial_volumes = false;     ///< partial-volume factors β near the horizon's edge
  bool surface_correction = false;  ///< energy-based directional surface correction
  bool affine_correction = false;   ///< affine-exact energy of incomplete families (pd::affine_correction)
  bool bond_based = false;          ///< bond-based PD (one element per bond pair, no dilatation)
  std::vector<Crack> cracks;        ///< bonds crossing these are removed before anything else
  /// Critical stretch s_c of bond failure (dimensionless); absent = bonds never break. Derived from
  /// fracture_energy by critical_stretch_from_fracture_energy when that is given instead.
  std::optional<double> critical_stretch;
  std::optional<double> fracture_energy;  ///< G_c (energy/length²) the critical stretch came from, if any
  std::vector<Region> no_fail;            ///< bonds with an end in one of these boxes never break
  /// This process (rank) of a launch of `ranks` processes: with ranks > 1 the particles are shared
  /// out in contiguous index ranges (the grids' layers: slabs), see PdBody.
  int rank = 0, ranks = 1;
};

/// An input problem found while building a PD body; `key` names the scene parameter to blame.
class PdInputError : public InputError {
 public:
  PdInputError(std::string key, const std::string& message) : InputError(message), key_(std::move(key)) {}
  /// The parameter (horizon, region, cracks, ...) the message is about.
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

/// A PD body. Node p = particle p; element e = particle e's family ({e} ∪ family(e)) for OSB, the
/// bond pair e for bond-based PD. basis_at and sample use the particle whose cell (the cube of edge
/// Δx around it) contains the point: PD has no interpolation between particles.
///
/// Shared out over the processes of a launch (PdOptions::ranks > 1), a process owns the particles
/// of its contiguous index range and builds the families only of the particles within 2R of them
/// (R = δ, or δ + Δx/2 with partial volumes; a box around its range grown by 2R): what its rows of
/// K and P need (the dilatations of its particles' neighbours, and their correction factors). The
/// others' families are empty, so its apply and assembly are correct on its own rows only
/// (DistributedRows). Results and files need the whole body: describe, particle_fields,
/// particle_state_fields, sample and check_support answer from a whole copy built on first use
/// (rank 0 only calls them).
class PdBody : public Body, public ParticleSet, public BreakableBonds, public StiffnessApply, public DistributedRows {
 public:
  /// Builds families, removes cut bonds, computes weighted volumes and corrections, and checks the
  /// result (no particle without bonds, bond directions spanning 3D). Throws PdInputError.
  PdBody(std::string name, ParticleGrid grid, PdOptions options);

  std::size_t node_count() const override { return grid_.size(); }
  std::size_t element_count() const override { return opt_.bond_based ? pairs_.size() : grid_.size(); }
  void element_nodes(std::size_t e, std::vector<std::size_t>& nodes) const override;
  void element_matrix(std::size_t e, Eigen::MatrixXd& ke) const override;
  /// P = the bond part of the stiffness, one element per bond pair (see preconditioner_element_matrix).
  std::size_t preconditioner_element_count() const override { return pairs_.size(); }
  void preconditioner_element_nodes(std::size_t e, std::vector<std::size_t>& nodes) const override;
  /// Bond pair e's term of P = Σ_i V_i (α_i/2) Σ_j s_ij e_ij² (pd::bond_pair_stiffness): the OSB
  /// energy without its dilatation coupling, whose range is δ instead of 2δ (a 7× cheaper factor on
  /// the seed's block). OSB's energy is P plus (K_b/2 − 5μ/6)·Σ V_i θ_i², and θ_i² <= (6/(5μ)) P_i,
  /// so min(1, ρ) P <= K <= max(1, ρ) P with ρ = 2(1+ν)/(5(1−2ν)) for every family (without the
  /// energy correction); affine families add a 6 × 6 form in the least-squares strain instead
  /// (docs/pd.md, "Solvers").
  void preconditioner_element_matrix(std::size_t e, Eigen::MatrixXd& ke) const override;
  /// The material has a density.
  void check_mass() const override;
  /// Lumped mass: one element per particle, ρ V_p I₃.
  std::size_t mass_element_count() const override { return grid_.size(); }
  void mass_element_nodes(std::size_t e, std::vector<std::size_t>& nodes) const override { nodes.assign(1, e); }
  void mass_element_matrix(std::size_t e, Eigen::MatrixXd& me) const override;
  bool contains(const Vec3& x, double tol) const override;
  Basis basis_at(const Vec3& x) const override;
  std::vector<std::size_t> dofs_in(const Region& region, std::array<bool, 3> components) const override;
  Sample sample(const Vec3& x, std::span<const double> u) const override;
  void describe(nlohmann::json& out) const override;
  /// Every bond-connected piece must be held against all six rigid motions by its held dofs.
  void check_support(const std::vector<bool>& held) const override;

  std::span<const Vec3> particle_positions() const override { return grid_.positions; }
  std::span<const double> particle_volumes() const override { return grid_.volumes; }
  double particle_spacing() const override { return grid_.spacing; }
  /// family_size, weighted_volume, piece (bond-connected component) of every particle.
  std::vector<std::pair<std::string, std::vector<double>>> particle_fields() const override;
  /// dilatation θ of every particle.
  std::vector<std::pair<std::string, std::vector<double>>> particle_state_fields(std::span<const double> u) const override;

  // Bond failure (BreakableBonds, docs/fracture.md). A broken bond keeps its place in the families
  // with β = 0, so the element nodes, and the stiffness's pattern, stay as they were.
  bool can_fail() const override { return opt_.critical_stretch.has_value(); }
  std::size_t bond_pair_count() const override { return pairs_.size(); }
  std::pair<std::size_t, std::size_t> bond_ends(std::size_t bond) const override;
  /// The bond pair itself (bond-based), or the families of its two ends (OSB).
  void bond_elements(std::size_t bond, std::vector<std::size_t>& elements) const override;
  void protect_nodes(std::span<const std::size_t> nodes) override;
  bool near_protected(std::size_t bond) const override;
  void stretch_ratios(std::span<const double> u, std::vector<double>& ratio) const override;
  double break_bonds(std::span<const std::size_t> bonds) override;
  bool is_broken(std::size_t bond) const override { return can_fail() && broken_[pairs_[bond].second]; }
  std::size_t broken_bond_count() const override { return broken_count_; }
  std::vector<double> damage() const override;
  /// Particles whose bonds a no_fail box keeps intact.
  std::size_t no_fail_particles() const;

  /// K u from the bond lists (pd::apply_stiffness); the bond arrays are prepared on the first call
  /// and again after break_bonds.
  void apply_stiffness(std::span<const double> u, std::span<double> f) const override;
  double stiffness_apply_bytes() const override { return apply_ready_ ? apply_.bytes() : 0.0; }

  /// The process whose index range holds particle p (0 unless shared out).
  int node_owner(std::size_t p) const override;
  /// Whether this process builds p's family and reads its displacement.
  bool node_needed(std::size_t p) const override { return needed_.empty() || needed_[p]; }

  /// The kernels' view of this body (families, ω, m, correction factors).
  const Model& model() const { return model_; }
  /// Families after pre-cracks.
  const Families& families() const { return families_; }
  /// Bond pairs removed by pre-cracks.
  std::size_t bonds_cut() const { return bonds_cut_; }
  /// Seconds spent in the neighbour search.
  double neighbour_search_seconds() const { return search_seconds_; }
  /// Particle whose cell contains x (grown by tol), or −1.
  long particle_at(const Vec3& x, double tol) const;

 private:
  ParticleGrid grid_;
  PdOptions opt_;
  Families families_;
  Model model_;
  CorrectionReport correction_;
  std::size_t affine_particles_ = 0;                          // families given the affine-exact energy
  std::vector<std::pair<std::uint32_t, std::size_t>> pairs_;  // bond pairs: (i, bond index of i → j > i)
  std::unordered_map<long long, std::uint32_t> by_index_;     // grid index key → particle
  std::size_t bonds_cut_ = 0, components_ = 0;
  std::vector<std::uint32_t> component_;
  double search_seconds_ = 0;
  mutable StiffnessApplyData apply_;  // matrix-free bond arrays, prepared on the first apply
  mutable bool apply_ready_ = false;
  // Failure state (sized only when can_fail()): per particle: bonds may break (not in a no-fail box,
  // not protected), near a protected particle, protected (tied), initial bond volume Σ β V_j; per directed bond:
  // broken.
  std::vector<std::uint8_t> may_fail_, near_protected_, tied_, broken_;
  std::vector<double> bond_volume0_;
  std::size_t broken_count_ = 0, protected_count_ = 0;
  std::vector<std::uint8_t> needed_;             // shared out: the particles with families here
  mutable std::unique_ptr<const PdBody> whole_;  // shared out: the whole body, for results
  long long key(long i, long j, long k) const;
  /// The particles this process builds families for (shared out: its range and the 2R around it).
  void share_out();
  /// The whole body (this one when not shared out).
  const PdBody& whole() const;
};

}  // namespace peribeam::pd
