#include "core/region_params.hpp"

#include <sstream>

namespace peribeam {

namespace {
const char* kAxes[] = {"x", "y", "z"};
}

std::shared_ptr<Schema> region_schema(const std::string& what) {
  auto s = std::make_shared<Schema>();
  for (const char* axis : kAxes)
    s->add(axis, ParamType::interval,
           std::string("coordinate ") + axis + " of the selected " + what + ": a value or [min, max]; absent = any")
        .with_unit("length");
  return s;
}

Region region_from(const ParamSet& at) {
  Region r;
  for (int a = 0; a < 3; ++a)
    if (at.has(kAxes[a])) {
      auto iv = at.interval(kAxes[a]);
      r.bounds[a] = {iv[0], iv[1]};
    }
  return r;
}

std::string region_text(const ParamSet& at) {
  std::ostringstream o;
  bool any = false;
  for (const char* a : kAxes)
    if (at.has(a)) {
      auto iv = at.interval(a);
      o << (any ? ", " : "") << a << " = ";
      if (iv[0] == iv[1]) o << iv[0];
      else o << "[" << iv[0] << ", " << iv[1] << "]";
      any = true;
    }
  return any ? o.str() : "everywhere";
}

}  // namespace peribeam
