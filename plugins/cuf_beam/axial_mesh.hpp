#pragma once
/// The beam's elements along its axis (docs/cuf_beam.md, "Axial meshes"): equal lengths (the
/// default), or the boundaries of a graded axis or of explicit nodes.
#include <vector>

namespace peribeam::cuf {

struct BeamOptions;

/// Element boundaries y_0 < … < y_E along the axis, and the beam nodes of elements of order p.
/// Equal elements use the arithmetic the beam has always used (y = from + e·le), so that a uniform
/// axis gives the same numbers whichever way it is built.
class AxialMesh {
 public:
  /// The axis of `o`: o.element_ends when given (from and to are its first and last entries), else
  /// o.elements equal elements. Throws InputError for fewer than two or non-increasing ends.
  explicit AxialMesh(const BeamOptions& o);

  /// Number of elements E.
  int elements() const { return elements_; }
  /// True for equal elements.
  bool uniform() const { return ends_.empty(); }
  /// y of element e's first end (length).
  double start(int e) const { return uniform() ? from_ + e * le_ : ends_[e]; }
  /// y of element e's second end: start(e) + length(e) for equal elements, else the boundary itself.
  double end(int e) const { return uniform() ? from_ + e * le_ + le_ : ends_[e + 1]; }
  /// Length of element e.
  double length(int e) const { return uniform() ? le_ : ends_[e + 1] - ends_[e]; }
  /// y of beam node i (node p·e + j is the j-th of element e's p + 1 equally spaced nodes).
  double node_y(int i) const;
  /// y of point a of `per_element` equal intervals per element (output meshes, i = a / per_element).
  double point_y(int a, int per_element) const;
  /// The element whose span holds y (the nearest one for y outside the axis).
  int element_near(double y) const;
  /// Index k of the boundary y_k within `tol` of y, or -1.
  int boundary_at(double y, double tol) const;
  /// Smallest and largest element length.
  double min_length() const;
  double max_length() const;

 private:
  double from_, to_, le_;
  int elements_, order_;
  std::vector<double> ends_;  ///< empty for equal elements
};

/// Boundaries of a graded axis [from, to] of `elements` elements (docs/cuf_beam.md): the axis is cut
/// at every point of `breaks` (span ends that must be element boundaries; inside (from, to)), each
/// piece gets elements in proportion to its length (at least one; D'Hondt rounding), and within a
/// piece the element lengths grow geometrically away from each of its ends that is in `targets`,
/// the largest `ratio` times the smallest (ratio = 1: equal lengths per piece). `targets` ⊂ breaks ∪
/// {from, to}. Throws InputError when there are fewer elements than pieces.
std::vector<double> graded_element_ends(double from, double to, int elements, double ratio, std::vector<double> breaks,
                                        const std::vector<double>& targets);

}  // namespace peribeam::cuf
