#include "geometry/quadrature.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace peribeam {

GaussRule gauss_legendre(int n) {
  if (n < 1) throw std::invalid_argument("gauss_legendre: n >= 1");
  GaussRule r;
  r.x.resize(n);
  r.w.resize(n);
  for (int i = 0; i < n; ++i) {
    // Chebyshev-like initial guess, then Newton on the Legendre recurrence.
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k) {
        double pk = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = pk;
      }
      if (n == 1) p0 = 1, p1 = x;
      dp = n * (x * p1 - p0) / (x * x - 1);
      double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    // Recompute the derivative at the converged point for the weight.
    double p0 = 1, p1 = x;
    for (int k = 2; k <= n; ++k) {
      double pk = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
      p0 = p1;
      p1 = pk;
    }
    dp = n == 1 ? 1.0 : n * (x * p1 - p0) / (x * x - 1);
    r.x[n - 1 - i] = x;
    r.w[n - 1 - i] = 2 / ((1 - x * x) * dp * dp);
  }
  return r;
}

void lagrange_1d(int p, double xi, double* n, double* dn) {
  if (p < 1) throw std::invalid_argument("lagrange_1d: order >= 1");
  double nodes[16];
  for (int i = 0; i <= p; ++i) nodes[i] = -1 + 2.0 * i / p;
  for (int i = 0; i <= p; ++i) {
    double v = 1, d = 0;
    for (int m = 0; m <= p; ++m) {
      if (m == i) continue;
      const double f = (xi - nodes[m]) / (nodes[i] - nodes[m]);
      // Product rule, accumulated: d(v·f) = d·f + v·f'.
      d = d * f + v / (nodes[i] - nodes[m]);
      v *= f;
    }
    n[i] = v;
    if (dn) dn[i] = d;
  }
}

void quad_shape(int p, double xi, double eta, Eigen::VectorXd& n, Eigen::VectorXd& dn_dxi, Eigen::VectorXd& dn_deta) {
  double a[16], da[16], b[16], db[16];
  lagrange_1d(p, xi, a, da);
  lagrange_1d(p, eta, b, db);
  const int m = p + 1;
  n.resize(m * m);
  dn_dxi.resize(m * m);
  dn_deta.resize(m * m);
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      n[i + m * j] = a[i] * b[j];
      dn_dxi[i + m * j] = da[i] * b[j];
      dn_deta[i + m * j] = a[i] * db[j];
    }
}

}  // namespace peribeam
