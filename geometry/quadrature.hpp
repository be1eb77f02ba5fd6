#pragma once
/// 1D Lagrange polynomials on equispaced nodes, Gauss–Legendre rules, and tensor-product quad
/// shape functions in the node order of SectionMesh (entry i + (p+1)·j at (ξ_i, η_j)).
#include <Eigen/Core>
#include <vector>

namespace peribeam {

/// Gauss–Legendre rule with n points on [−1, 1]: points and weights (exact to degree 2n−1).
struct GaussRule {
  std::vector<double> x, w;
};
/// The n-point rule (n ≥ 1), computed by Newton iteration on P_n.
GaussRule gauss_legendre(int n);

/// Values N_i(ξ) and derivatives dN_i/dξ of the order-p Lagrange polynomials on the p+1 equispaced
/// nodes ξ_i = −1 + 2i/p of [−1, 1] (p = 1, 2, 3, ...).
void lagrange_1d(int p, double xi, double* n, double* dn);

/// Tensor-product shape functions of an order-p quad at (ξ, η): n[(p+1)²], dn_dxi, dn_deta likewise.
void quad_shape(int p, double xi, double eta, Eigen::VectorXd& n, Eigen::VectorXd& dn_dxi, Eigen::VectorXd& dn_deta);

}  // namespace peribeam
