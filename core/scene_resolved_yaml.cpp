// The resolved scene (resolved_yaml, core/scene.hpp): every validated value written back, defaults
// included, in schema order, as YAML that load_scene accepts again.

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <string>
#include <variant>

#include "core/scene.hpp"

namespace peribeam {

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
        << YAML::BeginSeq << shortest(p.point[0]) << shortest(p.point[1]) << shortest(p.point[2]) << YAML::EndSeq;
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
