#include "geometry/section_layout.hpp"

#include <cmath>
#include <sstream>

namespace peribeam {

std::string number_text(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

void require_positive(double v, const std::string& key, const std::string& what) {
  if (!(v > 0) || !std::isfinite(v)) throw SectionInputError(key, what + " must be positive, got " + number_text(v));
}

}  // namespace peribeam
