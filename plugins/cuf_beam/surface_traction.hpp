#pragma once
/// Load "surface_traction" of plugin cuf_beam.
#include "plugins/cuf_beam/beam_load.hpp"

namespace peribeam::cuf {

/// Uniform traction over a rectangular patch of a section plane y = const (the whole section when no
/// patch is given), integrated with the body's own interpolation.
class SurfaceTraction : public BeamLoad {
 public:
  /// Reads body, y, patch and total_force (validated by the type's schema).
  SurfaceTraction(const ParamSet& p, BuildContext& ctx);
};

}  // namespace peribeam::cuf
