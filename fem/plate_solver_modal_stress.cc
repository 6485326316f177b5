// The modal rung's stresses (plate_model.h, ModalStressBasis): each kept mode's and each loaded
// face node's residual answer recovered once, so that a window of the modal rung costs a sum of
// these stresses instead of a plate. The recovery is linear in the displacement, so the sum is
// the stress of the modal rung's whole-plate displacement.
#include <deal.II/lac/petsc_solver.h>

#include <stdexcept>

#include "fem/local_values.h"
#include "fem/plate_solver.h"

namespace softimpact::fem {
using namespace dealii;

std::vector<std::vector<PlyStress>>
PlateSolver::damage_stresses(const std::vector<std::array<double, 2>>& columns) const {
  std::vector<double> z;
  for (const DamageDepth& d : damage_depths(prm_))
    z.push_back(d.z);
  const auto t = recovered_stress_at(columns, z);
  std::vector<std::vector<PlyStress>> stress(columns.size());
  for (std::size_t c = 0; c < columns.size(); ++c)
    for (const auto& s : t[c])
      stress[c].push_back({{s[0][0], s[1][1], s[2][2], s[1][2], s[0][2], s[0][1]}});
  return stress;
}

namespace {

std::vector<PlyStress> flattened(const std::vector<std::vector<PlyStress>>& by_column) {
  std::vector<PlyStress> all;
  for (const auto& column : by_column)
    all.insert(all.end(), column.begin(), column.end());
  return all;
}

} // namespace

ModalStressBasis PlateSolver::modal_stress_basis(double f_cut,
                                                 const std::vector<std::array<double, 2>>& columns,
                                                 const std::vector<std::size_t>& nodes) {
  const std::size_t n = top_face_nodes();
  for (const std::size_t j : nodes)
    if (j >= n)
      throw std::invalid_argument("modal_stress_basis: face node " + std::to_string(j) + " of " +
                                  std::to_string(n));
  if (modes_.empty())
    compute_modes_below(f_cut);
  ModalStressBasis b;
  b.omega = omega_;
  b.columns = columns;
  b.nodes = nodes;
  b.depths = damage_depths(prm_).size();
  const Vector saved = u_;
  const auto stress_of = [&](const Vector& field) {
    u_ = field;
    return flattened(damage_stresses(columns));
  };
  for (const Vector& phi : modes_) {
    b.shape.push_back(on_top_face(phi));
    b.mode.push_back(stress_of(phi));
  }

  // A unit load on each node, one back-substitution each (a clamped node's answer is zero),
  // less the kept modes' static share phi_m phi_m(j) / omega_m^2.
  SolverControl control(1, 0);
  PETScWrappers::SparseDirectMUMPS solver(control, comm_);
  solver.set_symmetric_mode(true);
  Vector load(owned_, comm_), x(owned_, comm_);
  for (const std::size_t j : nodes) {
    load = 0;
    bool free = false;
    for (std::size_t k = 0; k < top_dofs_.size(); ++k)
      if (top_nodes_[k] == j && !constraints_.is_constrained(top_dofs_[k])) {
        load[top_dofs_[k]] = 1.0;
        free = true;
      }
    load.compress(VectorOperation::insert);
    x = 0;
    if (Utilities::MPI::logical_or(free, comm_))
      solver.solve(stiffness_, x, load);
    for (std::size_t m = 0; m < modes_.size(); ++m)
      x.add(-b.shape[m][j] / (omega_[m] * omega_[m]), modes_[m]);
    b.residual.push_back(stress_of(x));
  }
  u_ = saved;
  return b;
}

} // namespace softimpact::fem
