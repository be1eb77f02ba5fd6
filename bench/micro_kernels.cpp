// Microbenchmarks of the hot kernels, with Google Benchmark: CUF section integrals
// (TE and LE), the element nucleus, the PD neighbour search and family stiffness, global assembly
// (pattern + fill) and the CHOLMOD factor + solve of the seed-like L9 I-beam. Each benchmark runs
// for a short fixed time so that the whole program takes well under a minute. The OpenMP kernels
// (neighbour search, fill, CHOLMOD) are timed by wall clock (UseRealTime): their items/s are per
// wall-clock second with every thread; the serial ones by the main thread's CPU time.
// Usage: micro_kernels [--benchmark_filter=REGEX] (any Google Benchmark flag).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "core/assembly.hpp"
#include "core/dof_map.hpp"
#include "core/linear_solver.hpp"
#include "core/material.hpp"
#include "geometry/section_gmsh.hpp"
#include "plugins/cuf_beam/cuf_beam.hpp"
#include "plugins/cuf_beam/cuf_kernels.hpp"
#include "plugins/osb_pd/pd_kernels.hpp"

using namespace peribeam;

namespace {

const IsotropicMaterial kAl(75000, 0.2);

/// The seed-like I-section (41 × 47, 5+5+4 cells) with L9 cells, built once.
std::shared_ptr<const SectionMesh> i_section() {
  static auto mesh = std::make_shared<const SectionMesh>(mesh_i_section(ISectionSpec{}, 2));
  return mesh;
}

/// The I-beam of share/scenes/ibeam_*.yaml: y ∈ [0, 1000], 10 B4 elements.
cuf::BeamOptions beam_options(cuf::ExpansionKind kind, int taylor_order) {
  cuf::BeamOptions o;
  o.expansion = kind;
  o.taylor_order = taylor_order;
  o.from = 0;
  o.to = 1000;
  o.elements = 10;
  o.element_order = 3;
  return o;
}

// ---- CUF: section integrals ---------------------------------------------------------------------

/// TE-N beam construction on the I-section: dominated by the section integrals S_lk (M × M, M =
/// (N+1)(N+2)/2 terms) over every cell's Gauss points.
void BM_CufSectionIntegrals_TE(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  auto mesh = i_section();
  for (auto _ : state) {
    cuf::CufBeam beam(mesh, kAl, beam_options(cuf::ExpansionKind::taylor, order));
    benchmark::DoNotOptimize(beam.term_count());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(mesh->cells.size()));  // per cell
  state.counters["terms"] = (order + 1) * (order + 2) / 2;
  state.counters["cells"] = static_cast<double>(mesh->cells.size());
}
BENCHMARK(BM_CufSectionIntegrals_TE)->Arg(1)->Arg(4)->Arg(8)->Unit(benchmark::kMicrosecond)->MinTime(0.3);

/// LE (L9) beam construction on the I-section: one 9 × 9 nucleus per cell.
void BM_CufSectionIntegrals_LE_L9(benchmark::State& state) {
  auto mesh = i_section();
  for (auto _ : state) {
    cuf::CufBeam beam(mesh, kAl, beam_options(cuf::ExpansionKind::lagrange, 1));
    benchmark::DoNotOptimize(beam.term_count());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(mesh->cells.size()));  // per cell
  state.counters["cells"] = static_cast<double>(mesh->cells.size());
}
BENCHMARK(BM_CufSectionIntegrals_LE_L9)->Unit(benchmark::kMicrosecond)->MinTime(0.3);

/// The inner kernel alone: TaylorBasis::eval + accumulate_section at one quadrature point.
void BM_CufAccumulateSectionPoint_TE(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  cuf::TaylorBasis basis(order, 0, 0, 20);
  cuf::ExpansionValues v;
  auto s = cuf::zero_nine(basis.terms());
  constexpr int points = 256;
  for (auto _ : state) {
    for (int p = 0; p < points; ++p) {
      const double x = -20 + 40.0 * p / points, z = 23 - 46.0 * p / points;
      basis.eval(x, z, v);
      cuf::accumulate_section(v, 1e-3, s);
    }
    benchmark::DoNotOptimize(s[0].data());
  }
  state.SetItemsProcessed(state.iterations() * points);  // per quadrature point
  state.counters["terms"] = basis.terms();
}
BENCHMARK(BM_CufAccumulateSectionPoint_TE)->Arg(1)->Arg(4)->Arg(8)->MinTime(0.2);

// ---- CUF: element nucleus -----------------------------------------------------------------------

/// CufBeam::element_matrix for every element of the beam: TE-4 (10 elements of 4 nodes × 15 terms,
/// 180² blocks) and LE-L9 (10 × 14 (beam element, cell) pairs of 4 × 9 nodes, 108² blocks).
void element_matrix_bench(benchmark::State& state, const cuf::CufBeam& beam) {
  Eigen::MatrixXd ke;
  const std::size_t n = beam.element_count();
  for (auto _ : state) {
    for (std::size_t e = 0; e < n; ++e) {
      beam.element_matrix(e, ke);
      benchmark::DoNotOptimize(ke.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(n));  // per element
  beam.element_matrix(0, ke);
  state.counters["ke_rows"] = static_cast<double>(ke.rows());
  state.counters["elements"] = static_cast<double>(n);
}
void BM_CufElementMatrix_TE4(benchmark::State& state) {
  cuf::CufBeam beam(i_section(), kAl, beam_options(cuf::ExpansionKind::taylor, 4));
  element_matrix_bench(state, beam);
}
BENCHMARK(BM_CufElementMatrix_TE4)->Unit(benchmark::kMicrosecond)->MinTime(0.3);
void BM_CufElementMatrix_LE_L9(benchmark::State& state) {
  cuf::CufBeam beam(i_section(), kAl, beam_options(cuf::ExpansionKind::lagrange, 1));
  element_matrix_bench(state, beam);
}
BENCHMARK(BM_CufElementMatrix_LE_L9)->Unit(benchmark::kMicrosecond)->MinTime(0.3);

// ---- PD -----------------------------------------------------------------------------------------

/// A cubic lattice of n³ particles at spacing 1.
std::vector<Vec3> lattice(int n) {
  std::vector<Vec3> x;
  x.reserve(static_cast<std::size_t>(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) x.emplace_back(i, j, k);
  return x;
}

/// find_families on an n³ lattice with δ = 2Δx (27³ = 19 683, 42³ = 74 088 particles).
void BM_PdNeighbourSearch(benchmark::State& state) {
  const auto x = lattice(static_cast<int>(state.range(0)));
  std::size_t bonds = 0;
  for (auto _ : state) {
    auto f = pd::find_families(x, 2.0, 1.0, false);
    bonds = f.bond_count();
    benchmark::DoNotOptimize(f.neighbour.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(x.size()));  // per particle
  state.counters["particles"] = static_cast<double>(x.size());
  state.counters["bonds"] = static_cast<double>(bonds);
}
BENCHMARK(BM_PdNeighbourSearch)->Arg(27)->Arg(42)->Unit(benchmark::kMillisecond)->MinTime(0.5)->UseRealTime();

/// family_stiffness (dense 3(n_f+1)² block) of every particle of a 27³ lattice, δ = 2Δx, serial.
void BM_PdFamilyStiffness(benchmark::State& state) {
  const auto x = lattice(27);
  const std::vector<double> volume(x.size(), 1.0);
  const auto families = pd::find_families(x, 2.0, 1.0, false);
  pd::Model model;
  model.x = x;
  model.volume = volume;
  model.families = &families;
  model.delta = 2.0;
  model.spacing = 1.0;
  model.bulk_modulus = 75000 / (3 * (1 - 2 * 0.2));
  model.shear_modulus = 75000 / (2 * (1 + 0.2));
  pd::weighted_volumes(model);
  Eigen::MatrixXd ke;
  for (auto _ : state) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      pd::family_stiffness(model, i, ke);
      benchmark::DoNotOptimize(ke.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(x.size()));  // per particle
  state.counters["particles"] = static_cast<double>(x.size());
  state.counters["bonds/particle"] = static_cast<double>(families.bond_count()) / x.size();
}
BENCHMARK(BM_PdFamilyStiffness)->Unit(benchmark::kMillisecond)->MinTime(0.5);

// ---- assembly and factorization of the L9 I-beam --------------------------------------------------

/// The L9 I-beam clamped at y = 0 (all three components).
struct ClampedBeam {
  cuf::CufBeam beam{i_section(), kAl, beam_options(cuf::ExpansionKind::lagrange, 1)};
  DofMap dofs{{&beam}};
  ClampedBeam() {
    beam.set_name("beam");
    Region clamp;
    clamp.bounds[1] = {0, 0};
    for (std::size_t d : beam.dofs_in(clamp, {true, true, true})) dofs.fix(beam, d, 0);
    dofs.finalize();
  }
};

void BM_AssembleL9IBeam(benchmark::State& state) {
  ClampedBeam b;
  Eigen::VectorXd rhs;
  std::size_t nnz = 0, elements = 0;
  for (auto _ : state) {
    SystemAssembler as(b.dofs);
    as.build_pattern();
    rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(b.dofs.free_count()));
    as.fill(rhs);
    nnz = static_cast<std::size_t>(as.matrix().nonZeros());
    elements = as.element_count();
    benchmark::DoNotOptimize(as.matrix().valuePtr());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(elements));  // per element
  state.counters["dofs"] = static_cast<double>(b.dofs.free_count());
  state.counters["nnz_upper"] = static_cast<double>(nnz);
}
BENCHMARK(BM_AssembleL9IBeam)->Unit(benchmark::kMillisecond)->MinTime(0.5)->UseRealTime();

void BM_CholmodL9IBeam(benchmark::State& state) {
  ClampedBeam b;
  SystemAssembler as(b.dofs);
  as.build_pattern();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(b.dofs.free_count()));
  as.fill(rhs);
  const Eigen::VectorXd f = Eigen::VectorXd::Ones(rhs.size());
  Eigen::VectorXd x;
  auto solver = make_cholmod_solver();
  SolveStats st;
  for (auto _ : state) {
    st = solver->solve(as.matrix(), Storage::upper, f, x);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["dofs"] = static_cast<double>(st.unknowns);
  state.counters["factor_nnz"] = st.factor_nnz;
  state.counters["factor_ms"] = 1e3 * st.factor_seconds;
  state.counters["solve_ms"] = 1e3 * st.solve_seconds;
}
BENCHMARK(BM_CholmodL9IBeam)->Unit(benchmark::kMillisecond)->MinTime(0.5)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
