// Requirement: `peribeam run` on a shipped scene writes a results.json holding every
// documented field, with probe values equal to the stored ones (tests/regression/expected/).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {
nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}
}  // namespace

TEST(Regression, SpringChainSceneResultsJson) {
  auto dir = test::temp_dir("regr_chain");
  auto r = test::run_peribeam("run -q '" + test::source_path("share/scenes/spring_chain.yaml").string() + "' -o '" +
                              (dir / "out").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = read_json(dir / "out" / "results.json");
  for (const char* key : {"peribeam_version", "status", "scene", "title", "overrides", "bodies", "dofs", "solver",
                          "assembly", "loads", "probes", "couplings", "files", "stages_seconds", "memory"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"total", "fixed", "free", "multipliers", "unknowns_solved", "per_body"})
    EXPECT_TRUE(j["dofs"].contains(key)) << key;
  for (const char* key : {"name", "constraint_method", "residual", "backward_error", "tolerance", "tolerance_kind",
                          "factor_nnz", "factor_mib", "factor_seconds", "solve_seconds", "iterations"})
    EXPECT_TRUE(j["solver"].contains(key)) << key;
  for (const char* stage : {"parse", "geometry", "build", "assemble", "solve", "post", "output", "total"})
    EXPECT_GE(j["stages_seconds"][stage].get<double>(), 0.0) << stage;
  EXPECT_GT(j["memory"]["peak_rss_mib"].get<double>(), 0.0);
  EXPECT_EQ(j["dofs"]["per_body"]["chain"], 33);

  const auto expected = read_json(test::source_path("tests/regression/expected/spring_chain.json"));
  for (const auto& [name, p] : expected["probes"].items())
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(j["probes"][name]["displacement"][c].get<double>(), p["displacement"][c].get<double>(),
                  1e-12 * (1 + std::abs(p["displacement"][c].get<double>())))
          << name << " component " << c;
  std::filesystem::remove_all(dir);
}

TEST(Regression, BeamScenesProbeValues) {
  // Stored values (tests/regression/expected/beam_scenes.json) of displacement components larger
  // than 1e-9 of the scene's largest, to a relative 1e-6: solver round-off passes, model changes fail.
  const auto expected = read_json(test::source_path("tests/regression/expected/beam_scenes.json"));
  for (const auto& [scene, values] : expected["scenes"].items()) {
    auto dir = test::temp_dir("regr_beam");
    auto r = test::run_peribeam("run -q '" + test::source_path("share/scenes/" + scene + ".yaml").string() + "' -o '" +
                                (dir / "out").string() + "'");
    ASSERT_EQ(r.exit_code, 0) << scene << ": " << r.err;
    const auto j = read_json(dir / "out" / "results.json");
    EXPECT_EQ(j["dofs"]["total"], values["dofs"]) << scene;
    double scale = 0;
    for (const auto& [name, p] : values["probes"].items())
      for (int c = 0; c < 3; ++c) scale = std::max(scale, std::abs(p["displacement"][c].get<double>()));
    for (const auto& [name, p] : values["probes"].items())
      for (int c = 0; c < 3; ++c) {
        const double want = p["displacement"][c].get<double>();
        const double got = j["probes"][name]["displacement"][c].get<double>();
        if (std::abs(want) < 1e-9 * scale) continue;
        EXPECT_NEAR(got, want, 1e-6 * std::abs(want)) << scene << " probe " << name << " component " << c;
      }
    std::filesystem::remove_all(dir);
  }
}
