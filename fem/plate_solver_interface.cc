// The top face as the coupling's interface mesh: its Q2 nodes, their z dofs, nodal loads in
// and nodal motion out. The exchange maps points to these nodes on its side (coupling/), once
// per step, instead of a RemotePointEvaluation per step here.
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/lac/petsc_solver.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "fem/local_values.h"
#include "fem/plate_solver.h"

namespace softimpact::fem {
using namespace dealii;

namespace {
// Index of the node coordinate nearest x on a row of vertices and midpoints.
unsigned int node_index(const std::vector<double>& v, double x) {
  unsigned int best = 0;
  double gap = INFINITY;
  for (unsigned int k = 0; k + 1 < 2 * v.size(); ++k) {
    const double c = k % 2 == 0 ? v[k / 2] : 0.5 * (v[k / 2] + v[k / 2 + 1]);
    if (std::abs(c - x) < gap) {
      gap = std::abs(c - x);
      best = k;
    }
  }
  if (gap > 1e-9 * (v.back() - v.front()))
    throw std::logic_error("top face: a support point is not on the face's Q2 grid");
  return best;
}
} // namespace

void PlateSolver::index_top_face() {
  std::map<types::global_dof_index, Point3> support;
  DoFTools::map_dofs_to_support_points(mapping_, dof_handler_, support);
  const IndexSet z_dofs =
      DoFTools::extract_dofs(dof_handler_, fe_.component_mask(FEValuesExtractors::Scalar(2)));
  const unsigned int nx = 2 * (top_xv_.size() - 1) + 1;
  const double tol = 1e-9 * prm_.thickness;
  top_dofs_.clear();
  top_entries_.clear();
  top_nodes_.clear();
  for (const auto& [dof, p] : support) {
    if (!owned_.is_element(dof) || !z_dofs.is_element(dof) || std::abs(p[2]) > tol)
      continue;
    top_dofs_.push_back(dof);
    top_entries_.push_back(owned_.index_within_set(dof));
    top_nodes_.push_back(node_index(top_yv_, p[1]) * nx + node_index(top_xv_, p[0]));
  }
}

std::size_t PlateSolver::top_face_nodes() const {
  return (2 * top_xv_.size() - 1) * (2 * top_yv_.size() - 1);
}

void PlateSolver::set_top_face_load(const std::vector<double>& fz) {
  if (fz.size() != top_face_nodes())
    throw std::invalid_argument("set_top_face_load: one force per top-face node is needed");
  point_load_ = 0; // sized at setup: no vector is made per step
  LocalValues load(point_load_);
  for (std::size_t k = 0; k < top_entries_.size(); ++k)
    load[top_entries_[k]] = fz[top_nodes_[k]];
}

std::vector<double> PlateSolver::on_top_face(const Vector& x) const {
  std::vector<double> mine(top_face_nodes(), 0.0), all(top_face_nodes());
  {
    const ConstLocalValues values(x);
    for (std::size_t k = 0; k < top_entries_.size(); ++k)
      mine[top_nodes_[k]] = values[top_entries_[k]];
  }
  if (Utilities::MPI::n_mpi_processes(comm_) == 1)
    return mine;
  // Each dof is owned by one rank: the sum puts every node's value on every rank.
  Utilities::MPI::sum(mine, comm_, all);
  return all;
}

void PlateSolver::top_face_motion(std::vector<double>& w, std::vector<double>& w_dot) const {
  w = on_top_face(u_);
  w_dot = on_top_face(v_);
}

void PlateSolver::unit_load_answer(PETScWrappers::SparseDirectMUMPS& solver, std::size_t j,
                                   Vector& x) const {
  Vector load(owned_, comm_);
  bool free = false; // a clamped node's column of K^-1 is zero
  for (std::size_t k = 0; k < top_dofs_.size(); ++k)
    if (top_nodes_[k] == j && !constraints_.is_constrained(top_dofs_[k])) {
      load[top_dofs_[k]] = 1.0;
      free = true;
    }
  load.compress(VectorOperation::insert);
  x = 0;
  if (Utilities::MPI::logical_or(free, comm_))
    solver.solve(stiffness_, x, load);
}

TopFaceModes PlateSolver::top_face_modes(double f_cut) {
  compute_modes_below(f_cut);
  TopFaceModes out;
  out.x_vertices = top_xv_;
  out.y_vertices = top_yv_;
  out.mass = mass();
  const std::size_t n = out.nodes = top_face_nodes();
  out.omega = omega_;
  for (const Vector& phi : modes_)
    out.shape.push_back(on_top_face(phi));

  // Columns of K^-1 on the face: a unit load on each node, one back-substitution each.
  SolverControl control(1, 0);
  PETScWrappers::SparseDirectMUMPS solver(control, comm_);
  solver.set_symmetric_mode(true);
  Vector x(owned_, comm_);
  std::vector<double> columns(n * n, 0.0);
  for (std::size_t j = 0; j < n; ++j) {
    unit_load_answer(solver, j, x);
    for (std::size_t k = 0; k < top_dofs_.size(); ++k)
      columns[j * n + top_nodes_[k]] = x[top_dofs_[k]];
  }
  out.flexibility.resize(n * n);
  Utilities::MPI::sum(columns, comm_, out.flexibility);
  // Less the kept modes' static share: what is left is the modes above the cut-off.
  for (std::size_t m = 0; m < out.omega.size(); ++m) {
    const std::vector<double>& s = out.shape[m];
    const double c = 1.0 / (out.omega[m] * out.omega[m]);
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t i = 0; i < n; ++i)
        out.flexibility[j * n + i] -= c * s[i] * s[j];
  }
  return out;
}

} // namespace softimpact::fem
