#pragma once
/// A run spread over the processes of an MPI launch (`mpirun -n N peribeam run`): which process
/// this is, read from the launcher's environment before any MPI call, and what a body whose rows
/// are shared out among the processes tells the solver. MPI itself is started only by the solver
/// that uses it (plugins/petsc); core never calls MPI.
#include <cstddef>

namespace peribeam {

/// This process's place in its launch: rank 0 of 1 when not launched by mpirun.
struct LaunchRanks {
  int rank = 0;  ///< 0 … size − 1
  int size = 1;  ///< processes in the launch
};

/// The launch as the launcher's environment says (Open MPI's OMPI_COMM_WORLD_RANK/SIZE, else
/// PMI_RANK/PMI_SIZE of MPICH and Slurm); read once. A malformed value is rank 0 of 1.
const LaunchRanks& launch_ranks();

/// A body whose rows (the equations of its nodes' dofs) are owned by different processes of the
/// launch; found by dynamic_cast like StiffnessApply. Its stiffness, applied or assembled on one
/// process, is correct on the rows of the nodes that process owns (the rest hold partial sums), and
/// reads only the values of the nodes it needs. Bodies that are not one are owned by rank 0 and
/// read everywhere.
class DistributedRows {
 public:
  virtual ~DistributedRows() = default;
  /// The rank that owns node's rows.
  virtual int node_owner(std::size_t node) const = 0;
  /// Whether this process's apply or assembly reads node's values (its own nodes and their ghosts).
  virtual bool node_needed(std::size_t node) const = 0;
};

}  // namespace peribeam
