// Requirement: Gauss rules integrate polynomials of degree 2n−1 exactly; Lagrange shape functions
// interpolate (Kronecker delta at nodes, partition of unity); section properties of a rectangle
// meshed by distorted-free cells equal b·h, b·h³/12, h·b³/12.
#include <gtest/gtest.h>

#include <cmath>

#include "geometry/quadrature.hpp"
#include "geometry/section_mesh.hpp"

using namespace peribeam;

TEST(Quadrature, GaussLegendreIsExactToDegree2nMinus1) {
  for (int n = 1; n <= 10; ++n) {
    GaussRule g = gauss_legendre(n);
    for (int deg = 0; deg <= 2 * n - 1; ++deg) {
      double s = 0;
      for (int k = 0; k < n; ++k) s += g.w[k] * std::pow(g.x[k], deg);
      const double exact = deg % 2 ? 0.0 : 2.0 / (deg + 1);
      EXPECT_NEAR(s, exact, 1e-14) << "n=" << n << " deg=" << deg;
    }
  }
}

TEST(Quadrature, LagrangeInterpolates) {
  for (int p = 1; p <= 4; ++p) {
    double n[16], dn[16];
    for (int i = 0; i <= p; ++i) {
      lagrange_1d(p, -1 + 2.0 * i / p, n, dn);
      for (int k = 0; k <= p; ++k) EXPECT_NEAR(n[k], k == i ? 1.0 : 0.0, 1e-14);
    }
    lagrange_1d(p, 0.3, n, dn);
    double s = 0, ds = 0, dx = 0;
    for (int k = 0; k <= p; ++k) s += n[k], ds += dn[k], dx += dn[k] * (-1 + 2.0 * k / p);
    EXPECT_NEAR(s, 1.0, 1e-14);
    EXPECT_NEAR(ds, 0.0, 1e-13);
    EXPECT_NEAR(dx, 1.0, 1e-13);  // derivative of the interpolated identity
  }
}

TEST(SectionMesh, RectanglePropertiesFromOneCell) {
  for (int p = 1; p <= 3; ++p) {
    SectionMesh m;
    m.order = p;
    const double b = 4, h = 10, x0 = 1, z0 = -2;
    std::vector<int> cell;
    for (int j = 0; j <= p; ++j)
      for (int i = 0; i <= p; ++i) {
        m.nodes.emplace_back(x0 + b * i / p, z0 + h * j / p);
        cell.push_back(static_cast<int>(m.nodes.size()) - 1);
      }
    m.cells.push_back(cell);
    m.cell_part = {0};
    m.part_names = {"all"};
    SectionProperties s = compute_properties(m);
    EXPECT_NEAR(s.area, b * h, 1e-12);
    EXPECT_NEAR(s.centroid[0], x0 + b / 2, 1e-12);
    EXPECT_NEAR(s.centroid[1], z0 + h / 2, 1e-12);
    EXPECT_NEAR(s.ixx, b * h * h * h / 12, 1e-9);
    EXPECT_NEAR(s.izz, h * b * b * b / 12, 1e-9);
    EXPECT_NEAR(s.ixz, 0, 1e-9);
    EXPECT_EQ(m.parts_named("all"), std::vector<int>{0});
    EXPECT_TRUE(m.parts_named("nope").empty());
  }
}
