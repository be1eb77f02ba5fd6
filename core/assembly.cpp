#include "core/assembly.hpp"

#include <algorithm>
#include <stdexcept>

namespace peribeam {

SystemAssembler::SystemAssembler(const DofMap& dofs, AssembledOperator op) : dofs_(dofs), op_(op) {}

void SystemAssembler::build_pattern(bool show_progress) {
  // Cache element connectivity in global node numbers.
  elem_ptr_.assign(1, 0);
  elem_nodes_.clear();
  elem_body_.clear();
  std::vector<std::size_t> local;
  for (const Body* b : dofs_.bodies()) {
    const std::size_t off = dofs_.node_offset(*b);
    const std::size_t count = op_ == AssembledOperator::stiffness        ? b->element_count()
                              : op_ == AssembledOperator::preconditioner ? b->preconditioner_element_count()
                                                                         : b->mass_element_count();
    for (std::size_t e = 0; e < count; ++e) {
      if (op_ == AssembledOperator::stiffness) b->element_nodes(e, local);
      else if (op_ == AssembledOperator::preconditioner) b->preconditioner_element_nodes(e, local);
      else b->mass_element_nodes(e, local);
      for (std::size_t n : local) {
        if (n >= b->node_count()) throw std::logic_error("body '" + b->name() + "': element node out of range");
        elem_nodes_.push_back(off + n);
      }
      elem_ptr_.push_back(elem_nodes_.size());
      elem_body_.emplace_back(b, e);
    }
  }
  const std::size_t n_nodes = dofs_.total_dofs() / 3;
  const std::size_t n_elems = elem_body_.size();

  // Node -> elements (CSR).
  std::vector<std::size_t> ne_ptr(n_nodes + 1, 0), ne(elem_nodes_.size());
  for (std::size_t g : elem_nodes_) ++ne_ptr[g + 1];
  for (std::size_t k = 0; k < n_nodes; ++k) ne_ptr[k + 1] += ne_ptr[k];
  {
    std::vector<std::size_t> fillp(ne_ptr.begin(), ne_ptr.end() - 1);
    for (std::size_t e = 0; e < n_elems; ++e)
      for (std::size_t k = elem_ptr_[e]; k < elem_ptr_[e + 1]; ++k) ne[fillp[elem_nodes_[k]]++] = e;
  }

  // Upper neighbours (i <= j) of every node, sorted: the block pattern of column j.
  std::vector<std::vector<std::size_t>> nbr(n_nodes);
  Progress progress("pattern", n_nodes, show_progress);
#pragma omp parallel
  {
    std::vector<std::size_t> mark(n_nodes, static_cast<std::size_t>(-1));
#pragma omp for schedule(dynamic, 256)
    for (std::size_t j = 0; j < n_nodes; ++j) {
      auto& out = nbr[j];
      for (std::size_t k = ne_ptr[j]; k < ne_ptr[j + 1]; ++k) {
        const std::size_t e = ne[k];
        for (std::size_t m = elem_ptr_[e]; m < elem_ptr_[e + 1]; ++m) {
          const std::size_t i = elem_nodes_[m];
          if (i <= j && mark[i] != j) {
            mark[i] = j;
            out.push_back(i);
          }
        }
      }
      std::sort(out.begin(), out.end());
      progress.tick();
    }
  }
  progress.done();

  // Scalar pattern: column c = eq(3j+cj); rows eq(3i+ci) of upper neighbours (ci <= cj on i == j).
  const std::size_t n = dofs_.free_count();
  std::vector<SparseIndex> outer(n + 1, 0);
  auto column_rows = [&](std::size_t j, int cj, auto&& emit) {
    for (std::size_t i : nbr[j])
      for (int ci = 0; ci < 3; ++ci) {
        if (i == j && ci > cj) break;
        const long r = dofs_.equation(3 * i + ci);
        if (r >= 0) emit(r);
      }
  };
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t j = 0; j < n_nodes; ++j)
    for (int cj = 0; cj < 3; ++cj) {
      const long c = dofs_.equation(3 * j + cj);
      if (c < 0) continue;
      SparseIndex count = 0;
      column_rows(j, cj, [&](long) { ++count; });
      outer[c + 1] = count;
    }
  for (std::size_t c = 0; c < n; ++c) outer[c + 1] += outer[c];

  k_ = SparseMatrix(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  k_.makeCompressed();
  k_.resizeNonZeros(outer[n]);
  std::copy(outer.begin(), outer.end(), k_.outerIndexPtr());
  SparseIndex* inner = k_.innerIndexPtr();
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t j = 0; j < n_nodes; ++j)
    for (int cj = 0; cj < 3; ++cj) {
      const long c = dofs_.equation(3 * j + cj);
      if (c < 0) continue;
      SparseIndex p = outer[c];
      column_rows(j, cj, [&](long r) { inner[p++] = r; });
    }
  std::fill(k_.valuePtr(), k_.valuePtr() + k_.nonZeros(), 0.0);
}

void SystemAssembler::fill(bool show_progress) {
  Eigen::VectorXd unused = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dofs_.free_count()));
  fill(unused, show_progress);
}

void SystemAssembler::fill(Eigen::VectorXd& rhs, bool show_progress) {
  if (k_.rows() != static_cast<Eigen::Index>(dofs_.free_count()))
    throw std::logic_error("SystemAssembler::fill before build_pattern");
  std::fill(k_.valuePtr(), k_.valuePtr() + k_.nonZeros(), 0.0);
  const bool lift = dofs_.has_nonzero_fixed();
  const std::size_t n_elems = elem_body_.size();
  Progress progress("assembly", n_elems, show_progress);
#pragma omp parallel
  {
    Eigen::MatrixXd ke;
#pragma omp for schedule(dynamic, 16)
    for (std::size_t e = 0; e < n_elems; ++e) {
      const auto [body, local_e] = elem_body_[e];
      if (op_ == AssembledOperator::stiffness) body->element_matrix(local_e, ke);
      else if (op_ == AssembledOperator::preconditioner) body->preconditioner_element_matrix(local_e, ke);
      else body->mass_element_matrix(local_e, ke);
      add_element(e, ke, 1.0, rhs, lift);
      progress.tick();
    }
  }
  progress.done();
}

void SystemAssembler::add_element(std::size_t e, const Eigen::MatrixXd& ke, double scale, Eigen::VectorXd& rhs, bool lift) {
  const SparseIndex* outer = k_.outerIndexPtr();
  const SparseIndex* inner = k_.innerIndexPtr();
  double* values = k_.valuePtr();
  const std::size_t* nodes = elem_nodes_.data() + elem_ptr_[e];
  const std::size_t nn = elem_ptr_[e + 1] - elem_ptr_[e];
  for (std::size_t b = 0; b < nn; ++b) {
    const std::size_t gb = nodes[b];
    long cols[3];
    long ref = -1;
    for (int cb = 0; cb < 3; ++cb) {
      cols[cb] = dofs_.equation(3 * gb + cb);
      if (ref < 0 && cols[cb] >= 0) ref = cols[cb];
    }
    if (ref < 0) continue;
    // The rows of a node ga <= gb sit at the same offset in each of gb's three columns (the rows
    // above the diagonal node are identical, and the diagonal node comes last): one search serves all.
    const SparseIndex* first = inner + outer[ref];
    const SparseIndex* last = inner + outer[ref + 1];
    for (std::size_t a = 0; a < nn; ++a) {
      const std::size_t ga = nodes[a];
      if (ga > gb) continue;
      long first_row = -1;
      for (int ca = 0; ca < 3 && first_row < 0; ++ca) first_row = dofs_.equation(3 * ga + ca);
      if (first_row < 0) continue;
      const SparseIndex rel = std::lower_bound(first, last, first_row) - first;
      for (int cb = 0; cb < 3; ++cb) {
        const long col = cols[cb];
        if (col < 0) continue;
        SparseIndex pos = outer[col] + rel;
        for (int ca = 0; ca < 3; ++ca) {
          if (ga == gb && ca > cb) break;
          if (dofs_.equation(3 * ga + ca) < 0) continue;
          const double v = scale * ke(3 * a + ca, 3 * b + cb);
#pragma omp atomic
          values[pos] += v;
          ++pos;
        }
      }
    }
  }
  if (lift) {
    for (std::size_t b = 0; b < nn; ++b)
      for (int cb = 0; cb < 3; ++cb) {
        const std::size_t gq = 3 * nodes[b] + cb;
        if (dofs_.equation(gq) >= 0) continue;
        const double uq = dofs_.fixed_value(gq);
        if (uq == 0) continue;
        for (std::size_t a = 0; a < nn; ++a)
          for (int ca = 0; ca < 3; ++ca) {
            const long r = dofs_.equation(3 * nodes[a] + ca);
            if (r < 0) continue;
            const double v = scale * ke(3 * a + ca, 3 * b + cb) * uq;
#pragma omp atomic
            rhs[r] -= v;
          }
      }
  }
}

void SystemAssembler::update(const Body& body, std::span<const std::size_t> elements, double sign, Eigen::VectorXd& rhs) {
  if (op_ != AssembledOperator::stiffness) throw std::logic_error("SystemAssembler::update assembles the stiffness only");
  const auto first = std::find_if(elem_body_.begin(), elem_body_.end(), [&](const auto& eb) { return eb.first == &body; });
  if (first == elem_body_.end())
    throw std::logic_error("SystemAssembler::update: body '" + body.name() + "' has no elements");
  const std::size_t e0 = static_cast<std::size_t>(first - elem_body_.begin());
  const bool lift = dofs_.has_nonzero_fixed();
  const long ne = static_cast<long>(elements.size());
  // A few elements (a bond or two broke) are not worth waking the threads for.
#pragma omp parallel if (ne > 64)
  {
    Eigen::MatrixXd ke;
#pragma omp for schedule(dynamic, 4)
    for (long k = 0; k < ne; ++k) {
      const std::size_t local_e = elements[static_cast<std::size_t>(k)];
      body.element_matrix(local_e, ke);
      add_element(e0 + local_e, ke, sign, rhs, lift);
    }
  }
}

Eigen::VectorXd internal_force(const Body& body, const Eigen::VectorXd& u) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(body.dof_count());
  std::vector<std::size_t> nodes;
  Eigen::MatrixXd ke;
  Eigen::VectorXd ue, fe;
  for (std::size_t e = 0; e < body.element_count(); ++e) {
    body.element_nodes(e, nodes);
    body.element_matrix(e, ke);
    ue.resize(3 * nodes.size());
    for (std::size_t a = 0; a < nodes.size(); ++a)
      for (int c = 0; c < 3; ++c) ue[3 * a + c] = u[3 * nodes[a] + c];
    fe = ke * ue;
    for (std::size_t a = 0; a < nodes.size(); ++a)
      for (int c = 0; c < 3; ++c) f[3 * nodes[a] + c] += fe[3 * a + c];
  }
  return f;
}

}  // namespace peribeam
