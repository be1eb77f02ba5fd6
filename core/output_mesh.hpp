#pragma once
/// The solid a body shows in result files and figures (.vtu, PNG): reference geometry only. Field
/// values are not part of it: outputs evaluate Body::sample at its points, so a body describes its
/// shape once and every output (files, figures, re-rendering) gets the same values from one place.
#include <vector>

#include "core/types.hpp"

namespace peribeam {

/// Cells of a body's reconstructed solid in VTK's conventions (plain data; core never includes VTK).
struct OutputMesh {
  /// VTK cell type ids used by bodies (values of VTK's VTKCellType).
  static constexpr int hexahedron = 12;               ///< 8 points
  static constexpr int triquadratic_hexahedron = 29;  ///< 27 points
  std::vector<Vec3> points;                           ///< reference positions (length), inside the body's material
  std::vector<int> cell_types;                        ///< one VTK cell type id per cell
  std::vector<std::vector<long>> cells;               ///< point ids of each cell in VTK point order
  /// Points along the body's axis for line data (e.g. the section centroid at increasing y); empty
  /// when the body has no axis. A point may lie outside the material (a box section's centroid).
  std::vector<Vec3> axis;
};

}  // namespace peribeam
