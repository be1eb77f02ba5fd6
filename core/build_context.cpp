#include "core/build_context.hpp"

namespace peribeam {

const Material& BuildContext::material(const ParamSet& p, const std::string& key) const {
  auto it = materials.find(p.string(key));
  if (it == materials.end()) p.fail(key, "material '" + p.string(key) + "' is not defined");
  return *it->second;
}

Body& BuildContext::body(const ParamSet& p, const std::string& key) const {
  Body* b = find_body(p.string(key));
  if (!b) p.fail(key, "body '" + p.string(key) + "' is not defined");
  return *b;
}

Body* BuildContext::find_body(const std::string& name) const {
  auto it = bodies.find(name);
  return it == bodies.end() ? nullptr : it->second.get();
}

}  // namespace peribeam
