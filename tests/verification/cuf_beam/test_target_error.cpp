// Requirement: the model chosen from a target error (tools/accuracy.hpp, docs/cuf_beam.md "Choosing
// the model from a target error") comes with an estimate that bounds the true error within a factor
// of two — effectivity, estimated over true error, in [0.5, 2] at every probe — at targets 2 %, 1 %,
// 0.5 % and 0.3 %, judged against the CalculiX C3D20 solids of tests/verification/reference/:
// the seed-like I-beam (ibeam_ccx) on its equal 10-element axis and graded 16:1 towards both ends,
// and the square cantilever under the end-face traction of share/bench/square_cantilever.yaml
// (square_ccx). The chosen model's true error is then at most target / 0.5 = 2 × target, which is
// asserted; docs/benchmarks.md ("Target error") lists the measured ratios (≤ 1.11 × target). The
// I-beam on equal elements at 0.3 % takes about 40 s and is measured there, not here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {

nlohmann::json read_json(const std::filesystem::path& f) {
  std::ifstream in(f);
  if (!in) return nlohmann::json();
  return nlohmann::json::parse(in);
}

struct Case {
  std::string scene;                  ///< under share/scenes
  std::vector<std::string> set;       ///< --set overrides
  std::map<std::string, double> ref;  ///< probe → reference u_z
};

void check_targets(const std::string& label, const Case& c, const std::vector<double>& targets) {
  const auto dir = test::temp_dir("target_error");
  std::string probes;
  for (const auto& [p, v] : c.ref) probes += (probes.empty() ? "" : ", ") + p;
  for (double target : targets) {
    const auto out = dir / ("t" + std::to_string(target));
    std::string args = "run '" + test::source_path("share/scenes/" + c.scene).string() + "' -q -o '" + out.string() +
                       "' --target-error " + std::to_string(target) +
                       " --set 'accuracy.quantity=z' --set 'accuracy.probes=[" + probes + "]'";
    for (const auto& s : c.set) args += " --set '" + s + "'";
    const auto r = test::run_peribeam(args);
    ASSERT_EQ(r.exit_code, 0) << label << " target " << target << ": " << r.out << r.err;
    const auto j = read_json(out / "results.json");
    const auto& a = j["accuracy"];
    ASSERT_TRUE(a["met"].get<bool>()) << r.out;
    double worst_true = 0, worst_est = 0;
    std::string line;
    for (const auto& [p, ref] : c.ref) {
      const double u = j["probes"][p]["displacement"][2].get<double>();
      const double truth = std::abs(u - ref) / std::abs(ref);
      const double est = a["estimated_errors"][p].get<double>();
      worst_true = std::max(worst_true, truth);
      worst_est = std::max(worst_est, est);
      char buf[160];
      std::snprintf(buf, sizeof buf, " %s est %.3f %% true %.3f %% eff %.2f;", p.c_str(), 100 * est, 100 * truth,
                    est / truth);
      line += buf;
      EXPECT_GE(est / truth, 0.5) << label << " target " << target << " probe " << p << ":" << line;
      EXPECT_LE(est / truth, 2.0) << label << " target " << target << " probe " << p << ":" << line;
    }
    EXPECT_LE(worst_est, target);  // met means met by the estimate
    EXPECT_LE(worst_true, 2 * target) << label << " target " << target << ":" << line;
    std::printf("[ target error ] %s %.2f %%: %s, %ld unknowns;%s true/target %.2f; %d solves %.1f s\n", label.c_str(),
                100 * target, a["chosen"].get<std::string>().c_str(), j["dofs"]["unknowns_solved"].get<long>(), line.c_str(),
                worst_true / target, a["cost"]["solves"].get<int>(), a["cost"]["seconds"].get<double>());
  }
  std::filesystem::remove_all(dir);
}

Case ibeam(const std::vector<std::string>& set) {
  const auto ref = read_json(test::source_path("tests/verification/reference/ibeam_ccx/reference.json"));
  Case c{"ibeam_l9.yaml", {"outputs=[]"}, {}};
  for (const auto& s : set) c.set.push_back(s);
  for (const char* p : {"A", "B"}) c.ref[p] = ref["best_estimate"][p]["uz"].get<double>();
  return c;
}

}  // namespace

TEST(TargetError, IBeamEqualElements) { check_targets("I-beam, equal elements", ibeam({}), {0.02, 0.01, 0.005}); }

TEST(TargetError, IBeamGradedAxis) {
  check_targets(
      "I-beam, graded 16:1",
      ibeam({"bodies.beam.axis={from: 0, to: 1000, elements: 8, element: B4, grading: {ratio: 16, towards: [ends]}}"}),
      {0.02, 0.01, 0.005, 0.003});
}

TEST(TargetError, SquareCantilever) {
  const auto ref = read_json(test::source_path("tests/verification/reference/square_ccx/reference.json"));
  ASSERT_TRUE(ref.contains("best_estimate")) << "square_ccx/reference.json missing";
  Case c{"square_cantilever.yaml",
         {"loads.0={type: surface_traction, body: beam, y: 1000, total_force: [0, 0, -1000]}"},
         {}};
  for (const char* p : {"tip", "mid"}) c.ref[p] = ref["best_estimate"][p]["uz"].get<double>();
  check_targets("square cantilever", c, {0.02, 0.01, 0.005, 0.003});
}
