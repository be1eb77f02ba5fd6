#pragma once
/// Load "surface_traction" of plugin cuf_beam.
#include <array>
#include <optional>
#include <string>

#include "core/options.hpp"
#include "plugins/cuf_beam/beam_load.hpp"

namespace peribeam::cuf {

/// A rectangle of a section plane: x and z ranges (absent: the section's extent).
struct PatchOptions {
  std::optional<Interval> x, z;  ///< length
  template <class F>
  void fields(F& f) {
    f("x", x, "x range [min, max]").with_unit("length");
    f("z", z, "z range [min, max]").with_unit("length");
  }
};

/// Parameters of surface_traction.
struct SurfaceTractionOptions {
  std::string body;
  double y = 0;  ///< length
  PatchOptions patch;
  std::array<double, 3> total_force{};  ///< force
  template <class F>
  void fields(F& f) {
    f.reference("body", body, "body", "the beam").require();
    f("y", y, "the section plane y = const carrying the traction").with_unit("length").require();
    f("patch", patch, "rectangle of the plane: x and z ranges (absent: the whole section)");
    f("total_force", total_force, "resultant force, spread uniformly over the patch area").with_unit("force").require();
  }
};

/// Uniform traction over a rectangular patch of a section plane y = const (the whole section when no
/// patch is given), integrated with the body's own interpolation.
class SurfaceTraction : public BeamLoad {
 public:
  /// The traction `o` on the beam it names; `p` (its validated parameters) locates errors.
  SurfaceTraction(const SurfaceTractionOptions& o, const ParamSet& p, BuildContext& ctx);
};

}  // namespace peribeam::cuf
