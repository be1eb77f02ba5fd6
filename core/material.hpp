#pragma once
/// Linear elastic materials.
#include <optional>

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
  /// Mass density ρ (mass/length³: t/mm³ with mm, N, MPa), when the scene gives one; dynamic
  /// analyses need it, static ones do not.
  virtual std::optional<double> density() const = 0;
};

/// Isotropic Hooke material: λ = Eν/((1+ν)(1−2ν)), μ = E/(2(1+ν)).
class IsotropicMaterial : public Material {
 public:
  IsotropicMaterial(double youngs_modulus, double poisson_ratio, std::optional<double> density = std::nullopt)
      : e_(youngs_modulus), nu_(poisson_ratio), rho_(density) {}
  Mat6 stiffness() const override;
  double youngs_modulus() const override { return e_; }
  double poisson_ratio() const override { return nu_; }
  std::optional<double> density() const override { return rho_; }
  /// Shear modulus μ = E / (2(1+ν)).
  double shear_modulus() const { return e_ / (2 * (1 + nu_)); }
  /// Bulk modulus K = E / (3(1−2ν)).
  double bulk_modulus() const { return e_ / (3 * (1 - 2 * nu_)); }

 private:
  double e_, nu_;
  std::optional<double> rho_;
};

/// Opaque cross-section made by a section plugin; beam plugins downcast to the concrete type.
class Section : public SceneObject {};

}  // namespace peribeam
