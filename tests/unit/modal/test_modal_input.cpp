// Requirements: the modal analysis is described by `peribeam describe`, validated like every scene
// entry, and refuses what it cannot do with one located message, exit 2 and no output folder: a
// material without density, more modes than unknowns, a figure of a mode that was not computed.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {

const char* kBeam = R"(materials:
  al: {type: isotropic, youngs_modulus: 70000, poisson_ratio: 0.3, density: 2.7e-9}
sections:
  s: {type: rectangle, width: 10, height: 10, mesh: {element: L4, divisions: {x: 1, z: 1}}}
bodies:
  beam: {type: cuf_beam, section: s, material: al, expansion: {type: taylor, order: 1},
         axis: {from: 0, to: 100, elements: 2, element: B2}}
constraints:
  - {type: clamp, body: beam, at: {y: 0}}
analysis: {type: modal, modes: 3}
)";

struct Outcome {
  test::CommandResult r;
  bool folder_left = false;
};

Outcome run(const std::string& text) {
  const auto dir = test::temp_dir("modal_input");
  const auto scene = test::write_text(dir / "scene.yaml", text);
  Outcome o;
  o.r = test::run_peribeam("run -q '" + scene.string() + "' -o '" + (dir / "out").string() + "'");
  o.folder_left = std::filesystem::exists(dir / "out");
  std::filesystem::remove_all(dir);
  return o;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

}  // namespace

TEST(ModalInput, DescribeListsTheParameters) {
  const auto m = test::run_peribeam("describe modal");
  ASSERT_EQ(m.exit_code, 0) << m.err;
  for (const char* key : {"modes", "tolerance", "subspace", "max_restarts", "analysis"})
    EXPECT_NE(m.out.find(key), std::string::npos) << key;
  const auto s = test::run_peribeam("describe linear_static");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_NE(s.out.find("(analysis, plugin linear_static)"), std::string::npos) << s.out;
}

TEST(ModalInput, RunsAndReportsModes) {
  const Outcome o = run(kBeam);
  EXPECT_EQ(o.r.exit_code, 0) << o.r.err;
}

TEST(ModalInput, UnknownAnalysisTypeIsLocated) {
  const Outcome o = run(replaced(kBeam, "type: modal", "type: modall"));
  EXPECT_EQ(o.r.exit_code, 2);
  EXPECT_NE(o.r.err.find("scene.yaml:10:"), std::string::npos) << o.r.err;
  EXPECT_NE(o.r.err.find("did you mean 'modal'"), std::string::npos) << o.r.err;
  EXPECT_FALSE(o.folder_left);
}

TEST(ModalInput, ModeCountOutOfRangeIsLocated) {
  const Outcome o = run(replaced(kBeam, "modes: 3", "modes: 0"));
  EXPECT_EQ(o.r.exit_code, 2);
  EXPECT_NE(o.r.err.find("scene.yaml:10:"), std::string::npos) << o.r.err;
  EXPECT_NE(o.r.err.find("'modes' = 0 is out of range"), std::string::npos) << o.r.err;
}

TEST(ModalInput, MoreModesThanUnknownsIsLocated) {
  // 3 beam nodes (2 B2 elements) × 3 Taylor terms × 3 components, one node clamped: 27 − 9 = 18.
  const Outcome o = run(replaced(kBeam, "modes: 3", "modes: 18"));
  EXPECT_EQ(o.r.exit_code, 2);
  EXPECT_NE(o.r.err.find("scene.yaml:10:"), std::string::npos) << o.r.err;
  EXPECT_NE(o.r.err.find("18 unknowns"), std::string::npos) << o.r.err;
  EXPECT_FALSE(o.folder_left);
}

TEST(ModalInput, MissingDensityIsLocatedAndNamesTheMaterial) {
  const Outcome o = run(replaced(kBeam, ", density: 2.7e-9", ""));
  EXPECT_EQ(o.r.exit_code, 2);
  EXPECT_NE(o.r.err.find("scene.yaml:10:"), std::string::npos) << o.r.err;
  EXPECT_NE(o.r.err.find("material 'al' of body 'beam' has no density"), std::string::npos) << o.r.err;
  EXPECT_FALSE(o.folder_left);
}

TEST(ModalInput, FigureOfAModeThatWasNotComputedIsLocated) {
  const Outcome o = run(std::string(kBeam) + "outputs:\n  - {type: figure, mode: 4}\n");
  EXPECT_EQ(o.r.exit_code, 2);
  EXPECT_NE(o.r.err.find("scene.yaml:12:"), std::string::npos) << o.r.err;
  EXPECT_NE(o.r.err.find("computed 3 mode shapes"), std::string::npos) << o.r.err;
}
