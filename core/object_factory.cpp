#include "core/object_factory.hpp"

namespace peribeam {

BuildContext build_context(const Scene& scene, int verbosity, bool show_progress) {
  BuildContext ctx;
  ctx.scene_dir = scene.file.parent_path();
  ctx.verbosity = verbosity;
  ctx.show_progress = show_progress;
  return ctx;
}

std::shared_ptr<SceneObject> ObjectFactory::make_object(Kind kind, const ParamSet& p) const {
  const TypeInfo* info = registry_.find(kind, p.type);
  if (!info) p.fail("", std::string("unknown ") + to_string(kind) + " type '" + p.type + "'");
  std::shared_ptr<SceneObject> obj = info->factory(p, ctx_);
  obj->set_name(p.name);
  return obj;
}

void ObjectFactory::make_geometry(const Scene& scene) const {
  for (const ParamSet& p : scene.materials) ctx_.materials[p.name] = make<Material>(Kind::material, p);
  for (const ParamSet& p : scene.sections) ctx_.sections[p.name] = make<Section>(Kind::section, p);
}

std::vector<std::shared_ptr<Body>> ObjectFactory::make_bodies(const Scene& scene) const {
  std::vector<std::shared_ptr<Body>> out;
  for (const ParamSet& p : scene.bodies) {
    auto b = make<Body>(Kind::body, p);
    ctx_.bodies[p.name] = b;
    out.push_back(b);
  }
  return out;
}

}  // namespace peribeam
