#pragma once
/// The content of results.json as one typed struct: core writes it, the command line's table, bench
/// and render read it back. Field by field in docs/results.md.
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/solver_settings.hpp"

namespace peribeam {

/// Version of the results.json layout; raised when a field changes meaning or goes away.
inline constexpr int kResultsSchemaVersion = 3;

/// Per body: counts and what the body's plugin reports (Body::describe).
struct BodyResult {
  std::string type;            ///< registered type ("cuf_beam", "osb_pd", ...)
  std::string discretization;  ///< "particles" (a ParticleSet) or "elements"
  std::size_t dofs = 0, nodes = 0, elements = 0;
  nlohmann::json facts = nlohmann::json::object();  ///< plugin facts, merged into the body's object
};

/// DOF counts of the run.
struct DofCounts {
  std::size_t total = 0, fixed = 0, free = 0;
  std::size_t multipliers = 0;      ///< multi-point constraint rows (one per Lagrange multiplier)
  std::size_t unknowns_solved = 0;  ///< size of the system handed to the solver
  std::map<std::string, std::size_t> per_body;
};

/// How the (last) linear solve went: SolveStats plus how constraints were enforced.
struct SolverResult {
  std::string name, constraint_method, tolerance_kind;
  std::string requested;  ///< the scene's solver type ("auto", "cholmod", ...) when its solver solved; else empty
  std::string choice;     ///< why `auto` chose `name`; empty for a solver the scene named
  std::size_t unknowns = 0, matrix_nnz = 0;
  double residual = 0, backward_error = 0, tolerance = 0, accepted_error = 0;
  std::string ordering;               ///< fill-reducing ordering of the factor (CHOLMOD, bond_factor); empty otherwise
  std::size_t ordering_vertices = 0;  ///< vertices of the graph that ordering ran on (nodes, or unknowns)
  SolverSettings settings;            ///< the solver's scene parameters as it used them
  double factor_nnz = 0, factor_mib = 0, factor_seconds = 0, analyze_seconds = 0, factor_flops = 0;
  double solve_seconds = 0, rcond = 0, constraint_violation = 0;
  long iterations = 0;
  /// Solver-specific facts (petsc: KSP and PC types, options used, residual history, matrix-free
  /// operator memory); null for the solvers that have none, and then not written.
  nlohmann::json details;
};

/// An operator assembled besides the stiffness (the preconditioner's P, the mass matrix M).
struct OperatorResult {
  double seconds = 0;
  std::size_t matrix_nnz = 0;
};

/// Assembly of the stiffness (and of other operators an analysis or solver asked for).
struct AssemblyResult {
  std::size_t elements = 0, matrix_nnz = 0;
  double pattern_seconds = 0, fill_seconds = 0;
  std::optional<OperatorResult> preconditioner_operator, mass_operator;
};

/// The loads of the scene.
struct LoadsResult {
  std::size_t count = 0;
  std::array<double, 3> applied_force{};  ///< resultant [Fx, Fy, Fz]
};

/// A probe's values (linear static).
struct ProbeResult {
  std::array<double, 3> point{}, displacement{};
  std::string body;
  std::optional<std::array<double, 6>> strain, stress;  ///< Voigt, engineering shear strain
};

/// Per coupling: its type, rows and what its plugin reports (Coupling::describe).
struct CouplingResult {
  std::string type;
  std::size_t constraints = 0;
  nlohmann::json facts = nlohmann::json::object();
};

/// One natural mode of K φ = ω² M φ.
struct ModeResult {
  int mode = 0;                                     ///< 1-based, by increasing frequency
  double frequency_hz = 0;                          ///< f = ω / (2π) (1/time; Hz with seconds)
  double eigenvalue = 0;                            ///< ω² (1/time²)
  double residual = 0;                              ///< ‖K φ − ω² M φ‖ / ‖K φ‖ on the solved (reduced) system
  std::array<double, 3> participation{};            ///< Γ_d = φᵀ M r_d for φᵀ M φ = 1, r_d unit translation along d
  std::array<double, 3> effective_mass{};           ///< Γ_d² = (φᵀ M r_d)² / (φᵀ M φ) (mass)
  std::array<double, 3> effective_mass_fraction{};  ///< effective mass / movable mass along d
  std::map<std::string, std::array<double, 3>> probes;  ///< the shape at each probe (largest component 1)
};

/// A modal analysis' result.
struct ModalResult {
  int modes_requested = 0;
  double shift = 0;                                            ///< σ of the shift-invert transform (ω², 1/time²)
  double total_mass = 0;                                       ///< rᵀ M r of a unit translation over every dof (mass)
  std::array<double, 3> movable_mass{};                        ///< the same over the free dofs, per direction
  std::array<double, 3> cumulative_effective_mass_fraction{};  ///< Σ over the modes found
  long lanczos_subspace = 0, lanczos_restarts = 0, lanczos_operations = 0;
  double lanczos_tolerance = 0;
  std::vector<ModeResult> modes;
};

/// One load step of a quasi-static fracture analysis: the state once no bond is over its critical
/// stretch at the step's load factor (or when the analysis stopped inside the step).
struct FractureStep {
  int step = 0;                    ///< 1-based
  double load_factor = 0;          ///< λ: the scene's loads (or the controlled displacement) times λ
  double load = 0;                 ///< load control: λ |F|; displacement control: the reaction (force)
  double displacement = 0;         ///< displacement control: λ·value; load control: F·u / |F| (length)
  double break_load = 0;           ///< the load at which the step's first bond reached s_c; 0 when none broke
  std::size_t bonds_broken = 0;    ///< in this step
  std::size_t resolves = 0;        ///< solves at this load factor after bonds broke
  long cg_iterations = 0;          ///< CG iterations preconditioned by the last factor (this step)
  std::size_t factorizations = 0;  ///< numeric factorizations (this step)
  double max_damage = 0;           ///< largest particle damage φ at the end of the step
  double seconds = 0;              ///< wall time of the step
};

/// A quasi-static fracture analysis' result (docs/fracture.md).
struct FractureResult {
  std::string control;                ///< "load" or "displacement"
  std::string break_mode;             ///< "most_critical" or "batch"
  double batch_fraction = 0;          ///< batch: bonds with s/s_c >= fraction · max break together
  std::string reuse;                  ///< how re-solves reuse the factor: "cg", "refactor" or "factor"
  double initiation_load_factor = 0;  ///< λ at which the first bond of the intact body reaches s_c
  double initiation_load = 0;         ///< the load (force) at that λ
  double peak_load = 0, peak_load_factor = 0, peak_displacement = 0;  ///< the largest load carried
  std::size_t bonds_broken = 0, solves = 0, factorizations = 0, symbolic_analyses = 0;
  long cg_iterations = 0;
  double dissipated_energy = 0;  ///< Σ over broken bonds of ½ k_b (s_c r)² (energy)
  std::string stop;              ///< why the analysis ended: target, load_drop, separated, interface, max_solves
  std::string stop_detail;       ///< the same in words
  std::vector<FractureStep> steps;
};

/// One model the target-error choice solved (tools/accuracy.cpp): a candidate or an enrichment of one.
struct AccuracyModel {
  std::string name;                                ///< e.g. "L16 ×1, 8 B4"
  std::vector<std::string> overrides;              ///< the --set PATH=VALUE that make it from the scene
  std::size_t dofs = 0, unknowns = 0;              ///< of its run (unknowns: handed to the solver)
  double seconds = 0;                              ///< its run's stages total
  std::map<std::string, double> values;            ///< the compared quantity at each probe
  std::optional<double> estimated_error;           ///< max over the probes, when an estimate was formed
  std::map<std::string, double> estimated_errors;  ///< per probe
  std::map<std::string, double> section_part;      ///< signed relative correction from the section enrichment
  std::map<std::string, double> axial_part;        ///< signed relative correction from the axial enrichment
  std::string status;  ///< chosen, rejected (estimate above target), enrichment (solved only to estimate others)
};

/// What `accuracy:` asked and what the choice found (docs/results.md, "Target error").
struct AccuracyResult {
  double target = 0;
  std::vector<std::string> probes;
  std::string quantity;
  bool met = false;                                ///< the chosen model's estimate meets the target
  std::string message;                             ///< one line: what was chosen, or why nothing was
  std::string chosen;                              ///< the model whose results these are (empty when none)
  std::map<std::string, double> estimated_errors;  ///< the chosen model's, per probe
  std::map<std::string, double> extrapolated;      ///< the estimate of the converged value per probe
  long budget_unknowns = 0;
  double budget_seconds = 0;
  double cost_seconds = 0;                         ///< wall time of every solve the choice made
  std::size_t cost_solves = 0, cost_unknowns = 0;  ///< solves made; unknowns summed over them
  std::size_t max_unknowns = 0;                    ///< the largest model solved
  bool reused_solve = false;                       ///< the chosen model's results are those of its estimate run
  std::vector<AccuracyModel> models;               ///< every model solved, in the order solved
};

/// Everything results.json holds.
struct Results {
  int schema_version = kResultsSchemaVersion;
  std::string peribeam_version, git_commit;  ///< git_commit empty when unknown
  std::string status = "ok";
  std::string scene, title;
  std::vector<std::string> overrides;  ///< "PATH=VALUE" in order
  std::string analysis;                ///< the analysis type that ran
  std::map<std::string, BodyResult> bodies;
  DofCounts dofs;
  SolverResult solver;
  AssemblyResult assembly;
  LoadsResult loads;
  std::map<std::string, ProbeResult> probes;
  std::vector<CouplingResult> couplings;
  std::optional<ModalResult> modal;
  std::optional<FractureResult> fracture;
  std::optional<AccuracyResult> accuracy;  ///< when the model was chosen from a target error
  std::vector<std::string> files, warnings;
  std::vector<std::pair<std::string, double>> stages_seconds;  ///< per stage in run order, then "total"
  double peak_rss_mib = 0;
  double user_seconds = 0, system_seconds = 0;  ///< CPU time of the run's process, all threads
  long minor_page_faults = 0;
  bool huge_pages = false;  ///< malloc asked for transparent huge pages (core/files.hpp)
  /// The cost estimate made before the bodies were built (core/cost_estimate.hpp): counts, the
  /// solver it assumed, peak_mib of that solver and of the alternatives; empty when none was made.
  nlohmann::json estimate = nlohmann::json::object();

  /// Seconds of a stage in stages_seconds (0 when absent).
  double stage_seconds(const std::string& name) const;
};

void to_json(nlohmann::json& j, const Results& r);
/// Reads results.json content; fields a file lacks (older layouts) keep their defaults.
void from_json(const nlohmann::json& j, Results& r);
/// Reads a results.json file; InputError naming the file when it is missing or malformed.
Results read_results(const std::filesystem::path& file);

}  // namespace peribeam
