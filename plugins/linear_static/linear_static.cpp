#include "plugins/linear_static/linear_static.hpp"

#include "core/analysis.hpp"
#include "core/options.hpp"
#include "core/run.hpp"

namespace peribeam::linear_static {

namespace {

/// K u = f under the constraints and couplings, with the scene's solver.
struct LinearStaticOptions {
  template <class F>
  void fields(F&) {}
};

class LinearStatic : public Analysis {
 public:
  void run(Run& run) const override {
    run.build(/*operator_solve=*/true);
    run.constrain();
    // A matrix-free solver applies K from the bodies' kernels: only f (and P) are assembled.
    if (run.solver().matrix_free()) run.assemble_matrix_free(run.preconditioner_applies());
    else run.assemble(run.preconditioner_applies(), false);
    run.solve();
    run.post();
    run.write();
  }
};

}  // namespace

void register_plugin(Registry& reg) {
  add_options<Analysis, LinearStaticOptions>(
      reg, Kind::analysis, "linear_static",
      "linear static analysis: K u = f under the constraints and couplings (the default)",
      [](const LinearStaticOptions&, const ParamSet&, BuildContext&) { return std::make_shared<LinearStatic>(); });
  reg.set_default(Kind::analysis, "linear_static");
}

}  // namespace peribeam::linear_static
