#include "plugins/osb_pd/osb_pd.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <variant>

#include "core/build_context.hpp"
#include "core/model.hpp"
#include "core/options.hpp"
#include "core/particle_set.hpp"
#include "core/region_params.hpp"
#include "plugins/osb_pd/pd_body.hpp"

namespace peribeam::osb_pd {

namespace {

using pd::PdBody;
using pd::PdOptions;

Vec3 vec3(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }

/// `region: {type: box}`: the closed box [min, max].
struct BoxRegion {
  static constexpr const char* type = "box";
  std::array<double, 3> min{}, max{};
  template <class F>
  void fields(F& f) {
    f("min", min, "lower corner").with_unit("length").require();
    f("max", max, "upper corner").with_unit("length").require();
  }
};

/// `region: {type: extruded_section}`: a meshed section's footprint swept along y.
struct ExtrudedSectionRegion {
  static constexpr const char* type = "extruded_section";
  std::string section;
  std::vector<std::string> parts;
  double from = 0, to = 0;
  template <class F>
  void fields(F& f) {
    f.reference("section", section, "section", "meshed section whose cells give the (x, z) footprint").require();
    f("parts", parts, "parts or groups of the section to fill; empty = all");
    f("from", from, "lowest y of the extrusion").with_unit("length").require();
    f("to", to, "highest y of the extrusion").with_unit("length").require();
  }
};

/// `region: {type: surface_file}`: the inside of a closed triangle surface.
struct SurfaceFileRegion {
  static constexpr const char* type = "surface_file";
  std::string file;
  template <class F>
  void fields(F& f) {
    f("file", file, "closed, outward-oriented triangle surface (.stl ascii/binary, .off, .obj), relative to the scene file")
        .require();
  }
};

/// What a pre-crack's `type` names.
enum class CrackShape { plane_patch, triangles };

/// One item of `cracks`.
struct CrackOptions {
  CrackShape type = CrackShape::plane_patch;
  std::optional<std::vector<double>> vertices;
  std::optional<std::string> file;
  template <class F>
  void fields(F& f) {
    f.choice("type", type, {{"plane_patch", CrackShape::plane_patch}, {"triangles", CrackShape::triangles}},
             "plane_patch (a planar polygon) or triangles (a triangle set)")
        .require();
    f("vertices", vertices,
      "plane_patch: polygon vertices in order; triangles: 3 points per triangle; as x1, y1, z1, x2, ...")
        .with_unit("length");
    f("file", file, "triangles: a triangle file (.stl, .off, .obj), relative to the scene file");
  }
};

/// The surface-effect correction a body asks for.
enum class SurfaceCorrection { none, energy, affine };

/// `osb_pd` (and, with bond_based, `bond_pd`): a peridynamic body on a particle grid.
struct OsbPdOptions {
  std::string material;
  double spacing = 0;
  std::optional<double> horizon;
  double horizon_factor = 3.0;
  pd::Influence influence = pd::Influence::one;
  bool partial_volumes = false;
  SurfaceCorrection surface_correction = SurfaceCorrection::none;
  std::optional<std::array<double, 3>> origin;
  std::variant<BoxRegion, ExtrudedSectionRegion, SurfaceFileRegion> region;
  std::vector<CrackOptions> cracks;
  std::optional<double> critical_stretch, fracture_energy;
  std::vector<RegionOptions<Selected::particles>> no_fail;
  bool bond_based = false;  ///< bond_pd: no dilatation, ν = 1/4 (not a parameter)
  template <class F>
  void fields(F& f) {
    f.reference("material", material, "material",
                bond_based ? "isotropic material; bond-based PD requires ν = 1/4" : "isotropic material (E, ν)")
        .require();
    f("spacing", spacing, "grid spacing Δx; every particle has volume Δx³").with_unit("length").positive().require();
    f("horizon", horizon, "horizon δ (absolute); when absent δ = horizon_factor·Δx").with_unit("length").positive();
    f("horizon_factor", horizon_factor, "δ/Δx, used when 'horizon' is absent (must be >= 1)").positive();
    f.choice("influence", influence,
             {{"one", pd::Influence::one},
              {"inverse_distance", pd::Influence::inverse_distance},
              {"gaussian", pd::Influence::gaussian}},
             "influence function ω(r): one (ω = 1), inverse_distance (ω = δ/r), gaussian (ω = exp(−r²/δ²))");
    f("partial_volumes", partial_volumes,
      "partial-volume factors β: the family reaches δ + Δx/2 and β falls linearly from 1 at δ − Δx/2 to 0");
    f.choice(
        "surface_correction", surface_correction,
        {{"none", SurfaceCorrection::none}, {"energy", SurfaceCorrection::energy}, {"affine", SurfaceCorrection::affine}},
        "surface-effect correction: none; energy (directional factors that restore the bulk dilatation and "
        "deviatoric energy of uniaxial strain at every particle); or affine (families that miss bonds take the "
        "continuum energy of their least-squares strain plus the OSB penalty on the non-affine rest: exact for "
        "every affine field, identical to OSB for complete families). Reported in results.json");
    f("origin", origin,
      "one grid point (particles sit at origin + Δx·(i, j, k)); absent = the region's lower bounding-box corner + "
      "Δx/2, i.e. particles at cell centres")
        .with_unit("length");
    f("region", region,
      "where the particles are (closed rule: grid points on the boundary are kept): box, extruded_section or "
      "surface_file")
        .require();
    f("cracks", cracks,
      "pre-cracks: bonds whose segment crosses one are removed before anything else (a bond ending exactly on the "
      "crack surface is kept)");
    f("critical_stretch", critical_stretch,
      "bond failure: a bond breaks when its stretch reaches s_c (quasi_static_fracture; docs/fracture.md); absent "
      "and no fracture_energy = bonds never break")
        .positive();
    f("fracture_energy", fracture_energy,
      "bond failure: the fracture energy G_c; s_c is the stretch at which the bonds crossing a lattice plane hold G_c "
      "per unit area (the lattice form of s_c = sqrt(4 G_c I4 / (15 μ I5)), I_k = ∫ ω r^k dr; docs/fracture.md); give it "
      "or critical_stretch, not both")
        .with_unit("energy/length²")
        .positive();
    f("no_fail", no_fail,
      "boxes whose particles keep every bond intact (near loads, supports and coupling interfaces); each must hold a "
      "particle");
  }
};
/// `bond_pd`: the parameters of osb_pd; only the material's doc differs.
struct BondPdOptions : OsbPdOptions {
  BondPdOptions() { bond_based = true; }
};

/// Points x1, y1, z1, x2, ... of parameter `key` of c.
std::vector<Vec3> triples(const std::vector<double>& v, const ParamSet& c, const std::string& key) {
  if (v.size() % 3 != 0)
    c.fail(key, "'" + key + "' lists points as x1, y1, z1, x2, ...: its length must be a multiple of 3");
  std::vector<Vec3> out;
  for (std::size_t k = 0; k < v.size(); k += 3) out.emplace_back(v[k], v[k + 1], v[k + 2]);
  return out;
}

ParticleGrid make_grid(const OsbPdOptions& o, const ParamSet& p, BuildContext& ctx) {
  GridSpec spec;
  spec.spacing = o.spacing;
  if (o.origin) spec.origin = vec3(*o.origin);
  const ParamSet& r = p.object("region");
  if (const auto* box = std::get_if<BoxRegion>(&o.region)) {
    for (int k = 0; k < 3; ++k)
      if (box->max[k] < box->min[k]) r.fail("max", "'max' must not be below 'min' on any axis");
    return grid_in_box(spec, vec3(box->min), vec3(box->max));
  }
  if (const auto* ext = std::get_if<ExtrudedSectionRegion>(&o.region)) {
    auto section = ctx.section<MeshedSection>(r, "section", "meshed section");
    std::vector<int> parts;
    for (const auto& name : ext->parts) {
      auto ids = section->mesh.parts_named(name);
      if (ids.empty()) {
        std::string all;
        for (const auto& n : section->mesh.part_names) all += (all.empty() ? "" : ", ") + n;
        r.fail("parts", "section '" + ext->section + "' has no part or group '" + name + "' (parts: " + all + ")");
      }
      parts.insert(parts.end(), ids.begin(), ids.end());
    }
    if (ext->to < ext->from) r.fail("to", "'to' must not be below 'from'");
    return grid_in_extruded_section(spec, section->mesh, parts, ext->from, ext->to);
  }
  const std::string& name = std::get<SurfaceFileRegion>(o.region).file;
  std::filesystem::path file = name;
  if (file.is_relative()) file = ctx.scene_dir / file;
  try {
    TriangleSurface s = read_triangle_surface(file);
    return grid_in_surface(spec, s, "surface file '" + name + "'");
  } catch (const InputError& e) {
    r.fail("file", e.message());
  }
}

std::vector<pd::Crack> make_cracks(const OsbPdOptions& o, const ParamSet& p, const std::filesystem::path& scene_dir) {
  std::vector<pd::Crack> out;
  const auto& given = p.objects("cracks");
  for (std::size_t k = 0; k < o.cracks.size(); ++k) {
    const CrackOptions& co = o.cracks[k];
    const ParamSet& c = *given[k];
    const std::string label = "crack " + std::to_string(k);
    if (co.type == CrackShape::plane_patch) {
      if (!co.vertices) c.fail("", label + ": a plane_patch needs 'vertices' (x1, y1, z1, x2, ...)");
      try {
        out.push_back(pd::polygon_crack(triples(*co.vertices, c, "vertices"), label));
      } catch (const std::invalid_argument& e) {
        c.fail("vertices", e.what());
      }
    } else {
      pd::Crack cr;
      cr.label = label;
      if (co.file) {
        std::filesystem::path file = *co.file;
        if (file.is_relative()) file = scene_dir / file;
        TriangleSurface s;
        try {
          s = read_triangle_surface(file);
        } catch (const InputError& e) {
          c.fail("file", e.message());
        }
        for (const auto& t : s.triangles) cr.triangles.push_back({s.vertices[t[0]], s.vertices[t[1]], s.vertices[t[2]]});
      }
      if (co.vertices) {
        auto v = triples(*co.vertices, c, "vertices");
        if (v.size() % 3 != 0) c.fail("vertices", label + ": triangles need 3 points each (9 numbers per triangle)");
        for (std::size_t t = 0; t < v.size(); t += 3) cr.triangles.push_back({v[t], v[t + 1], v[t + 2]});
      }
      if (cr.triangles.empty()) c.fail("", label + ": a triangles crack needs 'file' or 'vertices'");
      out.push_back(std::move(cr));
    }
  }
  return out;
}

/// Lattice points along one axis of [lo, hi] (the rule of grid_in_bounds: origin lo + Δx/2 unless
/// given, bounds grown by 1e-9·Δx).
double axis_points(double lo, double hi, double origin, double dx) {
  const double tol = 1e-9 * dx;
  return std::max(0.0, std::floor((hi + tol - origin) / dx) - std::ceil((lo - tol - origin) / dx) + 1);
}

/// Sizes of the body `opt` describes, from its region's extent or volume (no particle grid built).
BodyCost estimate_body(const OsbPdOptions& opt, const ParamSet& p, BuildContext& ctx) {
  const double dx = opt.spacing;
  const double delta = opt.horizon ? *opt.horizon : opt.horizon_factor * dx;
  pd::LatticeShape shape;
  std::array<double, 3>& extent = shape.extent;
  auto origin = [&](int a, double lo) { return opt.origin ? (*opt.origin)[a] : lo + 0.5 * dx; };
  if (const auto* box = std::get_if<BoxRegion>(&opt.region)) {
    for (int a = 0; a < 3; ++a) extent[a] = axis_points(box->min[a], box->max[a], origin(a, box->min[a]), dx);
  } else if (const auto* ext = std::get_if<ExtrudedSectionRegion>(&opt.region)) {
    auto section = ctx.section<MeshedSection>(p.object("region"), "section", "meshed section");
    const SectionMesh& m = section->mesh;
    std::vector<int> parts;
    for (const auto& name : ext->parts) {
      auto ids = m.parts_named(name);
      parts.insert(parts.end(), ids.begin(), ids.end());
    }
    // One layer of the grid, built as the body would build it: the extrusion repeats it.
    GridSpec spec;
    spec.spacing = dx;
    if (opt.origin) spec.origin = vec3(*opt.origin);
    // [from, from + Δx) holds exactly one lattice layer whatever the origin.
    const ParticleGrid layer = grid_in_extruded_section(spec, m, parts, ext->from, ext->from + dx * (1 - 1e-6));
    for (const auto& idx : layer.index) shape.section.push_back({idx[0], idx[2]});
    const double layers = axis_points(ext->from, ext->to, origin(1, ext->from), dx);
    // For the factor's fill model the layer is unrolled into a strip as thick as its walls: a
    // thin-walled section's separators cut through walls, not across a square of its area. Wall
    // thickness t = 2A / (boundary points), A the layer's points (a strip t × ℓ has 2ℓ on its boundary).
    std::set<std::array<long, 2>> in(shape.section.begin(), shape.section.end());
    double boundary = 0;
    for (const auto& q : shape.section)
      boundary += (in.count({q[0] + 1, q[1]}) && in.count({q[0] - 1, q[1]}) && in.count({q[0], q[1] + 1}) &&
                   in.count({q[0], q[1] - 1}))
                      ? 0
                      : 1;
    const double points = static_cast<double>(layer.size());
    const double t = std::clamp(2 * points / std::max(1.0, boundary), 1.0, std::sqrt(points));
    extent = {t, layers, points / t};
  } else {
    std::filesystem::path file = std::get<SurfaceFileRegion>(opt.region).file;
    if (file.is_relative()) file = ctx.scene_dir / file;
    double volume = 0;  // divergence theorem over the (outward) triangles
    try {
      const TriangleSurface s = read_triangle_surface(file);
      for (const auto& t : s.triangles) volume += s.vertices[t[0]].dot(s.vertices[t[1]].cross(s.vertices[t[2]])) / 6;
    } catch (const InputError& e) {
      p.object("region").fail("file", e.message());
    }
    shape.particles = std::max(1.0, std::abs(volume) / (dx * dx * dx));
    extent.fill(std::cbrt(shape.particles));
  }
  BodyCost c = pd::lattice_cost(shape, delta, dx, opt.partial_volumes, opt.bond_based);
  c.body = p.name;
  c.type = p.type;
  return c;
}

std::shared_ptr<PdBody> make_body(const OsbPdOptions& opt, const ParamSet& p, BuildContext& ctx) {
  const Material& mat = ctx.material(p, "material");
  PdOptions o;
  o.youngs_modulus = mat.youngs_modulus();
  o.poisson_ratio = mat.poisson_ratio();
  o.density = mat.density();
  o.material = mat.name();
  const double dx = opt.spacing;
  const bool factor_given = p.defaulted.count("horizon_factor") && !p.defaulted.at("horizon_factor");
  if (opt.horizon && factor_given) p.fail("horizon_factor", "give either 'horizon' or 'horizon_factor', not both");
  o.horizon = opt.horizon ? *opt.horizon : opt.horizon_factor * dx;
  o.influence = opt.influence;
  o.partial_volumes = opt.partial_volumes;
  o.surface_correction = opt.surface_correction == SurfaceCorrection::energy;
  o.affine_correction = opt.surface_correction == SurfaceCorrection::affine;
  o.bond_based = opt.bond_based;
  o.cracks = make_cracks(opt, p, ctx.scene_dir);
  const std::string key = opt.horizon ? "horizon" : "horizon_factor";
  // Without partial volumes a horizon below √2·Δx keeps only the 6 face neighbours: axial bonds
  // carry no shear, so every shear mode is a mechanism and the factorization would fail far from
  // the cause. Refuse it here; with partial volumes the diagonal neighbours join (weakly): warn.
  if (o.horizon >= dx * (1 - 1e-12) && o.horizon < std::sqrt(2.0) * dx * (1 - 1e-12) && !o.partial_volumes)
    p.fail(key, "PD body '" + p.name + "': δ = " + std::to_string(o.horizon / dx) +
                    "·Δx < √2·Δx leaves each particle only its 6 face neighbours, whose axial bonds carry no shear "
                    "(a mechanism); use δ >= 1.5Δx (typically 3Δx) or partial_volumes: true");
  if (o.horizon >= dx * (1 - 1e-12) && o.horizon < 2 * dx * (1 - 1e-12))
    ctx.warnings.push_back("PD body '" + p.name + "' (" + p.location(key).str() +
                           "): δ = " + std::to_string(o.horizon / dx) +
                           "·Δx < 2Δx: the family is so small that the lattice error of the moduli is tens of percent "
                           "(typical δ = 3Δx)");
  if (opt.critical_stretch && opt.fracture_energy)
    p.fail("fracture_energy", "give either 'critical_stretch' or 'fracture_energy', not both");
  o.critical_stretch = opt.critical_stretch;
  if (opt.fracture_energy) {
    o.fracture_energy = opt.fracture_energy;
    o.critical_stretch =
        pd::lattice_critical_stretch(o.influence, o.horizon, dx, o.partial_volumes,
                                     mat.youngs_modulus() / (2 * (1 + mat.poisson_ratio())), *opt.fracture_energy);
  }
  if (!opt.no_fail.empty() && !o.critical_stretch)
    p.fail("no_fail", "'no_fail' needs a failure criterion: give 'critical_stretch' or 'fracture_energy'");
  ParticleGrid grid = make_grid(opt, p, ctx);
  const auto& zones = p.objects("no_fail");
  for (std::size_t z = 0; z < opt.no_fail.size(); ++z) {
    const Region box = opt.no_fail[z].region();
    bool any = false;
    for (const Vec3& x : grid.positions) any = any || box.contains(x, 1e-9 * dx);
    if (!any)
      zones[z]->fail("", "no_fail box " + std::to_string(z) + " (" + opt.no_fail[z].text() +
                             ") holds no particle of PD body '" + p.name + "'");
    o.no_fail.push_back(box);
  }
  // Under mpirun every process builds the grid and shares out the families (PdBody).
  o.rank = launch_ranks().rank;
  o.ranks = launch_ranks().size;
  try {
    return std::make_shared<PdBody>(p.name, std::move(grid), std::move(o));
  } catch (const pd::PdInputError& e) {
    std::string key = e.key();
    if (key == "horizon" && !opt.horizon) key = "horizon_factor";
    p.fail(key, e.message());
  }
}

/// `body_force` (and, with total, `distributed_force`): forces on the particles of a region.
struct BodyForceOptions {
  std::string body;
  RegionOptions<Selected::particles> at;
  std::array<double, 3> force{};
  bool total = false;  ///< distributed_force: `force` is the total, spread by volume (not a parameter)
  template <class F>
  void fields(F& f) {
    f.reference("body", body, "body", "PD body the load acts on").require();
    f("at", at, "particles with x, y, z in the given values or ranges").require();
    if (total)
      f("total_force", force, "total force, spread over the selected particles in proportion to their volumes")
          .with_unit("force")
          .require();
    else
      f("force_density", force, "force per unit volume b; particle p receives b·V_p").with_unit("force/length³").require();
  }
};
/// `distributed_force`: body_force with a total force instead of a density.
struct DistributedForceOptions : BodyForceOptions {
  DistributedForceOptions() { total = true; }
};

/// Forces on the particles of a region: f_p = w_p·F with w_p ∝ V_p (distributed) or f_p = b·V_p (body force).
class ParticleLoad : public Load {
 public:
  ParticleLoad(const BodyForceOptions& o, const ParamSet& p, BuildContext& ctx) : body_(&ctx.body(p, "body")) {
    const auto* ps = dynamic_cast<const ParticleSet*>(body_);
    if (!ps) p.fail("body", "body '" + body_->name() + "' has no particles (this load acts on PD bodies)");
    const auto ids = ps->particles_in(o.at.region(), 1e-9 * ps->particle_spacing());
    if (ids.empty()) p.fail("at", "the region selects no particle of body '" + body_->name() + "'");
    const auto v = ps->particle_volumes();
    double vol = 0;
    for (std::size_t i : ids) vol += v[i];
    const Vec3 fv = vec3(o.force);
    for (std::size_t i : ids) forces_.emplace_back(i, o.total ? Vec3(fv * (v[i] / vol)) : Vec3(fv * v[i]));
    resultant_ = o.total ? fv : Vec3(fv * vol);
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

}  // namespace

void register_plugin(Registry& reg) {
  add_options<Body, OsbPdOptions>(
      reg, Kind::body, "osb_pd",
      "linearized ordinary state-based peridynamic body on a particle grid (box, extruded section, STL)",
      [](const OsbPdOptions& o, const ParamSet& p, BuildContext& c) { return make_body(o, p, c); });
  add_options<Body, BondPdOptions>(reg, Kind::body, "bond_pd", "bond-based peridynamic body (ν = 1/4), one element per bond",
                                   [](const BondPdOptions& o, const ParamSet& p, BuildContext& c) {
                                     return make_body(o, p, c);
                                   });
  for (const char* type : {"osb_pd", "bond_pd"})
    reg.set_estimator(Kind::body, type, [type](const ParamSet& p, BuildContext& c) {
      return std::string(type) == "bond_pd" ? estimate_body(read_options<BondPdOptions>(p), p, c)
                                            : estimate_body(read_options<OsbPdOptions>(p), p, c);
    });
  add_options<Load, BodyForceOptions>(
      reg, Kind::load, "body_force", "force per unit volume on the particles of a region of a PD body",
      [](const BodyForceOptions& o, const ParamSet& p, BuildContext& c) { return std::make_shared<ParticleLoad>(o, p, c); });
  add_options<Load, DistributedForceOptions>(
      reg, Kind::load, "distributed_force",
      "a total force spread over the particles of a region or layer of a PD body (by volume)",
      [](const DistributedForceOptions& o, const ParamSet& p, BuildContext& c) {
        return std::make_shared<ParticleLoad>(o, p, c);
      });
}

}  // namespace peribeam::osb_pd
