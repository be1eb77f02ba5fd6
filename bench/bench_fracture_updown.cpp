// Re-solves after a few broken bonds, three ways (docs/fracture.md "Cost"): a numeric
// refactorization (symbolic analysis kept), CG preconditioned by the factor of the intact matrix,
// and CHOLMOD's update/downdate of that factor (cholmod_l_updown) by the low-rank change of the
// (reduced) stiffness. The scene's system is built by the run's stages, as quasi_static_fracture
// builds it; then the most critical bond (largest s/s_c) breaks, one at a time, N times.
//   bench_fracture_updown [SCENE] [N]
// Not a test: it prints numbers (and the three solutions' agreement).
#include <cholmod.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include "core/analysis.hpp"
#include "core/assembly.hpp"
#include "core/breakable_bonds.hpp"
#include "core/cholmod_view.hpp"
#include "core/elimination.hpp"
#include "core/kernel.hpp"
#include "core/options.hpp"
#include "core/run.hpp"
#include "core/single_blas_thread.hpp"  // OpenBLAS's thread control (weak)
#include "plugins/builtin.hpp"

using namespace peribeam;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// The re-solves run with one BLAS thread, as in quasi_static_fracture.
void blas_threads(int n) {
  if (openblas_set_num_threads) openblas_set_num_threads(n);
}

double rel_residual(const SparseMatrix& a, const Eigen::VectorXd& x, const Eigen::VectorXd& b) {
  return (a.selfadjointView<Eigen::Upper>() * x - b).norm() / b.norm();
}

struct ProbeOptions {
  int bonds = 8;
  template <class F>
  void fields(F& f) {
    f("bonds", bonds, "bonds broken, one per re-solve").in_range(1.0, 10000.0);
  }
};

/// The analysis that measures: build, constrain, assemble and eliminate as quasi_static_fracture
/// does, then break and re-solve.
class UpdownProbe : public Analysis {
 public:
  explicit UpdownProbe(ProbeOptions o) : o_(o) {}
  void run(Run& run) const override {
    run.build();
    RunResult& res = run.result();
    Body* body = nullptr;
    BreakableBonds* bonds = nullptr;
    for (const auto& b : res.bodies)
      if (auto* bb = dynamic_cast<BreakableBonds*>(b.get()); bb && bb->can_fail()) body = b.get(), bonds = bb;
    if (!bonds) throw InputError("no breakable body");
    run.constrain();
    {
      // Bonds of tied particles never break (quasi_static_fracture's rule).
      std::vector<std::size_t> tied;
      for (const auto& m : run.constraints()) {
        if (m.slave.body == body) tied.push_back(m.slave.dof / 3);
        for (const auto& [ref, w] : m.masters)
          if (ref.body == body) tied.push_back(ref.dof / 3);
      }
      std::sort(tied.begin(), tied.end());
      tied.erase(std::unique(tied.begin(), tied.end()), tied.end());
      bonds->protect_nodes(tied);
    }
    const DofMap& dofs = run.dofs();
    const Eigen::VectorXd f_loads = run.system().rhs;
    run.assemble(false, false);
    run.system().stiffness = SparseMatrix();
    SystemAssembler assembler(dofs);
    assembler.build_pattern(false);
    Eigen::VectorXd rhs = f_loads;
    assembler.fill(rhs, false);
    const std::size_t n = dofs.free_count();
    const std::vector<ConstraintRow> rows = constraint_rows(dofs, run.constraints());
    std::optional<Elimination> elim;
    if (!rows.empty()) elim.emplace(n, rows);
    auto t = Clock::now();
    SparseMatrix kr = elim ? elim->reduce(assembler.matrix()) : assembler.matrix();
    const Eigen::VectorXd br = elim ? elim->reduce_rhs(rhs, assembler.matrix()) : rhs;
    std::printf("system: %zu free equations, %ld unknowns after elimination, %ld nonzeros (upper); reduction %.2f s\n", n,
                static_cast<long>(kr.rows()), static_cast<long>(kr.nonZeros()), since(t));
    std::vector<long> red_of(n, -1);
    if (elim)
      for (std::size_t r = 0; r < elim->retained_equations().size(); ++r)
        red_of[static_cast<std::size_t>(elim->retained_equations()[r])] = static_cast<long>(r);
    else
      for (std::size_t r = 0; r < n; ++r) red_of[r] = static_cast<long>(r);

    cholmod_common c;
    cholmod_l_start(&c);
    c.supernodal = CHOLMOD_SUPERNODAL;
    c.print = 0;
    cholmod_sparse m = cholmod_view(kr, 1);
    t = Clock::now();
    cholmod_factor* l0 = cholmod_l_analyze(&m, &c);
    const double analyse = since(t);
    t = Clock::now();
    cholmod_l_factorize(&m, l0, &c);
    const double factor = since(t);
    std::printf("CHOLMOD: ordering + symbolic analysis %.2f s, numeric factorization %.2f s, factor nnz %.3g (%s)\n",
                analyse, factor, c.lnz, l0->is_super ? "supernodal" : "simplicial");
    cholmod_factor* lref = cholmod_l_copy_factor(l0, &c);  // refactored each re-solve
    t = Clock::now();
    cholmod_factor* lud = cholmod_l_copy_factor(l0, &c);  // updated and downdated
    cholmod_l_change_factor(CHOLMOD_REAL, false, false, true, true, lud, &c);
    std::printf("copy + conversion of the factor to simplicial LDL' (needed by cholmod_l_updown, once) %.2f s\n", since(t));
    const auto* perm = static_cast<const SuiteSparse_long*>(l0->Perm);
    std::vector<long> iperm(kr.rows());
    for (long k = 0; k < kr.rows(); ++k) iperm[static_cast<std::size_t>(perm[k])] = k;

    blas_threads(1);
    auto body_u = [&](const Eigen::VectorXd& x) {
      const Eigen::VectorXd uf = elim ? elim->expand(x) : x;
      Eigen::VectorXd u = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dofs.total_dofs()));
      for (std::size_t g = 0; g < dofs.total_dofs(); ++g)
        if (dofs.equation(g) < 0) u[static_cast<Eigen::Index>(g)] = dofs.fixed_value(g);
      for (std::size_t e = 0; e < n; ++e)
        u[static_cast<Eigen::Index>(dofs.global_of_equation(static_cast<long>(e)))] = uf[static_cast<Eigen::Index>(e)];
      return res.body_values(*body, &u);
    };
    t = Clock::now();
    Eigen::VectorXd x = solve_with_factor(l0, br, &c);
    std::printf("a solve with the supernodal factor %.3f s; with the simplicial one ", since(t));
    t = Clock::now();
    (void)solve_with_factor(lud, br, &c);
    std::printf("%.3f s\n\n", since(t));
    std::printf("%5s %5s | %10s | %6s %10s | %5s %10s %10s %10s | %9s %9s\n", "bond", "rank", "refactor", "CG it", "CG",
                "cols", "updown", "solve", "sum", "|x-x_ref|", "|x_cg-x|");
    std::printf("      |  [s], +solve | on the intact factor | update/downdate of the last factor [s]  | relative\n");
    std::vector<double> ratio;
    std::vector<std::size_t> elems, one, nodes;
    const std::size_t off = dofs.offset(*body);
    double sum_ref = 0, sum_cg = 0, sum_ud = 0;
    for (int k = 1; k <= o_.bonds; ++k) {
      const Eigen::VectorXd ub = body_u(x);
      bonds->stretch_ratios(std::span<const double>(ub.data(), static_cast<std::size_t>(ub.size())), ratio);
      const std::size_t bond = static_cast<std::size_t>(std::max_element(ratio.begin(), ratio.end()) - ratio.begin());
      bonds->bond_elements(bond, elems);
      std::sort(elems.begin(), elems.end());
      elems.erase(std::unique(elems.begin(), elems.end()), elems.end());
      // ΔK over the retained unknowns the changed elements hold: dense, small.
      std::vector<long> touched;
      std::vector<std::vector<long>> ered(elems.size());
      std::vector<Eigen::MatrixXd> before(elems.size()), after(elems.size());
      for (std::size_t q = 0; q < elems.size(); ++q) {
        body->element_nodes(elems[q], nodes);
        body->element_matrix(elems[q], before[q]);
        for (std::size_t a : nodes)
          for (std::size_t cc = 0; cc < 3; ++cc) {
            const long eq = dofs.equation(off + 3 * a + cc);
            const long r = eq < 0 ? -1 : red_of[static_cast<std::size_t>(eq)];
            if (eq >= 0 && r < 0) throw NumericalError("a changed element holds a slave dof");
            ered[q].push_back(r);
            if (r >= 0) touched.push_back(r);
          }
      }
      assembler.update(*body, elems, -1.0, rhs);
      bonds->break_bonds(std::vector<std::size_t>{bond});
      assembler.update(*body, elems, 1.0, rhs);
      std::sort(touched.begin(), touched.end());
      touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
      const auto nt = static_cast<Eigen::Index>(touched.size());
      Eigen::MatrixXd d = Eigen::MatrixXd::Zero(nt, nt);
      for (std::size_t q = 0; q < elems.size(); ++q) {
        body->element_matrix(elems[q], after[q]);
        for (std::size_t a = 0; a < ered[q].size(); ++a)
          for (std::size_t b = 0; b < ered[q].size(); ++b) {
            if (ered[q][a] < 0 || ered[q][b] < 0) continue;
            const auto ia = std::lower_bound(touched.begin(), touched.end(), ered[q][a]) - touched.begin();
            const auto ib = std::lower_bound(touched.begin(), touched.end(), ered[q][b]) - touched.begin();
            d(ia, ib) += after[q](static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) -
                         before[q](static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
          }
      }
      // The new reduced matrix, in place (the pattern never changes).
      for (Eigen::Index jb = 0; jb < nt; ++jb)
        for (Eigen::Index ia = 0; ia <= jb; ++ia) {
          if (d(ia, jb) == 0) continue;
          kr.coeffRef(touched[static_cast<std::size_t>(ia)], touched[static_cast<std::size_t>(jb)]) += d(ia, jb);
        }
      // ΔK = Σ λ v vᵀ: the update takes the positive part, the downdate the negative part.
      auto t0 = Clock::now();
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(d);
      const double big = eig.eigenvalues().cwiseAbs().maxCoeff();
      std::vector<Eigen::Index> up, down;
      for (Eigen::Index e = 0; e < nt; ++e) {
        const double lam = eig.eigenvalues()[e];
        if (lam > 1e-12 * big) up.push_back(e);
        else if (lam < -1e-12 * big) down.push_back(e);
      }
      auto updown = [&](const std::vector<Eigen::Index>& cols, int update) {
        if (cols.empty()) return;
        cholmod_sparse* cm = cholmod_l_allocate_sparse(static_cast<std::size_t>(kr.rows()), cols.size(),
                                                       cols.size() * touched.size(), true, true, 0, CHOLMOD_REAL, &c);
        auto* cp = static_cast<SuiteSparse_long*>(cm->p);
        auto* ci = static_cast<SuiteSparse_long*>(cm->i);
        auto* cx = static_cast<double*>(cm->x);
        std::vector<std::pair<long, double>> col;
        SuiteSparse_long at = 0;
        for (std::size_t j = 0; j < cols.size(); ++j) {
          cp[j] = at;
          const double s = std::sqrt(std::abs(eig.eigenvalues()[cols[j]]));
          col.clear();
          for (Eigen::Index r = 0; r < nt; ++r)
            col.emplace_back(iperm[static_cast<std::size_t>(touched[static_cast<std::size_t>(r)])],
                             s * eig.eigenvectors()(r, cols[j]));
          std::sort(col.begin(), col.end());
          for (const auto& [row, v] : col) ci[at] = row, cx[at++] = v;
        }
        cp[cols.size()] = at;
        if (!cholmod_l_updown(update, cm, lud, &c)) throw NumericalError("cholmod_l_updown failed");
        cholmod_l_free_sparse(&cm, &c);
      };
      updown(up, 1);
      updown(down, 0);
      const double t_updown = since(t0);
      t0 = Clock::now();
      const Eigen::VectorXd x_ud = solve_with_factor(lud, br, &c);
      const double t_ud_solve = since(t0);

      t0 = Clock::now();
      kr.makeCompressed();
      cholmod_sparse mk = cholmod_view(kr, 1);
      blas_threads(2);
      cholmod_l_factorize(&mk, lref, &c);
      blas_threads(1);
      const Eigen::VectorXd x_ref = solve_with_factor(lref, br, &c);
      const double t_ref = since(t0);

      // CG on the intact matrix' factor, from the last solution.
      t0 = Clock::now();
      Eigen::VectorXd xc = x;
      Eigen::VectorXd r = br - kr.selfadjointView<Eigen::Upper>() * xc;
      Eigen::VectorXd z = solve_with_factor(l0, r, &c), p = z;
      double rz = r.dot(z);
      int it = 0;
      const double bn = br.norm();
      while (r.norm() > 1e-11 * bn && it < 200) {
        const Eigen::VectorXd ap = kr.selfadjointView<Eigen::Upper>() * p;
        const double alpha = rz / p.dot(ap);
        xc += alpha * p;
        r -= alpha * ap;
        z = solve_with_factor(l0, r, &c);
        const double rz1 = r.dot(z);
        p = z + (rz1 / rz) * p;
        rz = rz1;
        ++it;
      }
      const double t_cg = since(t0);
      sum_ref += t_ref, sum_cg += t_cg, sum_ud += t_updown + t_ud_solve;
      std::printf("%5d %5zu | %10.3f | %6d %10.3f | %5zu %10.3f %10.3f %10.3f | %9.1e %9.1e\n", k, up.size() + down.size(),
                  t_ref, it, t_cg, touched.size(), t_updown, t_ud_solve, t_updown + t_ud_solve,
                  (x_ud - x_ref).norm() / x_ref.norm(), (xc - x_ref).norm() / x_ref.norm());
      std::printf("      residuals: refactor %.1e, CG %.1e, updown %.1e\n", rel_residual(kr, x_ref, br),
                  rel_residual(kr, xc, br), rel_residual(kr, x_ud, br));
      x = x_ref;
    }
    std::printf("\nsum over %d re-solves: refactor %.2f s, CG on the intact factor %.2f s, update/downdate %.2f s\n",
                o_.bonds, sum_ref, sum_cg, sum_ud);
    blas_threads(2);
    cholmod_l_free_factor(&l0, &c);
    cholmod_l_free_factor(&lref, &c);
    cholmod_l_free_factor(&lud, &c);
    cholmod_l_finish(&c);
  }

 private:
  ProbeOptions o_;
};

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path scene = std::filesystem::path(PERIBEAM_SOURCE_DIR) / "share/scenes/ibeam_l9_pd_fracture.yaml";
  int bonds = 8;
  if (argc > 1) scene = argv[1];
  if (argc > 2) bonds = std::max(1, std::atoi(argv[2]));
  Kernel kernel;
  register_builtin_plugins(kernel.registry());
  add_options<Analysis, ProbeOptions>(
      kernel.registry(), Kind::analysis, "updown_probe", "re-solve costs after broken bonds (bench_fracture_updown)",
      [](const ProbeOptions& o, const ParamSet&, BuildContext&) { return std::make_shared<UpdownProbe>(o); });
  std::printf("scene %s, %d bonds\n", scene.c_str(), bonds);
  auto s =
      kernel.load(scene, {{"analysis", "{type: updown_probe, bonds: " + std::to_string(bonds) + "}"}, {"outputs", "[]"}});
  RunOptions o;
  o.out_dir = std::filesystem::temp_directory_path() / "peribeam_bench_updown";
  o.verbosity = 0;
  o.show_progress = false;
  try {
    kernel.run(s, o);
  } catch (const std::exception& e) {
    std::filesystem::remove_all(o.out_dir);
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  std::filesystem::remove_all(o.out_dir);
  return 0;
}
