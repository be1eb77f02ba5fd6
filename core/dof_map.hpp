#pragma once
/// Global numbering of the bodies' dofs; fixed dofs are eliminated, the rest get equation numbers.
#include <string>
#include <unordered_map>
#include <vector>

#include "core/body.hpp"

namespace peribeam {

/// Each body owns a contiguous block of global dofs (global = offset(body) + local). Fixed dofs have
/// no equation; free dofs are numbered 0 … free_count()−1 in increasing global order.
class DofMap {
 public:
  explicit DofMap(std::vector<const Body*> bodies);
  const std::vector<const Body*>& bodies() const { return bodies_; }
  /// First global dof of a body.
  std::size_t offset(const Body& b) const;
  /// First global node of a body (global node = offset / 3).
  std::size_t node_offset(const Body& b) const { return offset(b) / 3; }
  std::size_t total_dofs() const { return total_; }
  /// Prescribes u[global] = value. Fixing a dof twice with different values is an InputError.
  void fix(const Body& b, std::size_t local_dof, double value);
  /// Numbers the free dofs; call after every fix().
  void finalize();
  /// Equation number of a global dof, or −1 when fixed.
  long equation(std::size_t global) const { return eq_[global]; }
  std::size_t free_count() const { return free_; }
  std::size_t fixed_count() const { return total_ - free_; }
  /// Prescribed value of a fixed global dof (0 for free ones).
  double fixed_value(std::size_t global) const;
  /// Body and body-local dof of a global dof.
  std::pair<const Body*, std::size_t> locate(std::size_t global) const;
  /// "body 'beam' node 12 component uz" for messages.
  std::string describe(std::size_t global) const;
  /// Global dof of an equation number.
  std::size_t global_of_equation(long eq) const { return eq_to_global_[eq]; }
  /// True when at least one fixed dof has a nonzero prescribed value.
  bool has_nonzero_fixed() const { return nonzero_fixed_; }

 private:
  std::vector<const Body*> bodies_;
  std::vector<std::size_t> offsets_;
  std::size_t total_ = 0, free_ = 0;
  std::vector<long> eq_;
  std::vector<std::size_t> eq_to_global_;
  std::unordered_map<std::size_t, double> fixed_;
  bool nonzero_fixed_ = false;
};

}  // namespace peribeam
