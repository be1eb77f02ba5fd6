// Requirement: the cost estimate made before bodies are built (core/cost_estimate.hpp) counts what
// the built bodies then have — dofs, bonds, the stiffness pattern — exactly for box and extruded PD
// grids and for beams, and an upper bound for a body known only by its volume; `auto` chooses by the
// dofs it counts; a scene predicted over the memory available is refused (exit 2, one line, no
// folder) unless --force, and memory that still runs out is a numerical failure naming the stage;
// a coupled scene is estimated again once its tied particles are known.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/assembly.hpp"
#include "core/cost_estimate.hpp"
#include "core/dof_map.hpp"
#include "core/object_factory.hpp"
#include "core/solver_choice.hpp"
#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {

struct Built {
  CostEstimate estimate;
  std::vector<std::shared_ptr<Body>> bodies;
  std::size_t nnz = 0;  ///< K's upper nonzeros with every dof free
  std::vector<double> bonds;
};

/// The estimate of a shipped scene, and the same scene built and its pattern assembled without constraints.
Built build(const std::string& scene, const std::vector<Override>& overrides = {}) {
  Kernel k = test::make_kernel();
  auto s = k.load(test::source_path("share/scenes/" + scene), overrides);
  BuildContext ctx = build_context(*s, 0, false);
  ObjectFactory f(k.registry(), ctx);
  f.make_geometry(*s);
  Built b;
  b.estimate = estimate_cost(*s, k.registry(), ctx);
  b.bodies = f.make_bodies(*s);
  std::vector<const Body*> ptrs;
  for (const auto& body : b.bodies) {
    ptrs.push_back(body.get());
    nlohmann::json facts;
    body->describe(facts);
    b.bonds.push_back(facts.value("bonds", 0.0));
  }
  DofMap dofs(ptrs);
  dofs.finalize();
  SystemAssembler a(dofs);
  a.build_pattern();
  b.nnz = static_cast<std::size_t>(a.matrix().nonZeros());
  return b;
}

}  // namespace

TEST(CostEstimate, BoxGridCountsAreExact) {
  for (const char* scene : {"pd_cantilever.yaml", "pd_bar.yaml"}) {
    const Built b = build(scene);
    ASSERT_EQ(b.bodies.size(), 1u);
    EXPECT_TRUE(b.estimate.exact);
    EXPECT_EQ(b.estimate.dofs, static_cast<double>(b.bodies[0]->dof_count())) << scene;
    EXPECT_EQ(b.estimate.bonds, b.bonds[0]) << scene;
    EXPECT_EQ(b.estimate.stiffness_nnz, static_cast<double>(b.nnz)) << scene;
  }
}

TEST(CostEstimate, ExtrudedSectionCountsAreExactAndThePatternABound) {
  // The seed's I-section block, 25 layers: one layer's points times the layers. K's pattern is an
  // upper bound: in a non-convex section two particles an offset a − b apart need not share a
  // family member inside the body.
  const Built b = build("pd_ibeam_block.yaml", {{"bodies.block.region.to", "424.5"}});
  EXPECT_EQ(b.estimate.dofs, static_cast<double>(b.bodies[0]->dof_count()));
  EXPECT_EQ(b.estimate.bonds, b.bonds[0]);
  EXPECT_GE(b.estimate.stiffness_nnz, static_cast<double>(b.nnz));
  EXPECT_LT(b.estimate.stiffness_nnz, 1.002 * static_cast<double>(b.nnz));
  EXPECT_EQ(b.estimate.solver.type, "petsc");  // auto: a linear static PD-only scene
  EXPECT_EQ(b.estimate.solver.preconditioner, "matrix_free");
}

TEST(CostEstimate, BeamCountsAreExact) {
  for (const char* scene : {"ibeam_l9.yaml", "ibeam_te3.yaml", "square_cantilever.yaml"}) {
    const Built b = build(scene);
    EXPECT_EQ(b.estimate.dofs, static_cast<double>(b.bodies[0]->dof_count())) << scene;
    EXPECT_EQ(b.estimate.stiffness_nnz, static_cast<double>(b.nnz)) << scene;
    EXPECT_EQ(b.estimate.solver.type, "cholmod") << scene;  // auto: no PD body
  }
}

TEST(CostEstimate, AutoChoosesMatrixFreePetscForAnUncoupledPdScene) {
  const Built b = build("pd_notched_block.yaml");  // the scene names no solver
  EXPECT_EQ(b.estimate.solver.type, "petsc");
  EXPECT_EQ(b.estimate.solver.preconditioner, "matrix_free");
  EXPECT_NE(b.estimate.solver.reason.find("100 % of 14400"), std::string::npos) << b.estimate.solver.reason;
  // The pre-crack removes bonds the estimate counts: an upper bound, close.
  EXPECT_GE(b.estimate.bonds, b.bonds[0]);
  EXPECT_LT(b.estimate.bonds, 1.05 * b.bonds[0]);
  const Built coupled = build("ibeam_l9_pd.yaml");
  EXPECT_EQ(coupled.estimate.solver.type, "cholmod");
  EXPECT_NE(coupled.estimate.solver.reason.find("couplings"), std::string::npos);
  // An analysis that needs K assembled (one that cannot solve by an operator) gets bond-factor CG.
  const BodySize pd{14400, true}, beam{3000, false};
  const SolverChoice assembled = choose_solver(std::span(&pd, 1), 0, /*operator_solve=*/false);
  EXPECT_EQ(assembled.type, "cg");
  EXPECT_EQ(assembled.preconditioner, "bond_factor");
  const BodySize mostly_beam[] = {{3000, true}, {9000, false}};
  EXPECT_EQ(choose_solver(mostly_beam, 0, true).type, "cholmod");
  EXPECT_EQ(choose_solver(std::span(&beam, 1), 0, true).type, "cholmod");
}

TEST(CostEstimate, RunReportsTheChoiceAndTheEstimate) {
  const auto dir = test::temp_dir("estimate_run");
  const auto r = test::run_peribeam("run -q " + test::source_path("share/scenes/pd_notched_block.yaml").string() +
                                    " --set outputs=[] -o " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(dir / "out" / "results.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["solver"]["name"], "petsc");
  EXPECT_EQ(j["solver"]["requested"], "auto");
  EXPECT_NE(j["solver"]["choice"].get<std::string>().find("bond part"), std::string::npos);
  EXPECT_EQ(j["solver"]["settings"]["preconditioner"], "gamg");
  EXPECT_EQ(j["solver"]["settings"]["matrix_free"], "true");
  EXPECT_EQ(j["solver"]["settings"]["tolerance"], 1e-10);
  EXPECT_EQ(j["estimate"]["solver"], "petsc matrix_free");
  EXPECT_EQ(j["estimate"]["dofs"], 14400.0);
  const double ratio = j["estimate"]["peak_mib"].get<double>() / j["memory"]["peak_rss_mib"].get<double>();
  EXPECT_GT(ratio, 1 / 1.5);
  EXPECT_LT(ratio, 1.5);
}

TEST(CostEstimate, ATooBigSceneIsRefusedBeforeAnyWork) {
  const auto dir = test::temp_dir("estimate_refuse");
  const std::string scene = test::source_path("share/scenes/pd_ibeam_block.yaml").string();
  const std::string big = " --set bodies.block.spacing=0.1 --set bodies.block.horizon=0.2 -o " + (dir / "out").string();
  const auto check = test::run_peribeam("check " + scene + big);
  EXPECT_EQ(check.exit_code, 0) << check.err;
  EXPECT_NE(check.out.find("7.42e+07 particles"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("exceeds the memory available"), std::string::npos) << check.out;
  const auto r = test::run_peribeam("run " + scene + big);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("pd_ibeam_block.yaml:16:10: body 'block': the run needs about"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(CostEstimate, MemoryThatRunsOutIsANumericalFailureNamingTheStage) {
  // Under a 1.5 GiB address-space limit the 4.7-million-particle block (Δx = 0.25) is refused, and
  // with --force it runs out of memory: exit 1 and the stage, never an internal error.
  const auto dir = test::temp_dir("estimate_oom");
  const std::string run = "run " + test::source_path("share/scenes/pd_ibeam_block.yaml").string() +
                          " --set bodies.block.spacing=0.25 --set bodies.block.horizon=0.5 --set outputs=[] -o " +
                          (dir / "out").string();
  const std::string limit = "ulimit -v 1572864; ";
  const auto refused = test::run_peribeam(run, limit);
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("are available"), std::string::npos) << refused.err;
  const auto forced = test::run_peribeam(run + " --force", limit);
  EXPECT_EQ(forced.exit_code, 1) << forced.err;
  EXPECT_NE(forced.err.find("numerical failure: out of memory during stage '"), std::string::npos) << forced.err;
  EXPECT_EQ(forced.err.find("internal error"), std::string::npos) << forced.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(CostEstimate, ACoupledSceneIsReestimatedOnceTheTiedParticlesAreKnown) {
  // The beam–PD modal scene: the first estimate guesses the reduced factor (0.5× the measured peak
  // before the refinement); with the couplings' rows counted it must come within 1.5×.
  const auto dir = test::temp_dir("estimate_coupled");
  const auto r = test::run_peribeam("run -q " + test::source_path("share/scenes/ibeam_l9_pd_modal.yaml").string() +
                                    " --set outputs=[] -o " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(dir / "out" / "results.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_TRUE(j["estimate"]["couplings_counted"].get<bool>());
  EXPECT_GT(j["estimate"]["coupling_terms"].get<double>(), 0);
  const double ratio = j["estimate"]["peak_mib"].get<double>() / j["memory"]["peak_rss_mib"].get<double>();
  EXPECT_GT(ratio, 1 / 1.5);
  EXPECT_LT(ratio, 1.5);
}
