#pragma once
/// `--set path=value` overrides applied to a parsed scene document (core/scene_overrides.cpp),
/// for the scene parser (core/scene.cpp). Internal to core: yaml-cpp stays out of the public
/// headers.
#include <yaml-cpp/yaml.h>

#include <string>
#include <utility>
#include <vector>

#include "core/scene.hpp"

namespace peribeam {

/// Applies `overrides` to the document in order. Every node they made (the values, and the keys
/// absent from the file) is added to `located` with the override's text, so that a message about
/// it points at the --set. Throws InputError for a path that does not fit the document.
void apply_overrides(YAML::Node root, const std::vector<Override>& overrides,
                     std::vector<std::pair<YAML::Node, std::string>>& located);

}  // namespace peribeam
