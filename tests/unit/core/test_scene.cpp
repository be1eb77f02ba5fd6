// Requirement (issue 2): malformed scenes are rejected before any work with one message
// "FILE:LINE:COL: message" naming the offending value; --set overrides are validated the same way;
// the resolved scene (defaults filled in) parses back to the same scene.
#include <gtest/gtest.h>

#include <sstream>

#include "core/scene.hpp"
#include "tests/support/test_support.hpp"

using namespace peribeam;

namespace {

// Line numbers below refer to this text (1-based).
const char* kBase =
    "materials:\n"                          // 1
    "  steel:\n"                            // 2
    "    type: isotropic\n"                 // 3
    "    youngs_modulus: 210000\n"          // 4
    "    poisson_ratio: 0.3\n"              // 5
    "bodies:\n"                             // 6
    "  chain:\n"                            // 7
    "    type: spring_chain\n"              // 8
    "    from: 0\n"                         // 9
    "    to: 1000\n"                        // 10
    "constraints:\n"                        // 11
    "  - type: clamp\n"                     // 12
    "    body: chain\n"                     // 13
    "    at: {y: 0}\n"                      // 14
    "loads:\n"                              // 15
    "  - type: point_force\n"               // 16
    "    at: [0, 1000, 0]\n"                // 17
    "    force: [0, 0, -1]\n"               // 18
    "probes:\n"                             // 19
    "  tip: [0, 1000, 0]\n";                // 20

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

/// kBase with line `line` replaced by `text` ("" deletes it; a text with '\n' inserts lines).
std::string edit(int line, const std::string& text) {
  auto lines = lines_of(kBase);
  std::string out;
  for (int k = 1; k <= static_cast<int>(lines.size()); ++k) {
    if (k == line) {
      if (!text.empty()) out += text + "\n";
    } else {
      out += lines[k - 1] + "\n";
    }
  }
  return out;
}

struct Malformed {
  const char* name;
  std::string text;
  std::vector<Override> overrides;
  std::string where;    // expected "FILE:LINE:COL"
  std::string message;  // expected substring of the message
};

std::vector<Malformed> table() {
  return {
      {"unknown_key", edit(4, "    youngs_modulos: 210000"), {}, "s.yaml:4:5", "unknown key 'youngs_modulos' in material 'steel' (isotropic); did you mean 'youngs_modulus'?"},
      {"duplicate_key", edit(5, "    poisson_ratio: 0.3\n    poisson_ratio: 0.25"), {}, "s.yaml:6:5", "duplicate key 'poisson_ratio'"},
      {"wrong_type", edit(9, "    from: zero"), {}, "s.yaml:9:11", "'from' must be a number, got 'zero'"},
      {"missing_required", edit(10, ""), {}, "s.yaml:8:5", "missing required key 'to' in body 'chain' (spring_chain)"},
      {"out_of_range", edit(5, "    poisson_ratio: 0.5"), {}, "s.yaml:5:20", "'poisson_ratio' = 0.5 is out of range: must be < 0.5"},
      {"unknown_type", edit(8, "    type: spring_chian"), {}, "s.yaml:8:11", "unknown body type 'spring_chian'; did you mean 'spring_chain'?"},
      {"dangling_reference", edit(13, "    body: chian"), {}, "s.yaml:13:11", "body 'chian' is not defined in 'bodies'; did you mean 'chain'?"},
      {"vector_length", edit(18, "    force: [0, -1]"), {}, "s.yaml:18:12", "'force' must have 3 values, got 2"},
      {"bad_choice", std::string(kBase) + "solver: {type: umfpack, constraints: saddle}\n", {}, "s.yaml:21:38",
       "'constraints' = 'saddle' is not one of {saddle_point, eliminate}"},
      {"unknown_top_level", edit(19, "probe:"), {}, "s.yaml:19:1", "unknown top-level key 'probe'; did you mean 'probes'?"},
      {"zero_count", edit(10, "    to: 1000\n    springs: 0"), {}, "s.yaml:11:14", "'springs' = 0 is out of range: must be >= 1"},
      {"integer_expected", edit(10, "    to: 1000\n    springs: 2.5"), {}, "s.yaml:11:14", "'springs' must be an integer, got '2.5'"},
      {"list_expected", std::string(kBase).substr(0, std::string(kBase).find("loads:")) + "loads: {type: point_force}\n", {}, "s.yaml:15:8", "'loads' must be a list, got a map"},
      {"unknown_solver", std::string(kBase) + "solver: {type: cholmd}\n", {}, "s.yaml:21:16", "unknown solver type 'cholmd'; did you mean 'cholmod'?"},
      {"probe_length", edit(20, "  tip: [0, 1000]"), {}, "s.yaml:20:8", "must have 3 values, got 2"},
      {"duplicate_body", edit(10, "    to: 1000\n  chain:\n    type: spring_chain"), {}, "s.yaml:11:3", "duplicate key 'chain' in 'bodies'"},
      {"negative_modulus", edit(4, "    youngs_modulus: -1"), {}, "s.yaml:4:21", "'youngs_modulus' = -1 is out of range: must be > 0"},
      {"override_out_of_range", kBase, {{"bodies.chain.springs", "-3"}}, "--set bodies.chain.springs=-3:1:1",
       "'springs' = -3 is out of range: must be >= 1"},
      {"override_unknown_key", kBase, {{"bodies.chain.sprngs", "3"}}, "--set bodies.chain.sprngs=3:1:1",
       "unknown key 'sprngs' in body 'chain' (spring_chain); did you mean 'springs'?"},
      {"syntax_error", edit(17, "    at: [0, 1000, 0"), {}, "s.yaml:18:", "YAML syntax error"},
  };
}

void PrintTo(const Malformed& m, std::ostream* os) { *os << m.name; }

}  // namespace

class MalformedScene : public ::testing::TestWithParam<Malformed> {};

TEST_P(MalformedScene, GivesLocatedMessage) {
  const Malformed& m = GetParam();
  Kernel k = test::make_kernel();
  try {
    parse_scene(m.text, "s.yaml", m.overrides, k.registry());
    FAIL() << "accepted a malformed scene";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(m.where, 0), 0u) << what;
    EXPECT_NE(what.find(m.message), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Table, MalformedScene, ::testing::ValuesIn(table()),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Scene, MalformedTableHasAtLeastTwelveCases) { EXPECT_GE(table().size(), 12u); }

TEST(Scene, ValidBaseSceneParsesWithDefaults) {
  Kernel k = test::make_kernel();
  Scene s = parse_scene(kBase, "s.yaml", {}, k.registry());
  ASSERT_EQ(s.bodies.size(), 1u);
  EXPECT_EQ(s.bodies[0].name, "chain");
  EXPECT_EQ(s.bodies[0].integer("springs"), 10);  // schema default
  EXPECT_TRUE(s.bodies[0].defaulted.at("springs"));
  EXPECT_EQ(s.solver.type, "cholmod");  // default solver
  ASSERT_EQ(s.probes.size(), 1u);
  EXPECT_DOUBLE_EQ(s.probes[0].point[1], 1000.0);
  EXPECT_EQ(s.bodies[0].location("to").line, 10);
}

TEST(Scene, OverridesReplaceAndAddValues) {
  Kernel k = test::make_kernel();
  Scene s = parse_scene(kBase, "s.yaml",
                        {{"bodies.chain.springs", "25"}, {"loads.0.force", "[0, 0, -7]"}, {"materials.steel.poisson_ratio", "0.2"}},
                        k.registry());
  EXPECT_EQ(s.bodies[0].integer("springs"), 25);
  EXPECT_DOUBLE_EQ(s.loads[0].vec3("force")[2], -7.0);
  EXPECT_DOUBLE_EQ(s.materials[0].real("poisson_ratio"), 0.2);
  EXPECT_THROW(parse_scene(kBase, "s.yaml", {{"loads.3.force", "[0, 0, 1]"}}, k.registry()), InputError);
  // A solver option set on a scene without solver: applies to the default solver.
  Scene m = parse_scene(kBase, "s.yaml", {{"solver.ordering", "metis"}}, k.registry());
  EXPECT_EQ(m.solver.type, "cholmod");
  EXPECT_EQ(m.solver.string("ordering"), "metis");
  EXPECT_THROW(parse_override("no_equals_sign"), InputError);
}

TEST(Scene, ResolvedSceneParsesBackIdentically) {
  Kernel k = test::make_kernel();
  Scene a = parse_scene(kBase, "s.yaml", {{"bodies.chain.springs", "7"}}, k.registry());
  const std::string y1 = resolved_yaml(a);
  Scene b = parse_scene(y1, "resolved.yaml", {}, k.registry());
  EXPECT_EQ(resolved_yaml(b), y1);
  EXPECT_EQ(b.bodies[0].integer("springs"), 7);
  EXPECT_NE(y1.find("tolerance: 1e-10"), std::string::npos) << y1;  // defaults written out
}
