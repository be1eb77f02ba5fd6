#include "core/solver_choice.hpp"

#include <cstdio>

namespace peribeam {

SolverChoice choose_solver(std::span<const BodySize> bodies, std::size_t couplings, bool operator_solve) {
  std::size_t all = 0, pd = 0;
  for (const BodySize& b : bodies) {
    all += b.unknowns;
    if (b.particles) pd += b.unknowns;
  }
  char share[64];
  std::snprintf(share, sizeof share, "%.0f %% of %zu unknowns", all ? 100.0 * static_cast<double>(pd) / all : 0.0, all);
  if (pd == 0) return {"cholmod", "", "no PD body: a direct factorization of the beam-like stiffness fills in little"};
  if (couplings > 0)
    return {"cholmod", "",
            std::string("couplings tie the bodies (PD bodies hold ") + share +
                ") and the reduced system is solved directly after elimination"};
  if (2 * pd < all)
    return {"cholmod", "", std::string("PD bodies hold only ") + share + ": the stiffness is mostly beam-like"};
  if (operator_solve)
    return {"petsc", "matrix_free",
            std::string("PD bodies hold ") + share +
                ": applying K from the bond lists, with CG and GAMG on their bond part, is faster and leaner than "
                "forming K"};
  return {"cg", "bond_factor",
          std::string("PD bodies hold ") + share +
              ": CG preconditioned by the factor of their bond part (range δ instead of 2δ) is faster and leaner than "
              "factoring K"};
}

}  // namespace peribeam
