#pragma once
/// Loads, constraints and couplings: the scene objects that act on bodies' dofs.
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/body.hpp"

namespace peribeam {

/// Receives generalized forces on body-local dofs.
class ForceSink {
 public:
  virtual ~ForceSink() = default;
  virtual void add(const Body& body, std::size_t dof, double value) = 0;
};

/// Receives prescribed values of body-local dofs (eliminated from the system, not penalized).
class FixSink {
 public:
  virtual ~FixSink() = default;
  virtual void fix(const Body& body, std::size_t dof, double value) = 0;
};

/// A reference to one dof of one body.
struct DofRef {
  const Body* body;
  std::size_t dof;
};
/// A linear multi-point constraint u[slave] = Σ weight · u[master] (one row of B: e_s − Σ w e_m).
/// The slave appears in no other constraint; masters are never slaves.
struct MultiPointConstraint {
  DofRef slave;
  std::vector<std::pair<DofRef, double>> masters;
};

/// A load: adds to the right-hand side.
class Load : public SceneObject {
 public:
  virtual void apply(ForceSink& sink) const = 0;
  /// Total applied force (for equilibrium checks), global frame.
  virtual Vec3 resultant() const = 0;
};

/// A constraint: fixes dofs.
class Constraint : public SceneObject {
 public:
  virtual void apply(FixSink& sink) const = 0;
};

/// A coupling between bodies: multi-point constraints, enforced by multipliers or elimination.
class Coupling : public SceneObject {
 public:
  virtual std::vector<MultiPointConstraint> constraints() const = 0;
  /// Coupling-specific facts for results.json; lambda holds one multiplier per constraint, with the
  /// sign of K u + Bᵀλ = f: constraint k acts on its slave dof with the force −λ_k.
  virtual void describe(nlohmann::json& out, const std::vector<double>& lambda) const;
};

}  // namespace peribeam
