// Requirement: a scene's `accuracy:` (and `peribeam run --target-error`) is validated like every
// other key (one located line, exit 2); Richardson's correction is exact on a power law and falls
// back to the stated assumptions; the model grid of a scene's CUF beams has the documented levels;
// a run reports the chosen model, its estimate per probe, the cost and the rejected models, and a
// target no model within the budget meets exits 1 with one line and still writes results.json.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/scene.hpp"
#include "tests/support/test_support.hpp"
#include "tools/accuracy.hpp"

using namespace peribeam;

namespace {

// Line numbers below refer to this text (1-based).
const char* kBeam =
    "materials:\n"                                                                                      // 1
    "  al: {type: isotropic, youngs_modulus: 70000, poisson_ratio: 0.3}\n"                              // 2
    "sections:\n"                                                                                       // 3
    "  sq: {type: rectangle, width: 100, height: 100, mesh: {element: L9, divisions: {x: 2, z: 2}}}\n"  // 4
    "bodies:\n"                                                                                         // 5
    "  beam: {type: cuf_beam, section: sq, material: al, expansion: {type: taylor, order: 2},\n"        // 6
    "         axis: {from: 0, to: 1000, elements: 4, element: B4}}\n"                                   // 7
    "constraints:\n"                                                                                    // 8
    "  - {type: clamp, body: beam, at: {y: 0}}\n"                                                       // 9
    "loads:\n"                                                                                          // 10
    "  - {type: surface_traction, body: beam, y: 1000, total_force: [0, 0, -1000]}\n"                   // 11
    "probes:\n"                                                                                         // 12
    "  tip: [0, 1000, 0]\n"                                                                             // 13
    "  mid: [0, 500, 0]\n";                                                                             // 14

std::string with_accuracy(const std::string& line) { return std::string(kBeam) + line + "\n"; }  // line 15

struct Bad {
  const char* name;
  std::string accuracy;  ///< line 15
  std::vector<Override> overrides;
  std::string where, message;
};

class BadAccuracy : public ::testing::TestWithParam<Bad> {};

TEST_P(BadAccuracy, GivesOneLocatedLine) {
  const Bad& b = GetParam();
  Kernel k = test::make_kernel();
  try {
    parse_scene(with_accuracy(b.accuracy), "s.yaml", b.overrides, k.registry());
    FAIL() << "accepted " << b.accuracy;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(b.where, 0), 0u) << what;
    EXPECT_NE(what.find(b.message), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, BadAccuracy,
    ::testing::Values(
        Bad{"UnknownProbe",
            "accuracy: {target: 0.01, probes: [tip, tpi]}",
            {},
            "s.yaml:15:40",
            "unknown probe 'tpi' in accuracy probes; did you mean 'tip'?"},
        Bad{"TargetAboveOne", "accuracy: {target: 1.5}", {}, "s.yaml:15:20", "must lie in (0, 1)"},
        Bad{"TargetZero", "accuracy: {target: 0}", {}, "s.yaml:15:20", "must lie in (0, 1)"},
        Bad{"TargetNegativePercent", "accuracy: {target: -2%}", {}, "s.yaml:15:20", "must lie in (0, 1)"},
        Bad{"TargetNotANumber", "accuracy: {target: small}", {}, "s.yaml:15:20", "relative error such as"},
        Bad{"MissingTarget", "accuracy: {probes: [tip]}", {}, "s.yaml:15:11", "missing required key 'target'"},
        Bad{"UnknownKey",
            "accuracy: {target: 0.01, probs: [tip]}",
            {},
            "s.yaml:15:26",
            "unknown key 'probs' in 'accuracy'; did you mean 'probes'?"},
        Bad{"DuplicateProbe", "accuracy: {target: 0.01, probes: [tip, tip]}", {}, "s.yaml:15:40", "listed twice"},
        Bad{"BadQuantity", "accuracy: {target: 0.01, quantity: w}", {}, "s.yaml:15:36", "must be one of magnitude, x, y, z"},
        Bad{"BudgetUnknownsNotWhole",
            "accuracy: {target: 0.01, budget: {unknowns: 2.5}}",
            {},
            "s.yaml:15:45",
            "whole number"},
        Bad{"BudgetSecondsNegative",
            "accuracy: {target: 0.01, budget: {seconds: -1}}",
            {},
            "s.yaml:15:44",
            "positive number"},
        Bad{"BudgetUnknownKey",
            "accuracy: {target: 0.01, budget: {memory: 1}}",
            {},
            "s.yaml:15:35",
            "unknown key 'memory' in accuracy budget"},
        Bad{"TargetErrorOption", "", {{"accuracy.target", "150%"}}, "--set accuracy.target=150%", "must lie in (0, 1)"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Accuracy, SceneKeyReadsPercentDefaultsAndBudget) {
  Kernel k = test::make_kernel();
  const Scene s =
      parse_scene(with_accuracy("accuracy: {target: 0.5%, budget: {unknowns: 9000}}"), "s.yaml", {}, k.registry());
  ASSERT_TRUE(s.accuracy);
  EXPECT_DOUBLE_EQ(s.accuracy->target, 0.005);
  EXPECT_EQ(s.accuracy->probes, (std::vector<std::string>{"tip", "mid"}));  // every probe, in scene order
  EXPECT_EQ(s.accuracy->quantity, "magnitude");
  EXPECT_EQ(s.accuracy->max_unknowns, 9000);
  EXPECT_DOUBLE_EQ(s.accuracy->max_seconds, 600);
  // --target-error is `--set accuracy.target`: it creates the key in a scene without one.
  const Scene t = parse_scene(kBeam, "s.yaml", {{"accuracy.target", "0.02"}}, k.registry());
  ASSERT_TRUE(t.accuracy);
  EXPECT_DOUBLE_EQ(t.accuracy->target, 0.02);
  EXPECT_FALSE(parse_scene(kBeam, "s.yaml", {}, k.registry()).accuracy);
  EXPECT_EQ(parse_fraction("0.5 %"), 0.005);
  EXPECT_FALSE(parse_fraction("0.5%%"));
  EXPECT_FALSE(parse_fraction(""));
}

TEST(Accuracy, RichardsonIsExactOnAPowerLaw) {
  // u(h) = 2 − 3 h^1.5 on unequal steps: the correction from the middle level is 2 − u exactly.
  const auto u = [](double h) { return 2 - 3 * std::pow(h, 1.5); };
  const double h0 = 1.0 / 5, h1 = 1.0 / 8, h2 = 1.0 / 10, down = u(h0);
  EXPECT_NEAR(extrapolated_correction(u(h1), h1, u(h2), h2, &down, h0, 2), 2 - u(h1), 1e-12);
  // The observed order above the trusted one is not used: capped at 1 the correction is larger.
  EXPECT_GT(extrapolated_correction(u(h1), h1, u(h2), h2, &down, h0, 1), 2 - u(h1));
  // Two levels: order 1 assumed, (up − u)·h/(h − h_up).
  EXPECT_NEAR(extrapolated_correction(1.0, 0.5, 1.5, 0.25, nullptr, 0), 0.5 * 0.5 / 0.25, 1e-12);
  // Differences of opposite sign: order 1 again, not an extrapolation through the oscillation.
  const double osc = 1.4;
  EXPECT_NEAR(extrapolated_correction(1.0, 0.5, 1.5, 0.25, &osc, 1), 1.0, 1e-12);
  // A slowly converging sequence (ratio of differences near 1) keeps the smallest order, 0.5.
  const double slow = 0.01;
  const double c = extrapolated_correction(1.0, 0.5, 1.99, 0.25, &slow, 1);
  EXPECT_NEAR(c, 0.99 * std::sqrt(0.5) / (std::sqrt(0.5) - std::sqrt(0.25)), 1e-12);
}

TEST(Accuracy, GridOfTheIBeamScene) {
  Kernel k = test::make_kernel();
  const Scene s = load_scene(test::source_path("share/scenes/ibeam_l9.yaml"), {}, k.registry());
  const auto dims = accuracy_dimensions(s);
  ASSERT_EQ(dims.size(), 2u);
  EXPECT_EQ(dims[0].name, "section ibeam");
  ASSERT_EQ(dims[0].levels.size(), 6u);
  EXPECT_EQ(dims[0].levels[0].label, "L4 ×1");
  EXPECT_EQ(dims[0].levels[3].label, "L16 ×2");
  EXPECT_NE(std::find(dims[0].levels[3].set.begin(), dims[0].levels[3].set.end(),
                      "sections.ibeam.mesh.divisions.flange=[4, 2, 4]"),
            dims[0].levels[3].set.end());
  EXPECT_TRUE(dims[1].axial);
  EXPECT_EQ(dims[1].levels.front().label, "5 B4");
  EXPECT_EQ(dims[1].levels.back().label, "80 B4");
  EXPECT_DOUBLE_EQ(dims[1].max_order, 1);  // equal elements
  // A kinematics span on its own section: a dimension of its own (the expansion is chosen per span).
  const Scene m =
      load_scene(test::source_path("share/scenes/ibeam_l9.yaml"),
                 {{"sections.l16", "{type: i_section, flange_width: 41, flange_thickness: 3, web_thickness: 3, height: 47}"},
                  {"bodies.beam.kinematics", "[{from: 500, to: 1000, section: l16, expansion: {type: lagrange}}]"}},
                 k.registry());
  const auto mdims = accuracy_dimensions(m);
  ASSERT_EQ(mdims.size(), 3u);
  EXPECT_EQ(mdims[0].name, "section ibeam");
  EXPECT_EQ(mdims[1].name, "section l16");
  EXPECT_TRUE(mdims[2].axial);
  // A TE body: its order (TE-2 … with poisson_correction auto) and its axis, graded here.
  const Scene t = parse_scene(kBeam, "s.yaml", {{"bodies.beam.axis.grading", "{ratio: 4}"}}, k.registry());
  const auto tdims = accuracy_dimensions(t);
  ASSERT_EQ(tdims.size(), 2u);
  EXPECT_EQ(tdims[0].levels.front().label, "TE-2");
  EXPECT_EQ(tdims[1].levels.front().label, "2 B4 graded 4:1");
  EXPECT_DOUBLE_EQ(tdims[1].max_order, 2);
}

TEST(Accuracy, RunReportsChoiceEstimateCostAndRejectedModels) {
  const auto dir = test::temp_dir("accuracy");
  const auto scene = test::write_text(dir / "beam.yaml", with_accuracy("accuracy: {target: 2%, quantity: z}"));
  const auto r = test::run_peribeam("run '" + scene.string() + "' -q -o '" + (dir / "out").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("target error 2.00 % met: ", 0), 0u) << r.out;
  std::ifstream in(dir / "out" / "results.json");
  const auto j = nlohmann::json::parse(in);
  const auto& a = j["accuracy"];
  EXPECT_TRUE(a["met"].get<bool>());
  EXPECT_DOUBLE_EQ(a["target"].get<double>(), 0.02);
  ASSERT_TRUE(a["estimated_errors"].contains("tip"));
  double worst = 0;
  for (const auto& [p, e] : a["estimated_errors"].items()) worst = std::max(worst, e.get<double>());
  EXPECT_LE(worst, 0.02);
  EXPECT_GE(a["cost"]["solves"].get<int>(), 3);  // the model and one enrichment per dimension at least
  EXPECT_GT(a["cost"]["unknowns"].get<long>(), j["dofs"]["unknowns_solved"].get<long>());
  int chosen = 0, rejected = 0;
  for (const auto& m : a["models"]) {
    chosen += m["status"] == "chosen";
    if (m["status"].get<std::string>().rfind("rejected", 0) == 0) {
      ++rejected;
      EXPECT_GT(m["estimated_error"].get<double>(), 0.02);
    }
    EXPECT_GT(m["seconds"].get<double>(), 0);
  }
  EXPECT_EQ(chosen, 1);
  EXPECT_GE(rejected, 1);  // TE-2 on two elements is nowhere near 2 %
  EXPECT_EQ(j["probes"]["tip"]["displacement"][2].get<double>(), [&] {
    for (const auto& m : a["models"])
      if (m["status"] == "chosen") return m["values"]["tip"].get<double>();
    return 0.0;
  }());
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "scene.resolved.yaml"));
  std::filesystem::remove_all(dir);
}

TEST(Accuracy, UnreachableTargetExitsOneWithOneLineAndSaysWhatWasTried) {
  const auto dir = test::temp_dir("accuracy");
  const auto scene =
      test::write_text(dir / "beam.yaml", with_accuracy("accuracy: {target: 1e-6, budget: {unknowns: 1000}}"));
  const auto r = test::run_peribeam("run '" + scene.string() + "' -q -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.out.rfind("target error 0.000 % not met within the budget", 0), 0u) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  std::ifstream in(dir / "out" / "results.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_FALSE(j["accuracy"]["met"].get<bool>());
  bool over = false;
  for (const auto& m : j["accuracy"]["models"]) over |= m["status"].get<std::string>().rfind("over budget", 0) == 0;
  EXPECT_TRUE(over);
  std::filesystem::remove_all(dir);
}

TEST(Accuracy, BadTargetErrorOnTheCommandLineIsOneLocatedLineExitTwo) {
  const auto dir = test::temp_dir("accuracy");
  const auto scene = test::write_text(dir / "beam.yaml", kBeam);
  const auto r =
      test::run_peribeam("run '" + scene.string() + "' -q -o '" + (dir / "out").string() + "' --target-error 120%");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("--set accuracy.target=120%", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("must lie in (0, 1)"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  std::filesystem::remove_all(dir);
}

}  // namespace
