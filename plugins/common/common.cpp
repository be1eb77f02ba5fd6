#include "plugins/common/common.hpp"

#include <sstream>

#include "core/build_context.hpp"
#include "core/linear_solver.hpp"
#include "core/material.hpp"
#include "core/model.hpp"
#include "core/region_params.hpp"

namespace peribeam::common {

namespace {

class FixConstraint : public Constraint {
 public:
  FixConstraint(const ParamSet& p, BuildContext& ctx, bool clamp) : body_(&ctx.body(p, "body")) {
    const ParamSet& at = p.object("at");
    region_ = region_from(at);
    if (!clamp) {
      comps_ = {false, false, false};
      for (const auto& c : p.strings("components")) {
        if (c == "x") comps_[0] = true;
        else if (c == "y") comps_[1] = true;
        else if (c == "z") comps_[2] = true;
        else p.fail("components", "components are x, y and z, got '" + c + "'");
      }
      auto v = p.vec3("value");
      value_ = Vec3(v[0], v[1], v[2]);
    }
    try {
      dofs_ = body_->dofs_in(region_, comps_);
    } catch (const InputError& e) {
      if (!e.where().file.empty()) throw;
      p.fail("at", e.message());
    }
    if (dofs_.empty())
      p.fail("at", "the constraint selects no nodes of body '" + body_->name() + "' at " + region_text(at));
  }
  void apply(FixSink& sink) const override {
    for (std::size_t d : dofs_) sink.fix(*body_, d, value_[static_cast<int>(d % 3)]);
  }

 private:
  const Body* body_;
  Region region_;
  std::array<bool, 3> comps_{true, true, true};
  Vec3 value_ = Vec3::Zero();
  std::vector<std::size_t> dofs_;
};

class PointForce : public Load {
 public:
  PointForce(const ParamSet& p, BuildContext& ctx) {
    auto a = p.vec3("at");
    at_ = Vec3(a[0], a[1], a[2]);
    auto f = p.vec3("force");
    force_ = Vec3(f[0], f[1], f[2]);
    const double tol = 1e-9 * (1 + at_.norm());
    if (p.has("body")) {
      body_ = &ctx.body(p, "body");
      if (!body_->contains(at_, tol)) p.fail("at", "the point force lies outside body '" + body_->name() + "'");
    } else {
      for (const auto& [name, b] : ctx.bodies)
        if (b->contains(at_, tol)) {
          body_ = b.get();
          break;
        }
      if (!body_) p.fail("at", "the point force lies outside every body");
    }
    basis_ = body_->basis_at(at_);
  }
  void apply(ForceSink& sink) const override {
    for (int c = 0; c < 3; ++c)
      for (const auto& t : basis_[c]) sink.add(*body_, t.dof, t.weight * force_[c]);
  }
  Vec3 resultant() const override { return force_; }

 private:
  const Body* body_ = nullptr;
  Vec3 at_, force_;
  Basis basis_;
};

void add_tolerance(Schema& s) {
  s.optional("tolerance", ParamType::real, 1e-10,
             "largest accepted normwise backward error ‖Ax−b‖∞/(‖A‖∞‖x‖∞+‖b‖∞) (the relative residual is reported too)")
      .in_range(0.0, 1.0, true);
}

}  // namespace

void register_plugin(Registry& reg) {
  {
    Schema s;
    s.required("youngs_modulus", ParamType::real, "Young's modulus E").with_unit("stress (MPa with mm, N)").positive();
    s.required("poisson_ratio", ParamType::real, "Poisson's ratio ν").in_range(-1.0, 0.5, true, true);
    s.add("density", ParamType::real, "mass density ρ, needed by dynamic analyses (modal)")
        .with_unit("mass/length³ (t/mm³ with mm, N, MPa)")
        .positive();
    reg.add_type<Material>(Kind::material, "isotropic", "linear elastic isotropic material (E, ν, optional ρ)", s,
                           [](const ParamSet& p, BuildContext&) {
                             std::optional<double> rho;
                             if (p.has("density")) rho = p.real("density");
                             return std::make_shared<IsotropicMaterial>(p.real("youngs_modulus"), p.real("poisson_ratio"), rho);
                           });
    reg.set_default(Kind::material, "isotropic");
  }
  {
    Schema s;
    s.required("body", ParamType::reference, "body whose nodes are clamped").ref_kind = "body";
    auto& at = s.add("at", ParamType::object, "where: nodes with x, y, z in the given values or ranges");
    at.nested = region_schema("nodes");
    at.required = true;
    reg.add_type<Constraint>(Kind::constraint, "clamp", "fixes every displacement dof of the selected nodes", s,
                             [](const ParamSet& p, BuildContext& c) { return std::make_shared<FixConstraint>(p, c, true); });
  }
  {
    Schema s;
    s.required("body", ParamType::reference, "body whose nodes are fixed").ref_kind = "body";
    auto& at = s.add("at", ParamType::object, "where: nodes with x, y, z in the given values or ranges");
    at.nested = region_schema("nodes");
    at.required = true;
    s.optional("components", ParamType::strings, std::vector<std::string>{"x", "y", "z"},
               "displacement components to prescribe (x, y, z)")
        .items(1, 3);
    s.optional("value", ParamType::vec3, std::vector<double>{0, 0, 0},
               "prescribed value of each component (only the chosen ones are used)")
        .with_unit("length");
    reg.add_type<Constraint>(Kind::constraint, "fix", "prescribes chosen displacement components of the selected nodes",
                             s, [](const ParamSet& p, BuildContext& c) { return std::make_shared<FixConstraint>(p, c, false); });
  }
  {
    Schema s;
    s.add("body", ParamType::reference, "body the force acts on; absent = the first body that contains the point")
        .ref_kind = "body";
    s.required("at", ParamType::vec3, "point of application").with_unit("length");
    s.required("force", ParamType::vec3, "force vector").with_unit("force");
    reg.add_type<Load>(Kind::load, "point_force", "a concentrated force at a point, through the body's interpolation", s,
                       [](const ParamSet& p, BuildContext& c) { return std::make_shared<PointForce>(p, c); });
  }
  {
    Schema s;
    add_tolerance(s);
    s.optional("ordering", ParamType::choice, std::string("auto"),
               "fill-reducing ordering: auto (AMD, METIS when AMD fills in badly), amd, metis, nesdis")
        .choices = {"auto", "amd", "metis", "nesdis"};
    reg.add_type<LinearSolver>(Kind::solver, "cholmod",
                               "CHOLMOD supernodal Cholesky (SPD; couplings by elimination) — the default", s,
                               [](const ParamSet& p, BuildContext&) {
                                 auto out = std::shared_ptr<LinearSolver>(make_cholmod_solver(p.string("ordering")));
                                 out->set_tolerance(p.real("tolerance"));
                                 return out;
                               });
    reg.set_default(Kind::solver, "cholmod");
  }
  {
    Schema s;
    add_tolerance(s);
    s.optional("constraints", ParamType::choice, std::string("saddle_point"),
               "coupling constraints as the saddle-point system [K Bᵀ; B 0] or by elimination")
        .choices = {"saddle_point", "eliminate"};
    reg.add_type<LinearSolver>(Kind::solver, "umfpack", "UMFPACK sparse LU (general and saddle-point systems)", s,
                               [](const ParamSet& p, BuildContext&) {
                                 auto out = std::shared_ptr<LinearSolver>(make_umfpack_solver(
                                     p.string("constraints") == "eliminate" ? ConstraintMethod::eliminate
                                                                            : ConstraintMethod::saddle_point));
                                 out->set_tolerance(p.real("tolerance"));
                                 return out;
                               });
  }
  {
    Schema s;
    s.optional("preconditioner", ParamType::choice, std::string("jacobi"),
               "jacobi (diagonal), ichol (incomplete Cholesky) or bond_factor (Cholesky factor of the PD bodies' "
               "bond part, range δ instead of 2δ; other bodies' own stiffness)")
        .choices = {"jacobi", "ichol", "bond_factor"};
    s.optional("tolerance", ParamType::real, 1e-10,
               "relative residual ‖Ax−b‖/‖b‖ at which the iteration stops (10× this is accepted, and so is a "
               "round-off backward error of 1e-14 when an ill-conditioned system's residual cannot go lower)")
        .in_range(0.0, 1.0, true, true);
    s.optional("max_iterations", ParamType::integer, 0L, "iteration limit (0 = 10 × unknowns)").in_range(0.0, std::nullopt);
    reg.add_type<LinearSolver>(Kind::solver, "cg", "preconditioned conjugate gradients (SPD; jacobi is memory-lean, bond_factor fast on PD bodies)", s,
                               [](const ParamSet& p, BuildContext&) {
                                 return std::shared_ptr<LinearSolver>(make_cg_solver(
                                     p.string("preconditioner"), p.real("tolerance"), p.integer("max_iterations")));
                               });
  }
}

}  // namespace peribeam::common
