#include "plugins/cuf_beam/cuf_kernels.hpp"

#include <cmath>
#include <stdexcept>

#include "geometry/quadrature.hpp"

namespace peribeam::cuf {

Eigen::Matrix<double, 6, 3> selector(int k) {
  Eigen::Matrix<double, 6, 3> p = Eigen::Matrix<double, 6, 3>::Zero();
  switch (k) {
    case 0:  // ∂x: εxx ← ux, γxy ← uy, γxz ← uz
      p(0, 0) = p(3, 1) = p(4, 2) = 1;
      break;
    case 1:  // ∂y: εyy ← uy, γxy ← ux, γyz ← uz
      p(1, 1) = p(3, 0) = p(5, 2) = 1;
      break;
    case 2:  // ∂z: εzz ← uz, γxz ← ux, γyz ← uy
      p(2, 2) = p(4, 0) = p(5, 1) = 1;
      break;
    default: throw std::invalid_argument("selector: kind 0..2");
  }
  return p;
}

NineBlocks constitutive_blocks(const Mat6& c) {
  NineBlocks q;
  for (int l = 0; l < 3; ++l)
    for (int k = 0; k < 3; ++k) q[3 * l + k] = selector(l).transpose() * c * selector(k);
  return q;
}

NineMatrices zero_nine(Eigen::Index n) {
  NineMatrices s;
  for (auto& m : s) m = Eigen::MatrixXd::Zero(n, n);
  return s;
}

void accumulate_section(const ExpansionValues& v, double w, NineMatrices& s) {
  const Eigen::VectorXd* d[3] = {&v.fx, &v.f, &v.fz};
  for (int l = 0; l < 3; ++l)
    for (int k = 0; k < 3; ++k) s[3 * l + k].noalias() += (w * *d[l]) * d[k]->transpose();
}

NineMatrices axial_integrals(int order, double length, AxialIntegration rule) {
  const int nb = order + 1;
  NineMatrices a = zero_nine(nb);
  const GaussRule full = gauss_legendre(order + 1);
  const GaussRule reduced = gauss_legendre(std::max(1, order));
  double n[16], dn[16];
  for (int l = 0; l < 3; ++l)
    for (int k = 0; k < 3; ++k) {
      const bool use_full = rule == AxialIntegration::full || (rule == AxialIntegration::selective && l == 1 && k == 1);
      const GaussRule& g = use_full ? full : reduced;
      Eigen::MatrixXd& m = a[3 * l + k];
      for (std::size_t q = 0; q < g.x.size(); ++q) {
        lagrange_1d(order, g.x[q], n, dn);
        const double jac = length / 2;  // dy = L/2 dξ, dN/dy = dN/dξ · 2/L
        for (int j = 0; j < nb; ++j)
          for (int i = 0; i < nb; ++i) {
            const double dl = l == 1 ? dn[j] / jac : n[j];
            const double dk = k == 1 ? dn[i] / jac : n[i];
            m(j, i) += g.w[q] * jac * dl * dk;
          }
      }
    }
  return a;
}

void element_matrix(const NineBlocks& q, const NineMatrices& s, const NineMatrices& a, Eigen::MatrixXd& ke) {
  const Eigen::Index m = s[0].rows(), nb = a[0].rows();
  const Eigen::Index n = 3 * nb * m;
  ke.setZero(n, n);
  for (int lk = 0; lk < 9; ++lk) {
    const Eigen::Matrix3d& ql = q[lk];
    if (ql.isZero(0)) continue;
    const Eigen::MatrixXd& sl = s[lk];
    const Eigen::MatrixXd& al = a[lk];
    for (Eigen::Index j = 0; j < nb; ++j)
      for (Eigen::Index i = 0; i < nb; ++i) {
        const double aji = al(j, i);
        if (aji == 0) continue;
        for (Eigen::Index tau = 0; tau < m; ++tau)
          for (Eigen::Index sr = 0; sr < m; ++sr) {
            const double c = sl(sr, tau) * aji;
            if (c == 0) continue;
            ke.block<3, 3>(3 * (j * m + sr), 3 * (i * m + tau)).noalias() += c * ql;
          }
      }
  }
}

TaylorBasis::TaylorBasis(int order, double x0, double z0, double scale) : order_(order), x0_(x0), z0_(z0), h_(scale) {
  if (order < 0) throw std::invalid_argument("Taylor order >= 0");
  if (!(scale > 0)) throw std::invalid_argument("Taylor scale > 0");
  for (int deg = 0; deg <= order; ++deg)
    for (int b = 0; b <= deg; ++b) powers_.emplace_back(deg - b, b);
}

void TaylorBasis::eval(double x, double z, ExpansionValues& v) const {
  const double xs = (x - x0_) / h_, zs = (z - z0_) / h_;
  double px[32], pz[32];
  px[0] = pz[0] = 1;
  for (int k = 1; k <= order_; ++k) px[k] = px[k - 1] * xs, pz[k] = pz[k - 1] * zs;
  const int m = terms();
  v.f.resize(m);
  v.fx.resize(m);
  v.fz.resize(m);
  for (int t = 0; t < m; ++t) {
    auto [a, b] = powers_[t];
    v.f[t] = px[a] * pz[b];
    v.fx[t] = a > 0 ? a * px[a - 1] * pz[b] / h_ : 0.0;
    v.fz[t] = b > 0 ? b * px[a] * pz[b - 1] / h_ : 0.0;
  }
}

}  // namespace peribeam::cuf
