#include "plugins/common/common.hpp"

#include <sstream>

#include "core/build_context.hpp"
#include "core/linear_solver.hpp"
#include "core/material.hpp"
#include "core/model.hpp"
#include "core/options.hpp"
#include "core/region_params.hpp"

namespace peribeam::common {

namespace {

/// `clamp` and `fix`: prescribed displacement components of the nodes in a region.
struct FixOptions {
  std::string body;
  RegionOptions<Selected::nodes> at;
  std::vector<std::string> components{"x", "y", "z"};
  std::array<double, 3> value{0, 0, 0};
  bool clamp = false;  ///< clamp: every component, zero (not a parameter)
  template <class F>
  void fields(F& f) {
    f.reference("body", body, "body", clamp ? "body whose nodes are clamped" : "body whose nodes are fixed").require();
    f("at", at, "where: nodes with x, y, z in the given values or ranges").require();
    if (clamp) return;
    f("components", components, "displacement components to prescribe (x, y, z)").items(1, 3);
    f("value", value, "prescribed value of each component (only the chosen ones are used)").with_unit("length");
  }
};
struct ClampOptions : FixOptions {
  ClampOptions() { clamp = true; }
};

class FixConstraint : public Constraint {
 public:
  FixConstraint(const FixOptions& o, const ParamSet& p, BuildContext& ctx) : body_(&ctx.body(p, "body")) {
    region_ = o.at.region();
    if (!o.clamp) {
      comps_ = {false, false, false};
      for (const auto& c : o.components) {
        if (c == "x") comps_[0] = true;
        else if (c == "y") comps_[1] = true;
        else if (c == "z") comps_[2] = true;
        else p.fail("components", "components are x, y and z, got '" + c + "'");
      }
      value_ = Vec3(o.value[0], o.value[1], o.value[2]);
    }
    try {
      dofs_ = body_->dofs_in(region_, comps_);
    } catch (const InputError& e) {
      if (!e.where().file.empty()) throw;
      p.fail("at", e.message());
    }
    if (dofs_.empty()) p.fail("at", "the constraint selects no nodes of body '" + body_->name() + "' at " + o.at.text());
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

struct PointForceOptions {
  std::string body;
  std::array<double, 3> at{}, force{};
  template <class F>
  void fields(F& f) {
    f.reference("body", body, "body", "body the force acts on; absent = the first body that contains the point");
    f("at", at, "point of application").with_unit("length").require();
    f("force", force, "force vector").with_unit("force").require();
  }
};

class PointForce : public Load {
 public:
  PointForce(const PointForceOptions& o, const ParamSet& p, BuildContext& ctx)
      : at_(o.at[0], o.at[1], o.at[2]), force_(o.force[0], o.force[1], o.force[2]) {
    const double tol = 1e-9 * (1 + at_.norm());
    if (!o.body.empty()) {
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

struct IsotropicOptions {
  double youngs_modulus = 0, poisson_ratio = 0;
  std::optional<double> density;
  template <class F>
  void fields(F& f) {
    f("youngs_modulus", youngs_modulus, "Young's modulus E").with_unit("stress (MPa with mm, N)").positive().require();
    f("poisson_ratio", poisson_ratio, "Poisson's ratio ν").in_range(-1.0, 0.5, true, true).require();
    f("density", density, "mass density ρ, needed by dynamic analyses (modal)")
        .with_unit("mass/length³ (t/mm³ with mm, N, MPa)")
        .positive();
  }
};

/// The accuracy check every direct solver shares.
template <class F>
void tolerance_field(F& f, double& tolerance) {
  f("tolerance", tolerance,
    "largest accepted normwise backward error ‖Ax−b‖∞/(‖A‖∞‖x‖∞+‖b‖∞) (the relative residual is reported too)")
      .in_range(0.0, 1.0, true);
}

struct CholmodOptions {
  double tolerance = 1e-10;
  std::string ordering = "auto";
  template <class F>
  void fields(F& f) {
    tolerance_field(f, tolerance);
    f.choice("ordering", ordering, {"auto", "amd", "metis", "nesdis"},
             "fill-reducing ordering: auto (AMD, METIS when AMD fills in badly), amd, metis, nesdis");
  }
};

struct AutoOptions {
  double tolerance = 1e-10;
  template <class F>
  void fields(F& f) {
    f("tolerance", tolerance,
      "the chosen solver's tolerance: cholmod's backward error, cg's relative residual (see those types)")
        .in_range(0.0, 1.0, true);
  }
};

struct UmfpackOptions {
  double tolerance = 1e-10;
  ConstraintMethod constraints = ConstraintMethod::saddle_point;
  template <class F>
  void fields(F& f) {
    tolerance_field(f, tolerance);
    f.choice("constraints", constraints,
             {{"saddle_point", ConstraintMethod::saddle_point}, {"eliminate", ConstraintMethod::eliminate}},
             "coupling constraints as the saddle-point system [K Bᵀ; B 0] or by elimination");
  }
};

struct CgOptions {
  std::string preconditioner = "jacobi";
  double tolerance = 1e-10;
  long max_iterations = 0;
  template <class F>
  void fields(F& f) {
    f.choice("preconditioner", preconditioner, {"jacobi", "ichol", "bond_factor"},
             "jacobi (diagonal), ichol (incomplete Cholesky) or bond_factor (Cholesky factor of the PD bodies' "
             "bond part, range δ instead of 2δ; other bodies' own stiffness)");
    f("tolerance", tolerance,
      "relative residual ‖Ax−b‖/‖b‖ at which the iteration stops (10× this is accepted, and so is a "
      "round-off backward error of 1e-14 when an ill-conditioned system's residual cannot go lower)")
        .in_range(0.0, 1.0, true, true);
    f("max_iterations", max_iterations, "iteration limit (0 = 10 × unknowns)").in_range(0.0, std::nullopt);
  }
};

}  // namespace

void register_plugin(Registry& reg) {
  add_options<Material, IsotropicOptions>(reg, Kind::material, "isotropic",
                                          "linear elastic isotropic material (E, ν, optional ρ)",
                                          [](const IsotropicOptions& o, const ParamSet&, BuildContext&) {
                                            return std::make_shared<IsotropicMaterial>(o.youngs_modulus, o.poisson_ratio,
                                                                                       o.density);
                                          });
  reg.set_default(Kind::material, "isotropic");
  add_options<Constraint, ClampOptions>(reg, Kind::constraint, "clamp", "fixes every displacement dof of the selected nodes",
                                        [](const ClampOptions& o, const ParamSet& p, BuildContext& c) {
                                          return std::make_shared<FixConstraint>(o, p, c);
                                        });
  add_options<Constraint, FixOptions>(
      reg, Kind::constraint, "fix", "prescribes chosen displacement components of the selected nodes",
      [](const FixOptions& o, const ParamSet& p, BuildContext& c) { return std::make_shared<FixConstraint>(o, p, c); });
  add_options<Load, PointForceOptions>(
      reg, Kind::load, "point_force", "a concentrated force at a point, through the body's interpolation",
      [](const PointForceOptions& o, const ParamSet& p, BuildContext& c) { return std::make_shared<PointForce>(o, p, c); });
  add_options<LinearSolver, CholmodOptions>(reg, Kind::solver, "cholmod",
                                            "CHOLMOD supernodal Cholesky (SPD; couplings by elimination)",
                                            [](const CholmodOptions& o, const ParamSet&, BuildContext&) {
                                              auto out = std::shared_ptr<LinearSolver>(make_cholmod_solver(o.ordering));
                                              out->set_tolerance(o.tolerance);
                                              return out;
                                            });
  add_options<LinearSolver, AutoOptions>(
      reg, Kind::solver, "auto",
      "the default: where PD bodies hold most unknowns and nothing is coupled, petsc matrix-free (linear static) or "
      "cg with bond_factor; cholmod otherwise",
      [](const AutoOptions& o, const ParamSet&, BuildContext&) {
        return std::shared_ptr<LinearSolver>(make_auto_solver(o.tolerance));
      });
  reg.set_default(Kind::solver, "auto");
  add_options<LinearSolver, UmfpackOptions>(reg, Kind::solver, "umfpack",
                                            "UMFPACK sparse LU (general and saddle-point systems)",
                                            [](const UmfpackOptions& o, const ParamSet&, BuildContext&) {
                                              auto out = std::shared_ptr<LinearSolver>(make_umfpack_solver(o.constraints));
                                              out->set_tolerance(o.tolerance);
                                              return out;
                                            });
  add_options<LinearSolver, CgOptions>(
      reg, Kind::solver, "cg",
      "preconditioned conjugate gradients (SPD; jacobi is memory-lean, bond_factor fast on PD bodies)",
      [](const CgOptions& o, const ParamSet&, BuildContext&) {
        return std::shared_ptr<LinearSolver>(make_cg_solver(o.preconditioner, o.tolerance, o.max_iterations));
      });
}

}  // namespace peribeam::common
