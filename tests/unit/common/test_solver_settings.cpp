// Requirement: results.json reports every solver setting as the solve used it, equal to the
// scene's value in scene.resolved.yaml (the defaults filled in), and the ordering CHOLMOD used.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {

/// Runs the spring chain with `solver`; returns results.json's solver section and the resolved scene's solver map.
std::pair<nlohmann::json, YAML::Node> run_chain(const std::string& solver) {
  auto dir = test::temp_dir("solver_settings");
  auto r = test::run_peribeam("run -q '" + test::source_path("share/scenes/spring_chain.yaml").string() + "' -o '" +
                              (dir / "out").string() + "' --set 'solver=" + solver + "' --set 'outputs=[]'");
  EXPECT_EQ(r.exit_code, 0) << solver << ": " << r.err;
  std::ifstream in(dir / "out" / "results.json");
  auto j = nlohmann::json::parse(in);
  YAML::Node resolved = YAML::LoadFile((dir / "out" / "scene.resolved.yaml").string());
  std::filesystem::remove_all(dir);
  return {j["solver"], resolved["solver"]};
}

}  // namespace

TEST(SolverSettings, EveryReportedSettingEqualsTheResolvedScene) {
  for (const std::string solver :
       {"{type: cholmod}", "{type: cholmod, ordering: metis, tolerance: 1e-11}", "{type: umfpack}",
        "{type: umfpack, constraints: eliminate, tolerance: 1e-12}", "{type: cg, tolerance: 1e-10}",
        "{type: cg, preconditioner: ichol, tolerance: 3e-11, max_iterations: 500}",
        "{type: cg, preconditioner: bond_factor}"}) {
    SCOPED_TRACE(solver);
    const auto [s, scene] = run_chain(solver);
    ASSERT_TRUE(scene.IsMap());
    const auto& settings = s["settings"];
    // Every scene parameter but the type is reported, and nothing the scene does not have.
    std::size_t compared = 0;
    for (const auto& kv : scene) {
      const std::string key = kv.first.as<std::string>();
      if (key == "type") continue;
      ASSERT_TRUE(settings.contains(key)) << key;
      if (settings[key].is_string()) {
        EXPECT_EQ(settings[key].get<std::string>(), kv.second.as<std::string>()) << key;
      } else if (key == "max_iterations" && kv.second.as<double>() == 0) {
        // 0 means 10 × unknowns: the limit applied is reported.
        EXPECT_EQ(settings[key].get<double>(), 10.0 * s["unknowns"].get<double>());
      } else {
        EXPECT_EQ(settings[key].get<double>(), kv.second.as<double>()) << key;
      }
      ++compared;
    }
    EXPECT_EQ(compared, settings.size());
    EXPECT_EQ(s["tolerance"].get<double>(), settings["tolerance"].get<double>());
    // CG's check accepts a drifted residual up to 10× its target; direct solvers accept their tolerance.
    const double slack = s["name"] == "cg" ? 10 : 1;
    EXPECT_DOUBLE_EQ(s["accepted_error"].get<double>(), slack * s["tolerance"].get<double>());
    if (s["name"] == "cholmod") {
      const std::string asked = settings["ordering"].get<std::string>();
      const std::string used = s["ordering"].get<std::string>();
      if (asked == "auto") EXPECT_TRUE(used == "amd" || used == "metis" || used == "nesdis") << used;
      else EXPECT_EQ(used, asked);
    }
  }
}

TEST(SolverSettings, TheIterationLimitReportedIsTheOneThatStopsCg) {
  // One Jacobi-CG iteration cannot solve the chain: the run fails and names that limit.
  auto dir = test::temp_dir("solver_settings");
  auto r = test::run_peribeam("run -q '" + test::source_path("share/scenes/spring_chain.yaml").string() + "' -o '" +
                              (dir / "out").string() + "' --set 'solver={type: cg, max_iterations: 1}'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("in 1 iterations"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "results.json"));
  std::filesystem::remove_all(dir);
}
