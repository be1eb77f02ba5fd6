#pragma once
/// Validation of scene values against the registry's schemas (core/scene_validator.cpp), shared by
/// the scene parser (core/scene.cpp). Internal to core: yaml-cpp stays out of the public headers.
#include <yaml-cpp/yaml.h>

#include <string>
#include <utility>
#include <vector>

#include "core/params.hpp"
#include "core/registry.hpp"

namespace peribeam {

/// Turns YAML nodes into validated ParamSets. Every value keeps its location (file:line:col, or
/// the `--set` that made it); references are collected to be checked once every named entry is
/// known.
class SceneValidator {
 public:
  /// A reference parameter to check once every named entry is known.
  struct PendingRef {
    std::string kind, name;
    SourceLocation where;
  };

  /// Validates the values of scene `file` against `registry`'s schemas.
  SceneValidator(std::string file, const Registry& registry) : file_(std::move(file)), registry_(registry) {}

  /// Nodes that came from --set, with the override text that made them (located at the --set).
  std::vector<std::pair<YAML::Node, std::string>> override_nodes;
  /// Reference parameters seen so far, in scene order.
  std::vector<PendingRef> refs;

  /// Where node n came from: file:line:col, or the `--set` that made it.
  SourceLocation at(const YAML::Node& n) const;
  /// Throws InputError located at n.
  [[noreturn]] void fail(const YAML::Node& n, const std::string& msg) const;
  /// "a map", "a list", "'text'", "nothing" for messages.
  static std::string kind_of(const YAML::Node& n);
  /// Map entries in order; rejects non-maps and duplicate keys.
  std::vector<std::pair<YAML::Node, YAML::Node>> map_entries(const YAML::Node& n, const std::string& what) const;
  /// A list of numbers checked against p's range and item count (exactly 3 for vec3).
  std::vector<double> as_reals(const YAML::Node& n, const ParamSpec& p) const;
  /// An entry of a kind: a map whose `type` names a registered type (the kind's default when
  /// absent), validated against that type's schema; `name` is the entry's name ("" in lists).
  ParamSet entry(const YAML::Node& n, Kind kind, const std::string& name, const std::string& context);

 private:
  double as_real(const YAML::Node& n, const std::string& key) const;
  long as_integer(const YAML::Node& n, const std::string& key) const;
  void check_range(const YAML::Node& n, const ParamSpec& p, double v) const;
  std::vector<std::string> as_strings(const YAML::Node& n, const ParamSpec& p) const;
  void check_choice(const YAML::Node& n, const ParamSpec& p, const std::string& v) const;
  /// The value of one parameter; references are recorded in refs.
  ParamValue value(const YAML::Node& n, const ParamSpec& p, const std::string& context);
  /// Validates a map against a schema; `type` is recorded (and the `type` key skipped).
  ParamSet validate(const YAML::Node& n, const Schema& schema, const std::string& context, const std::string& type);

  std::string file_;
  const Registry& registry_;
};

}  // namespace peribeam
