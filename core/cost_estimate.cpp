#include "core/cost_estimate.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

namespace peribeam {

namespace {

constexpr double kMiB = 1024.0 * 1024.0;
// What the pieces of a run occupy (measured on the shipped scenes with peak_rss; docs/robustness.md):
constexpr double kProcessMib = 14;          // the binary and its libraries: 11-17 MiB measured, 2 MiB pages or not
constexpr double kGmshMib = 48;             // the gmsh module (any section)
constexpr double kVtkMib = 24;              // the VTK module (vtu files)
constexpr double kRenderMib = 150;          // offscreen rendering (figures)
constexpr double kPetscMib = 34;            // the PETSc module with Open MPI (33 MiB measured on a 384-particle block)
constexpr double kMatrixBytes = 18;         // per stored nonzero: value and 64-bit row index, plus the pattern's build
constexpr double kFactorBytes = 13;         // per factor nonzero: CHOLMOD's supernodal values with padding and indices
constexpr double kVectorsBytes = 8 * 8;     // per unknown: the right-hand side, solution and CG's vectors
constexpr double kPetscBytes = 2 * 2 * 12;  // per upper nonzero: PETSc's AIJ copy of both triangles (value and
                                            // 32-bit index) and about as much again for the AMG hierarchy
constexpr double kBondApplyBytes = 2 * 64;  // per bond pair: the matrix-free arrays of both directed bonds
constexpr double kEliminationBytes = 140;   // per coupling term (entry of W): elimination's products

double read_number(const char* file) {
  std::ifstream in(file);
  std::string s;
  if (!(in >> s) || s == "max") return std::numeric_limits<double>::infinity();
  try {
    return std::stod(s);
  } catch (...) {
    return std::numeric_limits<double>::infinity();
  }
}

}  // namespace

std::string format_count(double v) {
  char buf[32];
  if (v < 1e6) std::snprintf(buf, sizeof buf, "%.0f", v);
  else std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string format_mib(double v) {
  char buf[32];
  if (v < 1024) std::snprintf(buf, sizeof buf, "%.0f MiB", v);
  else std::snprintf(buf, sizeof buf, "%.1f GiB", v / 1024);
  return buf;
}

CostEstimate estimate_cost(const Scene& scene, const Registry& registry, BuildContext& ctx) {
  CostEstimate e;
  double storage = 0, k_factor = 0, p_factor = 0;
  std::vector<BodySize> sizes;
  for (const ParamSet& p : scene.bodies) {
    const TypeInfo* t = registry.find(Kind::body, p.type);
    if (!t || !t->estimator) continue;
    BodyCost c = t->estimator(p, ctx);
    e.dofs += 3 * c.nodes;
    if (c.particles) e.particles += c.nodes;
    e.bonds += c.bonds;
    e.stiffness_nnz += c.stiffness_nnz;
    e.preconditioner_nnz += c.preconditioner_nnz;
    k_factor += c.stiffness_factor_nnz;
    p_factor += c.preconditioner_factor_nnz;
    storage += c.storage_mib;
    e.exact = e.exact && c.exact;
    sizes.push_back({static_cast<std::size_t>(std::min(3 * c.nodes, 1e18)), c.particles});
    e.bodies.push_back(std::move(c));
  }
  e.couplings = scene.couplings.size();
  bool vtu = false, figures = false;
  for (const ParamSet& o : scene.outputs) {
    vtu = vtu || o.type == "vtu" || o.type == "figure";
    figures = figures || o.type == "figure";
  }
  e.base_mib = kProcessMib + (scene.sections.empty() ? 0 : kGmshMib) + (vtu ? kVtkMib : 0) + (figures ? kRenderMib : 0);
  e.common_mib = e.base_mib + storage + (kMatrixBytes * e.stiffness_nnz + kVectorsBytes * e.dofs) / kMiB;
  // A modal analysis adds the mass matrix (K's pattern) and its Lanczos basis (docs/modal.md).
  e.modal = scene.analysis.type == "modal";
  if (e.modal) {
    const double modes = scene.analysis.has("modes") ? static_cast<double>(scene.analysis.integer("modes")) : 10;
    e.common_mib += (kMatrixBytes * e.stiffness_nnz + 8 * (2 * modes + 20) * e.dofs) / kMiB;
  }
  e.stiffness_factor_nnz = k_factor;
  e.preconditioner_factor_nnz = p_factor;
  // Before the couplings' rows are known, elimination's reduced system is guessed at: what remains
  // is mostly beam and untied PD, for which the bond part's factor is a closer guess than K's
  // (refine_for_couplings replaces it once the tied dofs are counted).
  e.reduced_factor_nnz = e.couplings ? std::min(k_factor, p_factor) : k_factor;
  const std::string& type = scene.solver.type;
  if (scene.analysis.type != "linear_static") {
    // Modal and fracture analyses factor with CHOLMOD themselves (docs/modal.md, docs/fracture.md).
    e.solver = {"cholmod", "", "the " + scene.analysis.type + " analysis factors K with CHOLMOD itself"};
  } else if (type == "auto") {
    e.solver = choose_solver(sizes, e.couplings, /*operator_solve=*/true);
  } else if (type == "cg") {
    const std::string pre = scene.solver.has("preconditioner") ? scene.solver.string("preconditioner") : "jacobi";
    e.solver = {"cg", pre, "named by the scene"};
  } else if (type == "petsc") {
    // The petsc plugin's scene keys (plugins/petsc/petsc_solver.hpp): matrix-free, or the matrix
    // its preconditioner is built from.
    const bool mf = scene.solver.has("matrix_free") && scene.solver.boolean("matrix_free");
    const std::string on =
        scene.solver.has("preconditioner_operator") ? scene.solver.string("preconditioner_operator") : "auto";
    e.solver = {"petsc", mf ? "matrix_free" : (on == "bond" ? "bond" : "stiffness"), "named by the scene"};
  } else {
    e.solver = {type, "", "named by the scene"};
  }
  predict(e);
  return e;
}

void predict(CostEstimate& e) {
  const double cholmod = e.common_mib + kFactorBytes * e.reduced_factor_nnz / kMiB;
  const double bond =
      e.common_mib + (kMatrixBytes * e.preconditioner_nnz + kFactorBytes * e.preconditioner_factor_nnz) / kMiB;
  const double jacobi = e.common_mib;
  const std::string chosen =
      e.solver.type == "cg" || e.solver.type == "petsc" ? e.solver.type + " " + e.solver.preconditioner : e.solver.type;
  const std::vector<SolverMemory> all{{"cholmod", cholmod}, {"cg bond_factor", bond}, {"cg jacobi", jacobi}};
  e.alternatives.clear();
  // petsc: no factor; PETSc's copy of the preconditioner's matrix and its AMG hierarchy. Matrix-free
  // keeps no K (common_mib less K) but the bond arrays and P (docs/scale_out.md, memory per particle).
  if (chosen == "petsc stiffness")
    e.alternatives.push_back({chosen, e.common_mib + kPetscMib + kPetscBytes * e.stiffness_nnz / kMiB});
  if (chosen == "petsc bond")
    e.alternatives.push_back(
        {chosen, e.common_mib + kPetscMib + (kMatrixBytes + kPetscBytes) * e.preconditioner_nnz / kMiB});
  if (chosen == "petsc matrix_free")
    e.alternatives.push_back(
        {chosen, e.common_mib + kPetscMib - kMatrixBytes * e.stiffness_nnz / kMiB +
                     (kBondApplyBytes * e.bonds + (kMatrixBytes + kPetscBytes) * e.preconditioner_nnz) / kMiB});
  // UMFPACK's LU keeps both triangles; ichol's factor is about K's size.
  if (chosen == "umfpack")
    e.alternatives.push_back({"umfpack", e.common_mib + 2 * kFactorBytes * e.reduced_factor_nnz / kMiB});
  if (chosen == "cg ichol") e.alternatives.push_back({"cg ichol", e.common_mib + kMatrixBytes * e.stiffness_nnz / kMiB});
  for (const SolverMemory& m : all)
    if (m.solver == chosen) e.alternatives.insert(e.alternatives.begin(), m);
  for (const SolverMemory& m : all)
    if (m.solver != chosen) e.alternatives.push_back(m);
  e.peak_mib = e.alternatives.front().peak_mib;
  e.factor_nnz = chosen == "cholmod" || chosen == "umfpack" ? e.reduced_factor_nnz
                 : chosen == "cg bond_factor"               ? e.preconditioner_factor_nnz
                                                            : 0;
}

void refine_for_couplings(CostEstimate& e, const std::map<std::string, double>& tied, double terms) {
  if (e.refined) return;
  e.coupling_terms = terms;
  // Nested dissection of a 3D lattice fills like n^(4/3): a PD body of which a fraction f stays
  // after elimination keeps about f^(4/3) of its factor; beams and other bodies keep theirs.
  double reduced = 0, reduced_nnz = 0;
  for (const BodyCost& b : e.bodies) {
    const auto it = tied.find(b.body);
    const double gone = it == tied.end() ? 0.0 : it->second;
    const double left = b.nodes > 0 ? std::clamp(1 - gone / (3 * b.nodes), 0.0, 1.0) : 1.0;
    reduced += b.stiffness_factor_nnz * (b.particles ? std::pow(left, 4.0 / 3.0) : 1.0);
    reduced_nnz += b.stiffness_nnz * left;
  }
  e.reduced_factor_nnz = reduced;
  // Elimination (core/elimination.cpp) keeps K and builds the reduced matrix (and, for modal, the
  // reduced mass), and on the way A_RS and Wᵀ A_SR, whose size follows W's terms: 117–157 B per
  // term on the seed's TE1–PD and L9–PD scenes (kEliminationBytes).
  e.common_mib += (kMatrixBytes * reduced_nnz * (e.modal ? 2 : 1) + kEliminationBytes * terms) / kMiB;
  e.refined = true;
  predict(e);
}

double available_memory_mib() {
  double avail = std::numeric_limits<double>::infinity();
  {
    std::ifstream in("/proc/meminfo");
    std::string key;
    double kib = 0;
    std::string unit;
    while (in >> key >> kib >> unit)
      if (key == "MemAvailable:") avail = kib / 1024;
  }
  const double limit = read_number("/sys/fs/cgroup/memory.max");
  if (std::isfinite(limit)) avail = std::min(avail, (limit - read_number("/sys/fs/cgroup/memory.current")) / kMiB);
  rlimit rl{};
  if (getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) {
    std::ifstream in("/proc/self/status");  // VmSize: what the address-space limit counts
    std::string key;
    double mapped_kib = 0;
    for (std::string line; std::getline(in, line);)
      if (line.rfind("VmSize:", 0) == 0) mapped_kib = std::stod(line.substr(7));
    avail = std::min(avail, static_cast<double>(rl.rlim_cur) / kMiB - mapped_kib / 1024);
  }
  return avail;
}

std::string format_estimate(const CostEstimate& e) {
  std::string out = "estimate" + std::string(e.exact ? "" : " (PD counts from the regions' volumes)") + ": " +
                    format_count(e.dofs) + " dofs";
  if (e.particles > 0) out += ", " + format_count(e.particles) + " particles, " + format_count(e.bonds) + " bonds";
  out += ", " + format_count(e.stiffness_nnz) + " stiffness nonzeros (upper)\n";
  for (const BodyCost& b : e.bodies) {
    out += "  body " + b.body + " (" + b.type + "): " + format_count(3 * b.nodes) + " dofs";
    if (b.particles) out += ", " + format_count(b.nodes) + " particles, " + format_count(b.bonds) + " bonds";
    out += ", " + format_count(b.stiffness_nnz) + " nonzeros\n";
  }
  out += "  solver " + e.solver.type + (e.solver.preconditioner.empty() ? "" : " (" + e.solver.preconditioner + ")") + ": " +
         e.solver.reason + "\n";
  out += "  predicted peak memory:";
  for (std::size_t k = 0; k < e.alternatives.size(); ++k)
    out += std::string(k ? "," : "") + " " + e.alternatives[k].solver + " " + format_mib(e.alternatives[k].peak_mib) +
           (k == 0 ? " (this scene's)" : "");
  const double avail = available_memory_mib();
  if (std::isfinite(avail)) out += "; available " + format_mib(avail);
  out += "\n";
  if (e.peak_mib > avail) out += "  this exceeds the memory available: run refuses it unless --force\n";
  return out;
}

}  // namespace peribeam
