#include "core/build_context.hpp"
#include "core/error.hpp"
#include "plugins/cuf_beam/cuf_beam.hpp"
#include "plugins/cuf_beam/line_load.hpp"
#include "plugins/cuf_beam/surface_traction.hpp"

namespace peribeam::cuf {

void register_plugin(Registry& reg) {
  {
    Schema s;
    s.required("section", ParamType::reference, "cross-section (a meshed section)").ref_kind = "section";
    s.required("material", ParamType::reference, "material").ref_kind = "material";
    auto& ex = s.add("expansion", ParamType::variant, "cross-section expansion: taylor (TE-N) or lagrange (LE, the section mesh's cells)");
    ex.required = true;
    auto te = std::make_shared<Schema>();
    te->optional("order", ParamType::integer, 1L, "order N of the Taylor expansion (TE-N: (N+1)(N+2)/2 terms)").in_range(1.0, 20.0);
    te->optional("poisson_correction", ParamType::choice, std::string("auto"),
                 "decoupled normal stresses against Poisson locking (auto: on for TE-1 only)")
        .choices = {"auto", "on", "off"};
    ex.variants["taylor"] = te;
    ex.variants["lagrange"] = std::make_shared<Schema>();
    auto& axis = s.add("axis", ParamType::object, "the beam axis along y and its elements");
    axis.required = true;
    axis.nested = std::make_shared<Schema>();
    axis.nested->required("from", ParamType::real, "y of the first end").with_unit("length");
    axis.nested->required("to", ParamType::real, "y of the second end").with_unit("length");
    axis.nested->optional("elements", ParamType::integer, 10L, "number of beam elements (equal lengths)").in_range(1.0, 1e6);
    axis.nested->optional("element", ParamType::choice, std::string("B4"), "beam element: B2 (linear), B3 (quadratic), B4 (cubic)")
        .choices = {"B2", "B3", "B4"};
    axis.nested->optional("integration", ParamType::choice, std::string("full"),
                          "axial integration: full, selective (reduced for all but ∫N'N'; cures shear locking of slender B2/B3) or reduced")
        .choices = {"full", "selective", "reduced"};
    auto& rm = s.optional("remove", ParamType::objects, std::vector<std::shared_ptr<ParamSet>>{},
                          "spans where section parts are absent (variable section, e.g. where a PD subdomain lies)");
    rm.nested = std::make_shared<Schema>();
    rm.nested->required("parts", ParamType::strings, "section parts or groups removed").items(1, 1000);
    rm.nested->required("from", ParamType::real, "start of the span (an element boundary)").with_unit("length");
    rm.nested->required("to", ParamType::real, "end of the span (an element boundary)").with_unit("length");
    auto& pmat = s.optional("part_materials", ParamType::objects, std::vector<std::shared_ptr<ParamSet>>{},
                            "materials of some section parts (the rest take `material`), e.g. a stiff web: "
                            "[{parts: [web], material: steel}]; later entries win");
    pmat.nested = std::make_shared<Schema>();
    pmat.nested->required("parts", ParamType::strings, "section parts or groups").items(1, 1000);
    pmat.nested->required("material", ParamType::reference, "isotropic material of those parts").ref_kind = "material";
    auto& ko = s.optional("kinematic_only", ParamType::objects, std::vector<std::shared_ptr<ParamSet>>{},
                          "spans where the beam keeps its dofs but adds no stiffness: a coupled PD block covering the "
                          "whole section there carries the load, and the beam only the coupling's kinematics (no "
                          "stiffness counted twice where beam and block overlap)");
    ko.nested = std::make_shared<Schema>();
    ko.nested->required("from", ParamType::real, "start of the span (an element boundary)").with_unit("length");
    ko.nested->required("to", ParamType::real, "end of the span (an element boundary)").with_unit("length");
    reg.add_type<Body>(
        Kind::body, "cuf_beam", "refined 1D beam (Carrera Unified Formulation) with Taylor or Lagrange expansions", s,
        [](const ParamSet& p, BuildContext& ctx) {
          auto sec = ctx.section<MeshedSection>(p, "section", "meshed section");
          const ParamSet& ex = p.object("expansion");
          const ParamSet& ax = p.object("axis");
          BeamOptions o;
          o.expansion = ex.type == "lagrange" ? ExpansionKind::lagrange : ExpansionKind::taylor;
          if (o.expansion == ExpansionKind::taylor) {
            o.taylor_order = static_cast<int>(ex.integer("order"));
            const std::string& pc = ex.string("poisson_correction");
            o.poisson_correction = pc == "on" || (pc == "auto" && o.taylor_order == 1);
          }
          o.from = ax.real("from");
          o.to = ax.real("to");
          if (!(o.to > o.from)) ax.fail("to", "'to' must be greater than 'from'");
          o.elements = static_cast<int>(ax.integer("elements"));
          const std::string& el = ax.string("element");
          o.element_order = el == "B2" ? 1 : el == "B3" ? 2 : 3;
          const std::string& in = ax.string("integration");
          o.integration = in == "selective" ? AxialIntegration::selective
                          : in == "reduced" ? AxialIntegration::reduced
                                            : AxialIntegration::full;
          for (const auto& r : p.objects("remove")) {
            Removal rem;
            for (const auto& part : r->strings("parts")) {
              auto ids = sec->mesh.parts_named(part);
              if (ids.empty()) {
                std::string all;
                for (const auto& n : sec->mesh.part_names) all += " " + n;
                for (const auto& [g, ids2] : sec->mesh.groups) all += " " + g;
                r->fail("parts", "section '" + p.string("section") + "' has no part '" + part + "' (parts:" + all + ")");
              }
              rem.parts.insert(rem.parts.end(), ids.begin(), ids.end());
            }
            rem.from = r->real("from");
            rem.to = r->real("to");
            o.removals.push_back(rem);
          }
          for (const auto& r : p.objects("kinematic_only")) o.kinematic_only.emplace_back(r->real("from"), r->real("to"));
          for (const auto& r : p.objects("part_materials")) {
            const Material& mat = ctx.material(*r, "material");
            for (const auto& part : r->strings("parts")) {
              auto ids = sec->mesh.parts_named(part);
              if (ids.empty()) r->fail("parts", "section '" + p.string("section") + "' has no part or group '" + part + "'");
              for (int id : ids) {
                if (o.part_material.size() <= static_cast<std::size_t>(id)) o.part_material.resize(id + 1, nullptr);
                o.part_material[id] = &mat;
              }
            }
          }
          auto mesh = std::shared_ptr<const SectionMesh>(sec, &sec->mesh);
          try {
            return std::make_shared<CufBeam>(mesh, ctx.material(p, "material"), o);
          } catch (const InputError& e) {
            if (!e.where().file.empty()) throw;
            p.fail("", "body '" + p.name + "': " + e.message());
          }
        });
  }
  {
    Schema s;
    s.required("body", ParamType::reference, "the beam").ref_kind = "body";
    s.required("y", ParamType::real, "the section plane y = const carrying the traction").with_unit("length");
    auto& patch = s.add("patch", ParamType::object, "rectangle of the plane: x and z ranges (absent: the whole section)");
    patch.nested = std::make_shared<Schema>();
    patch.nested->add("x", ParamType::interval, "x range [min, max]").with_unit("length");
    patch.nested->add("z", ParamType::interval, "z range [min, max]").with_unit("length");
    s.required("total_force", ParamType::vec3, "resultant force, spread uniformly over the patch area").with_unit("force");
    reg.add_type<Load>(Kind::load, "surface_traction", "uniform traction over a patch of a beam section plane", s,
                       [](const ParamSet& p, BuildContext& c) { return std::make_shared<SurfaceTraction>(p, c); });
  }
  {
    Schema s;
    s.required("body", ParamType::reference, "the beam").ref_kind = "body";
    s.required("at", ParamType::reals, "section point [x, z] of the load line").with_unit("length").items(2, 2);
    s.required("from", ParamType::real, "start of the loaded span").with_unit("length");
    s.required("to", ParamType::real, "end of the loaded span").with_unit("length");
    s.required("force_per_length", ParamType::vec3, "force per unit length").with_unit("force/length");
    reg.add_type<Load>(Kind::load, "line_load", "distributed force along the beam axis at a section point", s,
                       [](const ParamSet& p, BuildContext& c) { return std::make_shared<LineLoad>(p, c); });
  }
}

}  // namespace peribeam::cuf
