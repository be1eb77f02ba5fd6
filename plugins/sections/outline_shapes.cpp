// Section types polygon and union (unstructured quads over named outlines): options and factories.
#include <map>

#include "core/build_context.hpp"
#include "plugins/sections/section_common.hpp"

namespace peribeam::sections {

namespace {

/// The default cell size of an outline section: the larger side of its bounding box over 8.
double default_size(const std::vector<OutlinePart>& parts) {
  const auto [lo, hi] = outline_bounds(parts);
  return (hi - lo).maxCoeff() / 8;
}

struct PolygonOptions {
  std::vector<double> points;  ///< length
  std::string part = "section";
  OutlineMesh mesh;
  std::vector<double> offset{0, 0};
  template <class F>
  void fields(F& f) {
    f("points", points, "vertices as a flat list x0, z0, x1, z1, ... (either orientation)")
        .with_unit(kLength)
        .items(6, static_cast<std::size_t>(-1))
        .require();
    f("part", part, "name of the polygon's part");
    mesh_and_offset_fields(f, mesh, offset);
  }
};

std::shared_ptr<Section> make_polygon(const PolygonOptions& o, const ParamSet& p, BuildContext&) {
  return build_section(p, o.offset, [&] {
    if (o.points.size() % 2)
      p.fail("points", "points must hold pairs x, z (an even count), got " + std::to_string(o.points.size()));
    const std::vector<OutlinePart> parts{polygon_outline(o.part, o.points)};
    const double size = o.mesh.element_size ? *o.mesh.element_size : default_size(parts);
    return mesh_outlines(parts, {}, size, o.mesh.order, false);
  });
}

/// One named part of a union.
struct UnionPartOptions {
  std::string name, shape;
  std::optional<Interval> x, z;               ///< length
  std::optional<std::vector<double>> points;  ///< length
  std::optional<std::vector<double>> center;  ///< length
  std::optional<double> radius;               ///< length
  std::vector<std::string> groups;
  template <class F>
  void fields(F& f) {
    f("name", name, "part name (parts with the same name form one part)").require();
    f.choice("shape", shape, {"rectangle", "polygon", "circle"},
             "outline: rectangle (x, z), polygon (points) or circle (center, radius)")
        .require();
    f("x", x, "rectangle: [x_min, x_max]").with_unit(kLength);
    f("z", z, "rectangle: [z_min, z_max]").with_unit(kLength);
    f("points", points, "polygon: vertices as a flat list x0, z0, x1, z1, ...").with_unit(kLength);
    f("center", center, "circle: centre [x, z]").with_unit(kLength).items(2, 2);
    f("radius", radius, "circle: radius").with_unit(kLength).positive();
    f("groups", groups, "names of groups this part belongs to");
  }
  /// The outline; `q` (this part's validated parameters) locates what is missing or impossible.
  OutlinePart outline(const ParamSet& q) const {
    auto need = [&](bool given, const char* key) {
      if (!given) q.fail("", "part '" + name + "' (" + shape + ") needs '" + key + "'");
    };
    if (shape == "rectangle") {
      need(x.has_value(), "x");
      need(z.has_value(), "z");
      if (!(x->hi > x->lo)) q.fail("x", "part '" + name + "': x must be [min, max] with min < max");
      if (!(z->hi > z->lo)) q.fail("z", "part '" + name + "': z must be [min, max] with min < max");
      return rectangle_outline(name, x->lo, x->hi, z->lo, z->hi);
    }
    if (shape == "polygon") {
      need(points.has_value(), "points");
      if (points->size() % 2 || points->size() < 6)
        q.fail("points", "part '" + name + "': points must hold at least 3 pairs x, z");
      return polygon_outline(name, *points);
    }
    need(center.has_value(), "center");
    need(radius.has_value(), "radius");
    return circle_outline(name, {(*center)[0], (*center)[1]}, *radius);
  }
};

struct UnionOptions {
  std::vector<UnionPartOptions> parts;
  OutlineMesh mesh;
  std::vector<double> offset{0, 0};
  template <class F>
  void fields(F& f) {
    f("parts", parts, "the named parts; touching parts are fused, overlapping ones rejected")
        .items(1, static_cast<std::size_t>(-1))
        .require();
    mesh_and_offset_fields(f, mesh, offset);
  }
};

std::shared_ptr<Section> make_union(const UnionOptions& o, const ParamSet& p, BuildContext&) {
  return build_section(p, o.offset, [&] {
    const auto& items = p.objects("parts");  // the parts' own parameters, to locate their errors
    std::vector<OutlinePart> outlines;
    std::map<std::string, std::vector<std::string>> groups;
    for (std::size_t k = 0; k < o.parts.size(); ++k) {
      const UnionPartOptions& part = o.parts[k];
      outlines.push_back(part.outline(*items[k]));
      for (const auto& g : part.groups) groups[g].push_back(part.name);
    }
    const double size = o.mesh.element_size ? *o.mesh.element_size : default_size(outlines);
    return mesh_outlines(outlines, groups, size, o.mesh.order, false);
  });
}

}  // namespace

void register_outline_shapes(Registry& reg) {
  add_options<Section, PolygonOptions>(reg, Kind::section, "polygon",
                                       "simple polygon, unstructured quads; one part (default name: section)", make_polygon);
  add_options<Section, UnionOptions>(
      reg, Kind::section, "union",
      "union of named rectangles, polygons and circles (unstructured quads); parts and groups as named", make_union);
}

}  // namespace peribeam::sections
