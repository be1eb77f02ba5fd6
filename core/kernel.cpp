#include "core/kernel.hpp"

#include <unordered_map>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/assembly.hpp"
#include "core/build_context.hpp"
#include "core/files.hpp"
#include "core/material.hpp"

namespace peribeam {

const char* version() { return "0.1.0"; }

void Body::describe(nlohmann::json&) const {}
void Coupling::describe(nlohmann::json&, const std::vector<double>&) const {}

namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

nlohmann::json vec_json(const Vec3& v) { return nlohmann::json::array({v[0], v[1], v[2]}); }

template <class T>
std::shared_ptr<T> make_object(const Registry& reg, Kind kind, const ParamSet& p, BuildContext& ctx) {
  const TypeInfo* info = reg.find(kind, p.type);
  if (!info) p.fail("", std::string("unknown ") + to_string(kind) + " type '" + p.type + "'");
  std::shared_ptr<SceneObject> obj = info->factory(p, ctx);
  auto typed = std::dynamic_pointer_cast<T>(obj);
  if (!typed)
    throw std::logic_error(std::string("plugin '") + info->plugin + "' registered " + to_string(kind) + " '" +
                           p.type + "' with a factory of the wrong kind");
  typed->set_name(p.name);
  return typed;
}

class GlobalForces : public ForceSink {
 public:
  GlobalForces(const DofMap& d, Eigen::VectorXd& f) : dofs_(d), f_(f) {}
  void add(const Body& b, std::size_t dof, double v) override {
    if (dof >= b.dof_count()) throw std::logic_error("load on a dof outside body '" + b.name() + "'");
    f_[dofs_.offset(b) + dof] += v;
  }

 private:
  const DofMap& dofs_;
  Eigen::VectorXd& f_;
};

class Fixer : public FixSink {
 public:
  explicit Fixer(DofMap& d) : dofs_(d) {}
  void fix(const Body& b, std::size_t dof, double v) override { dofs_.fix(b, dof, v); }

 private:
  DofMap& dofs_;
};

/// Removes a folder we created if the run failed before writing anything into it.
struct OutputDirGuard {
  std::filesystem::path dir;
  bool created = false;
  bool keep = false;
  ~OutputDirGuard() {
    if (created && !keep) {
      std::error_code ec;
      if (std::filesystem::is_empty(dir, ec)) std::filesystem::remove(dir, ec);
    }
  }
};

}  // namespace

void StageClock::start(const std::string& stage) {
  if (!current_.empty()) stop();
  current_ = stage;
  t0_ = now_seconds();
}

void StageClock::stop() {
  if (current_.empty()) return;
  stages_.emplace_back(current_, now_seconds() - t0_);
  current_.clear();
}

Eigen::VectorXd RunResult::body_displacement(const Body& b) const {
  return solution.u.segment(static_cast<Eigen::Index>(dofs->offset(b)), static_cast<Eigen::Index>(b.dof_count()));
}

std::shared_ptr<const Scene> Kernel::load(const std::filesystem::path& file,
                                          const std::vector<Override>& overrides) const {
  return std::make_shared<const Scene>(load_scene(file, overrides, registry_));
}

RunResult Kernel::run(std::shared_ptr<const Scene> scene_ptr, const RunOptions& opts, double parse_seconds) const {
  const Scene& scene = *scene_ptr;
  const double t_start = now_seconds();
  const bool progress = opts.show_progress && opts.verbosity > 0 && Progress::stderr_is_terminal();
  auto say = [&](int level, const std::string& msg) {
    if (opts.verbosity >= level) std::fprintf(stderr, "%s\n", msg.c_str());
  };
  StageClock clock;
  RunResult run;
  run.scene = scene_ptr;

  OutputDirGuard guard{opts.out_dir};
  guard.created = !std::filesystem::exists(opts.out_dir);
  prepare_output_dir(opts.out_dir);

  BuildContext ctx;
  ctx.scene_dir = scene.file.parent_path();
  ctx.show_progress = progress;
  ctx.verbosity = opts.verbosity;

  clock.start("geometry");
  say(2, "stage geometry");
  for (const ParamSet& p : scene.materials) ctx.materials[p.name] = make_object<Material>(registry_, Kind::material, p, ctx);
  for (const ParamSet& p : scene.sections) ctx.sections[p.name] = make_object<Section>(registry_, Kind::section, p, ctx);

  clock.start("build");
  say(2, "stage build");
  for (const ParamSet& p : scene.bodies) {
    auto b = make_object<Body>(registry_, Kind::body, p, ctx);
    ctx.bodies[p.name] = b;
    run.bodies.push_back(b);
  }
  if (run.bodies.empty()) throw InputError({scene.file.string(), 1, 1}, "the scene defines no bodies");
  for (const ParamSet& p : scene.couplings) run.couplings.push_back(make_object<Coupling>(registry_, Kind::coupling, p, ctx));
  std::vector<std::shared_ptr<Constraint>> constraints;
  for (const ParamSet& p : scene.constraints) constraints.push_back(make_object<Constraint>(registry_, Kind::constraint, p, ctx));
  std::vector<std::shared_ptr<Load>> loads;
  for (const ParamSet& p : scene.loads) loads.push_back(make_object<Load>(registry_, Kind::load, p, ctx));
  std::vector<std::shared_ptr<Output>> outputs;
  for (const ParamSet& p : scene.outputs) outputs.push_back(make_object<Output>(registry_, Kind::output, p, ctx));
  auto solver = make_object<LinearSolver>(registry_, Kind::solver, scene.solver, ctx);
  for (const auto& w : ctx.warnings) say(1, "warning: " + w);
  ConstraintMethod method = ConstraintMethod::eliminate;
  if (scene.solver.has("constraints") && scene.solver.string("constraints") == "saddle_point")
    method = ConstraintMethod::saddle_point;

  // Probes are resolved before any heavy work so that a misplaced probe costs nothing.
  struct ProbeAt {
    const Probe* probe;
    const Body* body;
  };
  std::vector<ProbeAt> probes;
  for (const Probe& p : scene.probes) {
    const Vec3 x(p.point[0], p.point[1], p.point[2]);
    const double tol = 1e-9 * (1 + x.norm());
    const Body* found = nullptr;
    if (!p.body.empty()) {
      found = ctx.find_body(p.body);
      if (found && !found->contains(x, tol))
        throw InputError(p.where, "probe '" + p.name + "' lies outside body '" + p.body + "'");
    } else {
      for (const auto& b : run.bodies)
        if (b->contains(x, tol)) {
          found = b.get();
          break;
        }
      if (!found) throw InputError(p.where, "probe '" + p.name + "' lies outside every body");
    }
    probes.push_back({&p, found});
  }

  clock.start("assemble");
  say(2, "stage assemble");
  std::vector<const Body*> body_ptrs;
  for (const auto& b : run.bodies) body_ptrs.push_back(b.get());
  run.dofs = std::make_unique<DofMap>(body_ptrs);
  DofMap& dofs = *run.dofs;
  Fixer fixer(dofs);
  for (std::size_t k = 0; k < constraints.size(); ++k) {
    try {
      constraints[k]->apply(fixer);
    } catch (const InputError& e) {
      if (!e.where().file.empty()) throw;
      throw InputError(scene.constraints[k].where, e.message());  // name the constraint that conflicts
    }
  }
  dofs.finalize();
  Eigen::VectorXd f_all = Eigen::VectorXd::Zero(dofs.total_dofs());
  GlobalForces forces(dofs, f_all);
  Vec3 applied = Vec3::Zero();
  for (const auto& l : loads) {
    l->apply(forces);
    applied += l->resultant();
  }
  std::vector<MultiPointConstraint> mpcs;
  std::vector<std::size_t> mpc_count;
  std::unordered_map<std::size_t, std::size_t> slave_owner;  // global slave dof -> coupling
  for (std::size_t k = 0; k < run.couplings.size(); ++k) {
    auto rows = run.couplings[k]->constraints();
    // Conflicts are named here, at the coupling, while it is still known which one it is.
    for (const auto& r : rows) {
      const std::size_t g = dofs.offset(*r.slave.body) + r.slave.dof;
      if (dofs.equation(g) < 0)
        throw InputError(scene.couplings[k].where, "coupling " + std::to_string(k) + " constrains " + dofs.describe(g) +
                                                       ", which a constraint already fixes");
      const auto [it, fresh] = slave_owner.emplace(g, k);
      if (!fresh)
        throw InputError(scene.couplings[k].where, "couplings " + std::to_string(it->second) + " and " + std::to_string(k) +
                                                       " both constrain " + dofs.describe(g));
    }
    mpc_count.push_back(rows.size());
    mpcs.insert(mpcs.end(), rows.begin(), rows.end());
  }
  // A body that nothing holds moves rigidly: say so before a factorization fails on it.
  for (const auto& b : run.bodies) {
    bool held = false;
    const std::size_t off = dofs.offset(*b);
    for (std::size_t d = 0; d < b->dof_count() && !held; ++d) held = dofs.equation(off + d) < 0;
    for (const auto& m : mpcs) {
      if (held) break;
      held = m.slave.body == b.get();
      for (const auto& [ref, w] : m.masters) held = held || ref.body == b.get();
    }
    if (!held && b->dof_count() > 0)
      throw NumericalError("body '" + b->name() +
                           "' is neither constrained nor coupled to another body: its rigid-body motions make the "
                           "system singular (add a clamp or fix constraint)");
  }
  // Bodies that know their own mechanisms (pieces cut loose, partly held parts) check them here.
  for (const auto& b : run.bodies) {
    std::vector<bool> held(b->dof_count(), false);
    const std::size_t off = dofs.offset(*b);
    for (std::size_t d = 0; d < b->dof_count(); ++d) held[d] = dofs.equation(off + d) < 0;
    for (const auto& m : mpcs) {
      if (m.slave.body == b.get()) held[m.slave.dof] = true;
      for (const auto& [ref, w] : m.masters)
        if (ref.body == b.get()) held[ref.dof] = true;
    }
    b->check_support(held);
  }
  SystemAssembler assembler(dofs);
  const double t_pattern = now_seconds();
  assembler.build_pattern(progress);
  const double pattern_seconds = now_seconds() - t_pattern;
  Eigen::VectorXd f(dofs.free_count());
  for (std::size_t e = 0; e < dofs.free_count(); ++e) f[e] = f_all[dofs.global_of_equation(static_cast<long>(e))];
  const double t_fill = now_seconds();
  assembler.fill(f, progress);
  const double fill_seconds = now_seconds() - t_fill;
  // The auxiliary operator of a preconditioner that asks for one (cg with bond_factor).
  SparseMatrix aux;
  double aux_seconds = 0;
  // (Not for a saddle-point system, which CG cannot solve: solve_constrained says so.)
  if (solver->wants_auxiliary() && !(method == ConstraintMethod::saddle_point && !mpcs.empty())) {
    say(2, "assembling the preconditioner operator");
    const double t_aux = now_seconds();
    SystemAssembler pa(dofs, AssembledOperator::preconditioner);
    pa.build_pattern(progress);
    Eigen::VectorXd unused = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dofs.free_count()));
    pa.fill(unused, progress);
    aux = pa.take_matrix();
    aux_seconds = now_seconds() - t_aux;
  }

  clock.start("solve");
  say(2, "stage solve");
  if (dofs.free_count() == 0) throw InputError("every dof is fixed: nothing to solve");
  const std::size_t aux_nnz = aux.nonZeros();
  run.solution = solve_constrained(dofs, assembler.matrix(), f, mpcs, *solver, method, std::move(aux));

  clock.start("post");
  say(2, "stage post");
  nlohmann::json& r = run.results;
  r["peribeam_version"] = version();
  r["scene"] = scene.file.string();
  r["title"] = scene.title;
  r["overrides"] = nlohmann::json::array();
  for (const auto& o : scene.overrides) r["overrides"].push_back(o.path + "=" + o.value);
  nlohmann::json bodies_json = nlohmann::json::object();
  for (const auto& b : run.bodies) {
    nlohmann::json bj;
    bj["type"] = [&] {
      for (const auto& p : scene.bodies)
        if (p.name == b->name()) return p.type;
      return std::string();
    }();
    bj["dofs"] = b->dof_count();
    bj["nodes"] = b->node_count();
    bj["elements"] = b->element_count();
    b->describe(bj);
    bodies_json[b->name()] = bj;
  }
  r["bodies"] = bodies_json;
  r["dofs"] = {{"total", dofs.total_dofs()},
               {"fixed", dofs.fixed_count()},
               {"free", dofs.free_count()},
               {"multipliers", mpcs.size()},
               {"unknowns_solved", run.solution.stats.unknowns}};
  for (const auto& b : run.bodies) r["dofs"]["per_body"][b->name()] = b->dof_count();
  const SolveStats& st = run.solution.stats;
  r["solver"] = {{"name", st.solver},
                 {"constraint_method", to_string(run.solution.method)},
                 {"unknowns", st.unknowns},
                 {"matrix_nnz", st.matrix_nnz},
                 {"residual", st.residual},
                 {"backward_error", st.backward_error},
                 {"tolerance", solver->tolerance()},
                 {"tolerance_kind", solver->tolerance_kind()},
                 {"factor_nnz", st.factor_nnz},
                 {"factor_mib", st.factor_mib},
                 {"factor_seconds", st.factor_seconds},
                 {"analyze_seconds", st.analyze_seconds},
                 {"factor_flops", st.factor_flops},
                 {"solve_seconds", st.solve_seconds},
                 {"iterations", st.iterations},
                 {"rcond", st.rcond},
                 {"constraint_violation", run.solution.constraint_violation}};
  r["assembly"] = {{"elements", assembler.element_count()},
                   {"pattern_seconds", pattern_seconds},
                   {"fill_seconds", fill_seconds},
                   {"matrix_nnz", assembler.matrix().nonZeros()}};
  if (solver->wants_auxiliary())
    r["assembly"]["preconditioner_operator"] = {{"seconds", aux_seconds}, {"matrix_nnz", aux_nnz}};
  r["loads"] = {{"count", loads.size()}, {"applied_force", vec_json(applied)}};
  nlohmann::json probes_json = nlohmann::json::object();
  for (const auto& pa : probes) {
    const Vec3 x(pa.probe->point[0], pa.probe->point[1], pa.probe->point[2]);
    Eigen::VectorXd ub = run.body_displacement(*pa.body);
    Sample s = pa.body->sample(x, std::span<const double>(ub.data(), static_cast<std::size_t>(ub.size())));
    nlohmann::json pj;
    pj["point"] = vec_json(x);
    pj["body"] = pa.body->name();
    pj["displacement"] = vec_json(s.displacement);
    if (s.strain) pj["strain"] = std::vector<double>(s.strain->data(), s.strain->data() + 6);
    if (s.stress) pj["stress"] = std::vector<double>(s.stress->data(), s.stress->data() + 6);
    probes_json[pa.probe->name] = pj;
  }
  r["probes"] = probes_json;
  r["couplings"] = nlohmann::json::array();
  {
    std::size_t off = 0;
    for (std::size_t k = 0; k < run.couplings.size(); ++k) {
      std::vector<double> lam;
      if (!run.solution.lambda.empty())
        lam.assign(run.solution.lambda.begin() + static_cast<long>(off),
                   run.solution.lambda.begin() + static_cast<long>(off + mpc_count[k]));
      off += mpc_count[k];
      nlohmann::json cj;
      cj["type"] = scene.couplings[k].type;
      cj["constraints"] = mpc_count[k];
      run.couplings[k]->describe(cj, lam);
      r["couplings"].push_back(cj);
    }
  }

  clock.start("output");
  say(2, "stage output");
  std::vector<std::string> files;
  for (const auto& o : outputs)
    for (auto& name : o->write(run, opts.out_dir)) files.push_back(name);
  write_file_atomic(opts.out_dir / "scene.resolved.yaml", resolved_yaml(scene));
  files.push_back("scene.resolved.yaml");
  clock.stop();

  r["files"] = files;
  r["warnings"] = ctx.warnings;
  nlohmann::json stages = nlohmann::json::object();
  stages["parse"] = parse_seconds;
  for (const auto& [name, s] : clock.stages()) stages[name] = s;
  stages["total"] = parse_seconds + (now_seconds() - t_start);
  r["stages_seconds"] = stages;
  r["memory"] = {{"peak_rss_mib", peak_rss_mib()}};
  r["status"] = "ok";
  write_file_atomic(opts.out_dir / "results.json", r.dump(2) + "\n");
  guard.keep = true;
  return run;
}

}  // namespace peribeam
