#pragma once
/// The rule behind `solver: auto`: which linear solver fits a scene, from the sizes of its bodies.
#include <cstddef>
#include <span>
#include <string>

namespace peribeam {

/// What the choice looks at, per body.
struct BodySize {
  std::size_t unknowns = 0;  ///< the body's dofs (3 per node or particle)
  bool particles = false;    ///< a particle (PD) body, whose bond part P makes the bond_factor preconditioner
};

/// The solver `auto` stands for, and why.
struct SolverChoice {
  std::string type;            ///< "cholmod", "cg" or "petsc"
  std::string preconditioner;  ///< "bond_factor" for cg, "matrix_free" for petsc; empty for cholmod
  std::string reason;          ///< one sentence for results.json and `check`
};

/// For scenes whose PD bodies hold at least half of the unknowns and whose bodies no coupling ties:
/// petsc matrix-free (K applied from the bond lists, CG with GAMG on the bond part P) when the
/// analysis solves K u = f by an operator (`operator_solve`: linear static), else cg with the
/// bond_factor preconditioner; cholmod otherwise. Why (docs/pd.md, "Solvers"): matrix-free never
/// forms K, whose fill costs more than the solve at δ = 3Δx and whose storage is 2δ wide; P has the
/// range δ, so its factor is 3–4× smaller than K's and bond-factor CG needs 7–9 iterations; beams
/// fill in little, and a coupled system is solved directly after elimination, where neither
/// iterative solver measured faster (docs/coupling.md).
SolverChoice choose_solver(std::span<const BodySize> bodies, std::size_t couplings, bool operator_solve);

}  // namespace peribeam
