// Requirement: the command line: help, version, plugins, describe, check, run; exit codes
// 0 ok, 1 numerical failure, 2 bad input; bad input leaves nothing behind in the output folder.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/test_support.hpp"

using namespace peribeam;
using test::run_peribeam;

namespace {
const char* kChain =
    "bodies:\n"
    "  chain: {type: spring_chain, from: 0, to: 10, springs: 5}\n"
    "constraints:\n"
    "  - {type: clamp, body: chain, at: {y: 0}}\n"
    "loads:\n"
    "  - {type: point_force, at: [0, 10, 0], force: [0, 1, 0]}\n";
}

TEST(Cli, HelpVersionAndUsage) {
  auto h = run_peribeam("--help");
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("peribeam run SCENE"), std::string::npos);
  EXPECT_NE(h.out.find("exit codes"), std::string::npos);
  auto v = run_peribeam("version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_EQ(v.out.rfind("peribeam ", 0), 0u);
  EXPECT_EQ(run_peribeam("").exit_code, 2);
  auto bad = run_peribeam("frobnicate");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("unknown command"), std::string::npos);
  EXPECT_EQ(run_peribeam("run --bogus x.yaml").exit_code, 2);
  // A stray (even empty) extra argument is named, with the usage line.
  auto extra = run_peribeam("run a.yaml ''");
  EXPECT_EQ(extra.exit_code, 2);
  EXPECT_NE(extra.err.find("expected one argument, got 2: 'a.yaml', ''"), std::string::npos) << extra.err;
  EXPECT_NE(extra.err.find("usage: peribeam run SCENE"), std::string::npos) << extra.err;
  auto none = run_peribeam("check");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("missing argument"), std::string::npos) << none.err;
}

TEST(Cli, PluginsAndDescribe) {
  auto p = run_peribeam("plugins");
  EXPECT_EQ(p.exit_code, 0);
  for (const char* kind : {"material:", "section:", "body:", "coupling:", "load:", "constraint:", "solver:", "output:"})
    EXPECT_NE(p.out.find(kind), std::string::npos) << kind;
  EXPECT_NE(p.out.find("spring_chain"), std::string::npos);
  auto d = run_peribeam("describe spring_chain");
  EXPECT_EQ(d.exit_code, 0);
  EXPECT_NE(d.out.find("axial_stiffness (real, force) default 1"), std::string::npos) << d.out;
  auto n = run_peribeam("describe spring_chian");
  EXPECT_EQ(n.exit_code, 2);
  EXPECT_NE(n.err.find("did you mean 'spring_chain'"), std::string::npos) << n.err;
}

TEST(Cli, CheckAcceptsShippedScenes) {
  for (const auto& e : std::filesystem::directory_iterator(test::source_path("share/scenes"))) {
    if (e.path().extension() != ".yaml") continue;
    auto r = run_peribeam("check '" + e.path().string() + "'");
    EXPECT_EQ(r.exit_code, 0) << e.path() << ": " << r.err;
  }
}

TEST(Cli, BadInputExitsTwoAndWritesNothing) {
  auto dir = test::temp_dir("cli_bad");
  auto scene = test::write_text(dir / "bad.yaml", std::string(kChain) + "probes:\n  p: [0, 5]\n");
  auto out = dir / "out";
  auto r = run_peribeam("run '" + scene.string() + "' -o '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(scene.string() + ":8:6: "), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));

  // A load outside every body is found at build time: still exit 2 and no output folder left.
  auto outside = test::write_text(dir / "outside.yaml",
                                  std::string(kChain) + "  - {type: point_force, at: [3, 5, 0], force: [1, 0, 0]}\n");
  r = run_peribeam("run '" + outside.string() + "' -o '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(outside.string() + ":7:29: the point force lies outside every body"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));

  // An output folder that cannot be created.
  auto blocker = test::write_text(dir / "file", "x");
  auto good = test::write_text(dir / "good.yaml", kChain);
  r = run_peribeam("run '" + good.string() + "' -o '" + (blocker / "sub").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot create output folder"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

TEST(Cli, SingularModelExitsOneNamingTheBody) {
  auto dir = test::temp_dir("cli_singular");
  // No constraint: the chain can move rigidly.
  auto scene = test::write_text(dir / "free.yaml",
                                "bodies:\n  chain: {type: spring_chain, from: 0, to: 10, springs: 5}\n"
                                "loads:\n  - {type: point_force, at: [0, 10, 0], force: [0, 1, 0]}\n");
  auto r = run_peribeam("run '" + scene.string() + "' -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("numerical failure"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("body 'chain'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "results.json"));
  std::filesystem::remove_all(dir);
}

TEST(Cli, RunWritesResultsAndHonoursOverrides) {
  auto dir = test::temp_dir("cli_run");
  auto scene = test::write_text(dir / "chain.yaml", std::string(kChain) + "probes:\n  tip: [0, 10, 0]\n");
  auto r = run_peribeam("run -q '" + scene.string() + "' -o '" + (dir / "out").string() +
                        "' --set bodies.chain.axial_stiffness=4");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << "quiet run printed: " << r.out;
  std::ifstream in(dir / "out" / "results.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto j = nlohmann::json::parse(text);
  // u_y(tip) = F L / EA = 1 * 10 / 4.
  EXPECT_NEAR(j["probes"]["tip"]["displacement"][1].get<double>(), 2.5, 1e-12);
  EXPECT_EQ(j["overrides"][0], "bodies.chain.axial_stiffness=4");
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "scene.resolved.yaml"));
  // No temporary files are left behind.
  for (const auto& e : std::filesystem::directory_iterator(dir / "out"))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
  std::filesystem::remove_all(dir);
}
