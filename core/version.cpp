#include "core/version.hpp"

namespace peribeam {

const char* version() { return "0.1.0"; }

}  // namespace peribeam
