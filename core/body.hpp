#pragma once
/// What a body offers the rest of the program, whichever plugin made it.
#include <array>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/output_mesh.hpp"
#include "core/registry.hpp"
#include "core/types.hpp"

namespace peribeam {

/// Axis-aligned box; an unbounded axis spans (−inf, inf). Used to select nodes and particles.
struct Region {
  static constexpr double inf = std::numeric_limits<double>::infinity();
  std::array<std::array<double, 2>, 3> bounds{{{-inf, inf}, {-inf, inf}, {-inf, inf}}};
  /// True when x lies in the box grown by tol on every side.
  bool contains(const Vec3& x, double tol) const {
    for (int a = 0; a < 3; ++a)
      if (x[a] < bounds[a][0] - tol || x[a] > bounds[a][1] + tol) return false;
    return true;
  }
};

/// One term of an interpolation: u_c(x) = Σ weight · u[dof] over the terms of component c.
struct BasisTerm {
  std::size_t dof;  ///< body-local dof index
  double weight;
};
/// Interpolation of the three displacement components at a point.
using Basis = std::array<std::vector<BasisTerm>, 3>;

/// Field values at a point.
struct Sample {
  Vec3 displacement = Vec3::Zero();
  std::optional<Vec6> strain;  ///< Voigt, engineering shear
  std::optional<Vec6> stress;  ///< Voigt [σxx, σyy, σzz, σxy, σxz, σyz]
};

/// A body: a block of unknowns organised in nodes of three dofs (local dof = 3·node + component),
/// a stiffness given element by element, and point-wise interpolation for loads, probes, couplings.
class Body : public SceneObject {
 public:
  /// Number of nodes; the body has 3·node_count() dofs.
  virtual std::size_t node_count() const = 0;
  std::size_t dof_count() const { return 3 * node_count(); }
  /// Number of stiffness contributions ("elements"; a PD body may use one per particle family).
  virtual std::size_t element_count() const = 0;
  /// Nodes of element e (body-local); its matrix has 3·n rows ordered node-major.
  virtual void element_nodes(std::size_t e, std::vector<std::size_t>& nodes) const = 0;
  /// Stiffness of element e, 3n × 3n, symmetric. Called concurrently from several threads.
  virtual void element_matrix(std::size_t e, Eigen::MatrixXd& ke) const = 0;
  /// A cheaper operator P ≈ K with sparser coupling, given element by element like the stiffness,
  /// for preconditioned CG (preconditioner: bond_factor). It must be symmetric positive semi-definite
  /// with the stiffness's rigid modes only, and spectrally close to K (c₁ P <= K <= c₂ P).
  /// Default: the stiffness itself (P = K).
  virtual std::size_t preconditioner_element_count() const { return element_count(); }
  /// Nodes of preconditioner element e (body-local).
  virtual void preconditioner_element_nodes(std::size_t e, std::vector<std::size_t>& nodes) const {
    element_nodes(e, nodes);
  }
  /// Matrix of preconditioner element e, 3n × 3n, symmetric. Called concurrently.
  virtual void preconditioner_element_matrix(std::size_t e, Eigen::MatrixXd& ke) const { element_matrix(e, ke); }
  /// Throws InputError naming what the body lacks for a mass matrix (a material without density,
  /// a type that has none); bodies with a mass matrix override it. Default: the type has none.
  virtual void check_mass() const;
  /// Mass matrix M (ρ ∫ Nᵀ N dV, symmetric positive semi-definite, mass units) given element by
  /// element like the stiffness; asked for only after check_mass() passed. Default: the stiffness's
  /// elements.
  virtual std::size_t mass_element_count() const { return element_count(); }
  /// Nodes of mass element e (body-local).
  virtual void mass_element_nodes(std::size_t e, std::vector<std::size_t>& nodes) const { element_nodes(e, nodes); }
  /// Matrix of mass element e, 3n × 3n, symmetric. Called concurrently.
  virtual void mass_element_matrix(std::size_t e, Eigen::MatrixXd& me) const;
  /// Body-local dofs of a unit rigid translation along axis a (0 x, 1 y, 2 z): u(x) = e_a everywhere.
  /// Default: 1 on every dof of component a (nodal bodies: particles, Lagrange expansions).
  virtual Eigen::VectorXd rigid_translation(int axis) const;
  /// True when x lies in the body's material (within tol).
  virtual bool contains(const Vec3& x, double tol) const = 0;
  /// Interpolation weights at x; throws InputError when x is outside the body.
  virtual Basis basis_at(const Vec3& x) const = 0;
  /// Body-local dofs of the selected components at nodes inside the region.
  virtual std::vector<std::size_t> dofs_in(const Region& region, std::array<bool, 3> components) const = 0;
  /// Displacement (and strain / stress where the body defines them) at x for body-local dofs u.
  virtual Sample sample(const Vec3& x, std::span<const double> u) const = 0;
  /// Body-specific facts for results.json (element type, expansion, ...).
  virtual void describe(nlohmann::json& out) const;
  /// Called once constraints and couplings are known, before assembly: held[d] is true for each
  /// body-local dof d that a constraint fixes or a coupling ties. Throws NumericalError naming the
  /// nodes that could still move freely (e.g. a PD piece cut loose by a crack). Default: no check.
  virtual void check_support(const std::vector<bool>& held) const {}
  /// The solid shown in .vtu files and figures, with `axial_cells` cells per element along an axis
  /// where that applies (core/output_mesh.hpp). Default: empty (the body is shown another way, e.g.
  /// a ParticleSet as points, or not at all).
  virtual OutputMesh output_mesh(int axial_cells) const { return {}; }
};

}  // namespace peribeam
