#pragma once
/// Linear elastic materials.
#include "core/registry.hpp"
#include "core/types.hpp"

namespace peribeam {

/// A linear elastic material; units follow the scene (MPa with mm and N).
class Material : public SceneObject {
 public:
  /// Constitutive matrix C (σ = C ε) in Voigt order [xx, yy, zz, xy, xz, yz], engineering shear.
  virtual Mat6 stiffness() const = 0;
  /// Young's modulus E and Poisson's ratio ν of an isotropic material; throws for anisotropic ones.
  virtual double youngs_modulus() const = 0;
  virtual double poisson_ratio() const = 0;
};

/// Isotropic Hooke material: λ = Eν/((1+ν)(1−2ν)), μ = E/(2(1+ν)).
class IsotropicMaterial : public Material {
 public:
  IsotropicMaterial(double youngs_modulus, double poisson_ratio) : e_(youngs_modulus), nu_(poisson_ratio) {}
  Mat6 stiffness() const override;
  double youngs_modulus() const override { return e_; }
  double poisson_ratio() const override { return nu_; }
  /// Shear modulus μ = E / (2(1+ν)).
  double shear_modulus() const { return e_ / (2 * (1 + nu_)); }
  /// Bulk modulus K = E / (3(1−2ν)).
  double bulk_modulus() const { return e_ / (3 * (1 - 2 * nu_)); }

 private:
  double e_, nu_;
};

/// Opaque cross-section made by a section plugin; beam plugins downcast to the concrete type.
class Section : public SceneObject {};

}  // namespace peribeam
