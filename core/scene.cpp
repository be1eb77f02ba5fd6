#include "core/scene.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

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

Override parse_override(const std::string& arg) {
  auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set expects path.to.key=value, got '" + arg + "'");
  return {arg.substr(0, eq), arg.substr(eq + 1)};
}

namespace {

/// Top-level keys, their kind, and whether they are maps of named entries.
struct Section {
  const char* key;
  Kind kind;
  bool named;
};
constexpr Section kTopLevel[] = {
    {"materials", Kind::material, true}, {"sections", Kind::section, true},
    {"bodies", Kind::body, true},        {"couplings", Kind::coupling, false},
    {"constraints", Kind::constraint, false}, {"loads", Kind::load, false},
    {"outputs", Kind::output, false},
};

const char* plural(const std::string& kind) {
  if (kind == "material") return "materials";
  if (kind == "section") return "sections";
  if (kind == "body") return "bodies";
  return "?";
}

struct Validator {
  std::string file;
  const Registry& registry;
  /// Nodes that came from --set, with the override text that made them.
  std::vector<std::pair<YAML::Node, std::string>> override_nodes;
  /// Reference parameters to check once every named entry is known.
  struct PendingRef {
    std::string kind, name;
    SourceLocation where;
  };
  std::vector<PendingRef> refs;

  SourceLocation at(const YAML::Node& n) const {
    for (const auto& [node, text] : override_nodes)
      if (node.is(n)) return {"--set " + text, 1, std::max(0, n.Mark().column) + 1};
    const YAML::Mark m = n.Mark();
    if (m.line < 0) return {file, 0, 0};
    return {file, m.line + 1, m.column + 1};
  }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& msg) const { throw InputError(at(n), msg); }

  static std::string kind_of(const YAML::Node& n) {
    switch (n.Type()) {
      case YAML::NodeType::Map: return "a map";
      case YAML::NodeType::Sequence: return "a list";
      case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
      case YAML::NodeType::Null: return "nothing";
      default: return "an undefined value";
    }
  }

  /// Map entries in order; rejects non-maps and duplicate keys.
  std::vector<std::pair<YAML::Node, YAML::Node>> map_entries(const YAML::Node& n, const std::string& what) const {
    if (n.IsNull()) return {};
    if (!n.IsMap()) fail(n, what + " must be a map, got " + kind_of(n));
    std::vector<std::pair<YAML::Node, YAML::Node>> out;
    std::map<std::string, YAML::Node> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (!it->first.IsScalar()) fail(it->first, "keys in " + what + " must be plain names");
      const std::string key = it->first.Scalar();
      if (auto s = seen.find(key); s != seen.end())
        fail(it->first, "duplicate key '" + key + "' in " + what + " (first given at line " +
                            std::to_string(at(s->second).line) + ")");
      seen.emplace(key, it->first);
      out.emplace_back(it->first, it->second);
    }
    return out;
  }

  double as_real(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, "'" + key + "' must be a number, got " + kind_of(n));
    const std::string& s = n.Scalar();
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(s, &used);
    } catch (...) {
      used = 0;
    }
    if (used == 0 || used != s.size()) fail(n, "'" + key + "' must be a number, got '" + s + "'");
    if (!std::isfinite(v)) fail(n, "'" + key + "' must be finite, got '" + s + "'");
    return v;
  }

  long as_integer(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, "'" + key + "' must be an integer, got " + kind_of(n));
    const std::string& s = n.Scalar();
    std::size_t used = 0;
    long v = 0;
    try {
      v = std::stol(s, &used);
    } catch (...) {
      used = 0;
    }
    if (used == 0 || used != s.size()) fail(n, "'" + key + "' must be an integer, got '" + s + "'");
    return v;
  }

  void check_range(const YAML::Node& n, const ParamSpec& p, double v) const {
    auto num = [](double x) {
      std::ostringstream o;
      o.precision(12);
      o << x;
      return o.str();
    };
    if (p.min && (v < *p.min || (p.min_exclusive && v == *p.min)))
      fail(n, "'" + p.name + "' = " + num(v) + " is out of range: must be " + (p.min_exclusive ? "> " : ">= ") +
                  num(*p.min));
    if (p.max && (v > *p.max || (p.max_exclusive && v == *p.max)))
      fail(n, "'" + p.name + "' = " + num(v) + " is out of range: must be " + (p.max_exclusive ? "< " : "<= ") +
                  num(*p.max));
  }

  std::vector<double> as_reals(const YAML::Node& n, const ParamSpec& p) const {
    if (!n.IsSequence()) fail(n, "'" + p.name + "' must be a list of numbers, got " + kind_of(n));
    std::vector<double> out;
    for (const auto& item : n) {
      double v = as_real(item, p.name);
      check_range(item, p, v);
      out.push_back(v);
    }
    std::size_t lo = p.type == ParamType::vec3 ? 3 : p.min_items;
    std::size_t hi = p.type == ParamType::vec3 ? 3 : p.max_items;
    if (out.size() < lo || out.size() > hi) {
      std::string want = lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi);
      if (hi == static_cast<std::size_t>(-1)) want = "at least " + std::to_string(lo);
      fail(n, "'" + p.name + "' must have " + want + " values, got " + std::to_string(out.size()));
    }
    return out;
  }

  std::vector<std::string> as_strings(const YAML::Node& n, const ParamSpec& p) const {
    if (!n.IsSequence()) fail(n, "'" + p.name + "' must be a list of names, got " + kind_of(n));
    std::vector<std::string> out;
    for (const auto& item : n) {
      if (!item.IsScalar()) fail(item, "items of '" + p.name + "' must be names, got " + kind_of(item));
      out.push_back(item.Scalar());
    }
    if (out.size() < p.min_items || out.size() > p.max_items)
      fail(n, "'" + p.name + "' has " + std::to_string(out.size()) + " items, outside the allowed count");
    return out;
  }

  void check_choice(const YAML::Node& n, const ParamSpec& p, const std::string& v) const {
    if (std::find(p.choices.begin(), p.choices.end(), v) != p.choices.end()) return;
    std::string all;
    for (const auto& c : p.choices) all += (all.empty() ? "" : ", ") + c;
    std::string near = nearest(v, p.choices);
    fail(n, "'" + p.name + "' = '" + v + "' is not one of {" + all + "}" +
                (near.empty() ? "" : "; did you mean '" + near + "'?"));
  }

  ParamValue value(const YAML::Node& n, const ParamSpec& p, const std::string& context) {
    switch (p.type) {
      case ParamType::real: {
        double v = as_real(n, p.name);
        check_range(n, p, v);
        return v;
      }
      case ParamType::integer: {
        long v = as_integer(n, p.name);
        check_range(n, p, static_cast<double>(v));
        return v;
      }
      case ParamType::boolean: {
        if (n.IsScalar()) {
          const std::string& s = n.Scalar();
          if (s == "true" || s == "True" || s == "yes" || s == "on") return true;
          if (s == "false" || s == "False" || s == "no" || s == "off") return false;
        }
        fail(n, "'" + p.name + "' must be true or false, got " + kind_of(n));
      }
      case ParamType::string:
      case ParamType::choice:
      case ParamType::reference: {
        if (!n.IsScalar()) fail(n, "'" + p.name + "' must be a " + to_string(p.type) + ", got " + kind_of(n));
        std::string v = n.Scalar();
        if (p.type == ParamType::choice) check_choice(n, p, v);
        if (p.type == ParamType::reference) refs.push_back({p.ref_kind, v, at(n)});
        return v;
      }
      case ParamType::vec3:
      case ParamType::reals: return as_reals(n, p);
      case ParamType::interval: {
        if (n.IsScalar()) {
          double v = as_real(n, p.name);
          check_range(n, p, v);
          return std::vector<double>{v};
        }
        ParamSpec two = p;
        two.min_items = 1;
        two.max_items = 2;
        auto v = as_reals(n, two);
        if (v.size() == 2 && v[0] > v[1]) fail(n, "'" + p.name + "' must be [min, max] with min <= max");
        return v;
      }
      case ParamType::strings:
      case ParamType::references: {
        auto v = as_strings(n, p);
        if (p.type == ParamType::references) {
          std::size_t k = 0;
          for (const auto& item : n) refs.push_back({p.ref_kind, v[k++], at(item)});
        }
        return v;
      }
      case ParamType::object:
        return std::make_shared<ParamSet>(validate(n, *p.nested, "'" + p.name + "' of " + context, ""));
      case ParamType::objects: {
        if (!n.IsSequence()) fail(n, "'" + p.name + "' must be a list of maps, got " + kind_of(n));
        std::vector<std::shared_ptr<ParamSet>> out;
        std::size_t k = 0;
        for (const auto& item : n) {
          out.push_back(std::make_shared<ParamSet>(
              validate(item, *p.nested, "item " + std::to_string(k) + " of '" + p.name + "'", "")));
          ++k;
        }
        if (out.size() < p.min_items || out.size() > p.max_items)
          fail(n, "'" + p.name + "' has " + std::to_string(out.size()) + " items, outside the allowed count");
        return out;
      }
      case ParamType::variant: {
        if (!n.IsMap()) fail(n, "'" + p.name + "' must be a map with a 'type', got " + kind_of(n));
        std::string type = p.variant_default;
        YAML::Node type_node = n["type"];
        if (type_node) {
          if (!type_node.IsScalar()) fail(type_node, "'type' must be a name");
          type = type_node.Scalar();
        }
        std::vector<std::string> names;
        for (const auto& [k, s] : p.variants) names.push_back(k);
        auto it = p.variants.find(type);
        if (it == p.variants.end()) {
          std::string all;
          for (const auto& k : names) all += (all.empty() ? "" : ", ") + k;
          if (type.empty()) fail(n, "'" + p.name + "' needs a 'type': one of {" + all + "}");
          std::string near = nearest(type, names);
          fail(type_node, "unknown " + p.name + " type '" + type + "': one of {" + all + "}" +
                              (near.empty() ? "" : "; did you mean '" + near + "'?"));
        }
        return std::make_shared<ParamSet>(validate(n, *it->second, "'" + p.name + "' (" + type + ")", type));
      }
    }
    fail(n, "internal: unhandled parameter type");
  }

  /// Validates a map against a schema; `type` is recorded (and the `type` key skipped).
  ParamSet validate(const YAML::Node& n, const Schema& schema, const std::string& context,
                    const std::string& type) {
    ParamSet out;
    out.type = type;
    out.where = at(n);
    std::map<std::string, YAML::Node> given;
    for (auto& [k, v] : map_entries(n, context)) {
      const std::string key = k.Scalar();
      if (key == "type" && !type.empty()) continue;
      if (!schema.find(key) && !schema.allow_extra) {
        std::vector<std::string> names;
        for (const auto& p : schema.params) names.push_back(p.name);
        std::string near = nearest(key, names);
        std::string msg = "unknown key '" + key + "' in " + context;
        if (!near.empty()) msg += "; did you mean '" + near + "'?";
        else if (names.empty()) msg += " (it takes no parameters)";
        else {
          msg += " (valid:";
          for (const auto& nm : names) msg += " " + nm;
          msg += ")";
        }
        fail(k, msg);
      }
      given.emplace(key, v);
    }
    for (const auto& p : schema.params) {
      out.order.push_back(p.name);
      auto it = given.find(p.name);
      if (it == given.end() || it->second.IsNull()) {
        if (p.required) fail(n, "missing required key '" + p.name + "' in " + context + " (" + p.doc + ")");
        if (p.type == ParamType::variant && !p.variant_default.empty()) {
          // An absent variant takes its default type with that type's own defaults.
          YAML::Node empty(YAML::NodeType::Map);
          auto ps = validate(empty, *p.variants.at(p.variant_default), "'" + p.name + "'", p.variant_default);
          ps.where = out.where;
          out.values[p.name] = std::make_shared<ParamSet>(std::move(ps));
        } else if (p.type == ParamType::object && p.nested) {
          YAML::Node empty(YAML::NodeType::Map);
          bool any_required = std::any_of(p.nested->params.begin(), p.nested->params.end(),
                                          [](const ParamSpec& q) { return q.required; });
          if (!any_required) {
            auto ps = validate(empty, *p.nested, "'" + p.name + "'", "");
            ps.where = out.where;
            out.values[p.name] = std::make_shared<ParamSet>(std::move(ps));
          }
        } else {
          out.values[p.name] = p.default_value;
        }
        out.locations[p.name] = out.where;
        out.defaulted[p.name] = true;
        continue;
      }
      out.values[p.name] = value(it->second, p, context);
      out.locations[p.name] = at(it->second);
      out.defaulted[p.name] = false;
    }
    if (schema.allow_extra) {
      for (const auto& [key, v] : given) {
        if (schema.find(key)) continue;
        // Extra keys hold a number or a list of numbers (user-named maps such as divisions).
        ParamSpec any;
        any.name = key;
        any.type = v.IsSequence() ? ParamType::reals : ParamType::real;
        out.values[key] = value(v, any, context);
        out.locations[key] = at(v);
        out.order.push_back(key);
      }
    }
    return out;
  }

  /// An entry of a kind: a map whose `type` names a registered type.
  ParamSet entry(const YAML::Node& n, Kind kind, const std::string& name, const std::string& context) {
    if (!n.IsMap()) fail(n, context + " must be a map with a 'type', got " + kind_of(n));
    map_entries(n, context);  // duplicates
    const YAML::Node t = n["type"];
    auto names = registry.names(kind);
    std::string type;
    if (t) {
      if (!t.IsScalar()) fail(t, "'type' must be a name");
      type = t.Scalar();
    } else if (const TypeInfo* def = registry.default_type(kind)) {
      type = def->name;  // e.g. the one material most scenes need, or --set solver.ordering=... without solver:
    } else {
      std::string all;
      for (const auto& k : names) all += (all.empty() ? "" : ", ") + k;
      fail(n, context + " needs a 'type' (" + std::string(to_string(kind)) + " types: " + all + ")");
    }
    const TypeInfo* info = registry.find(kind, type);
    if (!info) {
      std::string near = nearest(type, names);
      std::string msg = "unknown " + std::string(to_string(kind)) + " type '" + type + "'";
      if (!near.empty()) msg += "; did you mean '" + near + "'?";
      else {
        msg += " (known:";
        for (const auto& k : names) msg += " " + k;
        msg += ")";
      }
      fail(t ? t : n, msg + " ('peribeam plugins' lists every type)");
    }
    ParamSet ps = validate(n, info->schema, context + " (" + type + ")", type);
    ps.name = name;
    return ps;
  }
};

/// Applies one override to the document; returns the new node for location tracking.
YAML::Node apply_override(YAML::Node root, const Override& o) {
  std::vector<std::string> parts;
  std::stringstream ss(o.path);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw InputError("--set " + o.path + ": empty path component");
    parts.push_back(part);
  }
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    throw InputError({"--set " + o.path + "=" + o.value, 1, e.mark.column + 1}, e.msg);
  }
  if (!value.IsDefined() || value.IsNull()) value = YAML::Node(o.value);
  std::vector<YAML::Node> chain{root};
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    YAML::Node cur = chain.back();
    YAML::Node next;
    if (cur.IsSequence()) {
      std::size_t idx = 0;
      try {
        idx = std::stoul(parts[k]);
      } catch (...) {
        throw InputError("--set " + o.path + ": '" + parts[k] + "' must be a list index");
      }
      if (idx >= cur.size())
        throw InputError("--set " + o.path + ": index " + parts[k] + " is past the end of the list (" +
                         std::to_string(cur.size()) + " items)");
      next = cur[idx];
    } else if (cur.IsMap() || cur.IsNull()) {
      next = cur[parts[k]];
      if (!next.IsDefined() || next.IsNull()) {
        cur[parts[k]] = YAML::Node(YAML::NodeType::Map);
        next = cur[parts[k]];
      }
    } else {
      throw InputError("--set " + o.path + ": '" + parts[k] + "' is not inside a map or list");
    }
    chain.push_back(next);
  }
  YAML::Node parent = chain.back();
  const std::string& last = parts.back();
  if (parent.IsSequence()) {
    std::size_t idx = 0;
    try {
      idx = std::stoul(last);
    } catch (...) {
      throw InputError("--set " + o.path + ": '" + last + "' must be a list index");
    }
    if (idx >= parent.size()) throw InputError("--set " + o.path + ": index past the end of the list");
    parent[idx] = value;
    return parent[idx];
  }
  if (!parent.IsMap() && !parent.IsNull()) throw InputError("--set " + o.path + ": parent is not a map");
  parent[last] = value;
  return parent[last];
}

/// The key node of `key` in map `parent` (to locate keys created by an override).
YAML::Node key_node(const YAML::Node& parent, const std::string& key) {
  if (parent.IsMap())
    for (auto it = parent.begin(); it != parent.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == key) return it->first;
  return YAML::Node();
}

void collect_nodes(const YAML::Node& n, const std::string& text,
                   std::vector<std::pair<YAML::Node, std::string>>& out) {
  out.emplace_back(n, text);
  if (n.IsSequence())
    for (const auto& c : n) collect_nodes(c, text, out);
  else if (n.IsMap())
    for (const auto& kv : n) {
      out.emplace_back(kv.first, text);
      collect_nodes(kv.second, text, out);
    }
}

Scene build_scene(YAML::Node root, const std::string& file, const std::vector<Override>& overrides,
                  const Registry& registry) {
  Validator v{file, registry, {}, {}};
  if (!root.IsDefined() || root.IsNull()) throw InputError({file, 1, 1}, "the scene is empty");
  if (!root.IsMap()) v.fail(root, "a scene must be a map of sections (bodies:, loads:, ...)");
  for (const auto& o : overrides) {
    YAML::Node n = apply_override(root, o);
    const std::string text = o.path + "=" + o.value;
    collect_nodes(n, text, v.override_nodes);
    // Keys the override created (absent from the file) are located at the override too.
    std::vector<std::string> parts;
    std::stringstream ss(o.path);
    for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
    YAML::Node cur = root;
    for (const auto& part : parts) {
      if (!cur.IsMap()) break;
      YAML::Node k = key_node(cur, part);
      if (k.IsDefined() && k.Mark().line < 0) v.override_nodes.emplace_back(k, text);
      YAML::Node next = cur[part];
      cur.reset(next);
    }
  }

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
  for (const auto& s : kTopLevel) {
    YAML::Node n = root[s.key];
    auto& list = s.kind == Kind::material ? scene.materials
                 : s.kind == Kind::section ? scene.sections
                 : s.kind == Kind::body ? scene.bodies
                 : s.kind == Kind::coupling ? scene.couplings
                 : s.kind == Kind::constraint ? scene.constraints
                 : s.kind == Kind::load ? scene.loads
                                          : scene.outputs;
    if (!n || n.IsNull()) continue;
    if (s.named) {
      for (auto& [k, entry] : v.map_entries(n, std::string("'") + s.key + "'")) {
        const std::string name = k.Scalar();
        list.push_back(v.entry(entry, s.kind, name, std::string(to_string(s.kind)) + " '" + name + "'"));
        defined[to_string(s.kind)].insert(name);
      }
    } else {
      if (!n.IsSequence()) v.fail(n, std::string("'") + s.key + "' must be a list, got " + Validator::kind_of(n));
      std::size_t idx = 0;
      for (const auto& entry : n) {
        list.push_back(v.entry(entry, s.kind, "", std::string(to_string(s.kind)) + " " + std::to_string(idx)));
        ++idx;
      }
    }
  }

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

  if (YAML::Node pn = root["probes"]) {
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

  for (const auto& r : v.refs) {
    const auto& names = defined[r.kind];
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

Scene load_scene(const std::filesystem::path& file, const std::vector<Override>& overrides,
                 const Registry& registry) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError("cannot open scene file '" + file.string() + "'");
  std::stringstream buf;
  buf << in.rdbuf();
  return parse_scene(buf.str(), file.string(), overrides, registry);
}

namespace {

void emit_value(YAML::Emitter& e, const ParamValue& v);

void emit_set(YAML::Emitter& e, const ParamSet& ps) {
  e << YAML::BeginMap;
  if (!ps.type.empty()) e << YAML::Key << "type" << YAML::Value << ps.type;
  for (const auto& key : ps.order) {
    auto it = ps.values.find(key);
    if (it == ps.values.end() || std::holds_alternative<std::monostate>(it->second)) continue;
    e << YAML::Key << key << YAML::Value;
    emit_value(e, it->second);
  }
  e << YAML::EndMap;
}

/// Shortest text that reads back to the same double.
std::string shortest(double d) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, d);
  return std::string(buf, res.ptr);
}

void emit_value(YAML::Emitter& e, const ParamValue& v) {
  if (const double* d = std::get_if<double>(&v)) e << shortest(*d);
  else if (const long* i = std::get_if<long>(&v)) e << *i;
  else if (const bool* b = std::get_if<bool>(&v)) e << *b;
  else if (const std::string* s = std::get_if<std::string>(&v)) e << *s;
  else if (const auto* r = std::get_if<std::vector<double>>(&v)) {
    e << YAML::Flow << YAML::BeginSeq;
    for (double x : *r) e << shortest(x);
    e << YAML::EndSeq;
  } else if (const auto* r = std::get_if<std::vector<std::string>>(&v)) {
    e << YAML::Flow << YAML::BeginSeq;
    for (const auto& x : *r) e << x;
    e << YAML::EndSeq;
  } else if (const auto* o = std::get_if<std::shared_ptr<ParamSet>>(&v)) {
    emit_set(e, **o);
  } else if (const auto* l = std::get_if<std::vector<std::shared_ptr<ParamSet>>>(&v)) {
    e << YAML::BeginSeq;
    for (const auto& o : *l) emit_set(e, *o);
    e << YAML::EndSeq;
  } else {
    e << YAML::Null;
  }
}

}  // namespace

std::string resolved_yaml(const Scene& scene) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::Comment("resolved scene: every default filled in; re-run with 'peribeam run' on this file");
  e << YAML::BeginMap;
  if (!scene.title.empty()) e << YAML::Key << "title" << YAML::Value << scene.title;
  auto named = [&](const char* key, const std::vector<ParamSet>& list) {
    if (list.empty()) return;
    e << YAML::Key << key << YAML::Value << YAML::BeginMap;
    for (const auto& ps : list) {
      e << YAML::Key << ps.name << YAML::Value;
      emit_set(e, ps);
    }
    e << YAML::EndMap;
  };
  auto listed = [&](const char* key, const std::vector<ParamSet>& list) {
    if (list.empty()) return;
    e << YAML::Key << key << YAML::Value << YAML::BeginSeq;
    for (const auto& ps : list) emit_set(e, ps);
    e << YAML::EndSeq;
  };
  named("materials", scene.materials);
  named("sections", scene.sections);
  named("bodies", scene.bodies);
  listed("couplings", scene.couplings);
  listed("constraints", scene.constraints);
  listed("loads", scene.loads);
  if (!scene.solver.type.empty()) {
    e << YAML::Key << "solver" << YAML::Value;
    emit_set(e, scene.solver);
  }
  if (!scene.analysis.type.empty()) {
    e << YAML::Key << "analysis" << YAML::Value;
    emit_set(e, scene.analysis);
  }
  if (!scene.probes.empty()) {
    e << YAML::Key << "probes" << YAML::Value << YAML::BeginMap;
    for (const auto& p : scene.probes) {
      e << YAML::Key << p.name << YAML::Value << YAML::BeginMap << YAML::Key << "at" << YAML::Value << YAML::Flow
        << YAML::BeginSeq << shortest(p.point[0]) << shortest(p.point[1]) << shortest(p.point[2])
        << YAML::EndSeq;
      if (!p.body.empty()) e << YAML::Key << "body" << YAML::Value << p.body;
      e << YAML::EndMap;
    }
    e << YAML::EndMap;
  }
  listed("outputs", scene.outputs);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace peribeam
