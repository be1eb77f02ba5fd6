#pragma once
/// What factories see while a scene is built: the objects made so far, by name.
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/body.hpp"
#include "core/material.hpp"
#include "core/params.hpp"

namespace peribeam {

struct BuildContext {
  std::filesystem::path scene_dir;  ///< relative file names in the scene are resolved here
  bool show_progress = false;
  int verbosity = 1;  ///< 0 quiet, 1 normal, 2 verbose
  std::map<std::string, std::shared_ptr<Material>> materials;
  std::map<std::string, std::shared_ptr<Section>> sections;
  std::map<std::string, std::shared_ptr<Body>> bodies;
  /// Valid but doubtful choices found while building ("PD body 'b': δ = Δx ..."): printed as
  /// "warning: ..." lines and listed in results.json under `warnings`.
  std::vector<std::string> warnings;

  /// The material named by parameter `key` of `p` (validated to exist).
  const Material& material(const ParamSet& p, const std::string& key) const;
  /// The section named by parameter `key`, cast to the plugin's type T; InputError if it is not a T.
  template <class T>
  std::shared_ptr<T> section(const ParamSet& p, const std::string& key, const char* expected) const {
    auto it = sections.find(p.string(key));
    if (it == sections.end()) p.fail(key, "section '" + p.string(key) + "' is not defined");
    auto s = std::dynamic_pointer_cast<T>(it->second);
    if (!s) p.fail(key, "section '" + p.string(key) + "' is not a " + expected);
    return s;
  }
  /// The body named by parameter `key`.
  Body& body(const ParamSet& p, const std::string& key) const;
  /// Looks up a body by name (nullptr when absent).
  Body* find_body(const std::string& name) const;
};

}  // namespace peribeam
