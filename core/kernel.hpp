#pragma once
/// The kernel: owns the registry and runs a scene through every stage to results.json.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/body.hpp"
#include "core/constrained_solve.hpp"
#include "core/dof_map.hpp"
#include "core/linear_solver.hpp"
#include "core/model.hpp"
#include "core/registry.hpp"
#include "core/scene.hpp"

namespace peribeam {

/// How to run.
struct RunOptions {
  std::filesystem::path out_dir = "results";
  bool show_progress = true;  ///< progress lines on a terminal (never when stderr is not a tty)
  int verbosity = 1;          ///< 0 quiet, 1 normal, 2 verbose (stage lines on stderr)
};

/// Everything a run produced; handed to outputs and returned to callers.
struct RunResult {
  std::shared_ptr<const Scene> scene;
  std::vector<std::shared_ptr<Body>> bodies;  ///< scene order
  std::vector<std::shared_ptr<Coupling>> couplings;
  std::unique_ptr<DofMap> dofs;
  ConstrainedSolution solution;
  nlohmann::json results;                     ///< the content of results.json
  /// Body-local displacement vector of a body.
  Eigen::VectorXd body_displacement(const Body& b) const;
};

/// Writes files from a finished run (figures, .vtu, CSV).
class Output : public SceneObject {
 public:
  /// Writes into `dir` (atomically); returns the file names written, relative to dir.
  virtual std::vector<std::string> write(const RunResult& run, const std::filesystem::path& dir) const = 0;
};

/// Times a sequence of named stages.
class StageClock {
 public:
  void start(const std::string& stage);
  void stop();
  /// Seconds spent per stage, in order.
  const std::vector<std::pair<std::string, double>>& stages() const { return stages_; }

 private:
  std::vector<std::pair<std::string, double>> stages_;
  std::string current_;
  double t0_ = 0;
};

/// Owns the registry (no global state); `peribeam` fills it with the built-in plugins.
class Kernel {
 public:
  Registry& registry() { return registry_; }
  const Registry& registry() const { return registry_; }
  /// Parses and validates a scene file (stage "parse"); throws InputError.
  std::shared_ptr<const Scene> load(const std::filesystem::path& file, const std::vector<Override>& overrides) const;
  /// Runs a scene: geometry, build, assemble, solve, post, output. Writes results.json and
  /// scene.resolved.yaml into opts.out_dir. parse_seconds is reported as the "parse" stage.
  RunResult run(std::shared_ptr<const Scene> scene, const RunOptions& opts, double parse_seconds = 0) const;

 private:
  Registry registry_;
};

/// Version string of peribeam.
const char* version();

}  // namespace peribeam
