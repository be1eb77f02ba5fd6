#pragma once
/// Basic numeric types shared by every stage.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>

namespace peribeam {

/// A point or vector in the global frame (x, y along the beam axis, z), in scene length units.
using Vec3 = Eigen::Vector3d;
/// Voigt stress or strain [xx, yy, zz, xy, xz, yz] (engineering shear strains).
using Vec6 = Eigen::Matrix<double, 6, 1>;
/// 6x6 constitutive matrix in Voigt order.
using Mat6 = Eigen::Matrix<double, 6, 6>;
/// Index type of global sparse matrices (SuiteSparse_long).
using SparseIndex = long;
/// Global sparse matrix, compressed by columns. Symmetric matrices store the upper triangle only.
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, SparseIndex>;

}  // namespace peribeam
