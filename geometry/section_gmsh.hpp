#pragma once
/// Cross-section meshes made by gmsh (OpenCASCADE kernel) behind a plain header: no gmsh type
/// appears here, gmsh.h is included by section_gmsh.cpp only. Coordinates are the section plane
/// (x, z) in the scene's length unit; every mesh is a conforming SectionMesh of L4/L9/L16 cells.
/// The shapes themselves (their blocks, parts and outlines) are the catalogue of section_shapes.hpp.
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "geometry/section_layout.hpp"
#include "geometry/section_mesh.hpp"
#include "geometry/section_shapes.hpp"

namespace peribeam {

// ---- structured sections: quadrilateral blocks meshed transfinitely ------------------------------

/// Meshes a block layout with gmsh (transfinite, recombined) into cells of `order` 1/2/3 (L4/L9/L16).
/// Curved edges are followed by the high-order nodes. Throws SectionInputError for a bad layout.
SectionMesh mesh_blocks(const BlockLayout& layout, int order, bool verbose = false);

/// Shortcuts: the mesh of a shape with cells of `order` (1 = L4, 2 = L9, 3 = L16).
SectionMesh mesh_rectangle(const RectangleSpec& s, int order);
SectionMesh mesh_i_section(const ISectionSpec& s, int order);
/// Rectangle width b × height h (length) with nx × nz cells of `order`, centred at the origin.
SectionMesh make_rectangle_section(double b, double h, int order, int nx, int nz);

// ---- unstructured sections: named outlines fused by OpenCASCADE, meshed by gmsh -------------------

/// Fuses the parts (OpenCASCADE fragments, so that shared boundaries get shared nodes) and meshes
/// them with quads of about `element_size` (gmsh Frontal-Delaunay, blossom full-quad recombination).
/// Parts with the same name form one part. Throws SectionInputError for overlapping parts (key
/// "parts"), degenerate outlines, or a mesh that is not all quads.
SectionMesh mesh_outlines(const std::vector<OutlinePart>& parts,
                          const std::map<std::string, std::vector<std::string>>& groups, double element_size, int order,
                          bool verbose = false);

/// How a section file is imported.
struct ImportOptions {
  int order = 2;             ///< 1 = L4, 2 = L9, 3 = L16
  double element_size = 0;   ///< > 0: largest cell size (length); 0 = the file's own settings
  std::string default_part;  ///< part name for all surfaces when the file has no physical surfaces ("" = error)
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
