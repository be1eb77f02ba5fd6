#pragma once
/// The one place where a scene entry's type name becomes an object: through the registry, into a
/// BuildContext, for `run` and for the commands that build part of a scene (section, voxelize,
/// render).
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/body.hpp"
#include "core/build_context.hpp"
#include "core/registry.hpp"
#include "core/scene.hpp"

namespace peribeam {

/// A BuildContext for a scene: relative file names resolve at the scene's folder.
BuildContext build_context(const Scene& scene, int verbosity, bool show_progress);

/// Makes scene objects from validated parameters with the registry's factories.
class ObjectFactory {
 public:
  ObjectFactory(const Registry& registry, BuildContext& context) : registry_(registry), ctx_(context) {}

  /// The object of entry `p` of `kind`, named after the entry. InputError (at the entry) for an
  /// unknown type; std::logic_error when a plugin's factory makes an object of another kind than T.
  template <class T>
  std::shared_ptr<T> make(Kind kind, const ParamSet& p) const {
    auto typed = std::dynamic_pointer_cast<T>(make_object(kind, p));
    if (!typed)
      throw std::logic_error(std::string("plugin type ") + to_string(kind) + " '" + p.type +
                             "' made an object of the wrong class");
    return typed;
  }
  /// The scene's materials and sections, into the context (the stage "geometry").
  void make_geometry(const Scene& scene) const;
  /// The scene's bodies in scene order, also entered in the context (needs make_geometry first).
  std::vector<std::shared_ptr<Body>> make_bodies(const Scene& scene) const;

 private:
  std::shared_ptr<SceneObject> make_object(Kind kind, const ParamSet& p) const;
  const Registry& registry_;
  BuildContext& ctx_;
};

}  // namespace peribeam
