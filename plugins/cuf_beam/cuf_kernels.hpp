#pragma once
/// The separable CUF "fundamental nucleus": section integrals × axial integrals × constitutive
/// blocks, as free functions over arrays (no scene, no registry).
///
/// Strain of one term, u = F_τ(x,z) N_i(y) u_τi:  ε = Σ_k P_k (D_k F_τ)(D_k N_i) u_τi with three
/// derivative kinds k: 0 = (∂x F)·N, 1 = F·(∂y N), 2 = (∂z F)·N, and P_k the 6×3 selectors of Voigt
/// ε = [εxx, εyy, εzz, γxy, γxz, γyz]. The 3×3 block of row (s, j), column (τ, i) is
///   K = Σ_{l,k} Q_lk · S_lk(s, τ) · A_lk(j, i),  Q_lk = P_lᵀ C P_k,
///   S_lk(s, τ) = ∫_A D_l F_s D_k F_τ dA,  A_lk(j, i) = ∫_L D_l N_j D_k N_i dy.
#include <array>
#include <functional>

#include "core/types.hpp"

namespace peribeam::cuf {

/// Nine matrices indexed 3·l + k.
using NineMatrices = std::array<Eigen::MatrixXd, 9>;
/// Nine 3×3 constitutive blocks Q_lk = P_lᵀ C P_k, indexed 3·l + k.
using NineBlocks = std::array<Eigen::Matrix3d, 9>;

/// The selector P_k (6×3) of derivative kind k (0: ∂x F·N, 1: F·∂y N, 2: ∂z F·N).
Eigen::Matrix<double, 6, 3> selector(int k);
/// Q_lk = P_lᵀ C P_k for a Voigt constitutive matrix C.
NineBlocks constitutive_blocks(const Mat6& c);

/// Expansion functions at a section point: values F, ∂F/∂x, ∂F/∂z (one entry per term).
struct ExpansionValues {
  Eigen::VectorXd f, fx, fz;
};
/// Accumulates S_lk += w · D_l F ⊗ D_k F at one quadrature point (D_0 = ∂x F, D_1 = F, D_2 = ∂z F).
void accumulate_section(const ExpansionValues& v, double w, NineMatrices& s);
/// Nine zero matrices of size n × n.
NineMatrices zero_nine(Eigen::Index n);

/// How the axial integrals are computed: full (p+1 Gauss points for order-p elements), selective
/// (p points for every integral except ∫ N' N', which carries bending and stretching), reduced
/// (p points for all).
enum class AxialIntegration { full, selective, reduced };

/// A_lk(j, i) = ∫ D_l N_j D_k N_i dy for an order-p Lagrange element of length L (D = N, or N' for
/// kind 1), with equispaced nodes.
NineMatrices axial_integrals(int order, double length, AxialIntegration rule);

/// Element stiffness (3·nb·M)² from the nucleus; node index a = j·M + s (beam node j, term s),
/// dof 3a + component. `terms` maps the local term s to a row of the section matrices.
void element_matrix(const NineBlocks& q, const NineMatrices& s, const NineMatrices& a, Eigen::MatrixXd& ke);

/// Taylor monomials x̂^a ẑ^b (a + b ≤ N, ordered by degree then by decreasing a) in scaled
/// coordinates x̂ = (x − x0)/h, ẑ = (z − z0)/h; (N+1)(N+2)/2 terms. Scaling keeps high orders
/// well conditioned and spans the same polynomial space as plain x^a z^b.
class TaylorBasis {
 public:
  TaylorBasis(int order, double x0, double z0, double scale);
  int order() const { return order_; }
  int terms() const { return static_cast<int>(powers_.size()); }
  /// Values and derivatives (with respect to x and z, not the scaled coordinates) at (x, z).
  void eval(double x, double z, ExpansionValues& v) const;
  /// Exponents (a, b) of term τ.
  std::pair<int, int> powers(int term) const { return powers_[term]; }

 private:
  int order_;
  double x0_, z0_, h_;
  std::vector<std::pair<int, int>> powers_;
};

}  // namespace peribeam::cuf
