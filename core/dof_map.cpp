#include "core/dof_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"

namespace peribeam {

DofMap::DofMap(std::vector<const Body*> bodies) : bodies_(std::move(bodies)) {
  for (const Body* b : bodies_) {
    offsets_.push_back(total_);
    total_ += b->dof_count();
  }
  eq_.assign(total_, 0);
}

std::size_t DofMap::offset(const Body& b) const {
  for (std::size_t k = 0; k < bodies_.size(); ++k)
    if (bodies_[k] == &b) return offsets_[k];
  throw std::logic_error("DofMap: body '" + b.name() + "' is not in the model");
}

void DofMap::fix(const Body& b, std::size_t local_dof, double value) {
  if (local_dof >= b.dof_count()) throw std::logic_error("DofMap::fix: dof out of range");
  const std::size_t g = offset(b) + local_dof;
  auto [it, inserted] = fixed_.emplace(g, value);
  if (!inserted && std::abs(it->second - value) > 1e-14 * std::max(std::abs(value), std::abs(it->second)))
    throw InputError("constraints prescribe two different values for " + describe(g));
  if (value != 0) nonzero_fixed_ = true;
}

void DofMap::finalize() {
  free_ = 0;
  eq_to_global_.clear();
  for (std::size_t g = 0; g < total_; ++g) {
    if (fixed_.count(g)) {
      eq_[g] = -1;
    } else {
      eq_[g] = static_cast<long>(free_++);
      eq_to_global_.push_back(g);
    }
  }
}

double DofMap::fixed_value(std::size_t global) const {
  auto it = fixed_.find(global);
  return it == fixed_.end() ? 0.0 : it->second;
}

std::pair<const Body*, std::size_t> DofMap::locate(std::size_t global) const {
  auto it = std::upper_bound(offsets_.begin(), offsets_.end(), global);
  std::size_t k = static_cast<std::size_t>(it - offsets_.begin()) - 1;
  // Skip bodies without dofs that share an offset.
  while (k + 1 < bodies_.size() && offsets_[k + 1] <= global) ++k;
  return {bodies_[k], global - offsets_[k]};
}

std::string DofMap::describe(std::size_t global) const {
  auto [b, local] = locate(global);
  static const char* comp[] = {"ux", "uy", "uz"};
  return "body '" + b->name() + "' node " + std::to_string(local / 3) + " component " + comp[local % 3];
}

}  // namespace peribeam
