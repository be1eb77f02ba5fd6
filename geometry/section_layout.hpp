#pragma once
/// What the section shape catalogue (section_shapes.hpp) hands the mesher (section_gmsh.hpp): plain
/// geometry in the section plane (x, z), in the scene's length unit — quadrilateral blocks for
/// structured meshes, named outlines for unstructured ones — and the error both report.
#include <Eigen/Core>
#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"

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

// ---- unstructured sections: named outlines fused by OpenCASCADE ----------------------------------

/// One named part of a union: a polygon (vertices in either orientation) or a circle (radius > 0).
struct OutlinePart {
  std::string name;
  std::vector<Eigen::Vector2d> polygon;  ///< vertices (x, z), at least 3, when a polygon
  Eigen::Vector2d center{0, 0};          ///< circle centre (x, z)
  double radius = 0;                     ///< circle radius (length); 0 = a polygon
};

// ---- checks shared by the catalogue and the mesher -------------------------------------------------

/// v as a stream prints it, for messages.
std::string number_text(double v);
/// Throws SectionInputError at `key` ("<what> must be positive, got v") unless v is positive and finite.
void require_positive(double v, const std::string& key, const std::string& what);

}  // namespace peribeam
