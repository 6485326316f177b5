// Point forces onto nodal loads and field values at arbitrary points, both through
// RemotePointEvaluation so that points may lie on any rank.
#include <deal.II/base/mpi_remote_point_evaluation.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/numerics/vector_tools.h>
#include <deal.II/numerics/vector_tools_evaluate.h>

#include <sstream>
#include <stdexcept>

#include "fem/plate_solver.h"

namespace softimpact::fem {
using namespace dealii;

namespace {
// Collective: throws on every rank if any rank has a point outside the plate.
void require_all_found(const Utilities::MPI::RemotePointEvaluation<dim, dim>& rpe,
                       const std::vector<Point3>& points, MPI_Comm comm, const char* what) {
  unsigned int first_missing = numbers::invalid_unsigned_int;
  for (unsigned int i = 0; i < points.size(); ++i)
    if (!rpe.point_found(i)) {
      first_missing = i;
      break;
    }
  const unsigned int missing = first_missing != numbers::invalid_unsigned_int ? 1u : 0u;
  if (Utilities::MPI::sum(missing, comm) == 0)
    return;
  std::ostringstream s;
  s << what << ": point outside the plate";
  if (missing)
    s << " (" << points[first_missing] << ")";
  throw std::runtime_error(s.str());
}
} // namespace

Vector PlateSolver::assemble_point_forces(const std::vector<Point3>& points,
                                          const std::vector<Tensor1>& forces) const {
  if (points.size() != forces.size())
    throw std::invalid_argument("assemble_point_forces: points and forces differ in number");
  // enforce_unique_mapping: a point on a shared face/edge/vertex goes to one cell only, so its
  // force is counted once (docs/plate.md).
  Utilities::MPI::RemotePointEvaluation<dim, dim> rpe(1e-8, true);
  rpe.reinit(points, triangulation_, mapping_); // collective, also with no points
  require_all_found(rpe, points, comm_, "point force");

  Vector load(owned_, comm_);
  const unsigned int n = fe_.n_dofs_per_cell();
  std::vector<types::global_dof_index> dofs(n);
  dealii::Vector<double> fe_load(n);
  std::vector<Tensor1> buffer;
  const auto scatter = [&](const ArrayView<const Tensor1>& values,
                           const Utilities::MPI::RemotePointEvaluation<dim, dim>::CellData& cd) {
    unsigned int k = 0;
    for (unsigned int c = 0; c < cd.cells.size(); ++c) {
      const typename DoFHandler<dim>::active_cell_iterator cell(&triangulation_, cd.cells[c].first,
                                                                cd.cells[c].second, &dof_handler_);
      fe_load = 0;
      // Nodal load f_i = phi_i(p) . F: Q2 shape functions sum to one and reproduce x, so the
      // total force and moment are kept exactly.
      for (unsigned int p = cd.reference_point_ptrs[c]; p < cd.reference_point_ptrs[c + 1];
           ++p, ++k)
        for (unsigned int i = 0; i < n; ++i) {
          const unsigned int comp = fe_.system_to_component_index(i).first;
          fe_load(i) +=
              fe_.shape_value_component(i, cd.reference_point_values[p], comp) * values[k][comp];
        }
      cell->get_dof_indices(dofs);
      load.add(dofs, fe_load);
    }
  };
  rpe.process_and_evaluate<Tensor1>(forces, buffer, scatter);
  load.compress(VectorOperation::add);
  return load;
}

void PlateSolver::set_point_forces(const std::vector<Point3>& points,
                                   const std::vector<Tensor1>& forces) {
  point_load_ = assemble_point_forces(points, forces);
}

Tensor1 PlateSolver::total_force(const Vector& nodal_load) const {
  Tensor1 f;
  for (unsigned int c = 0; c < dim; ++c) {
    const IndexSet comp =
        DoFTools::extract_dofs(dof_handler_, fe_.component_mask(FEValuesExtractors::Scalar(c)));
    for (const auto i : comp)
      f[c] += nodal_load[i]; // owned dofs only: each once
  }
  return Utilities::MPI::sum(f, comm_);
}

Tensor1 PlateSolver::total_moment(const Vector& nodal_load, const Point3& about) const {
  // Moment of the nodal forces at the Q2 support points: r x f, each owned dof once.
  std::map<types::global_dof_index, Point3> support;
  DoFTools::map_dofs_to_support_points(mapping_, dof_handler_, support);
  Tensor1 m;
  for (unsigned int c = 0; c < dim; ++c) {
    const IndexSet comp =
        DoFTools::extract_dofs(dof_handler_, fe_.component_mask(FEValuesExtractors::Scalar(c)));
    for (const auto i : comp) {
      Tensor1 f;
      f[c] = nodal_load[i];
      m += cross_product_3d(support.at(i) - about, f);
    }
  }
  return Utilities::MPI::sum(m, comm_);
}

Utilities::MPI::RemotePointEvaluation<dim, dim>&
PlateSolver::evaluation_cache(const std::vector<Point3>& points) const {
  // Re-initialise only when the points change (reinit is collective: all ranks decide alike).
  const unsigned int same = (eval_cache_ && points == eval_points_) ? 1u : 0u;
  if (Utilities::MPI::min(same, comm_) == 0) {
    eval_cache_ = std::make_unique<Utilities::MPI::RemotePointEvaluation<dim, dim>>(1e-8, false);
    eval_cache_->reinit(points, triangulation_, mapping_);
    eval_points_ = points;
    require_all_found(*eval_cache_, points, comm_, "evaluation");
  }
  return *eval_cache_;
}

void PlateSolver::sync_ghosts() const {
  u_ghost_ = u_;
  v_ghost_ = v_;
}

std::vector<Tensor1> PlateSolver::values_at(const Vector& ghosted,
                                            const std::vector<Point3>& points) const {
  auto& cache = evaluation_cache(points);
  return VectorTools::point_values<dim>(cache, dof_handler_, ghosted);
}

std::vector<Tensor1> PlateSolver::displacement_at(const std::vector<Point3>& points) const {
  u_ghost_ = u_;
  return values_at(u_ghost_, points);
}

std::vector<SymmetricTensor<2, dim>>
PlateSolver::stress_at(const std::vector<Point3>& points) const {
  u_ghost_ = u_;
  auto& cache = evaluation_cache(points);
  const auto gradients = VectorTools::point_gradients<dim>(cache, dof_handler_, u_ghost_);
  std::vector<SymmetricTensor<2, dim>> stress(points.size());
  for (std::size_t k = 0; k < points.size(); ++k)
    stress[k] = stiffness_at(points[k][2]) * symmetrize(gradients[k]);
  return stress;
}

std::vector<Tensor1> PlateSolver::velocity_at(const std::vector<Point3>& points) const {
  v_ghost_ = v_;
  return values_at(v_ghost_, points);
}

void PlateSolver::interpolate_displacement(const std::function<Tensor1(const Point3&)>& f) {
  struct Field : public Function<dim> {
    explicit Field(const std::function<Tensor1(const Point3&)>& g) : Function<dim>(dim), g(g) {}
    double value(const Point<dim>& p, const unsigned int c) const override { return g(p)[c]; }
    const std::function<Tensor1(const Point3&)>& g;
  } field(f);
  VectorTools::interpolate(mapping_, dof_handler_, field, u_);
  v_ = 0;
}

} // namespace softimpact::fem
