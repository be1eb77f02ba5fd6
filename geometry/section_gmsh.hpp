#pragma once
/// Cross-section meshes made by gmsh (OpenCASCADE kernel) behind a plain header: no gmsh type
/// appears here, gmsh.h is included by section_gmsh.cpp only. Coordinates are the section plane
/// (x, z) in the scene's length unit; every mesh is a conforming SectionMesh of L4/L9/L16 cells.
#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "geometry/section_mesh.hpp"

namespace peribeam {

/// Bad section geometry or meshing input. key() names the offending parameter as a scene spells it,
/// dotted for nested ones ("web_thickness", "mesh.divisions.flange"; "" = the section as a whole),
/// so that the section plugin can point at the scene line.
class SectionInputError : public InputError {
 public:
  /// `key` as above; `message` without location.
  SectionInputError(std::string key, const std::string& message) : InputError(message), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

// ---- structured sections: quadrilateral blocks meshed transfinitely ------------------------------

/// One edge of a block: straight, or a circular arc (less than 180°) about `center`.
struct BlockEdge {
  bool arc = false;
  Eigen::Vector2d center{0, 0};  ///< arc centre (x, z); unused for straight edges
};

/// A four-sided patch meshed as a structured nu × nv grid of cells. Corners in counter-clockwise
/// order; edge k runs from corner k to corner k+1; edges 0 and 2 get nu cells, edges 1 and 3 nv.
struct SectionBlock {
  std::array<Eigen::Vector2d, 4> corners;
  std::array<BlockEdge, 4> edges;
  int nu = 1, nv = 1;  ///< cells along edges 0/2 and 1/3 (≥ 1)
  int part = 0;        ///< index into BlockLayout::part_names
};

/// Blocks that meet edge-to-edge (a shared edge has the same two corners and the same divisions in
/// both blocks), their part names and groups.
struct BlockLayout {
  std::vector<SectionBlock> blocks;
  std::vector<std::string> part_names;
  std::map<std::string, std::vector<int>> groups;  ///< group name -> part indices
};

/// Meshes a block layout with gmsh (transfinite, recombined) into cells of `order` 1/2/3 (L4/L9/L16).
/// Curved edges are followed by the high-order nodes. Throws SectionInputError for a bad layout.
SectionMesh mesh_blocks(const BlockLayout& layout, int order, bool verbose = false);

/// Cells for a length at a target element size: ceil(length / size), at least 1.
int divisions_for(double length, double element_size);

/// Solid rectangle, x ∈ [−width/2, width/2], z ∈ [−height/2, height/2]; one part "section".
struct RectangleSpec {
  double width = 1, height = 1;  ///< length
  int nx = 1, nz = 1;            ///< cells along x and along z
};

/// Doubly symmetric I-section centred at the origin; defaults are the seed-like I-beam of
/// DESIGN.md §8 with its 5+5+4-cell mesh (L9: 87 nodes, 14 cells, area 369).
/// Parts: top_flange_left, top_flange_middle (over the web), top_flange_right, web (clear height
/// between the flanges), bottom_flange_left/_middle/_right; groups top_flange, bottom_flange, flanges.
struct ISectionSpec {
  double flange_width = 41, flange_thickness = 3, web_thickness = 3, height = 47;  ///< length
  std::array<int, 3> flange_divisions{2, 1, 2};  ///< cells across the flange: left of, over, right of the web
  int flange_thickness_divisions = 1;            ///< cells through each flange's thickness
  int web_divisions = 4;                         ///< cells along the web's clear height
};

/// T-section: flange on top, x symmetric about 0, z ∈ [0, height] (flange top at z = height).
/// Parts: flange_left, flange_middle (over the web), flange_right, web; group flange.
struct TSectionSpec {
  double flange_width = 1, flange_thickness = 0.1, web_thickness = 0.1, height = 1;  ///< length
  std::array<int, 3> flange_divisions{2, 1, 2};  ///< cells across the flange: left of, over, right of the web
  int flange_thickness_divisions = 1;            ///< cells through the flange's thickness
  int web_divisions = 4;                         ///< cells along the web below the flange
};

/// Channel (C) section: web on the left with its back at x = 0, flanges towards +x up to
/// x = flange_width, z symmetric ∈ [−height/2, height/2].
/// Parts: top_flange_corner (over the web), top_flange_outstand, web (clear height), bottom_flange_corner,
/// bottom_flange_outstand; groups top_flange, bottom_flange, flanges.
struct CSectionSpec {
  double flange_width = 1, flange_thickness = 0.1, web_thickness = 0.1, height = 1;  ///< length
  int flange_divisions = 2;            ///< cells along each flange outstand (x ∈ [web_thickness, flange_width])
  int web_thickness_divisions = 1;     ///< cells across the web's thickness
  int flange_thickness_divisions = 1;  ///< cells through each flange's thickness
  int web_divisions = 4;               ///< cells along the web's clear height
};

/// Angle (L) section: corner at the origin, horizontal leg along +x to x = width, vertical leg along
/// +z to z = height, both `thickness` thick. Parts: corner, horizontal_leg, vertical_leg.
struct LSectionSpec {
  double width = 1, height = 1, thickness = 0.1;  ///< length
  int horizontal_divisions = 4;  ///< cells along the horizontal leg beyond the corner
  int vertical_divisions = 4;    ///< cells along the vertical leg beyond the corner
  int thickness_divisions = 1;   ///< cells through the thickness
};

/// Rectangular tube centred at the origin: outer width × height, top/bottom walls flange_thickness,
/// side walls web_thickness. Parts: top_flange and bottom_flange (full width, corners included),
/// left_web and right_web (clear height); groups flanges, webs.
struct BoxSpec {
  double width = 1, height = 1, flange_thickness = 0.1, web_thickness = 0.1;  ///< length
  int width_divisions = 4;               ///< cells across the clear width between the webs
  int height_divisions = 4;              ///< cells along the clear height between the flanges
  int flange_thickness_divisions = 1;    ///< cells through the top and bottom walls
  int web_thickness_divisions = 1;       ///< cells through the side walls
};

/// Solid circle centred at the origin as an O-grid (a central square and four curved sectors);
/// one part "section".
struct CircleSpec {
  double radius = 1;          ///< length
  int circumferential = 16;   ///< cells around the circumference (a multiple of 4)
  int radial = 2;             ///< cells from the central square to the rim
};

/// Annulus (tube) centred at the origin, four 90° sectors; one part "section".
struct AnnulusSpec {
  double outer_radius = 1, inner_radius = 0.5;  ///< length
  int circumferential = 16;  ///< cells around (a multiple of 4)
  int radial = 2;            ///< cells through the wall
};

/// Block layouts of the shapes above; throw SectionInputError (key = the spec's scene name) for
/// impossible geometry (zero or negative sizes, a web thicker than its flange, ...).
BlockLayout rectangle_blocks(const RectangleSpec& s);
BlockLayout i_section_blocks(const ISectionSpec& s);
BlockLayout t_section_blocks(const TSectionSpec& s);
BlockLayout c_section_blocks(const CSectionSpec& s);
BlockLayout l_section_blocks(const LSectionSpec& s);
BlockLayout box_blocks(const BoxSpec& s);
BlockLayout circle_blocks(const CircleSpec& s);
BlockLayout annulus_blocks(const AnnulusSpec& s);

/// Shortcuts: the mesh of a shape with cells of `order` (1 = L4, 2 = L9, 3 = L16).
SectionMesh mesh_rectangle(const RectangleSpec& s, int order);
SectionMesh mesh_i_section(const ISectionSpec& s, int order);
/// Rectangle width b × height h (length) with nx × nz cells of `order`, centred at the origin.
SectionMesh make_rectangle_section(double b, double h, int order, int nx, int nz);

// ---- unstructured sections: named outlines fused by OpenCASCADE, meshed by gmsh -------------------

/// One named part of a union: a polygon (vertices in either orientation) or a circle (radius > 0).
struct OutlinePart {
  std::string name;
  std::vector<Eigen::Vector2d> polygon;  ///< vertices (x, z), at least 3, when a polygon
  Eigen::Vector2d center{0, 0};          ///< circle centre (x, z)
  double radius = 0;                     ///< circle radius (length); 0 = a polygon
};

/// Fuses the parts (OpenCASCADE fragments, so that shared boundaries get shared nodes) and meshes
/// them with quads of about `element_size` (gmsh Frontal-Delaunay, blossom full-quad recombination).
/// Parts with the same name form one part. Throws SectionInputError for overlapping parts (key
/// "parts"), degenerate outlines, or a mesh that is not all quads.
SectionMesh mesh_outlines(const std::vector<OutlinePart>& parts, const std::map<std::string, std::vector<std::string>>& groups,
                          double element_size, int order, bool verbose = false);

/// How a section file is imported.
struct ImportOptions {
  int order = 2;               ///< 1 = L4, 2 = L9, 3 = L16
  double element_size = 0;     ///< > 0: largest cell size (length); 0 = the file's own settings
  std::string default_part;    ///< part name for all surfaces when the file has no physical surfaces ("" = error)
  bool verbose = false;
};

/// Meshes a .geo, .step/.stp or .brep file whose geometry lies in its z = 0 plane (file x → section x,
/// file y → section z). Each physical surface group becomes a part named after the group
/// ("group_<tag>" when unnamed); only grouped surfaces are kept. Throws SectionInputError (key "file")
/// for a missing or unreadable file, no physical surfaces (and no default_part), geometry off the
/// plane, or a mesh that is not all quads.
SectionMesh import_section(const std::filesystem::path& file, const ImportOptions& options);

// ---- helpers --------------------------------------------------------------------------------------

/// Moves every node by (dx, dz) (length).
void translate(SectionMesh& mesh, double dx, double dz);
/// A MeshedSection holding `mesh` and its properties (compute_properties).
std::shared_ptr<MeshedSection> make_meshed_section(SectionMesh mesh);

}  // namespace peribeam
