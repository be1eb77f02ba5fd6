#pragma once
/// What a body whose bonds can break offers besides Body (PD bodies given `critical_stretch` or
/// `fracture_energy`, docs/fracture.md). The quasi_static_fracture analysis reaches it by
/// dynamic_cast<BreakableBonds*>(&body), so it never includes a PD plugin. Breaking a bond changes
/// the body's element matrices (the bond's terms become zero) but never their nodes, so the
/// stiffness keeps its sparsity pattern.
#include <cstddef>
#include <span>
#include <utility>
#include <vector>

namespace peribeam {

/// Bonds (pairs of nodes) that break when their stretch reaches a critical value.
class BreakableBonds {
 public:
  virtual ~BreakableBonds() = default;
  /// True when the body has a failure criterion (a critical stretch s_c > 0).
  virtual bool can_fail() const = 0;
  /// Number of bond pairs, intact or broken; bonds are numbered 0 … bond_pair_count() − 1.
  virtual std::size_t bond_pair_count() const = 0;
  /// The two nodes (particles) a bond joins.
  virtual std::pair<std::size_t, std::size_t> bond_ends(std::size_t bond) const = 0;
  /// The body's stiffness elements (Body::element_matrix numbers) whose matrices change when the
  /// bond breaks.
  virtual void bond_elements(std::size_t bond, std::vector<std::size_t>& elements) const = 0;
  /// Keeps every bond of these nodes intact whatever its stretch (nodes tied to another body), and
  /// marks the nodes within a family of them as near the interface (near_protected).
  virtual void protect_nodes(std::span<const std::size_t> nodes) = 0;
  /// True when a bond has an end that is protected or bonded to a protected node.
  virtual bool near_protected(std::size_t bond) const = 0;
  /// ratio[b] = s_b / s_c for each bond, s_b = n·(u_j − u_i)/|x_j − x_i| the linearized stretch
  /// under body-local displacements u (3 per node); 0 for broken bonds and for bonds that cannot
  /// break (no-fail zones, protected nodes). Size bond_pair_count().
  virtual void stretch_ratios(std::span<const double> u, std::vector<double>& ratio) const = 0;
  /// Breaks the given intact bonds; returns the energy they held at the critical stretch,
  /// Σ ½ k_b (s_c r_b)² (energy; k_b the bond's stiffness, r_b its length).
  virtual double break_bonds(std::span<const std::size_t> bonds) = 0;
  /// True once break_bonds broke the bond.
  virtual bool is_broken(std::size_t bond) const = 0;
  /// Number of bonds broken so far by break_bonds.
  virtual std::size_t broken_bond_count() const = 0;
  /// Damage φ_i = 1 − (intact bond volume / initial bond volume) of every node, in [0, 1].
  virtual std::vector<double> damage() const = 0;
};

}  // namespace peribeam
