#pragma once
/// A scene file parsed and validated against the registry's schemas; defaults resolved.
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/params.hpp"
#include "core/registry.hpp"

namespace peribeam {

/// A named point where displacement (and stress where the body offers it) is reported.
struct Probe {
  std::string name;
  std::array<double, 3> point{};  ///< global coordinates
  std::string body;               ///< "" = the first body that contains the point
  SourceLocation where;
};

/// One `--set path.to.key=value` override.
struct Override {
  std::string path;   ///< dotted path; list entries by index: loads.0.total_force
  std::string value;  ///< YAML text of the new value
};

/// The validated scene. Named kinds (materials, sections, bodies) keep file order.
struct Scene {
  std::filesystem::path file;
  std::string title;
  std::vector<ParamSet> materials, sections, bodies;  ///< ParamSet::name holds the entry name
  std::vector<ParamSet> couplings, constraints, loads, outputs;
  ParamSet solver;    ///< the registry's default solver when the scene has none
  ParamSet analysis;  ///< the registry's default analysis when the scene has none
  std::vector<Probe> probes;
  std::vector<Override> overrides;

  /// Entries of a kind (solver and analysis as one-element lists).
  std::vector<const ParamSet*> entries(Kind kind) const;
};

/// Reads, overrides and validates a scene file. Throws InputError "FILE:LINE:COL: message".
Scene load_scene(const std::filesystem::path& file, const std::vector<Override>& overrides, const Registry& registry);
/// The same from text; `file` only names it in messages (tests, stdin).
Scene parse_scene(const std::string& text, const std::string& file, const std::vector<Override>& overrides,
                  const Registry& registry);
/// One entry of `kind` from YAML text (a flow map such as "{type: petsc, matrix_free: true}"),
/// validated with every default filled in; messages name `origin`. For entries a run makes itself.
ParamSet parse_entry(const std::string& text, Kind kind, const std::string& origin, const Registry& registry);
/// Parses "path=value" (as given to --set). Throws InputError when there is no '='.
Override parse_override(const std::string& arg);
/// The scene with every default filled in, as YAML that load_scene accepts again.
std::string resolved_yaml(const Scene& scene);

}  // namespace peribeam
