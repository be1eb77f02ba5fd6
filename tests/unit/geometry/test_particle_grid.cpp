// Requirement: particle grids from a box, an extruded section (some of its parts, over a
// y-range) and a closed triangle surface (STL ascii/binary, OFF), with explicit spacing and origin, one
// boundary rule (closed: grid points on the boundary are kept), and checks of surface inputs (closed,
// not self-intersecting, outward oriented) that name the failed check.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "geometry/particle_grid.hpp"
#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {

/// The seed I-section (docs/seed_ibeam.md) as L4 cells of 1 mm: bottom flange, web, top flange parts.
SectionMesh i_section() {
  SectionMesh m;
  m.order = 1;
  m.part_names = {"bottom_flange", "web", "top_flange"};
  auto rect = [&](double x0, double x1, double z0, double z1, int part) {
    const int base = static_cast<int>(m.nodes.size());
    m.nodes.emplace_back(x0, z0);
    m.nodes.emplace_back(x1, z0);
    m.nodes.emplace_back(x0, z1);
    m.nodes.emplace_back(x1, z1);
    m.cells.push_back({base, base + 1, base + 2, base + 3});  // tensor order: (ξ0,η0) (ξ1,η0) (ξ0,η1) (ξ1,η1)
    m.cell_part.push_back(part);
  };
  rect(-20.5, 20.5, -23.5, -20.5, 0);
  rect(-1.5, 1.5, -20.5, 20.5, 1);
  rect(-20.5, 20.5, 20.5, 23.5, 2);
  m.groups["flanges"] = {0, 2};
  return m;
}

/// A cube [0, a]³ as 12 outward triangles.
TriangleSurface cube(double a, const Vec3& shift = Vec3::Zero()) {
  TriangleSurface s;
  for (int k = 0; k < 8; ++k) s.vertices.push_back(shift + a * Vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1));
  s.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return s;
}

void write_ascii_stl(const std::filesystem::path& p, const TriangleSurface& s) {
  std::ofstream o(p);
  o << "solid t\n";
  for (const auto& t : s.triangles) {
    o << "facet normal 0 0 0\nouter loop\n";
    for (int v : t) o << "vertex " << s.vertices[v][0] << " " << s.vertices[v][1] << " " << s.vertices[v][2] << "\n";
    o << "endloop\nendfacet\n";
  }
  o << "endsolid t\n";
}

void write_binary_stl(const std::filesystem::path& p, const TriangleSurface& s) {
  std::ofstream o(p, std::ios::binary);
  char header[80] = {};
  std::strcpy(header, "binary cube");
  o.write(header, 80);
  const std::uint32_t n = static_cast<std::uint32_t>(s.triangles.size());
  o.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : s.triangles) {
    float f[12] = {};
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a) f[3 + 3 * k + a] = static_cast<float>(s.vertices[t[k]][a]);
    o.write(reinterpret_cast<const char*>(f), 48);
    const std::uint16_t attr = 0;
    o.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

}  // namespace

TEST(ParticleGrid, BoxDefaultOriginIsCellCentred) {
  // [0,4]×[0,3]×[0,2] at Δx = 1: cell centres 0.5…, 4·3·2 = 24 particles, volume sums to the box's 24.
  auto g = grid_in_box({1.0, std::nullopt}, Vec3(0, 0, 0), Vec3(4, 3, 2));
  ASSERT_EQ(g.size(), 24u);
  EXPECT_DOUBLE_EQ(g.positions[0][0], 0.5);
  double v = 0;
  for (double x : g.volumes) v += x;
  EXPECT_DOUBLE_EQ(v, 24.0);
  // Layers of constant y are contiguous (y slowest).
  for (std::size_t p = 1; p < g.size(); ++p) EXPECT_GE(g.positions[p][1], g.positions[p - 1][1]);
}

TEST(ParticleGrid, BoxExplicitOriginKeepsBoundaryPoints) {
  // Closed rule: with the origin on the corner, the points on every face are in: 5·4·3 = 60.
  auto g = grid_in_box({1.0, Vec3(0, 0, 0)}, Vec3(0, 0, 0), Vec3(4, 3, 2));
  EXPECT_EQ(g.size(), 60u);
  // A shifted origin that is not a cell centre: x ∈ {0.25, 1.25, 2.25, 3.25}.
  auto h = grid_in_box({1.0, Vec3(0.25, 0.5, 0.5)}, Vec3(0, 0, 0), Vec3(4, 3, 2));
  EXPECT_EQ(h.size(), 24u);
  EXPECT_DOUBLE_EQ(h.positions[0][0], 0.25);
}

TEST(ParticleGrid, ExtrudedISectionHasSeedCounts) {
  // docs/seed_ibeam.md: 369 particles per 1 mm layer, 201 layers for y ∈ [399.5, 600.5]: 74169 particles.
  const SectionMesh m = i_section();
  auto one = grid_in_extruded_section({1.0, std::nullopt}, m, {}, 399.5, 400.5);
  EXPECT_EQ(one.size(), 369u);
  EXPECT_DOUBLE_EQ(one.positions[0][1], 400.0);  // default origin: cell centres at integers
  EXPECT_DOUBLE_EQ(one.positions[0][0], -20.0);
  auto all = grid_in_extruded_section({1.0, std::nullopt}, m, {}, 399.5, 600.5);
  EXPECT_EQ(all.size(), 74169u);
  // The web alone: 3 × 41 per layer; the flanges group: 2 × 41 × 3.
  EXPECT_EQ(grid_in_extruded_section({1.0, std::nullopt}, m, {1}, 399.5, 400.5).size(), 123u);
  EXPECT_EQ(grid_in_extruded_section({1.0, std::nullopt}, m, m.parts_named("flanges"), 399.5, 400.5).size(), 246u);
}

TEST(ParticleGrid, ExtrudedSectionFollowsCurvedL9Cells) {
  // One L9 cell whose top edge bulges: nodes of the top edge at z = 2, 3, 2 (a parabola through them).
  SectionMesh m;
  m.order = 2;
  m.part_names = {"p"};
  const double zs[3][3] = {{0, 0, 0}, {1, 1.5, 1}, {2, 3, 2}};
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) m.nodes.emplace_back(-2.0 + 2.0 * i, zs[j][i]);
  m.cells.push_back({0, 1, 2, 3, 4, 5, 6, 7, 8});
  m.cell_part.push_back(0);
  // Top edge z(x) = 3 − x²/4: the point (0, 2.9) is inside, (1.9, 2.9) is not (z(1.9) ≈ 2.1).
  auto g = grid_in_extruded_section({0.1, Vec3(0, 0, 0)}, m, {}, 0, 0);
  bool found_top = false, found_corner = false;
  for (const auto& p : g.positions) {
    if (std::abs(p[0]) < 1e-9 && std::abs(p[2] - 2.9) < 1e-9) found_top = true;
    if (std::abs(p[0] - 1.9) < 1e-9 && std::abs(p[2] - 2.9) < 1e-9) found_corner = true;
  }
  EXPECT_TRUE(found_top);
  EXPECT_FALSE(found_corner);
}

TEST(ParticleGrid, SurfaceFilesAsciiBinaryOff) {
  const auto dir = test::temp_dir("pgrid");
  const TriangleSurface c = cube(10);
  EXPECT_EQ(check_closed_surface(c), "");
  write_ascii_stl(dir / "cube.stl", c);
  write_binary_stl(dir / "cube_bin.stl", c);
  {
    std::ofstream o(dir / "cube.off");
    o << "OFF\n8 12 0\n";
    for (const auto& v : c.vertices) o << v[0] << " " << v[1] << " " << v[2] << "\n";
    for (const auto& t : c.triangles) o << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  }
  for (const char* name : {"cube.stl", "cube_bin.stl", "cube.off"}) {
    auto s = read_triangle_surface(dir / name);
    EXPECT_EQ(s.vertices.size(), 8u) << name;  // STL's repeated vertices merged
    auto g = grid_in_surface({1.0, std::nullopt}, s, name);
    EXPECT_EQ(g.size(), 1000u) << name;  // cell centres 0.5 … 9.5
  }
  // Closed rule on a surface: with the origin on the corner, boundary points are in: 11³.
  EXPECT_EQ(grid_in_surface({1.0, Vec3(0, 0, 0)}, c, "cube").size(), 1331u);
}

TEST(ParticleGrid, SurfaceChecksNameTheFailure) {
  TriangleSurface inward = cube(1);
  for (auto& t : inward.triangles) std::swap(t[1], t[2]);
  EXPECT_NE(check_closed_surface(inward).find("outward oriented"), std::string::npos) << check_closed_surface(inward);
  TriangleSurface open = cube(1);
  open.triangles.resize(10);
  EXPECT_NE(check_closed_surface(open).find("closed"), std::string::npos) << check_closed_surface(open);
  TriangleSurface two = cube(2), other = cube(2, Vec3(1, 1, 1));
  for (auto t : other.triangles) {
    for (int& v : t) v += 8;
    two.triangles.push_back(t);
  }
  two.vertices.insert(two.vertices.end(), other.vertices.begin(), other.vertices.end());
  EXPECT_NE(check_closed_surface(two).find("self-intersecting"), std::string::npos) << check_closed_surface(two);
  TriangleSurface flipped_one = cube(1);
  std::swap(flipped_one.triangles[0][1], flipped_one.triangles[0][2]);
  EXPECT_NE(check_closed_surface(flipped_one).find("orientable manifold"), std::string::npos);
  try {
    grid_in_surface({0.5, std::nullopt}, inward, "surface file 'x.stl'");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x.stl"), std::string::npos);
  }
  EXPECT_THROW(read_triangle_surface("/nonexistent/a.stl"), InputError);
  EXPECT_THROW(read_triangle_surface("a.step"), InputError);
}
