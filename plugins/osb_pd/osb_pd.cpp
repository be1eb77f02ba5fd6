#include "plugins/osb_pd/osb_pd.hpp"

#include <cmath>
#include <sstream>

#include "core/build_context.hpp"
#include "core/model.hpp"
#include "core/particle_set.hpp"
#include "core/region_params.hpp"
#include "plugins/osb_pd/pd_body.hpp"

namespace peribeam::osb_pd {

namespace {

using pd::PdBody;
using pd::PdOptions;

std::vector<Vec3> triples(const ParamSet& p, const std::string& key) {
  const auto& v = p.reals(key);
  if (v.size() % 3 != 0) p.fail(key, "'" + key + "' lists points as x1, y1, z1, x2, ...: its length must be a multiple of 3");
  std::vector<Vec3> out;
  for (std::size_t k = 0; k < v.size(); k += 3) out.emplace_back(v[k], v[k + 1], v[k + 2]);
  return out;
}

ParticleGrid make_grid(const ParamSet& p, BuildContext& ctx) {
  GridSpec spec;
  spec.spacing = p.real("spacing");
  if (p.has("origin")) {
    auto o = p.vec3("origin");
    spec.origin = Vec3(o[0], o[1], o[2]);
  }
  const ParamSet& r = p.object("region");
  if (r.type == "box") {
    auto a = r.vec3("min"), b = r.vec3("max");
    for (int k = 0; k < 3; ++k)
      if (b[k] < a[k]) r.fail("max", "'max' must not be below 'min' on any axis");
    return grid_in_box(spec, Vec3(a[0], a[1], a[2]), Vec3(b[0], b[1], b[2]));
  }
  if (r.type == "extruded_section") {
    auto section = ctx.section<MeshedSection>(r, "section", "meshed section");
    std::vector<int> parts;
    for (const auto& name : r.strings("parts")) {
      auto ids = section->mesh.parts_named(name);
      if (ids.empty()) {
        std::string all;
        for (const auto& n : section->mesh.part_names) all += (all.empty() ? "" : ", ") + n;
        r.fail("parts", "section '" + r.string("section") + "' has no part or group '" + name + "' (parts: " + all + ")");
      }
      parts.insert(parts.end(), ids.begin(), ids.end());
    }
    if (r.real("to") < r.real("from")) r.fail("to", "'to' must not be below 'from'");
    return grid_in_extruded_section(spec, section->mesh, parts, r.real("from"), r.real("to"));
  }
  // surface_file
  std::filesystem::path file = r.string("file");
  if (file.is_relative()) file = ctx.scene_dir / file;
  try {
    TriangleSurface s = read_triangle_surface(file);
    return grid_in_surface(spec, s, "surface file '" + r.string("file") + "'");
  } catch (const InputError& e) {
    r.fail("file", e.message());
  }
}

std::vector<pd::Crack> make_cracks(const ParamSet& p, const std::filesystem::path& scene_dir) {
  std::vector<pd::Crack> out;
  std::size_t k = 0;
  for (const auto& c : p.objects("cracks")) {
    const std::string label = "crack " + std::to_string(k++);
    if (c->string("type") == "plane_patch") {
      if (!c->has("vertices")) c->fail("", label + ": a plane_patch needs 'vertices' (x1, y1, z1, x2, ...)");
      try {
        out.push_back(pd::polygon_crack(triples(*c, "vertices"), label));
      } catch (const std::invalid_argument& e) {
        c->fail("vertices", e.what());
      }
    } else {
      pd::Crack cr;
      cr.label = label;
      if (c->has("file")) {
        std::filesystem::path file = c->string("file");
        if (file.is_relative()) file = scene_dir / file;
        TriangleSurface s;
        try {
          s = read_triangle_surface(file);
        } catch (const InputError& e) {
          c->fail("file", e.message());
        }
        for (const auto& t : s.triangles) cr.triangles.push_back({s.vertices[t[0]], s.vertices[t[1]], s.vertices[t[2]]});
      }
      if (c->has("vertices")) {
        auto v = triples(*c, "vertices");
        if (v.size() % 3 != 0) c->fail("vertices", label + ": triangles need 3 points each (9 numbers per triangle)");
        for (std::size_t t = 0; t < v.size(); t += 3) cr.triangles.push_back({v[t], v[t + 1], v[t + 2]});
      }
      if (cr.triangles.empty()) c->fail("", label + ": a triangles crack needs 'file' or 'vertices'");
      out.push_back(std::move(cr));
    }
  }
  return out;
}

std::shared_ptr<PdBody> make_body(const ParamSet& p, BuildContext& ctx, bool bond_based) {
  const Material& mat = ctx.material(p, "material");
  PdOptions o;
  o.youngs_modulus = mat.youngs_modulus();
  o.poisson_ratio = mat.poisson_ratio();
  o.density = mat.density();
  o.material = mat.name();
  const double dx = p.real("spacing");
  const bool factor_given = p.defaulted.count("horizon_factor") && !p.defaulted.at("horizon_factor");
  if (p.has("horizon") && factor_given) p.fail("horizon_factor", "give either 'horizon' or 'horizon_factor', not both");
  o.horizon = p.has("horizon") ? p.real("horizon") : p.real("horizon_factor") * dx;
  const std::string infl = p.string("influence");
  o.influence = infl == "one" ? pd::Influence::one : infl == "inverse_distance" ? pd::Influence::inverse_distance : pd::Influence::gaussian;
  o.partial_volumes = p.boolean("partial_volumes");
  o.surface_correction = p.string("surface_correction") == "energy";
  o.affine_correction = p.string("surface_correction") == "affine";
  o.bond_based = bond_based;
  o.cracks = make_cracks(p, ctx.scene_dir);
  const std::string key = p.has("horizon") ? "horizon" : "horizon_factor";
  // Without partial volumes a horizon below √2·Δx keeps only the 6 face neighbours: axial bonds
  // carry no shear, so every shear mode is a mechanism and the factorization would fail far from
  // the cause. Refuse it here; with partial volumes the diagonal neighbours join (weakly): warn.
  if (o.horizon >= dx * (1 - 1e-12) && o.horizon < std::sqrt(2.0) * dx * (1 - 1e-12) && !o.partial_volumes)
    p.fail(key, "PD body '" + p.name + "': δ = " + std::to_string(o.horizon / dx) +
                    "·Δx < √2·Δx leaves each particle only its 6 face neighbours, whose axial bonds carry no shear "
                    "(a mechanism); use δ >= 1.5Δx (typically 3Δx) or partial_volumes: true");
  if (o.horizon >= dx * (1 - 1e-12) && o.horizon < 2 * dx * (1 - 1e-12))
    ctx.warnings.push_back("PD body '" + p.name + "' (" + p.location(key).str() + "): δ = " + std::to_string(o.horizon / dx) +
                           "·Δx < 2Δx: the family is so small that the lattice error of the moduli is tens of percent "
                           "(typical δ = 3Δx)");
  ParticleGrid grid = make_grid(p, ctx);
  try {
    return std::make_shared<PdBody>(p.name, std::move(grid), std::move(o));
  } catch (const pd::PdInputError& e) {
    std::string key = e.key();
    if (key == "horizon" && !p.has("horizon")) key = "horizon_factor";
    p.fail(key, e.message());
  }
}

Schema body_schema(bool bond_based) {
  Schema s;
  s.required("material", ParamType::reference,
             bond_based ? "isotropic material; bond-based PD requires ν = 1/4" : "isotropic material (E, ν)")
      .ref_kind = "material";
  s.required("spacing", ParamType::real, "grid spacing Δx; every particle has volume Δx³").with_unit("length").positive();
  s.add("horizon", ParamType::real, "horizon δ (absolute); when absent δ = horizon_factor·Δx").with_unit("length").positive();
  s.optional("horizon_factor", ParamType::real, 3.0, "δ/Δx, used when 'horizon' is absent (must be >= 1)").positive();
  s.optional("influence", ParamType::choice, std::string("one"),
             "influence function ω(r): one (ω = 1), inverse_distance (ω = δ/r), gaussian (ω = exp(−r²/δ²))")
      .choices = {"one", "inverse_distance", "gaussian"};
  s.optional("partial_volumes", ParamType::boolean, false,
             "partial-volume factors β: the family reaches δ + Δx/2 and β falls linearly from 1 at δ − Δx/2 to 0");
  s.optional("surface_correction", ParamType::choice, std::string("none"),
             "surface-effect correction: none; energy (directional factors that restore the bulk dilatation and "
             "deviatoric energy of uniaxial strain at every particle); or affine (families that miss bonds take the "
             "continuum energy of their least-squares strain plus the OSB penalty on the non-affine rest: exact for "
             "every affine field, identical to OSB for complete families). Reported in results.json")
      .choices = {"none", "energy", "affine"};
  s.add("origin", ParamType::vec3, "one grid point (particles sit at origin + Δx·(i, j, k)); absent = the region's lower "
                                    "bounding-box corner + Δx/2, i.e. particles at cell centres")
      .with_unit("length");
  auto& region = s.add("region", ParamType::variant,
                       "where the particles are (closed rule: grid points on the boundary are kept): box, "
                       "extruded_section or surface_file");
  region.required = true;
  {
    auto b = std::make_shared<Schema>();
    b->required("min", ParamType::vec3, "lower corner").with_unit("length");
    b->required("max", ParamType::vec3, "upper corner").with_unit("length");
    region.variants["box"] = b;
  }
  {
    auto e = std::make_shared<Schema>();
    e->required("section", ParamType::reference, "meshed section whose cells give the (x, z) footprint").ref_kind = "section";
    e->optional("parts", ParamType::strings, std::vector<std::string>{}, "parts or groups of the section to fill; empty = all");
    e->required("from", ParamType::real, "lowest y of the extrusion").with_unit("length");
    e->required("to", ParamType::real, "highest y of the extrusion").with_unit("length");
    region.variants["extruded_section"] = e;
  }
  {
    auto f = std::make_shared<Schema>();
    f->required("file", ParamType::string, "closed, outward-oriented triangle surface (.stl ascii/binary, .off, .obj), "
                                           "relative to the scene file");
    region.variants["surface_file"] = f;
  }
  auto& cracks = s.optional("cracks", ParamType::objects, std::vector<std::shared_ptr<ParamSet>>{},
                            "pre-cracks: bonds whose segment crosses one are removed before anything else (a bond "
                            "ending exactly on the crack surface is kept)");
  {
    auto c = std::make_shared<Schema>();
    c->required("type", ParamType::choice, "plane_patch (a planar polygon) or triangles (a triangle set)").choices = {
        "plane_patch", "triangles"};
    c->add("vertices", ParamType::reals,
           "plane_patch: polygon vertices in order; triangles: 3 points per triangle; as x1, y1, z1, x2, ...")
        .with_unit("length");
    c->add("file", ParamType::string, "triangles: a triangle file (.stl, .off, .obj), relative to the scene file");
    cracks.nested = c;
  }
  return s;
}

/// Forces on the particles of a region: f_p = w_p·F with w_p ∝ V_p (distributed) or f_p = b·V_p (body force).
class ParticleLoad : public Load {
 public:
  ParticleLoad(const ParamSet& p, BuildContext& ctx, bool total) : body_(&ctx.body(p, "body")) {
    const auto* ps = dynamic_cast<const ParticleSet*>(body_);
    if (!ps) p.fail("body", "body '" + body_->name() + "' has no particles (this load acts on PD bodies)");
    const auto ids = ps->particles_in(region_from(p.object("at")), 1e-9 * ps->particle_spacing());
    if (ids.empty()) p.fail("at", "the region selects no particle of body '" + body_->name() + "'");
    const auto v = ps->particle_volumes();
    double vol = 0;
    for (std::size_t i : ids) vol += v[i];
    auto f = p.vec3(total ? "total_force" : "force_density");
    const Vec3 fv(f[0], f[1], f[2]);
    for (std::size_t i : ids) forces_.emplace_back(i, total ? Vec3(fv * (v[i] / vol)) : Vec3(fv * v[i]));
    resultant_ = total ? fv : Vec3(fv * vol);
  }
  void apply(ForceSink& sink) const override {
    for (const auto& [i, f] : forces_)
      for (int c = 0; c < 3; ++c) sink.add(*body_, 3 * i + c, f[c]);
  }
  Vec3 resultant() const override { return resultant_; }

 private:
  const Body* body_;
  std::vector<std::pair<std::size_t, Vec3>> forces_;
  Vec3 resultant_ = Vec3::Zero();
};

Schema load_schema(bool total) {
  Schema s;
  s.required("body", ParamType::reference, "PD body the load acts on").ref_kind = "body";
  auto& at = s.add("at", ParamType::object, "particles with x, y, z in the given values or ranges");
  at.nested = region_schema("particles");
  at.required = true;
  if (total)
    s.required("total_force", ParamType::vec3, "total force, spread over the selected particles in proportion to their volumes")
        .with_unit("force");
  else
    s.required("force_density", ParamType::vec3, "force per unit volume b; particle p receives b·V_p").with_unit("force/length³");
  return s;
}

}  // namespace

void register_plugin(Registry& reg) {
  reg.add_type<Body>(Kind::body, "osb_pd",
                     "linearized ordinary state-based peridynamic body on a particle grid (box, extruded section, STL)",
                     body_schema(false), [](const ParamSet& p, BuildContext& c) { return make_body(p, c, false); });
  reg.add_type<Body>(Kind::body, "bond_pd", "bond-based peridynamic body (ν = 1/4), one element per bond",
                     body_schema(true), [](const ParamSet& p, BuildContext& c) { return make_body(p, c, true); });
  reg.add_type<Load>(Kind::load, "body_force", "force per unit volume on the particles of a region of a PD body",
                     load_schema(false),
                     [](const ParamSet& p, BuildContext& c) { return std::make_shared<ParticleLoad>(p, c, false); });
  reg.add_type<Load>(Kind::load, "distributed_force",
                     "a total force spread over the particles of a region or layer of a PD body (by volume)",
                     load_schema(true),
                     [](const ParamSet& p, BuildContext& c) { return std::make_shared<ParticleLoad>(p, c, true); });
}

}  // namespace peribeam::osb_pd
