// Requirement: .vtu files written by peribeam read back with VTK to the same points, cells and
// arrays; bad array lengths are refused; no temporary file is left.
#include <gtest/gtest.h>

#include <fstream>

#include "render/vtu_writer.hpp"
#include "tests/support/test_support.hpp"

using namespace peribeam;

TEST(Vtu, RoundTripThroughVtk) {
  auto dir = test::temp_dir("vtu");
  VtuGrid g;
  g.points = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 2, 2};
  g.cell_types = {VtuCell::quad, VtuCell::vertex};
  g.cells = {{0, 1, 2, 3}, {4}};
  g.point_data.push_back({"displacement", 3, std::vector<double>(15, 0.5)});
  g.point_data[0].values[14] = -7.25;
  g.cell_data.push_back({"part", 1, {3, 4}});
  write_vtu(dir / "a.vtu", g);
  VtuGrid r = read_vtu(dir / "a.vtu");
  EXPECT_EQ(r.points, g.points);
  EXPECT_EQ(r.cells, g.cells);
  ASSERT_EQ(r.cell_types.size(), 2u);
  EXPECT_EQ(r.cell_types[0], VtuCell::quad);
  ASSERT_EQ(r.point_data.size(), 1u);
  EXPECT_EQ(r.point_data[0].name, "displacement");
  EXPECT_EQ(r.point_data[0].values, g.point_data[0].values);
  EXPECT_EQ(r.cell_data[0].values, g.cell_data[0].values);
  for (const auto& e : std::filesystem::directory_iterator(dir)) EXPECT_EQ(e.path().filename(), "a.vtu");
  write_pvd(dir / "run.pvd", {"a.vtu"});
  std::ifstream in(dir / "run.pvd");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("file=\"a.vtu\""), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(Vtu, WrongArrayLengthIsRefused) {
  VtuGrid g;
  g.points = {0, 0, 0};
  g.cell_types = {VtuCell::vertex};
  g.cells = {{0}};
  g.point_data.push_back({"u", 3, {1, 2}});
  EXPECT_THROW(write_vtu(std::filesystem::temp_directory_path() / "never.vtu", g), std::invalid_argument);
}
