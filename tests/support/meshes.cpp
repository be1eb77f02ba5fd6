#include "tests/support/meshes.hpp"

#include <cmath>
#include <numbers>

namespace peribeam::test {

namespace {
/// Structured grid of (nx·p+1) × (nz·p+1) nodes from a map (s, t) ∈ [0,1]² → (x, z).
template <class Map>
std::shared_ptr<SectionMesh> grid(int nx, int nz, int p, bool periodic_s, Map map, const std::string& part) {
  auto m = std::make_shared<SectionMesh>();
  m->order = p;
  const int ns = nx * p + (periodic_s ? 0 : 1), nt = nz * p + 1;
  for (int j = 0; j < nt; ++j)
    for (int i = 0; i < ns; ++i)
      m->nodes.push_back(map(static_cast<double>(i) / (nx * p), static_cast<double>(j) / (nz * p)));
  for (int cj = 0; cj < nz; ++cj)
    for (int ci = 0; ci < nx; ++ci) {
      std::vector<int> cell;
      for (int b = 0; b <= p; ++b)
        for (int a = 0; a <= p; ++a) {
          int i = ci * p + a, j = cj * p + b;
          if (periodic_s) i %= ns;
          cell.push_back(i + ns * j);
        }
      m->cells.push_back(cell);
      m->cell_part.push_back(0);
    }
  m->part_names = {part};
  return m;
}
}  // namespace

std::shared_ptr<SectionMesh> rectangle_mesh(double x0, double x1, double z0, double z1, int nx, int nz, int order,
                                            const std::string& part) {
  return grid(
      nx, nz, order, false, [=](double s, double t) { return Eigen::Vector2d(x0 + (x1 - x0) * s, z0 + (z1 - z0) * t); },
      part);
}

std::shared_ptr<SectionMesh> annulus_mesh(double r_in, double r_out, int nr, int nt, int order) {
  // s runs around (counter-clockwise), t outwards: (∂x/∂s, ∂x/∂t) then has a negative determinant,
  // so map s clockwise... use t for the angle instead: s radial, t angular would not be periodic in s.
  // Keep s angular and flip the angle direction to get counter-clockwise cells in (ξ, η).
  return grid(
      nt, nr, order, true,
      [=](double s, double t) {
        const double th = -2 * std::numbers::pi * s;
        const double r = r_in + (r_out - r_in) * t;
        return Eigen::Vector2d(r * std::cos(th), r * std::sin(th));
      },
      "ring");
}

}  // namespace peribeam::test

#include "core/build_context.hpp"
#include "tests/support/test_support.hpp"

namespace peribeam::test {

void register_test_sections(Registry& reg) {
  reg.set_current_plugin("test");
  {
    Schema s;
    s.required("x", ParamType::interval, "x range");
    s.required("z", ParamType::interval, "z range");
    s.optional("nx", ParamType::integer, 1L, "cells along x").in_range(1.0, 1000.0);
    s.optional("nz", ParamType::integer, 1L, "cells along z").in_range(1.0, 1000.0);
    s.optional("order", ParamType::integer, 2L, "cell order").in_range(1.0, 3.0);
    reg.add_type<Section>(Kind::section, "test_rectangle", "structured rectangle (tests only)", s,
                          [](const ParamSet& p, BuildContext&) {
                            auto x = p.interval("x"), z = p.interval("z");
                            auto sec = std::make_shared<MeshedSection>();
                            sec->mesh =
                                *rectangle_mesh(x[0], x[1], z[0], z[1], static_cast<int>(p.integer("nx")),
                                                static_cast<int>(p.integer("nz")), static_cast<int>(p.integer("order")));
                            sec->properties = compute_properties(sec->mesh);
                            return sec;
                          });
  }
  {
    Schema s;
    s.required("r_in", ParamType::real, "inner radius").positive();
    s.required("r_out", ParamType::real, "outer radius").positive();
    s.optional("nr", ParamType::integer, 1L, "cells across the wall").in_range(1.0, 1000.0);
    s.optional("nt", ParamType::integer, 8L, "cells around").in_range(3.0, 1000.0);
    s.optional("order", ParamType::integer, 2L, "cell order").in_range(1.0, 3.0);
    reg.add_type<Section>(Kind::section, "test_annulus", "structured annulus (tests only)", s,
                          [](const ParamSet& p, BuildContext&) {
                            auto sec = std::make_shared<MeshedSection>();
                            sec->mesh =
                                *annulus_mesh(p.real("r_in"), p.real("r_out"), static_cast<int>(p.integer("nr")),
                                              static_cast<int>(p.integer("nt")), static_cast<int>(p.integer("order")));
                            sec->properties = compute_properties(sec->mesh);
                            return sec;
                          });
  }
  reg.set_current_plugin("");
}

Kernel make_test_kernel() {
  Kernel k = make_kernel();
  register_test_sections(k.registry());
  return k;
}

}  // namespace peribeam::test
