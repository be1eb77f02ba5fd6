#pragma once
/// Load "line_load" of plugin cuf_beam.
#include <array>
#include <string>
#include <vector>

#include "core/options.hpp"
#include "plugins/cuf_beam/beam_load.hpp"

namespace peribeam::cuf {

/// Parameters of line_load.
struct LineLoadOptions {
  std::string body;
  std::vector<double> at;                    ///< section point [x, z] (length)
  double from = 0, to = 0;                   ///< loaded span of y (length)
  std::array<double, 3> force_per_length{};  ///< force/length
  template <class F>
  void fields(F& f) {
    f.reference("body", body, "body", "the beam").require();
    f("at", at, "section point [x, z] of the load line").with_unit("length").items(2, 2).require();
    f("from", from, "start of the loaded span").with_unit("length").require();
    f("to", to, "end of the loaded span").with_unit("length").require();
    f("force_per_length", force_per_length, "force per unit length").with_unit("force/length").require();
  }
};

/// A force per unit length along y at a section point (x, z), over [from, to].
class LineLoad : public BeamLoad {
 public:
  /// The load `o` on the beam it names; `p` (its validated parameters) locates errors.
  LineLoad(const LineLoadOptions& o, const ParamSet& p, BuildContext& ctx);
};

}  // namespace peribeam::cuf
