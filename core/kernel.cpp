#include "core/kernel.hpp"

#include "core/analysis.hpp"

namespace peribeam {

std::shared_ptr<const Scene> Kernel::load(const std::filesystem::path& file, const std::vector<Override>& overrides) const {
  return std::make_shared<const Scene>(load_scene(file, overrides, registry_));
}

RunResult Kernel::run(std::shared_ptr<const Scene> scene, const RunOptions& opts, double parse_seconds) const {
  if (scene->analysis.type.empty())
    throw InputError({scene->file.string(), 1, 1}, "the scene names no analysis and the registry has no default");
  Run run(registry_, scene, opts);
  run.add_stage_seconds("parse", parse_seconds);
  const auto analysis = run.factory().make<Analysis>(Kind::analysis, scene->analysis);
  analysis->run(run);
  return run.take_result();
}

}  // namespace peribeam
