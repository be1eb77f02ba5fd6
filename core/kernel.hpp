#pragma once
/// The kernel: owns the registry and runs a scene's analysis over the stages of a Run.
#include <filesystem>
#include <memory>
#include <vector>

#include "core/registry.hpp"
#include "core/run.hpp"
#include "core/scene.hpp"

namespace peribeam {

/// Owns the registry (no global state); `peribeam` fills it with the built-in plugins.
class Kernel {
 public:
  Registry& registry() { return registry_; }
  const Registry& registry() const { return registry_; }
  /// Parses and validates a scene file; throws InputError.
  std::shared_ptr<const Scene> load(const std::filesystem::path& file, const std::vector<Override>& overrides) const;
  /// Runs the scene's analysis; it writes results.json and scene.resolved.yaml into opts.out_dir.
  /// parse_seconds is reported as the stage "parse".
  RunResult run(std::shared_ptr<const Scene> scene, const RunOptions& opts, double parse_seconds = 0) const;

 private:
  Registry registry_;
};

}  // namespace peribeam
