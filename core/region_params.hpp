#pragma once
/// The `at:` selector shared by constraints and region loads: each of x, y, z a value or [min, max],
/// absent = any. One schema and one reader so that every type selects regions the same way.
#include <memory>
#include <string>

#include "core/body.hpp"
#include "core/params.hpp"

namespace peribeam {

/// Schema of an `at:` map; `what` names the selected things in the docs ("nodes", "particles").
std::shared_ptr<Schema> region_schema(const std::string& what);
/// The box an `at:` map describes.
Region region_from(const ParamSet& at);
/// "y = 0, x = [1, 2]" (or "everywhere") for messages.
std::string region_text(const ParamSet& at);

}  // namespace peribeam
