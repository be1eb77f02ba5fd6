#include "plugins/cuf_beam/axial_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "plugins/cuf_beam/beam_options.hpp"

namespace peribeam::cuf {

AxialMesh::AxialMesh(const BeamOptions& o)
    : from_(o.from), to_(o.to), le_(0), elements_(o.elements), order_(o.element_order), ends_(o.element_ends) {
  if (ends_.empty()) {
    le_ = (to_ - from_) / elements_;
    return;
  }
  if (ends_.size() < 2) throw InputError("an axis given by its nodes needs at least two of them");
  for (std::size_t k = 1; k < ends_.size(); ++k)
    if (!(ends_[k] > ends_[k - 1])) {
      std::ostringstream m;
      m << "the axis nodes must increase: " << ends_[k - 1] << " is followed by " << ends_[k];
      throw InputError(m.str());
    }
  from_ = ends_.front();
  to_ = ends_.back();
  elements_ = static_cast<int>(ends_.size()) - 1;
}

double AxialMesh::node_y(int i) const {
  // The uniform formula is the one the beam always used (one division, not start + length·j/p).
  if (uniform()) return from_ + (to_ - from_) * i / (static_cast<double>(elements_) * order_);
  const int e = std::min(i / order_, elements_ - 1);
  return start(e) + length(e) * (i - e * order_) / order_;
}

double AxialMesh::point_y(int a, int per_element) const {
  if (uniform()) return from_ + a * le_ / per_element;
  const int e = std::min(a / per_element, elements_ - 1);
  return start(e) + length(e) * (a - e * per_element) / per_element;
}

int AxialMesh::element_near(double y) const {
  if (uniform()) return std::clamp(static_cast<int>(std::floor((y - from_) / le_)), 0, elements_ - 1);
  const auto it = std::upper_bound(ends_.begin(), ends_.end(), y);
  return std::clamp(static_cast<int>(it - ends_.begin()) - 1, 0, elements_ - 1);
}

int AxialMesh::boundary_at(double y, double tol) const {
  if (uniform()) {
    const double s = (y - from_) / le_;
    const bool on = std::abs(s - std::round(s)) * le_ <= tol && s > -0.5 && s < elements_ + 0.5;
    return on ? static_cast<int>(std::lround(s)) : -1;
  }
  for (int k = 0; k <= elements_; ++k)
    if (std::abs(ends_[k] - y) <= tol) return k;
  return -1;
}

double AxialMesh::min_length() const {
  double m = length(0);
  for (int e = 1; e < elements_; ++e) m = std::min(m, length(e));
  return m;
}

double AxialMesh::max_length() const {
  double m = length(0);
  for (int e = 1; e < elements_; ++e) m = std::max(m, length(e));
  return m;
}

std::vector<double> graded_element_ends(double from, double to, int elements, double ratio, std::vector<double> breaks,
                                        const std::vector<double>& targets) {
  const double tol = 1e-9 * (std::abs(from) + std::abs(to) + (to - from));
  std::vector<double> cuts{from};
  std::sort(breaks.begin(), breaks.end());
  for (double b : breaks)
    if (b > from + tol && b < to - tol && b > cuts.back() + tol) cuts.push_back(b);
  cuts.push_back(to);
  const std::size_t pieces = cuts.size() - 1;
  if (static_cast<std::size_t>(elements) < pieces)
    throw InputError("the graded axis is cut into " + std::to_string(pieces) +
                     " pieces at its span ends and grading targets, so it needs at least that many elements, not " +
                     std::to_string(elements));
  // D'Hondt: each further element goes to the piece whose elements are longest now.
  std::vector<int> n(pieces, 1);
  for (int left = elements - static_cast<int>(pieces); left > 0; --left) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < pieces; ++k)
      if ((cuts[k + 1] - cuts[k]) / n[k] > (cuts[best + 1] - cuts[best]) / n[best]) best = k;
    ++n[best];
  }
  auto is_target = [&](double y) {
    return std::any_of(targets.begin(), targets.end(), [&](double t) { return std::abs(t - y) <= tol; });
  };
  std::vector<double> ends{from};
  for (std::size_t k = 0; k < pieces; ++k) {
    const double a = cuts[k], b = cuts[k + 1];
    const bool ga = is_target(a), gb = is_target(b);
    // Exponent of element i's length: its distance, in elements, from the nearest graded end.
    std::vector<int> power(n[k], 0);
    for (int i = 0; i < n[k]; ++i) {
      const int from_a = ga ? i : n[k], from_b = gb ? n[k] - 1 - i : n[k];
      power[i] = (ga || gb) ? std::min(from_a, from_b) : 0;
    }
    const int top = *std::max_element(power.begin(), power.end());
    const double q = top > 0 ? std::pow(ratio, 1.0 / top) : 1.0;
    std::vector<double> h(n[k]);
    double sum = 0;
    for (int i = 0; i < n[k]; ++i) sum += h[i] = std::pow(q, power[i]);
    double y = a;
    for (int i = 0; i + 1 < n[k]; ++i) ends.push_back(y += (b - a) * h[i] / sum);
    ends.push_back(b);
  }
  return ends;
}

}  // namespace peribeam::cuf
