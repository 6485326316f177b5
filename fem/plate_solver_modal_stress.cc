// The modal rung's stresses (plate_model.h, ModalStressBasis): each kept mode's and each loaded
// face node's residual answer recovered once, so that a window of the modal rung costs a sum of
// these stresses instead of a plate. The recovery is linear in the displacement, so the sum is
// the stress of the modal rung's whole-plate displacement.
#include <deal.II/lac/petsc_solver.h>

#include <stdexcept>

#include "fem/plate_solver.h"

namespace softimpact::fem {
using namespace dealii;

namespace {

// The basis keeps a column's depths one after another: c * depths + d.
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
  // The basis is read off fields set as the displacement: the model's own is put back after,
  // also when a solve or a recovery throws.
  struct Restore {
    Vector& u;
    const Vector saved;
    ~Restore() { u = saved; }
  } restore{u_, u_};
  const auto stress_of = [&](const Vector& field) {
    u_ = field;
    return flattened(damage_stresses(columns));
  };
  for (const Vector& phi : modes_) {
    b.shape.push_back(on_top_face(phi));
    b.mode.push_back(stress_of(phi));
  }
  // A unit load on each node less the kept modes' static share phi_m phi_m(j) / omega_m^2.
  SolverControl control(1, 0);
  PETScWrappers::SparseDirectMUMPS solver(control, comm_);
  solver.set_symmetric_mode(true);
  Vector x(owned_, comm_);
  for (const std::size_t j : nodes) {
    unit_load_answer(solver, j, x);
    for (std::size_t m = 0; m < modes_.size(); ++m)
      x.add(-b.shape[m][j] / (omega_[m] * omega_[m]), modes_[m]);
    b.residual.push_back(stress_of(x));
  }
  return b;
}

} // namespace softimpact::fem
