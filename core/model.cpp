#include "core/model.hpp"

namespace peribeam {

void Coupling::describe(nlohmann::json&, const std::vector<double>&) const {}

}  // namespace peribeam
