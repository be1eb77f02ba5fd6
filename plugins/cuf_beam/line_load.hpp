#pragma once
/// Load "line_load" of plugin cuf_beam.
#include "plugins/cuf_beam/beam_load.hpp"

namespace peribeam::cuf {

/// A force per unit length along y at a section point (x, z), over [from, to].
class LineLoad : public BeamLoad {
 public:
  /// Reads body, at, from, to and force_per_length (validated by the type's schema).
  LineLoad(const ParamSet& p, BuildContext& ctx);
};

}  // namespace peribeam::cuf
