#include "plugins/modal/modal.hpp"

#include <Spectra/SymGEigsShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/analysis.hpp"
#include "core/cholmod_factor.hpp"
#include "core/elimination.hpp"
#include "core/options.hpp"
#include "core/particle_set.hpp"
#include "core/run.hpp"

namespace peribeam::modal {

namespace {

/// y = (K − σM)⁻¹ x through a CHOLMOD factor: Spectra's shift-invert operator.
class ShiftInvert {
 public:
  using Scalar = double;
  ShiftInvert(const SparseMatrix& k, const SparseMatrix& m) : k_(k), m_(m) {}
  Eigen::Index rows() const { return k_.rows(); }
  Eigen::Index cols() const { return k_.cols(); }
  void set_shift(double sigma) {
    SparseMatrix shifted;
    if (sigma != 0 || !k_.isCompressed()) {
      shifted = sigma != 0 ? SparseMatrix(k_ - sigma * m_) : k_;
      shifted.makeCompressed();
    }
    const SparseMatrix& a = sigma != 0 || !k_.isCompressed() ? shifted : k_;
    stats_ = SolveStats();
    stats_.solver = "cholmod";
    stats_.unknowns = static_cast<std::size_t>(a.rows());
    stats_.matrix_nnz = static_cast<std::size_t>(a.nonZeros());
    factor_.factor(a, "auto", 1e-15, stats_);
  }
  void perform_op(const double* x, double* y) const {
    const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(x, rows());
    Eigen::Map<Eigen::VectorXd>(y, rows()) = factor_.solve(v);
  }
  const SolveStats& stats() const { return stats_; }

 private:
  const SparseMatrix& k_;
  const SparseMatrix& m_;
  CholmodFactor factor_;
  SolveStats stats_;
};

/// y = M x for M given as its upper triangle.
class MassProduct {
 public:
  using Scalar = double;
  explicit MassProduct(const SparseMatrix& m) : m_(m) {}
  Eigen::Index rows() const { return m_.rows(); }
  Eigen::Index cols() const { return m_.cols(); }
  void perform_op(const double* x, double* y) const {
    Eigen::Map<Eigen::VectorXd>(y, rows()) =
        m_.selfadjointView<Eigen::Upper>() * Eigen::Map<const Eigen::VectorXd>(x, rows());
  }

 private:
  const SparseMatrix& m_;
};

struct ModalOptions {
  int modes = 6;
  double tolerance = 1e-10;
  int subspace = 0;
  int max_restarts = 1000;
  template <class F>
  void fields(F& f) {
    f("modes", modes, "number of natural modes, the lowest frequencies first").in_range(1.0, 1000.0);
    f("tolerance", tolerance, "Lanczos convergence tolerance of the Ritz values (Spectra)").in_range(0.0, 1e-2, true);
    f("subspace", subspace, "Lanczos subspace size (0 = max(2·modes + 1, 20), at most the number of unknowns)")
        .in_range(0.0, std::nullopt);
    f("max_restarts", max_restarts, "largest number of implicit restarts").in_range(1.0, std::nullopt);
  }
};

/// The lowest natural modes of K φ = ω² M φ under the scene's constraints and couplings.
class Modal : public Analysis {
 public:
  Modal(ModalOptions o, SourceLocation where) : o_(o), where_(std::move(where)) {}

  void run(Run& run) const override {
    run.build();
    if (!run.scene().loads.empty())
      run.warn("modal analysis: the scene's " + std::to_string(run.scene().loads.size()) +
               " load(s) play no part in the natural modes");
    run.constrain();
    try {
      run.assemble(false, true);
    } catch (const InputError& e) {
      if (!e.where().file.empty()) throw;
      throw InputError(where_, e.message() + " (modal analysis)");
    }
    solve(run);
    run.post();
    report(run);
    run.write();
  }

 private:
  /// Reduced (eliminated) K and M, the eigenpairs, the mode shapes over every global dof.
  void solve(Run& run) const {
    StageTimer t = run.stage("solve");
    const DofMap& dofs = run.dofs();
    AssembledSystem& sys = run.system();
    const std::size_t n = dofs.free_count();
    if (n == 0) throw InputError("every dof is fixed: nothing to solve");
    const std::vector<ConstraintRow> rows = constraint_rows(dofs, run.constraints());
    std::optional<Elimination> elim;
    SparseMatrix kr, mr;
    if (rows.empty()) {
      kr = sys.stiffness;
      mr = sys.mass;
    } else {
      elim.emplace(n, rows);
      kr = elim->reduce(sys.stiffness);
      mr = elim->reduce(sys.mass);
    }
    const auto nr = static_cast<int>(kr.rows());
    if (o_.modes >= nr)
      throw InputError(where_, "modes = " + std::to_string(o_.modes) + " asks for at least as many modes as the " +
                                   std::to_string(nr) + " unknowns of the constrained system");
    const int ncv = std::min(nr, o_.subspace > 0 ? std::max(o_.subspace, o_.modes + 1) : std::max(2 * o_.modes + 1, 20));
    ShiftInvert op(kr, mr);
    MassProduct bop(mr);
    const double sigma = 0;
    const auto t0 = std::chrono::steady_clock::now();
    Spectra::SymGEigsShiftSolver<ShiftInvert, MassProduct, Spectra::GEigsMode::ShiftInvert> eigs(op, bop, o_.modes, ncv,
                                                                                                 sigma);
    eigs.init();
    const auto found =
        eigs.compute(Spectra::SortRule::LargestMagn, o_.max_restarts, o_.tolerance, Spectra::SortRule::SmallestAlge);
    if (eigs.info() != Spectra::CompInfo::Successful || found < o_.modes)
      throw NumericalError("modal: Lanczos found " + std::to_string(found) + " of " + std::to_string(o_.modes) +
                           " modes in " + std::to_string(eigs.num_iterations()) +
                           " restarts (raise max_restarts or subspace, or loosen tolerance)");
    const Eigen::VectorXd lambda = eigs.eigenvalues();
    const Eigen::MatrixXd phi = eigs.eigenvectors();
    SolveStats st = op.stats();
    st.solve_seconds = seconds_since(t0) - st.factor_seconds;
    st.iterations = eigs.num_operations();

    ModalResult& m = run.result().results.modal.emplace();
    m.modes_requested = o_.modes;
    m.shift = sigma;
    m.lanczos_subspace = ncv;
    m.lanczos_restarts = eigs.num_iterations();
    m.lanczos_operations = eigs.num_operations();
    m.lanczos_tolerance = o_.tolerance;
    // Normwise backward error of each pair, ‖Kφ − λMφ‖ / ((‖K‖ + |λ| ‖M‖) ‖φ‖), with ∞-norms: what a
    // converged pair keeps near round-off however ill-conditioned K is (slender beams).
    auto norm_inf = [](const SparseMatrix& a) {
      Eigen::VectorXd s = Eigen::VectorXd::Zero(a.cols());
      for (Eigen::Index c = 0; c < a.outerSize(); ++c)
        for (SparseMatrix::InnerIterator it(a, c); it; ++it) {
          s[c] += std::abs(it.value());
          if (it.row() != c) s[it.row()] += std::abs(it.value());
        }
      return s.size() ? s.maxCoeff() : 0.0;
    };
    const double nk = norm_inf(kr), nm = norm_inf(mr);
    double worst_backward = 0, worst_residual = 0;
    for (int k = 0; k < o_.modes; ++k) {
      const Eigen::VectorXd v = phi.col(k);
      const Eigen::VectorXd kv = kr.selfadjointView<Eigen::Upper>() * v;
      const Eigen::VectorXd mv = mr.selfadjointView<Eigen::Upper>() * v;
      const Eigen::VectorXd r = kv - lambda[k] * mv;
      ModeResult md;
      md.mode = k + 1;
      md.eigenvalue = lambda[k];
      md.frequency_hz = std::sqrt(std::max(lambda[k], 0.0)) / (2 * std::numbers::pi);
      md.residual = r.norm() / kv.norm();
      worst_residual = std::max(worst_residual, md.residual);
      worst_backward = std::max(worst_backward, r.lpNorm<Eigen::Infinity>() /
                                                    ((nk + std::abs(lambda[k]) * nm) * v.lpNorm<Eigen::Infinity>()));
      m.modes.push_back(md);
      // Over every global dof: fixed ones 0 (a mode is homogeneous), slaves from the ties.
      const Eigen::VectorXd free = elim ? elim->expand(v, true) : v;
      Eigen::VectorXd g = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dofs.total_dofs()));
      for (std::size_t e = 0; e < n; ++e)
        g[static_cast<Eigen::Index>(dofs.global_of_equation(static_cast<long>(e)))] = free[static_cast<Eigen::Index>(e)];
      run.result().fields.push_back({"mode_" + std::to_string(k + 1), "", std::move(g)});
    }
    if (!(worst_backward <= 1e-10))
      throw NumericalError("modal: an eigenpair's backward error is " + std::to_string(worst_backward) +
                           " (not converged; tighten tolerance or raise subspace)");
    st.residual = worst_residual;
    st.backward_error = worst_backward;
    run.record_solve(st, ConstraintMethod::eliminate, o_.tolerance, o_.tolerance, "lanczos_convergence", {});
  }

  /// Participation and effective mass per direction, shapes scaled to a largest displacement of 1,
  /// their values at the probes.
  void report(Run& run) const {
    StageTimer t = run.stage("post");
    RunResult& res = run.result();
    const DofMap& dofs = run.dofs();
    const SparseMatrix& mass = run.system().mass;
    const std::size_t n = dofs.free_count();
    ModalResult& m = *res.results.modal;
    // Unit translations over the free equations, and the total mass over every dof of every body.
    std::array<Eigen::VectorXd, 3> r;
    for (int a = 0; a < 3; ++a) {
      r[a] = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
      for (const auto& b : res.bodies) {
        const Eigen::VectorXd t_local = b->rigid_translation(a);
        const std::size_t off = dofs.offset(*b);
        for (std::size_t d = 0; d < b->dof_count(); ++d) {
          const long e = dofs.equation(off + d);
          if (e >= 0) r[a][e] = t_local[static_cast<Eigen::Index>(d)];
        }
      }
      const Eigen::VectorXd mr = mass.selfadjointView<Eigen::Upper>() * r[a];
      m.movable_mass[a] = r[a].dot(mr);
    }
    m.total_mass = total_mass(res);
    for (std::size_t k = 0; k < m.modes.size(); ++k) {
      ModeResult& md = m.modes[k];
      Eigen::VectorXd& g = res.fields[k].values;
      Eigen::VectorXd phi(static_cast<Eigen::Index>(n));
      for (std::size_t e = 0; e < n; ++e)
        phi[static_cast<Eigen::Index>(e)] = g[static_cast<Eigen::Index>(dofs.global_of_equation(static_cast<long>(e)))];
      const Eigen::VectorXd mphi = mass.selfadjointView<Eigen::Upper>() * phi;
      const double mm = phi.dot(mphi);  // 1: Spectra returns M-normalized vectors
      for (int a = 0; a < 3; ++a) {
        const double l = r[a].dot(mphi);
        md.participation[a] = l / std::sqrt(mm);
        md.effective_mass[a] = l * l / mm;
        md.effective_mass_fraction[a] = m.movable_mass[a] > 0 ? md.effective_mass[a] / m.movable_mass[a] : 0;
        m.cumulative_effective_mass_fraction[a] += md.effective_mass_fraction[a];
      }
      // Scale: the largest displacement magnitude the outputs show is 1, and the largest component
      // of that displacement positive.
      double peak = 0;
      int sign = 1;
      for (const auto& b : res.bodies)
        for_each_shown_point(*b, res.body_values(*b, &g), [&](const Vec3& u) {
          if (u.norm() <= peak) return;
          peak = u.norm();
          Eigen::Index c = 0;
          u.cwiseAbs().maxCoeff(&c);
          sign = u[c] < 0 ? -1 : 1;
        });
      if (peak > 0) {
        g *= sign / peak;
        for (auto& p : md.participation) p *= sign;  // Γ of the mass-normalized shape, its sign as shown
      }
      res.fields[k].label = "mode " + std::to_string(md.mode);
      for (const auto& pa : run.probes()) {
        const Vec3 x(pa.probe->point[0], pa.probe->point[1], pa.probe->point[2]);
        const Eigen::VectorXd ub = res.body_values(*pa.body, &g);
        const Vec3 u =
            pa.body->sample(x, std::span<const double>(ub.data(), static_cast<std::size_t>(ub.size()))).displacement;
        md.probes[pa.probe->name] = {u[0], u[1], u[2]};
      }
    }
  }

  /// Calls f with the displacement at every point a body shows: particles, or its output mesh.
  template <class F>
  static void for_each_shown_point(const Body& b, const Eigen::VectorXd& u, F&& f) {
    const std::span<const double> us(u.data(), static_cast<std::size_t>(u.size()));
    if (const auto* ps = dynamic_cast<const ParticleSet*>(&b)) {
      for (std::size_t p = 0; p < ps->particle_positions().size(); ++p) f(Vec3(u[3 * p], u[3 * p + 1], u[3 * p + 2]));
      return;
    }
    for (const auto& x : b.output_mesh(1).points) f(b.sample(x, us).displacement);
  }

  /// Σ over bodies and mass elements of rᵀ M_e r for a unit translation along x (every dof, fixed
  /// ones included): ρ times the volume the bodies carry.
  static double total_mass(const RunResult& res) {
    double total = 0;
    std::vector<std::size_t> nodes;
    Eigen::MatrixXd me;
    for (const auto& b : res.bodies) {
      const Eigen::VectorXd r = b->rigid_translation(0);
      for (std::size_t e = 0; e < b->mass_element_count(); ++e) {
        b->mass_element_nodes(e, nodes);
        b->mass_element_matrix(e, me);
        Eigen::VectorXd re(3 * static_cast<Eigen::Index>(nodes.size()));
        for (std::size_t a = 0; a < nodes.size(); ++a)
          for (int c = 0; c < 3; ++c)
            re[static_cast<Eigen::Index>(3 * a + c)] = r[static_cast<Eigen::Index>(3 * nodes[a] + c)];
        total += re.dot(me * re);
      }
    }
    return total;
  }

  ModalOptions o_;
  SourceLocation where_;
};

}  // namespace

void register_plugin(Registry& reg) {
  add_options<Analysis, ModalOptions>(
      reg, Kind::analysis, "modal",
      "natural frequencies and mode shapes, K φ = ω² M φ, by shift-invert Lanczos (Spectra) on CHOLMOD",
      [](const ModalOptions& o, const ParamSet& p, BuildContext&) { return std::make_shared<Modal>(o, p.where); });
}

}  // namespace peribeam::modal
