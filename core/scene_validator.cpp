#include "core/scene_validator.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace peribeam {

SourceLocation SceneValidator::at(const YAML::Node& n) const {
  for (const auto& [node, text] : override_nodes)
    if (node.is(n)) return {"--set " + text, 1, std::max(0, n.Mark().column) + 1};
  const YAML::Mark m = n.Mark();
  if (m.line < 0) return {file_, 0, 0};
  return {file_, m.line + 1, m.column + 1};
}
void SceneValidator::fail(const YAML::Node& n, const std::string& msg) const { throw InputError(at(n), msg); }

std::string SceneValidator::kind_of(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    case YAML::NodeType::Null: return "nothing";
    default: return "an undefined value";
  }
}

std::vector<std::pair<YAML::Node, YAML::Node>> SceneValidator::map_entries(const YAML::Node& n,
                                                                           const std::string& what) const {
  if (n.IsNull()) return {};
  if (!n.IsMap()) fail(n, what + " must be a map, got " + kind_of(n));
  std::vector<std::pair<YAML::Node, YAML::Node>> out;
  std::map<std::string, YAML::Node> seen;
  for (auto it = n.begin(); it != n.end(); ++it) {
    if (!it->first.IsScalar()) fail(it->first, "keys in " + what + " must be plain names");
    const std::string key = it->first.Scalar();
    if (auto s = seen.find(key); s != seen.end())
      fail(it->first,
           "duplicate key '" + key + "' in " + what + " (first given at line " + std::to_string(at(s->second).line) + ")");
    seen.emplace(key, it->first);
    out.emplace_back(it->first, it->second);
  }
  return out;
}

double SceneValidator::as_real(const YAML::Node& n, const std::string& key) const {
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

long SceneValidator::as_integer(const YAML::Node& n, const std::string& key) const {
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

void SceneValidator::check_range(const YAML::Node& n, const ParamSpec& p, double v) const {
  auto num = [](double x) {
    std::ostringstream o;
    o.precision(12);
    o << x;
    return o.str();
  };
  if (p.min && (v < *p.min || (p.min_exclusive && v == *p.min)))
    fail(n, "'" + p.name + "' = " + num(v) + " is out of range: must be " + (p.min_exclusive ? "> " : ">= ") + num(*p.min));
  if (p.max && (v > *p.max || (p.max_exclusive && v == *p.max)))
    fail(n, "'" + p.name + "' = " + num(v) + " is out of range: must be " + (p.max_exclusive ? "< " : "<= ") + num(*p.max));
}

std::vector<double> SceneValidator::as_reals(const YAML::Node& n, const ParamSpec& p) const {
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

std::vector<std::string> SceneValidator::as_strings(const YAML::Node& n, const ParamSpec& p) const {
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

void SceneValidator::check_choice(const YAML::Node& n, const ParamSpec& p, const std::string& v) const {
  if (std::find(p.choices.begin(), p.choices.end(), v) != p.choices.end()) return;
  std::string all;
  for (const auto& c : p.choices) all += (all.empty() ? "" : ", ") + c;
  std::string near = nearest(v, p.choices);
  fail(n, "'" + p.name + "' = '" + v + "' is not one of {" + all + "}" +
              (near.empty() ? "" : "; did you mean '" + near + "'?"));
}

ParamValue SceneValidator::value(const YAML::Node& n, const ParamSpec& p, const std::string& context) {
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
    case ParamType::object: return std::make_shared<ParamSet>(validate(n, *p.nested, "'" + p.name + "' of " + context, ""));
    case ParamType::objects: {
      if (!n.IsSequence()) fail(n, "'" + p.name + "' must be a list of maps, got " + kind_of(n));
      std::vector<std::shared_ptr<ParamSet>> out;
      std::size_t k = 0;
      for (const auto& item : n) {
        out.push_back(
            std::make_shared<ParamSet>(validate(item, *p.nested, "item " + std::to_string(k) + " of '" + p.name + "'", "")));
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

ParamSet SceneValidator::validate(const YAML::Node& n, const Schema& schema, const std::string& context,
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
        bool any_required =
            std::any_of(p.nested->params.begin(), p.nested->params.end(), [](const ParamSpec& q) { return q.required; });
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

ParamSet SceneValidator::entry(const YAML::Node& n, Kind kind, const std::string& name, const std::string& context) {
  if (!n.IsMap()) fail(n, context + " must be a map with a 'type', got " + kind_of(n));
  map_entries(n, context);  // duplicates
  const YAML::Node t = n["type"];
  auto names = registry_.names(kind);
  std::string type;
  if (t) {
    if (!t.IsScalar()) fail(t, "'type' must be a name");
    type = t.Scalar();
  } else if (const TypeInfo* def = registry_.default_type(kind)) {
    type = def->name;  // e.g. the one material most scenes need, or --set solver.ordering=... without solver:
  } else {
    std::string all;
    for (const auto& k : names) all += (all.empty() ? "" : ", ") + k;
    fail(n, context + " needs a 'type' (" + std::string(to_string(kind)) + " types: " + all + ")");
  }
  const TypeInfo* info = registry_.find(kind, type);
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

}  // namespace peribeam
