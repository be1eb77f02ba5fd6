// Parsing a scene: the document's sections, entries and probes (values are validated by
// SceneValidator, overrides applied by apply_overrides, the resolved YAML written in
// core/scene_resolved_yaml.cpp).

#include "core/scene.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/scene_overrides.hpp"
#include "core/scene_validator.hpp"

namespace peribeam {

std::vector<const ParamSet*> Scene::entries(Kind kind) const {
  const std::vector<ParamSet>* list = nullptr;
  switch (kind) {
    case Kind::material: list = &materials; break;
    case Kind::section: list = &sections; break;
    case Kind::body: list = &bodies; break;
    case Kind::coupling: list = &couplings; break;
    case Kind::load: list = &loads; break;
    case Kind::constraint: list = &constraints; break;
    case Kind::output: list = &outputs; break;
    case Kind::solver: return {&solver};
    case Kind::analysis: return {&analysis};
  }
  std::vector<const ParamSet*> out;
  for (const auto& p : *list) out.push_back(&p);
  return out;
}

namespace {

/// Top-level keys, their kind, and whether they are maps of named entries.
struct Section {
  const char* key;
  Kind kind;
  bool named;
};
constexpr Section kTopLevel[] = {
    {"materials", Kind::material, true},  {"sections", Kind::section, true},        {"bodies", Kind::body, true},
    {"couplings", Kind::coupling, false}, {"constraints", Kind::constraint, false}, {"loads", Kind::load, false},
    {"outputs", Kind::output, false},
};

const char* plural(const std::string& kind) {
  if (kind == "material") return "materials";
  if (kind == "section") return "sections";
  if (kind == "body") return "bodies";
  return "?";
}

/// The `probes:` map: a point, or {at: point, body: name}.
void parse_probes(const YAML::Node& pn, SceneValidator& v, Scene& scene) {
  for (auto& [k, p] : v.map_entries(pn, "'probes'")) {
    Probe probe;
    probe.name = k.Scalar();
    probe.where = v.at(k);
    YAML::Node point = p;
    if (p.IsMap()) {
      for (auto& [pk, pv] : v.map_entries(p, "probe '" + probe.name + "'")) {
        const std::string key = pk.Scalar();
        if (key != "at" && key != "body") {
          std::string near = nearest(key, {"at", "body"});
          v.fail(pk, "unknown key '" + key + "' in probe '" + probe.name + "'" +
                         (near.empty() ? " (valid: at body)" : "; did you mean '" + near + "'?"));
        }
      }
      point.reset(p["at"]);
      if (!point) v.fail(p, "missing required key 'at' in probe '" + probe.name + "'");
      if (YAML::Node b = p["body"]) {
        if (!b.IsScalar()) v.fail(b, "'body' must be a name");
        probe.body = b.Scalar();
        v.refs.push_back({"body", probe.body, v.at(b)});
      }
    }
    ParamSpec spec;
    spec.name = "probe " + probe.name;
    spec.type = ParamType::vec3;
    auto xyz = v.as_reals(point, spec);
    probe.point = {xyz[0], xyz[1], xyz[2]};
    scene.probes.push_back(probe);
  }
}

/// Every name a reference parameter gave must be an entry of its kind.
void check_references(const SceneValidator& v, const std::map<std::string, std::set<std::string>>& defined) {
  for (const auto& r : v.refs) {
    const auto it = defined.find(r.kind);
    const std::set<std::string> none;
    const auto& names = it == defined.end() ? none : it->second;
    if (names.count(r.name)) continue;
    std::vector<std::string> list(names.begin(), names.end());
    std::string near = nearest(r.name, list);
    std::string msg = r.kind + " '" + r.name + "' is not defined in '" + plural(r.kind) + "'";
    if (!near.empty()) msg += "; did you mean '" + near + "'?";
    else if (list.empty()) msg += " (there are none)";
    else {
      msg += " (defined:";
      for (const auto& nm : list) msg += " " + nm;
      msg += ")";
    }
    throw InputError(r.where, msg);
  }
}

/// The scene's list of a kind.
std::vector<ParamSet>& list_of(Scene& scene, Kind kind) {
  switch (kind) {
    case Kind::material: return scene.materials;
    case Kind::section: return scene.sections;
    case Kind::body: return scene.bodies;
    case Kind::coupling: return scene.couplings;
    case Kind::constraint: return scene.constraints;
    case Kind::load: return scene.loads;
    default: return scene.outputs;
  }
}

/// The entries of the top-level maps and lists; the names of named entries into `defined`.
void parse_entries(const YAML::Node& root, SceneValidator& v, Scene& scene,
                   std::map<std::string, std::set<std::string>>& defined) {
  for (const auto& s : kTopLevel) {
    YAML::Node n = root[s.key];
    auto& list = list_of(scene, s.kind);
    if (!n || n.IsNull()) continue;
    if (s.named) {
      for (auto& [k, entry] : v.map_entries(n, std::string("'") + s.key + "'")) {
        const std::string name = k.Scalar();
        list.push_back(v.entry(entry, s.kind, name, std::string(to_string(s.kind)) + " '" + name + "'"));
        defined[to_string(s.kind)].insert(name);
      }
    } else {
      if (!n.IsSequence()) v.fail(n, std::string("'") + s.key + "' must be a list, got " + SceneValidator::kind_of(n));
      std::size_t idx = 0;
      for (const auto& entry : n) {
        list.push_back(v.entry(entry, s.kind, "", std::string(to_string(s.kind)) + " " + std::to_string(idx)));
        ++idx;
      }
    }
  }
}

Scene build_scene(YAML::Node root, const std::string& file, const std::vector<Override>& overrides,
                  const Registry& registry) {
  SceneValidator v(file, registry);
  if (!root.IsDefined() || root.IsNull()) throw InputError({file, 1, 1}, "the scene is empty");
  if (!root.IsMap()) v.fail(root, "a scene must be a map of sections (bodies:, loads:, ...)");
  apply_overrides(root, overrides, v.override_nodes);

  Scene scene;
  scene.file = file;
  scene.overrides = overrides;
  std::vector<std::string> top;
  for (const auto& s : kTopLevel) top.push_back(s.key);
  for (const char* k : {"title", "probes", "solver", "analysis"}) top.push_back(k);
  for (auto& [k, value] : v.map_entries(root, "the scene")) {
    const std::string key = k.Scalar();
    if (std::find(top.begin(), top.end(), key) == top.end()) {
      std::string near = nearest(key, top);
      v.fail(k, "unknown top-level key '" + key + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?"));
    }
  }
  if (YAML::Node t = root["title"]) {
    if (!t.IsScalar()) v.fail(t, "'title' must be text");
    scene.title = t.Scalar();
  }

  std::map<std::string, std::set<std::string>> defined;
  parse_entries(root, v, scene, defined);
  // Solver and analysis: one map each with a type; the registry's default when absent.
  auto single = [&](const char* key, Kind kind, ParamSet& out) {
    YAML::Node n = root[key];
    if (n && !n.IsNull()) {
      out = v.entry(n, kind, "", key);
    } else if (const TypeInfo* def = registry.default_type(kind)) {
      YAML::Node d(YAML::NodeType::Map);
      d["type"] = def->name;
      out = v.entry(d, kind, "", key);
    }
  };
  single("solver", Kind::solver, scene.solver);
  single("analysis", Kind::analysis, scene.analysis);
  if (YAML::Node pn = root["probes"]) parse_probes(pn, v, scene);
  check_references(v, defined);
  return scene;
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& file, const std::vector<Override>& overrides,
                  const Registry& registry) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError({file, e.mark.line + 1, e.mark.column + 1}, "YAML syntax error: " + e.msg);
  }
  return build_scene(root, file, overrides, registry);
}

ParamSet parse_entry(const std::string& text, Kind kind, const std::string& origin, const Registry& registry) {
  SceneValidator v(origin, registry);
  return v.entry(YAML::Load(text), kind, "", origin);
}

Scene load_scene(const std::filesystem::path& file, const std::vector<Override>& overrides, const Registry& registry) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError("cannot open scene file '" + file.string() + "'");
  std::stringstream buf;
  buf << in.rdbuf();
  return parse_scene(buf.str(), file.string(), overrides, registry);
}

}  // namespace peribeam
