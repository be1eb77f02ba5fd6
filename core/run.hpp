#pragma once
/// One run of a scene: the stages core provides (build, constrain, assemble, solve, post, output)
/// and the state they pass on. An Analysis calls the stages in its order and adds its own between
/// them; each stage is timed by one StageTimer into results.json's stages_seconds.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/build_context.hpp"
#include "core/cost_estimate.hpp"
#include "core/linear_solver.hpp"
#include "core/object_factory.hpp"
#include "core/output.hpp"
#include "core/run_result.hpp"
#include "core/stage_timer.hpp"

namespace peribeam {

/// How to run.
struct RunOptions {
  std::filesystem::path out_dir = "results";
  bool show_progress = true;  ///< progress lines on a terminal (never when stderr is not a tty)
  int verbosity = 1;          ///< 0 quiet, 1 normal, 2 verbose (stage lines on stderr)
  bool force = false;         ///< run even when the cost estimate exceeds the memory available
};

/// A probe of the scene and the body it is evaluated in.
struct LocatedProbe {
  const Probe* probe;
  const Body* body;
};

/// The operators of the assemble stage, over the free equations (upper triangles).
struct AssembledSystem {
  SparseMatrix stiffness;       ///< K
  Eigen::VectorXd rhs;          ///< f, lifted by the prescribed values (−K_fc u_c)
  SparseMatrix preconditioner;  ///< P (AssembledOperator::preconditioner) when asked for, else empty
  SparseMatrix mass;            ///< M when asked for, else empty
};

class Run {
 public:
  /// Prepares the output folder (created when missing; removed again, with what the run wrote into
  /// it, unless the run completes — also when SIGINT or SIGTERM stops it, see core/interrupt.hpp).
  Run(const Registry& registry, std::shared_ptr<const Scene> scene, RunOptions options);
  ~Run();
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  // The stages, in the order analyses call them.
  /// "geometry": materials and sections; "build": bodies, couplings, constraints, loads, outputs,
  /// the solver; probes located (a misplaced probe fails before any heavy work). `operator_solve`:
  /// the analysis can solve with K applied (assemble_matrix_free), so `auto` may choose a
  /// matrix-free solver.
  void build(bool operator_solve = false);
  /// "estimate" (inside build, after the geometry): the cost estimate into results.json; InputError
  /// when its peak memory exceeds the memory available, unless RunOptions::force. constrain()
  /// refines it once the couplings' tied dofs are known, and checks again.
  void estimate();
  /// "constrain": the dof map with the constraints' values, the load vector, the couplings' rows
  /// (conflicts named at the scene entry), and the checks that every body is held.
  void constrain();
  /// "assemble": K and f; P for the solver's preconditioner when `preconditioner`; M when `mass`
  /// (every body's check_mass() first).
  void assemble(bool preconditioner, bool mass);
  /// "assemble" for a matrix-free solver (LinearSolver::matrix_free): f lifted by the prescribed
  /// values through the bodies' operators (core/system_operator.hpp), P when `preconditioner`; no K.
  /// solve() then hands the solver the operator.
  void assemble_matrix_free(bool preconditioner);
  /// True when the solver wants an assembled preconditioner operator that applies to this system
  /// (not to a saddle-point system, which CG cannot solve anyway).
  bool preconditioner_applies() const;
  /// "solve": K u = f under the couplings with the scene's solver.
  void solve();
  /// "post": what every analysis reports (bodies, dofs, solver, assembly, loads, couplings) and,
  /// when a static solution exists, the probes.
  void post();
  /// "output": the scene's outputs, scene.resolved.yaml and results.json.
  void write();

  /// Adds a constraint an analysis prescribes itself (a controlled displacement); call between
  /// build() and constrain().
  void add_constraint(std::shared_ptr<Constraint> constraint) { constraint_objects_.push_back(std::move(constraint)); }
  /// A file the output stage writes (atomically) into the output folder and lists in results.json.
  void add_file(std::string name, std::string content) { extra_files_.emplace_back(std::move(name), std::move(content)); }

  /// A timer for a stage of the analysis' own, or for more work in one of the stages above.
  StageTimer stage(const std::string& name) { return StageTimer(times_, name, options_.verbosity, progress_); }
  /// Records the statistics of the system an analysis solved itself (results.json's `solver`): the
  /// tolerance it was given, the bound its check accepted, what they bound, and the settings used.
  void record_solve(const SolveStats& stats, ConstraintMethod method, double tolerance, double accepted_error,
                    std::string tolerance_kind, SolverSettings settings);
  /// Prints "warning: ..." (unless quiet) and lists it in results.json.
  void warn(const std::string& message);

  const Scene& scene() const { return *result_.scene; }
  const DofMap& dofs() const { return *result_.dofs; }
  /// The couplings' multi-point constraints (constrain stage).
  const std::vector<MultiPointConstraint>& constraints() const { return mpcs_; }
  AssembledSystem& system() { return system_; }
  /// Resultant of the scene's loads (constrain stage), force.
  const Vec3& applied_force() const { return applied_; }
  /// True when an output of the scene wants the states of every step (Output::wants_steps).
  bool outputs_want_steps() const;
  /// The scene's loads (build stage), in the order of `loads:`.
  const std::vector<std::shared_ptr<Load>>& loads() const { return loads_; }
  LinearSolver& solver() { return *solver_; }
  const std::vector<LocatedProbe>& probes() const { return probes_; }
  RunResult& result() { return result_; }
  /// True when progress lines are shown (a terminal, not quiet).
  bool progress() const { return progress_; }
  int verbosity() const { return options_.verbosity; }
  /// The registry's factories over this run's BuildContext.
  const ObjectFactory& factory() const { return factory_; }
  /// Adds the seconds a caller measured before the run (parsing the scene).
  void add_stage_seconds(const std::string& name, double seconds) { times_.add(name, seconds); }
  /// Hands the result over once write() has run.
  RunResult take_result() { return std::move(result_); }

 private:
  const Registry& registry_;
  RunOptions options_;
  bool progress_;
  std::chrono::steady_clock::time_point start_;
  bool created_dir_ = false, wrote_ = false;
  StageTimes times_;
  BuildContext ctx_;
  ObjectFactory factory_;
  RunResult result_;
  std::vector<std::shared_ptr<Constraint>> constraint_objects_;
  std::vector<std::shared_ptr<Load>> loads_;
  std::vector<std::shared_ptr<Output>> outputs_;
  std::vector<std::pair<std::string, std::string>> extra_files_;  ///< add_file: name, content
  std::shared_ptr<LinearSolver> solver_;
  std::vector<LocatedProbe> probes_;
  std::vector<MultiPointConstraint> mpcs_;
  std::vector<std::size_t> mpc_count_;  ///< rows per coupling
  Vec3 applied_ = Vec3::Zero();
  AssembledSystem system_;
  AssemblyResult assembly_;
  SolveStats stats_;
  ConstraintMethod method_ = ConstraintMethod::eliminate;
  double tolerance_ = 0, accepted_error_ = 0;
  bool scene_solver_solved_ = false;
  bool matrix_free_ = false;  ///< assemble_matrix_free ran: solve() applies K instead of factoring it  ///< solve() ran with
                              ///< the scene's solver (not an analysis' own)
  std::string tolerance_kind_;
  SolverSettings settings_;
  CostEstimate estimate_;
  /// results.json's `estimate` from estimate_, and the refusal when it does not fit.
  void record_estimate();
};

}  // namespace peribeam
