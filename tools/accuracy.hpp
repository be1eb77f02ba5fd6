#pragma once
/// Choosing the model from a target error (`accuracy:` in a scene, `peribeam run --target-error`;
/// docs/cuf_beam.md, "Choosing the model from a target error"). The scene's CUF beams span a grid of
/// models: one dimension per section expansion (an LE section mesh: L4, L9, L16 cells, then the
/// mesh refined ×2, ×3, ×4; a TE region: its order) and one per beam axis (element counts ½ … 8
/// times the scene's). The error of a model is estimated from one step richer in every dimension,
/// with the geometric (Richardson) tail when the step below exists too; the walk goes from the
/// cheapest model towards richer ones, each step in the dimension whose estimated share of the
/// error is largest, until a model's estimate meets the target or the budget ends. Every model is an
/// in-process run of the scene with `--set` overrides (as `peribeam bench` runs a ladder's models),
/// without outputs, kept under OUT/accuracy/.
#include <filesystem>
#include <string>
#include <vector>

#include "core/kernel.hpp"
#include "core/results.hpp"
#include "core/scene.hpp"

namespace peribeam {

/// One step of a dimension of the model grid: a label, the overrides that make it, and its size.
struct AccuracyLevel {
  std::string label;             ///< e.g. "L16 ×2", "TE-3", "8 B4"
  std::vector<std::string> set;  ///< PATH=VALUE overrides
  double size = 1;  ///< h of the error model C·h^q: 1/elements (axis), 1/(refinement × cell order) (LE), 1/order (TE)
};

/// A dimension of the model grid, its levels from cheap to rich.
struct AccuracyDimension {
  std::string name;  ///< "section ibeam", "expansion of beam", "axis of beam"
  bool axial = false;
  double max_order = 2;  ///< the largest order q trusted in Richardson's error model (extrapolated_correction)
  std::vector<AccuracyLevel> levels;
};

/// The dimensions a scene's CUF beams offer (bodies of type cuf_beam); empty when it has none.
std::vector<AccuracyDimension> accuracy_dimensions(const Scene& scene);

/// Richardson's correction u∞ − u of a value u at size h, from the level one richer (`up` at size
/// h_up < h) and, when it exists, the one poorer (`down` at h_down > h): with the error model
/// u∞ − u ≈ C·h^q, the correction is (up − u)·h^q/(h^q − h_up^q). With three levels q is the observed
/// order, kept in [0.5, max_order] (a smaller order than observed would only enlarge the estimate, a
/// larger one is not trusted); with two, or when the differences change sign, q = 1 is assumed.
double extrapolated_correction(double u, double h, double up, double h_up, const double* down, double h_down,
                               double max_order = 2);

/// How to run a scene to a target error.
struct AccuracyOptions {
  std::filesystem::path out_dir;    ///< results.json (with `accuracy`) and the scene's outputs; models under accuracy/
  std::vector<Override> overrides;  ///< the command line's --set, applied before each model's own
  int verbosity = 1;                ///< 0 quiet, 1 a line per model solved and the choice
  bool force = false;               ///< as RunOptions::force
};

/// What the choice found: the chosen model's results with their `accuracy` block (written to
/// OUT/results.json), and whether the target was met.
struct AccuracyOutcome {
  Results results;
  bool met = false;
  std::string message;  ///< one line
};

/// Walks the scene's model grid to the scene's `accuracy` target (scene.accuracy must be set).
/// InputError when the scene has nothing to refine (no CUF beam) or its analysis reports no probes.
AccuracyOutcome run_to_target(const Kernel& kernel, const Scene& scene, const AccuracyOptions& options);

}  // namespace peribeam
