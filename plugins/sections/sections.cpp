#include "plugins/sections/sections.hpp"

#include <cmath>
#include <optional>

#include "core/build_context.hpp"
#include "geometry/section_gmsh.hpp"

namespace peribeam::sections {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr const char* kLength = "length";

// ---- schemas ------------------------------------------------------------------------------------

/// One integer division count with its default.
struct Division {
  const char* name;
  long value;
  const char* doc;
};

/// The `mesh:` map: cell type, optional element size and (for structured shapes) the divisions.
ParamSpec& add_mesh(Schema& s, const std::vector<Division>& counts, bool flange_list, const char* size_doc = nullptr) {
  auto m = std::make_shared<Schema>();
  m->optional("element", ParamType::choice, std::string("L9"), "cross-section cell: L4 (bilinear), L9 (biquadratic), L16 (bicubic)")
      .choices = {"L4", "L9", "L16"};
  m->add("element_size", ParamType::real,
         size_doc ? size_doc : "target cell size; every division not written out under 'divisions' is computed from it")
      .with_unit(kLength)
      .positive();
  if (!counts.empty() || flange_list) {
    auto d = std::make_shared<Schema>();
    if (flange_list)
      d->optional("flange", ParamType::reals, std::vector<double>{2, 1, 2},
                  "cells across the flange: [left of the web, over the web, right of the web] (the web gets the middle count across its thickness)")
          .in_range(1.0, std::nullopt)
          .items(3, 3);
    for (const auto& c : counts) d->optional(c.name, ParamType::integer, c.value, c.doc).in_range(1.0, std::nullopt);
    auto& div = m->add("divisions", ParamType::object, "cells per part, along each direction");
    div.nested = d;
  }
  auto& mesh = s.add("mesh", ParamType::object, "how the section is meshed");
  mesh.nested = m;
  return mesh;
}

void add_offset(Schema& s) {
  s.optional("offset", ParamType::reals, std::vector<double>{0, 0}, "translation [dx, dz] applied to the whole section")
      .with_unit(kLength)
      .items(2, 2);
}

// ---- factory helpers ------------------------------------------------------------------------------

/// Throws InputError located at a dotted key ("mesh.divisions.flange"), walking nested maps as far as
/// they exist.
[[noreturn]] void fail_at(const ParamSet& p, const std::string& dotted, const std::string& message) {
  const ParamSet* at = &p;
  std::string rest = dotted;
  while (true) {
    const auto dot = rest.find('.');
    if (dot == std::string::npos) break;
    const std::string head = rest.substr(0, dot);
    auto it = at->values.find(head);
    if (it == at->values.end()) break;
    const auto* nested = std::get_if<std::shared_ptr<ParamSet>>(&it->second);
    if (!nested || !*nested) break;
    at = nested->get();
    rest = rest.substr(dot + 1);
  }
  at->fail(at->values.count(rest) ? rest : "", message);
}

/// Reads the mesh settings of a structured shape.
class MeshSettings {
 public:
  explicit MeshSettings(const ParamSet& p) : mesh_(p.object("mesh")) {
    const std::string& e = mesh_.string("element");
    order_ = e == "L4" ? 1 : e == "L9" ? 2 : 3;
    if (mesh_.has("element_size")) size_ = mesh_.real("element_size");
    if (mesh_.has("divisions")) div_ = &mesh_.object("divisions");
  }
  int order() const { return order_; }
  std::optional<double> size() const { return size_; }
  /// A division count: as written, else from the element size over `length`, else the default.
  int count(const std::string& key, double length) const {
    return sized(key) ? divisions_for(length, *size_) : static_cast<int>(div_->integer(key));
  }
  /// True when `key` is to be computed from the element size (given, and the count not written out).
  bool sized(const std::string& key) const { return size_ && defaulted(key); }
  /// The three flange counts [left, middle, right] over the given lengths.
  std::array<int, 3> flange(const std::array<double, 3>& lengths) const {
    std::array<int, 3> out{};
    if (size_ && defaulted("flange")) {
      for (int k = 0; k < 3; ++k) out[k] = divisions_for(lengths[k], *size_);
      return out;
    }
    const auto& v = div_->reals("flange");
    for (int k = 0; k < 3; ++k) {
      if (v[k] != std::floor(v[k])) div_->fail("flange", "flange divisions must be whole numbers");
      out[k] = static_cast<int>(v[k]);
    }
    return out;
  }

 private:
  bool defaulted(const std::string& key) const {
    auto it = div_->defaulted.find(key);
    return it == div_->defaulted.end() || it->second;
  }
  const ParamSet& mesh_;
  const ParamSet* div_ = nullptr;
  int order_ = 2;
  std::optional<double> size_;
};

int order_of(const ParamSet& p) {
  const std::string& e = p.object("mesh").string("element");
  return e == "L4" ? 1 : e == "L9" ? 2 : 3;
}

/// Meshes through `make`, turning geometry errors into errors located in the scene, applies the
/// offset and computes the properties.
template <class F>
std::shared_ptr<MeshedSection> build(const ParamSet& p, F&& make) {
  SectionMesh mesh;
  try {
    mesh = make();
  } catch (const SectionInputError& e) {
    fail_at(p, e.key(), "section '" + p.name + "': " + e.message());
  }
  const auto& off = p.reals("offset");
  translate(mesh, off[0], off[1]);
  return make_meshed_section(std::move(mesh));
}

double real(const ParamSet& p, const char* key) { return p.real(key); }

}  // namespace

void register_plugin(Registry& reg) {
  {
    Schema s;
    s.required("width", ParamType::real, "extent along x").with_unit(kLength).positive();
    s.required("height", ParamType::real, "extent along z").with_unit(kLength).positive();
    add_mesh(s, {{"x", 4, "cells along x"}, {"z", 4, "cells along z"}}, false);
    add_offset(s);
    reg.add_type<Section>(Kind::section, "rectangle", "solid rectangle centred at the origin; part: section", s,
                          [](const ParamSet& p, BuildContext&) {
                            return build(p, [&] {
                              MeshSettings m(p);
                              RectangleSpec r{real(p, "width"), real(p, "height"), 1, 1};
                              r.nx = m.count("x", r.width);
                              r.nz = m.count("z", r.height);
                              return mesh_blocks(rectangle_blocks(r), m.order());
                            });
                          });
  }
  {
    Schema s;
    s.required("flange_width", ParamType::real, "width of both flanges (along x)").with_unit(kLength).positive();
    s.required("flange_thickness", ParamType::real, "thickness of each flange (along z)").with_unit(kLength).positive();
    s.required("web_thickness", ParamType::real, "thickness of the web (along x)").with_unit(kLength).positive();
    s.required("height", ParamType::real, "overall height, flange top to flange bottom (along z)").with_unit(kLength).positive();
    add_mesh(s, {{"flange_thickness", 1, "cells through each flange's thickness"}, {"web", 4, "cells along the web's clear height"}},
             true);
    add_offset(s);
    reg.add_type<Section>(
        Kind::section, "i_section",
        "doubly symmetric I-section centred at the origin; parts top_/bottom_flange_left/_middle/_right and web, groups "
        "top_flange, bottom_flange, flanges",
        s, [](const ParamSet& p, BuildContext&) {
          return build(p, [&] {
            MeshSettings m(p);
            ISectionSpec i{real(p, "flange_width"), real(p, "flange_thickness"), real(p, "web_thickness"), real(p, "height")};
            const double side = (i.flange_width - i.web_thickness) / 2;
            i.flange_divisions = m.flange({side, i.web_thickness, side});
            i.flange_thickness_divisions = m.count("flange_thickness", i.flange_thickness);
            i.web_divisions = m.count("web", i.height - 2 * i.flange_thickness);
            return mesh_blocks(i_section_blocks(i), m.order());
          });
        });
  }
  {
    Schema s;
    s.required("flange_width", ParamType::real, "width of the flange (along x)").with_unit(kLength).positive();
    s.required("flange_thickness", ParamType::real, "thickness of the flange (along z)").with_unit(kLength).positive();
    s.required("web_thickness", ParamType::real, "thickness of the web (along x)").with_unit(kLength).positive();
    s.required("height", ParamType::real, "overall height, web bottom (z = 0) to flange top").with_unit(kLength).positive();
    add_mesh(s, {{"flange_thickness", 1, "cells through the flange's thickness"}, {"web", 4, "cells along the web below the flange"}},
             true);
    add_offset(s);
    reg.add_type<Section>(Kind::section, "t_section",
                          "T-section, flange on top, x symmetric, z from 0 to height; parts flange_left/_middle/_right and web, "
                          "group flange",
                          s, [](const ParamSet& p, BuildContext&) {
                            return build(p, [&] {
                              MeshSettings m(p);
                              TSectionSpec t{real(p, "flange_width"), real(p, "flange_thickness"), real(p, "web_thickness"),
                                             real(p, "height")};
                              const double side = (t.flange_width - t.web_thickness) / 2;
                              t.flange_divisions = m.flange({side, t.web_thickness, side});
                              t.flange_thickness_divisions = m.count("flange_thickness", t.flange_thickness);
                              t.web_divisions = m.count("web", t.height - t.flange_thickness);
                              return mesh_blocks(t_section_blocks(t), m.order());
                            });
                          });
  }
  {
    Schema s;
    s.required("flange_width", ParamType::real, "width of both flanges including the web (along x)").with_unit(kLength).positive();
    s.required("flange_thickness", ParamType::real, "thickness of each flange (along z)").with_unit(kLength).positive();
    s.required("web_thickness", ParamType::real, "thickness of the web (along x)").with_unit(kLength).positive();
    s.required("height", ParamType::real, "overall height (along z)").with_unit(kLength).positive();
    add_mesh(s,
             {{"flange", 2, "cells along each flange outstand, beyond the web"},
              {"web_thickness", 1, "cells across the web's thickness"},
              {"flange_thickness", 1, "cells through each flange's thickness"},
              {"web", 4, "cells along the web's clear height"}},
             false);
    add_offset(s);
    reg.add_type<Section>(Kind::section, "c_section",
                          "channel, web back at x = 0, flanges towards +x, z symmetric; parts top_/bottom_flange_corner, "
                          "top_/bottom_flange_outstand, web; groups top_flange, bottom_flange, flanges",
                          s, [](const ParamSet& p, BuildContext&) {
                            return build(p, [&] {
                              MeshSettings m(p);
                              CSectionSpec c{real(p, "flange_width"), real(p, "flange_thickness"), real(p, "web_thickness"),
                                             real(p, "height")};
                              c.flange_divisions = m.count("flange", c.flange_width - c.web_thickness);
                              c.web_thickness_divisions = m.count("web_thickness", c.web_thickness);
                              c.flange_thickness_divisions = m.count("flange_thickness", c.flange_thickness);
                              c.web_divisions = m.count("web", c.height - 2 * c.flange_thickness);
                              return mesh_blocks(c_section_blocks(c), m.order());
                            });
                          });
  }
  {
    Schema s;
    s.required("width", ParamType::real, "outer width: the horizontal leg runs from x = 0 to width").with_unit(kLength).positive();
    s.required("height", ParamType::real, "outer height: the vertical leg runs from z = 0 to height").with_unit(kLength).positive();
    s.required("thickness", ParamType::real, "thickness of both legs").with_unit(kLength).positive();
    add_mesh(s,
             {{"horizontal_leg", 4, "cells along the horizontal leg beyond the corner"},
              {"vertical_leg", 4, "cells along the vertical leg beyond the corner"},
              {"thickness", 1, "cells through the thickness"}},
             false);
    add_offset(s);
    reg.add_type<Section>(Kind::section, "l_section",
                          "angle, corner at the origin, legs along +x and +z; parts corner, horizontal_leg, vertical_leg", s,
                          [](const ParamSet& p, BuildContext&) {
                            return build(p, [&] {
                              MeshSettings m(p);
                              LSectionSpec l{real(p, "width"), real(p, "height"), real(p, "thickness")};
                              l.horizontal_divisions = m.count("horizontal_leg", l.width - l.thickness);
                              l.vertical_divisions = m.count("vertical_leg", l.height - l.thickness);
                              l.thickness_divisions = m.count("thickness", l.thickness);
                              return mesh_blocks(l_section_blocks(l), m.order());
                            });
                          });
  }
  {
    Schema s;
    s.required("width", ParamType::real, "outer width (along x)").with_unit(kLength).positive();
    s.required("height", ParamType::real, "outer height (along z)").with_unit(kLength).positive();
    s.required("flange_thickness", ParamType::real, "thickness of the top and bottom walls").with_unit(kLength).positive();
    s.required("web_thickness", ParamType::real, "thickness of the side walls").with_unit(kLength).positive();
    add_mesh(s,
             {{"width", 4, "cells across the clear width between the webs"},
              {"height", 4, "cells along the clear height between the flanges"},
              {"flange_thickness", 1, "cells through the top and bottom walls"},
              {"web_thickness", 1, "cells through the side walls"}},
             false);
    add_offset(s);
    reg.add_type<Section>(Kind::section, "box",
                          "rectangular tube centred at the origin; parts top_flange, bottom_flange (corners included), "
                          "left_web, right_web; groups flanges, webs",
                          s, [](const ParamSet& p, BuildContext&) {
                            return build(p, [&] {
                              MeshSettings m(p);
                              BoxSpec b{real(p, "width"), real(p, "height"), real(p, "flange_thickness"), real(p, "web_thickness")};
                              b.width_divisions = m.count("width", b.width - 2 * b.web_thickness);
                              b.height_divisions = m.count("height", b.height - 2 * b.flange_thickness);
                              b.flange_thickness_divisions = m.count("flange_thickness", b.flange_thickness);
                              b.web_thickness_divisions = m.count("web_thickness", b.web_thickness);
                              return mesh_blocks(box_blocks(b), m.order());
                            });
                          });
  }
  {
    Schema s;
    s.required("radius", ParamType::real, "radius").with_unit(kLength).positive();
    add_mesh(s,
             {{"circumferential", 16, "cells around the rim (a multiple of 4)"},
              {"radial", 2, "cells from the central square of the O-grid to the rim"}},
             false);
    add_offset(s);
    reg.add_type<Section>(Kind::section, "circle", "solid circle centred at the origin (O-grid); part: section", s,
                          [](const ParamSet& p, BuildContext&) {
                            return build(p, [&] {
                              MeshSettings m(p);
                              CircleSpec c{real(p, "radius")};
                              // From a size, count per quarter of the rim so that the total is a multiple of 4.
                              c.circumferential = m.sized("circumferential")
                                                      ? 4 * divisions_for(2 * kPi * c.radius / 4, *m.size())
                                                      : m.count("circumferential", 0);
                              c.radial = m.count("radial", 0.6 * c.radius);
                              return mesh_blocks(circle_blocks(c), m.order());
                            });
                          });
  }
  {
    Schema s;
    s.required("outer_radius", ParamType::real, "outer radius").with_unit(kLength).positive();
    s.required("inner_radius", ParamType::real, "inner radius").with_unit(kLength).positive();
    add_mesh(s, {{"circumferential", 16, "cells around (a multiple of 4)"}, {"radial", 2, "cells through the wall"}}, false);
    add_offset(s);
    reg.add_type<Section>(Kind::section, "annulus", "circular tube centred at the origin; part: section", s,
                          [](const ParamSet& p, BuildContext&) {
                            return build(p, [&] {
                              MeshSettings m(p);
                              AnnulusSpec a{real(p, "outer_radius"), real(p, "inner_radius")};
                              a.circumferential = m.sized("circumferential")
                                                      ? 4 * divisions_for(2 * kPi * a.outer_radius / 4, *m.size())
                                                      : m.count("circumferential", 0);
                              a.radial = m.count("radial", a.outer_radius - a.inner_radius);
                              return mesh_blocks(annulus_blocks(a), m.order());
                            });
                          });
  }
  {
    Schema s;
    s.required("points", ParamType::reals, "vertices as a flat list x0, z0, x1, z1, ... (either orientation)")
        .with_unit(kLength)
        .items(6, static_cast<std::size_t>(-1));
    s.optional("part", ParamType::string, std::string("section"), "name of the polygon's part");
    add_mesh(s, {}, false, "target cell size (default: the larger bounding-box side / 8)");
    add_offset(s);
    reg.add_type<Section>(Kind::section, "polygon", "simple polygon, unstructured quads; one part (default name: section)", s,
                          [](const ParamSet& p, BuildContext&) {
                            return build(p, [&] {
                              const auto& v = p.reals("points");
                              if (v.size() % 2) p.fail("points", "points must hold pairs x, z (an even count), got " + std::to_string(v.size()));
                              OutlinePart part;
                              part.name = p.string("part");
                              Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
                              for (std::size_t k = 0; k < v.size(); k += 2) {
                                part.polygon.emplace_back(v[k], v[k + 1]);
                                lo = lo.cwiseMin(part.polygon.back());
                                hi = hi.cwiseMax(part.polygon.back());
                              }
                              const ParamSet& m = p.object("mesh");
                              const double size = m.has("element_size") ? m.real("element_size") : (hi - lo).maxCoeff() / 8;
                              return mesh_outlines({part}, {}, size, order_of(p), false);
                            });
                          });
  }
  {
    auto part = std::make_shared<Schema>();
    part->required("name", ParamType::string, "part name (parts with the same name form one part)");
    part->required("shape", ParamType::choice, "outline: rectangle (x, z), polygon (points) or circle (center, radius)").choices = {
        "rectangle", "polygon", "circle"};
    part->add("x", ParamType::interval, "rectangle: [x_min, x_max]").with_unit(kLength);
    part->add("z", ParamType::interval, "rectangle: [z_min, z_max]").with_unit(kLength);
    part->add("points", ParamType::reals, "polygon: vertices as a flat list x0, z0, x1, z1, ...").with_unit(kLength);
    part->add("center", ParamType::reals, "circle: centre [x, z]").with_unit(kLength).items(2, 2);
    part->add("radius", ParamType::real, "circle: radius").with_unit(kLength).positive();
    part->optional("groups", ParamType::strings, std::vector<std::string>{}, "names of groups this part belongs to");
    Schema s;
    auto& parts = s.required("parts", ParamType::objects, "the named parts; touching parts are fused, overlapping ones rejected");
    parts.nested = part;
    parts.items(1, static_cast<std::size_t>(-1));
    add_mesh(s, {}, false, "target cell size (default: the larger bounding-box side / 8)");
    add_offset(s);
    reg.add_type<Section>(Kind::section, "union",
                          "union of named rectangles, polygons and circles (unstructured quads); parts and groups as named", s,
                          [](const ParamSet& p, BuildContext&) {
                            return build(p, [&] {
                              std::vector<OutlinePart> outlines;
                              std::map<std::string, std::vector<std::string>> groups;
                              Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
                              for (const auto& q : p.objects("parts")) {
                                OutlinePart o;
                                o.name = q->string("name");
                                const std::string& shape = q->string("shape");
                                auto need = [&](const char* key) {
                                  if (!q->has(key)) q->fail("", "part '" + o.name + "' (" + shape + ") needs '" + key + "'");
                                };
                                if (shape == "rectangle") {
                                  need("x");
                                  need("z");
                                  auto x = q->interval("x"), z = q->interval("z");
                                  if (!(x[1] > x[0])) q->fail("x", "part '" + o.name + "': x must be [min, max] with min < max");
                                  if (!(z[1] > z[0])) q->fail("z", "part '" + o.name + "': z must be [min, max] with min < max");
                                  o.polygon = {{x[0], z[0]}, {x[1], z[0]}, {x[1], z[1]}, {x[0], z[1]}};
                                } else if (shape == "polygon") {
                                  need("points");
                                  const auto& v = q->reals("points");
                                  if (v.size() % 2 || v.size() < 6)
                                    q->fail("points", "part '" + o.name + "': points must hold at least 3 pairs x, z");
                                  for (std::size_t k = 0; k < v.size(); k += 2) o.polygon.emplace_back(v[k], v[k + 1]);
                                } else {
                                  need("center");
                                  need("radius");
                                  o.center = {q->reals("center")[0], q->reals("center")[1]};
                                  o.radius = q->real("radius");
                                  lo = lo.cwiseMin(o.center - Eigen::Vector2d::Constant(o.radius));
                                  hi = hi.cwiseMax(o.center + Eigen::Vector2d::Constant(o.radius));
                                }
                                for (const auto& v : o.polygon) {
                                  lo = lo.cwiseMin(v);
                                  hi = hi.cwiseMax(v);
                                }
                                for (const auto& g : q->strings("groups")) groups[g].push_back(o.name);
                                outlines.push_back(std::move(o));
                              }
                              const ParamSet& m = p.object("mesh");
                              const double size = m.has("element_size") ? m.real("element_size") : (hi - lo).maxCoeff() / 8;
                              return mesh_outlines(outlines, groups, size, order_of(p), false);
                            });
                          });
  }
  {
    Schema s;
    s.required("file", ParamType::string, "a .geo, .step/.stp or .brep file (relative to the scene); its physical surfaces become parts");
    s.optional("default_part", ParamType::string, std::string(""),
               "part name for all surfaces when the file has no physical surfaces (empty: such a file is an error)");
    add_mesh(s, {}, false, "largest cell size (default: the file's own mesh settings)");
    add_offset(s);
    reg.add_type<Section>(Kind::section, "import",
                          "section from a gmsh .geo, STEP or BREP file in its z = 0 plane (x → x, y → z); parts = physical "
                          "surfaces",
                          s, [](const ParamSet& p, BuildContext& ctx) {
                            return build(p, [&] {
                              std::filesystem::path file = p.string("file");
                              if (file.is_relative()) file = ctx.scene_dir / file;
                              ImportOptions o;
                              o.order = order_of(p);
                              const ParamSet& m = p.object("mesh");
                              if (m.has("element_size")) o.element_size = m.real("element_size");
                              o.default_part = p.string("default_part");
                              return import_section(file, o);
                            });
                          });
  }
}

}  // namespace peribeam::sections
