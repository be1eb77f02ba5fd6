#include "core/region_params.hpp"

#include <sstream>

namespace peribeam {

std::string region_text(const std::optional<Interval>& x, const std::optional<Interval>& y,
                        const std::optional<Interval>& z) {
  std::ostringstream o;
  bool any = false;
  const char* names[] = {"x", "y", "z"};
  const std::optional<Interval>* axes[] = {&x, &y, &z};
  for (int a = 0; a < 3; ++a)
    if (*axes[a]) {
      const Interval& iv = **axes[a];
      o << (any ? ", " : "") << names[a] << " = ";
      if (iv.lo == iv.hi) o << iv.lo;
      else o << "[" << iv.lo << ", " << iv.hi << "]";
      any = true;
    }
  return any ? o.str() : "everywhere";
}

}  // namespace peribeam
