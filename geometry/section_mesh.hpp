#pragma once
/// A meshed beam cross-section in the (x, z) plane, as the CUF beams consume it. Plain data:
/// no gmsh type appears here (gmsh stays inside geometry/section_gmsh.cpp).
#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "core/material.hpp"

namespace peribeam {

/// Area and second moments of a section, about its centroid unless stated.
struct SectionProperties {
  double area = 0;                 ///< A = ∫ dA
  Eigen::Vector2d centroid{0, 0};  ///< (x_c, z_c) = ∫ (x, z) dA / A
  double ixx = 0;                  ///< ∫ (z − z_c)² dA  (bending about the x axis)
  double izz = 0;                  ///< ∫ (x − x_c)² dA  (bending about the z axis)
  double ixz = 0;                  ///< ∫ (x − x_c)(z − z_c) dA
};

/// Quadrilateral Lagrange cells of order 1 (L4), 2 (L9) or 3 (L16) on a conforming mesh: cells that
/// share an edge share its nodes.
struct SectionMesh {
  int order = 2;                       ///< 1 = L4, 2 = L9, 3 = L16
  std::vector<Eigen::Vector2d> nodes;  ///< node coordinates (x, z)
  /// Node ids of each cell, (order+1)² of them in tensor-product order: entry i + (order+1)·j is the
  /// node at reference point (ξ_i, η_j), ξ_i = −1 + 2i/order, η_j likewise; the map (ξ, η) → (x, z)
  /// has a positive Jacobian (counter-clockwise cells).
  std::vector<std::vector<int>> cells;
  std::vector<int> cell_part;           ///< part index of every cell
  std::vector<std::string> part_names;  ///< named parts ("web", "top_flange_left", ...)
  /// Group names usable wherever a part name is (e.g. "top_flange" = its left, middle and right parts).
  std::map<std::string, std::vector<int>> groups;
  int nodes_per_cell() const { return (order + 1) * (order + 1); }
  /// Part indices named by a part or group name; empty when the name is unknown.
  std::vector<int> parts_named(const std::string& name) const;
};

/// A section made by a section plugin: its mesh and properties.
class MeshedSection : public Section {
 public:
  SectionMesh mesh;
  SectionProperties properties;
};

/// Properties integrated on the mesh (Gauss quadrature exact for the cells' geometry).
SectionProperties compute_properties(const SectionMesh& mesh);

/// A point of the section in cell coordinates.
struct CellPoint {
  int cell = -1;           ///< −1 when the point is outside every searched cell
  double xi = 0, eta = 0;  ///< reference coordinates in [−1, 1]²
};
/// Finds the cell containing p = (x, z) among `cells` (all cells when empty), by bounding boxes
/// and Newton inversion of the isoparametric map; points within tol (length) of a cell count.
CellPoint locate(const SectionMesh& mesh, const Eigen::Vector2d& p, double tol, const std::vector<int>& cells = {});
/// Position (x, z) of reference point (ξ, η) of a cell.
Eigen::Vector2d cell_point(const SectionMesh& mesh, int cell, double xi, double eta);

}  // namespace peribeam
