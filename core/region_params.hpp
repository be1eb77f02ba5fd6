#pragma once
/// The `at:` selector shared by constraints and region loads: each of x, y, z a value or [min, max],
/// absent = any. One declaration so that every type selects regions the same way.
#include <optional>
#include <string>

#include "core/body.hpp"
#include "core/options.hpp"

namespace peribeam {

/// "y = 0, x = [1, 2]" (or "everywhere") for messages.
std::string region_text(const std::optional<Interval>& x, const std::optional<Interval>& y,
                        const std::optional<Interval>& z);

/// What an `at:` map selects, for its docs.
enum class Selected { nodes, particles };

/// An `at:` map (options struct, core/options.hpp).
template <Selected S>
struct RegionOptions {
  std::optional<Interval> x, y, z;
  template <class F>
  void fields(F& f) {
    const char* doc[2][3] = {{"coordinate x of the selected nodes: a value or [min, max]; absent = any",
                              "coordinate y of the selected nodes: a value or [min, max]; absent = any",
                              "coordinate z of the selected nodes: a value or [min, max]; absent = any"},
                             {"coordinate x of the selected particles: a value or [min, max]; absent = any",
                              "coordinate y of the selected particles: a value or [min, max]; absent = any",
                              "coordinate z of the selected particles: a value or [min, max]; absent = any"}};
    const int k = S == Selected::nodes ? 0 : 1;
    f("x", x, doc[k][0]).with_unit("length");
    f("y", y, doc[k][1]).with_unit("length");
    f("z", z, doc[k][2]).with_unit("length");
  }
  /// The box the map describes.
  Region region() const {
    Region r;
    const std::optional<Interval>* axes[] = {&x, &y, &z};
    for (int a = 0; a < 3; ++a)
      if (*axes[a]) r.bounds[a] = {(*axes[a])->lo, (*axes[a])->hi};
    return r;
  }
  /// "y = 0, x = [1, 2]" (or "everywhere") for messages.
  std::string text() const { return region_text(x, y, z); }
};

}  // namespace peribeam
