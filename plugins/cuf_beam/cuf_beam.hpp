#pragma once
/// Plugin "cuf_beam": refined 1D beams of the Carrera Unified Formulation along y, with Taylor (TE)
/// or Lagrange (LE) cross-section expansions and B2/B3/B4 elements (DESIGN.md §5.1).
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/body.hpp"
#include "core/material.hpp"
#include "core/registry.hpp"
#include "geometry/section_mesh.hpp"
#include "plugins/cuf_beam/cuf_kernels.hpp"

namespace peribeam::cuf {

/// Cross-section expansion kind.
enum class ExpansionKind { taylor, lagrange };

/// A span of the axis over which some section parts are absent (variable section).
struct Removal {
  std::vector<int> parts;  ///< part indices of the section mesh
  double from = 0, to = 0; ///< y range; must fall on element boundaries
};

/// Everything that defines a beam, independent of scene files.
struct BeamOptions {
  ExpansionKind expansion = ExpansionKind::taylor;
  int taylor_order = 1;             ///< N of TE-N
  bool poisson_correction = false;  ///< TE: decoupled normal stresses (σ = E ε for normal components)
  double from = 0, to = 1;          ///< axis span (y)
  int elements = 10;
  int element_order = 3;            ///< 1 = B2, 2 = B3, 3 = B4
  AxialIntegration integration = AxialIntegration::full;
  std::vector<Removal> removals;
  /// Spans (element boundaries) whose elements keep their dofs but add no stiffness: a coupled PD
  /// block that covers the whole section there carries the load, the beam only its kinematics.
  std::vector<std::pair<double, double>> kinematic_only;
  /// Material of each section part (index = part); empty or nullptr = the body's material.
  std::vector<const Material*> part_material;
};

/// A CUF beam body. Body nodes are pairs (beam node i, expansion term τ) that some element uses;
/// its stiffness is given per beam element (TE) or per (beam element, section cell) (LE).
class CufBeam : public Body {
 public:
  CufBeam(std::shared_ptr<const SectionMesh> mesh, const Material& material, BeamOptions options);

  std::size_t node_count() const override { return node_pairs_.size(); }
  std::size_t element_count() const override { return elements_.size(); }
  void element_nodes(std::size_t e, std::vector<std::size_t>& nodes) const override;
  /// Nodes that only kinematic_only elements use have no stiffness: each must be fixed or tied.
  void check_support(const std::vector<bool>& held) const override;
  void element_matrix(std::size_t e, Eigen::MatrixXd& ke) const override;
  /// Every material slot in use has a density.
  void check_mass() const override;
  /// Consistent mass of element e from the same nucleus as the stiffness:
  /// M[(j,s),(i,τ)] = Σ_slots ρ · ∫_A F_s F_τ dA · ∫_L N_j N_i dy · I₃ (full Gauss rule along the axis,
  /// whatever the stiffness's axial integration); zero on kinematic_only spans, whose material the
  /// coupled PD block carries.
  void mass_element_matrix(std::size_t e, Eigen::MatrixXd& me) const override;
  /// TE: the constant term (F = 1) of every beam node; LE: every section node (a partition of unity).
  Eigen::VectorXd rigid_translation(int axis) const override;
  bool contains(const Vec3& x, double tol) const override;
  Basis basis_at(const Vec3& x) const override;
  std::vector<std::size_t> dofs_in(const Region& region, std::array<bool, 3> components) const override;
  Sample sample(const Vec3& x, std::span<const double> u) const override;
  void describe(nlohmann::json& out) const override;
  /// Section cells × axial cells of every kept element: L9 sections give triquadratic hexahedra
  /// (27 points, one per section node × 3 axial points), other orders linear hexahedra on the
  /// cells' node grids; the axis runs through the section centroid at every beam node.
  OutputMesh output_mesh(int axial_cells) const override;

  /// Number of expansion terms per beam node (TE: (N+1)(N+2)/2; LE: section nodes).
  int term_count() const { return terms_; }
  /// Beam elements kept (with at least one active cell) out of options().elements.
  int kept_elements() const;
  const BeamOptions& options() const { return opt_; }
  const SectionMesh& mesh() const { return *mesh_; }
  /// Constitutive matrix of the body's material (with the Poisson correction when on); section
  /// cell c uses constitutive(cell) (part_materials).
  const Mat6& constitutive() const { return c_[0]; }
  const Mat6& constitutive(int cell) const { return c_[static_cast<std::size_t>(cell_material_[static_cast<std::size_t>(cell)])]; }
  /// Cells active in beam element e (empty when the element is dropped).
  const std::vector<int>& active_cells(int e) const { return active_[e]; }
  /// y of beam node i.
  double node_y(int i) const;

 private:
  struct Element {
    int beam_element;
    int cell;  ///< LE: the section cell; TE: −1 (all active cells)
    std::vector<std::size_t> nodes;
    /// Section nuclei of this element with the material slot each one takes (LE: one; TE: one per
    /// material among the element's active cells).
    std::vector<std::pair<int, const NineMatrices*>> sections;
  };
  /// Expansion values at (x, z) in beam element e: terms and their body node columns.
  struct Evaluated {
    std::vector<int> terms;  ///< expansion term ids τ
    ExpansionValues v;
    int cell = -1;           ///< section cell holding the point
  };
  bool evaluate(int e, double x, double z, double tol, Evaluated& out) const;
  /// A point located along the axis and in the section: its element, section functions, and the
  /// element's N_j(y) and dN_j/dy. Throws InputError when x is outside the beam.
  struct AxialPoint {
    int element = -1;
    Evaluated section;
    double n[4] = {}, dn[4] = {};
  };
  AxialPoint axial_point(const Vec3& x) const;
  int element_of(double y, double x, double z, double tol) const;
  long pair_node(int beam_node, int term) const { return node_of_pair_[static_cast<std::size_t>(beam_node) * terms_ + term]; }

  std::shared_ptr<const SectionMesh> mesh_;
  BeamOptions opt_;
  std::vector<const Material*> materials_;  ///< material slots: 0 = the body's material, then the parts' own
  std::vector<Mat6> c_;        ///< constitutive matrix per material slot
  std::vector<NineBlocks> q_;
  std::vector<int> cell_material_;  ///< material slot of each section cell
  int terms_ = 0;
  std::unique_ptr<TaylorBasis> taylor_;
  std::vector<std::vector<int>> active_;             ///< per beam element
  std::vector<std::pair<int, int>> node_pairs_;      ///< body node -> (beam node, term)
  std::vector<long> node_of_pair_;                   ///< (beam node, term) -> body node or −1
  std::vector<Element> elements_;
  std::vector<char> kinematic_only_;  // per beam element: no stiffness (BeamOptions::kinematic_only)
  NineMatrices axial_;                               ///< equal-length elements share it
  Eigen::MatrixXd axial_mass_;                       ///< ∫ N_j N_i dy, full rule
  /// TE: per active cell set, one nucleus per material slot present in it.
  std::map<std::vector<int>, std::vector<std::pair<int, NineMatrices>>> te_section_;
  std::vector<NineMatrices> le_section_;                 ///< LE: per cell
};

/// Registers body cuf_beam and loads surface_traction, line_load.
void register_plugin(Registry& registry);

}  // namespace peribeam::cuf
