#pragma once
/// An analysis: which of a run's stages it calls, in which order, and what it solves between them
/// (linear static: K u = f; modal: K φ = ω² M φ). Made by an analysis plugin from the scene's
/// `analysis:` entry; Kernel::run hands it the Run.
#include "core/registry.hpp"

namespace peribeam {

class Run;

class Analysis : public SceneObject {
 public:
  /// Drives `run` from its build stage to its output stage.
  virtual void run(Run& run) const = 0;
};

}  // namespace peribeam
