// The deal.II plate: a 3D linear-elastic solid of Q2 hexahedra on a p4est-distributed mesh with
// PETSc algebra. Internal header (includes deal.II): the coupling layer uses plate_model.h.
#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/base/tensor.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/solver_control.h>

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fem/material_tensors.h"
#include "fem/plate_model.h"
#include "fem/plate_parameters.h"

namespace dealii::Utilities::MPI {
template <int dim, int spacedim> class RemotePointEvaluation;
}
namespace dealii::PETScWrappers {
class SparseDirectMUMPS;
}

namespace softimpact::fem {

template <typename Number> class SymmetricBlockMatrix;
constexpr int dim = 3;
using Point3 = dealii::Point<dim>;
using Tensor1 = dealii::Tensor<1, dim>;
using Vector = dealii::PETScWrappers::MPI::Vector;
using Matrix = dealii::PETScWrappers::MPI::SparseMatrix;

// Boundary ids of the colourised box, plus the clamped rim of the window support.
enum BoundaryId : unsigned int {
  x_min = 0,
  x_max = 1,
  y_min = 2,
  y_max = 3,
  bottom = 4,
  top = 5,
  window_rim = 6
};

class PlateSolver {
public:
  PlateSolver(const PlateParameters& parameters, MPI_Comm communicator);
  ~PlateSolver();
  PlateSolver(const PlateSolver&) = delete;
  PlateSolver& operator=(const PlateSolver&) = delete;

  const PlateParameters& parameters() const { return prm_; }
  MPI_Comm communicator() const { return comm_; }
  dealii::types::global_dof_index n_dofs() const { return dof_handler_.n_dofs(); }
  unsigned int n_cells() const { return triangulation_.n_global_active_cells(); }
  double mass() const; // total mass from the lumped mass vector [kg]

  // ---- loads (all collective) -------------------------------------------------------------
  // Nodal load of point forces, each force handed to exactly one cell (also on faces, edges,
  // vertices and rank boundaries). Every rank passes its own points (maybe none); the loads
  // of all ranks add up. No constraints applied: the raw nodal forces.
  Vector assemble_point_forces(const std::vector<Point3>& points,
                               const std::vector<Tensor1>& forces) const;
  // Consistent nodal load of the static load of the parameter file (uniform, sinusoidal or
  // central point).
  Vector assemble_static_load() const;
  // The load of the next steps: point part + scale * pattern part (constrained entries dropped).
  void set_point_forces(const std::vector<Point3>& points, const std::vector<Tensor1>& forces);
  void set_load_pattern(const Vector& pattern);
  void set_pattern_scale(double scale) { pattern_scale_ = scale; }
  const Vector& point_load() const { return point_load_; }

  // Total force and moment about `about` of a nodal load vector (support points x forces).
  Tensor1 total_force(const Vector& nodal_load) const;
  Tensor1 total_moment(const Vector& nodal_load, const Point3& about) const;

  // ---- evaluation (collective) ------------------------------------------------------------
  // Values at this rank's points (points anywhere in the solid, typically z = 0).
  std::vector<Tensor1> displacement_at(const std::vector<Point3>& points) const;
  // The stress [Pa] in the laminate's axes at points inside the plate: the ply stiffness at
  // each point's z times the displacement's symmetric gradient (displacement-based; the
  // transverse stresses are the elements', not recovered). A point on a ply interface takes
  // the ply its z falls in: nudge it into the one wanted. Collective.
  std::vector<dealii::SymmetricTensor<2, dim>> stress_at(const std::vector<Point3>& points) const;
  // The stress [Pa] through the thickness on columns (x, y) at depths z (-h to 0, the same for
  // every column), in the laminate's axes: the in-plane components as stress_at gives them, the
  // transverse ones (xz, yz, zz) recovered by integrating the equilibrium equations up from the
  // bottom face, which carries no load (plate_solver_recovery.cc, docs/damage.md). Result
  // [column][depth]. Collective.
  std::vector<std::vector<dealii::SymmetricTensor<2, dim>>>
  recovered_stress_at(const std::vector<std::array<double, 2>>& columns,
                      const std::vector<double>& depths) const;
  std::vector<Tensor1> velocity_at(const std::vector<Point3>& points) const;
  // Sets the displacement to the interpolant of f (3 components) and the velocity to zero.
  void interpolate_displacement(const std::function<Tensor1(const Point3&)>& f);
  const Vector& displacement() const { return u_; }
  const Vector& velocity() const { return v_; }

  // ---- static -----------------------------------------------------------------------------
  // Solves K u = load (point + pattern); direct solver (MUMPS).
  void solve_static();

  // ---- dynamics ---------------------------------------------------------------------------
  // Largest stable step of the explicit scheme, 2 / omega_max, omega_max^2 from a power
  // iteration on M_lumped^-1 K (a lower bound that converges from below; see docs/plate.md).
  double critical_time_step();
  // Prepares a method for steps of dt (factorises K + 4/dt^2 M once for Newmark, computes
  // modes for modal). The explicit method refuses dt > critical step if enforce is true.
  void start_dynamics(TimeMethod method, double dt);
  TimeMethod method() const { return method_; }
  double time_step() const { return dt_; }
  // One step with the load held constant over the step (callers pass the mid-step load).
  void advance();
  double time() const { return time_; }
  unsigned int step_number() const { return step_; }

  double kinetic_energy() const;                 // 1/2 v.M v (lumped M for explicit)
  double strain_energy() const;                  // 1/2 u.K u
  double work_received() const { return work_; } // sum of load . (u_{n+1} - u_n)
  // Checkpoints (plate_model.h): the state of the started dynamics, and back (one rank).
  PlateState dynamic_state() const;
  void restore_dynamic_state(const PlateState& s);

  // ---- modes ------------------------------------------------------------------------------
  // Lowest n natural frequencies [Hz] (SLEPc Krylov-Schur, shift-invert with MUMPS); keeps
  // the M-normalised modes.
  std::vector<double> compute_modes(unsigned int n);
  // Modes below f_cut [Hz], computed in growing batches.
  std::vector<double> compute_modes_below(double f_cut);
  unsigned int n_modes() const { return static_cast<unsigned int>(modes_.size()); }

  // ---- the top face as the coupling's interface mesh ---------------------------------------
  // x and y of the top face's cell vertices, increasing (the same on every rank). Node (i, j)
  // of the face's Q2 grid (i along x over 2 cells + 1 nodes) is number j * nx + i.
  const std::vector<double>& top_x_vertices() const { return top_xv_; }
  const std::vector<double>& top_y_vertices() const { return top_yv_; }
  // Nodal forces along z on the top face's nodes (the same vector on every rank), replacing
  // the point load of the next steps.
  void set_top_face_load(const std::vector<double>& fz);
  // Displacement and velocity along z of every top-face node, on every rank (collective).
  void top_face_motion(std::vector<double>& w, std::vector<double>& w_dot) const;
  // The modes below f_cut and the residual flexibility on the top face (plate_model.h).
  TopFaceModes top_face_modes(double f_cut);

  // The modal rung's stresses on damage columns (plate_model.h; plate_solver_modal_stress.cc).
  ModalStressBasis modal_stress_basis(double f_cut,
                                      const std::vector<std::array<double, 2>>& columns,
                                      const std::vector<std::size_t>& nodes);
  // The stresses of the present displacement at damage_depths on each column, in Voigt order
  // (the in-plane ones displacement-based, the transverse ones recovered;
  // plate_solver_recovery.cc). Collective.
  std::vector<std::vector<PlyStress>>
  damage_stresses(const std::vector<std::array<double, 2>>& columns) const;

  // The benchmark of the stiffness product (plate_products.cc, built with it only) reads the
  // assembled operator.
  friend struct StiffnessProducts;

  // ---- output -----------------------------------------------------------------------------
  // Writes dir/plate_NNNN.{vtu,pvtu} (displacement, velocity, applied load, stress) and
  // returns the pvtu file name (relative to dir).
  // top_pressure: a field on the top-face nodes (as set_top_face_load's), written as the
  // vector field top_pressure along z; null: none.
  std::string write_vtu(const std::string& dir, unsigned int counter,
                        const std::vector<double>* top_pressure = nullptr) const;

  // Stiffness of the material at depth z (ply by ply).
  const Stiffness& stiffness_at(double z) const { return group_c_[group_at(z)]; }

private:
  void make_mesh();
  void setup_dofs();
  void assemble_matrices();
  unsigned int group_at(double z) const; // ply group containing depth z
  Vector effective_load() const;
  // dst = K src, through the stored upper triangle once the dynamics have started.
  void multiply_stiffness(Vector& dst, const Vector& src) const;
  // One step of each kind; each returns the load's work over it.
  double step_explicit();
  double step_implicit(); // Newmark's or the modal one
  void step_newmark(const Vector& f);
  void step_modal(const Vector& f);
  void sync_ghosts() const;
  void index_top_face();
  std::size_t top_face_nodes() const;
  // z of a vector on every top-face node, on every rank (collective).
  std::vector<double> on_top_face(const Vector& x) const;
  // x = K^-1 of a unit z load on top-face node j through `solver` (which factorises K once and
  // back-substitutes after); zero for a clamped node. Collective.
  void unit_load_answer(dealii::PETScWrappers::SparseDirectMUMPS& solver, std::size_t j,
                        Vector& x) const;
  dealii::Utilities::MPI::RemotePointEvaluation<dim, dim>&
  evaluation_cache(const std::vector<Point3>& points) const;
  std::vector<Tensor1> values_at(const Vector& ghosted, const std::vector<Point3>& points) const;

  PlateParameters prm_;
  MPI_Comm comm_;
  dealii::parallel::distributed::Triangulation<dim> triangulation_;
  dealii::FESystem<dim> fe_;
  dealii::MappingQ1<dim> mapping_;
  dealii::DoFHandler<dim> dof_handler_;
  dealii::IndexSet owned_, relevant_;
  dealii::AffineConstraints<double> constraints_;
  std::vector<Stiffness> group_c_; // per ply group (one group if isotropic), top first
  std::vector<double> group_rho_;
  std::vector<double> group_bottom_; // z of the bottom of each group
  std::vector<double> layer_z_;      // z of the element layers' faces, bottom (-h) to top (0)
  // Volume quadrature per material id (= ply group, or element layer when the plies are
  // integrated inside the elements).
  std::vector<dealii::Quadrature<dim>> cell_quadrature_;

  Matrix stiffness_, mass_;
  // K's upper triangle in 3 x 3 blocks, a third of its bytes: the stepping methods' product,
  // in double, or in float for the explicit step if Transient/Explicit stiffness values asks.
  std::unique_ptr<SymmetricBlockMatrix<double>> upper_stiffness_;
  std::unique_ptr<SymmetricBlockMatrix<float>> upper_stiffness_single_;
  Vector lumped_mass_, inverse_lumped_mass_; // inverse is 0 on constrained dofs
  Vector u_, v_, internal_force_;            // internal_force_ = K u (explicit)
  Vector point_load_, pattern_;
  double pattern_scale_ = 0.0;
  mutable Vector u_ghost_, v_ghost_;

  TimeMethod method_ = TimeMethod::automatic;
  double dt_ = 0.0, time_ = 0.0, work_ = 0.0, critical_dt_ = 0.0;
  unsigned int step_ = 0;
  Matrix newmark_matrix_;
  std::unique_ptr<dealii::PETScWrappers::SparseDirectMUMPS> newmark_solver_;
  std::unique_ptr<dealii::SolverControl> newmark_control_;
  std::unique_ptr<dealii::PETScWrappers::SparseDirectMUMPS> static_solver_; // modal correction
  std::unique_ptr<dealii::SolverControl> static_control_;
  std::vector<Vector> modes_;
  std::vector<double> omega_;
  std::vector<double> q_, qdot_;

  std::vector<double> top_xv_, top_yv_;
  // This rank's owned z dofs of the top face and their interface node numbers.
  std::vector<dealii::types::global_dof_index> top_dofs_;
  std::vector<std::size_t> top_entries_; // their places among this rank's entries
  std::vector<unsigned int> top_nodes_;

  mutable std::unique_ptr<dealii::Utilities::MPI::RemotePointEvaluation<dim, dim>> eval_cache_;
  mutable std::vector<Point3> eval_points_;
};

} // namespace softimpact::fem
