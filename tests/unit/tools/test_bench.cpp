// Requirement: `peribeam bench` runs a ladder of models of one scene and reports,
// per model, DOFs, stage times, peak memory, probe values and their relative error against the
// reference (command line, ladder file, or the most refined model), marks the Pareto front, and
// writes ladder.md/.csv/.json and a time-against-error PNG. Bad ladder files fail with file:line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "render/figures.hpp"
#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {

std::filesystem::path write_ladder(const std::filesystem::path& dir, const std::string& body) {
  const auto f = dir / "ladder.yaml";
  std::ofstream(f) << "scene: " << test::source_path("share/scenes/square_cantilever.yaml").string() << "\n" << body;
  return f;
}

const char* kTwoModels =
    "title: smoke\n"
    "probes: [tip, mid]\n"
    "component: z\n"
    "models:\n"
    "  - {name: TE-1, set: [\"bodies.beam.expansion={type: taylor, order: 1}\"]}\n"
    "  - {name: TE-3, set: [\"bodies.beam.expansion={type: taylor, order: 3}\"]}\n";

nlohmann::json read_json(const std::filesystem::path& f) {
  std::ifstream in(f);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(Bench, TwoModelLadderAgainstCommandLineReference) {
  const auto dir = test::temp_dir("bench");
  const auto ladder = write_ladder(dir, kTwoModels);
  const auto out = dir / "out";
  auto r =
      test::run_peribeam("bench '" + ladder.string() + "' -o '" + out.string() + "' -q --reference tip=-0.5758,mid=-0.18");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| TE-1 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| TE-3 |"), std::string::npos);
  EXPECT_NE(r.out.find("err(tip)"), std::string::npos);
  for (const char* f : {"ladder.md", "ladder.csv", "ladder.json", "pareto.png", "models/te_1/results/results.json"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  const auto png = read_png(out / "pareto.png");
  EXPECT_GT(png.width, 100);
  const auto j = read_json(out / "ladder.json");
  ASSERT_EQ(j["models"].size(), 2u);
  bool any_pareto = false;
  for (const auto& m : j["models"]) {
    ASSERT_EQ(m["status"], "ok");
    EXPECT_GT(m["unknowns"].get<long>(), 0);
    EXPECT_GT(m["peak_rss_mib"].get<double>(), 0);
    EXPECT_GT(m["stages_seconds"]["total"].get<double>(), 0);
    // The error column is |u − u_ref| / |u_ref| of the probe values it reports.
    const double tip = m["values"]["tip"].get<double>();
    EXPECT_NEAR(m["errors"]["tip"].get<double>(), std::abs(tip + 0.5758) / 0.5758, 1e-12);
    EXPECT_NEAR(m["max_error"].get<double>(), std::max(m["errors"]["tip"].get<double>(), m["errors"]["mid"].get<double>()),
                1e-15);
    any_pareto = any_pareto || m["pareto"].get<bool>();
  }
  EXPECT_TRUE(any_pareto);  // the fastest model is always on the front
  std::filesystem::remove_all(dir);
}

TEST(Bench, MostRefinedModelIsTheDefaultReference) {
  const auto dir = test::temp_dir("bench");
  const auto out = dir / "out";
  auto r = test::run_peribeam("bench '" + write_ladder(dir, kTwoModels).string() + "' -o '" + out.string() +
                              "' -q --no-figures --only TE-1,TE-3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = read_json(out / "ladder.json");
  EXPECT_NE(j["reference"]["source"].get<std::string>().find("TE-3"), std::string::npos);
  EXPECT_TRUE(j["models"][1]["is_reference"].get<bool>());
  EXPECT_GT(j["models"][0]["max_error"].get<double>(), 0);
  EXPECT_FALSE(std::filesystem::exists(out / "pareto.png"));
  std::filesystem::remove_all(dir);
}

TEST(Bench, BadLadderFailsWithLocation) {
  const auto dir = test::temp_dir("bench");
  auto r = test::run_peribeam("bench '" + write_ladder(dir, "probes: [tip]\nmodels:\n  - {name: a, sett: []}\n").string() +
                              "' -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("ladder.yaml:4:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown key 'sett'"), std::string::npos) << r.err;
  // A model that fails is reported in its row and makes the command exit 1.
  auto f = test::run_peribeam(
      "bench '" +
      write_ladder(dir, "probes: [tip]\nmodels:\n  - {name: bad, set: [\"bodies.beam.axis.elements=0\"]}\n").string() +
      "' -o '" + (dir / "out").string() + "' --no-figures");
  EXPECT_EQ(f.exit_code, 1);
  EXPECT_NE(f.out.find("| bad | failed: exit 2"), std::string::npos) << f.out;
  std::filesystem::remove_all(dir);
}
