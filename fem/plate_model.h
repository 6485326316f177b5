// The deal.II plate behind a deal.II-free face: point forces or top-face nodal forces in,
// top-face displacement and velocity out (the coupling's PlateBody drives it).
// deal.II-free (pimpl): including this header does not pull in deal.II or MPI.
// MPI must be initialised by the caller (every rank constructs the model and calls every
// member: they are collective). Units SI. Top face at z = 0.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "fem/plate_parameters.h"
#include "fem/ply_damage.h"
#include "fem/ranks.h"
#include <array>

namespace softimpact::fem {

class PlateSolver;

// The plate reduced to a spring and mass: the static stiffness at a point of the top face,
// (x, y) from its centre [m] (point load, deflection read on the mid-plane under it: the
// top-face point under a point force is singular in the 3D solid), and the first natural
// frequency.
struct SpringEquivalent {
  double stiffness; // [N/m]
  double frequency; // [Hz]
  double free_mass; // of the span free to move (the clamped window's, or the whole plate) [kg]
};
SpringEquivalent spring_equivalent(const PlateParameters& p, double x = 0, double y = 0);

// The plate reduced on its top face (the mode-acceleration method): a load f on the face's
// nodes moves them by sum_i shape_i q_i + G f, with q_i'' + omega_i^2 q_i = shape_i . f for the
// modes below the cut-off, and G = P K^-1 P^T - sum_i shape_i shape_i^T / omega_i^2 the
// residual flexibility of the modes above it (they answer quasi-statically). Nodes numbered as
// PlateModel::top_face_motion's.
struct TopFaceModes {
  std::vector<double> x_vertices, y_vertices; // the face's cells, as top_x_vertices()
  double mass = 0;                            // the plate's [kg]
  std::size_t nodes = 0;
  std::vector<double> omega;              // [rad/s], increasing
  std::vector<std::vector<double>> shape; // per mode, z on each node (M-orthonormal) [kg^-1/2]
  std::vector<double> flexibility;        // G(i, j) at [j * nodes + i] [m/N], symmetric
};

// The stresses of the modal rung's state on damage columns (docs/damage.md). They are linear in
// its modal coordinates q and in the load L on the face's nodes that its residual flexibility
// answers: at column c and damage depth d (damage_depths, `depths` of them),
//   sum_m q_m mode[m][c * depths + d] + sum_k L[nodes[k]] residual[k][c * depths + d],
// mode[m] the stress of mode m's shape, residual[k] that of the static answer to a unit load on
// face node nodes[k] less the kept modes' static share (the residual flexibility's column, in
// the whole plate). The transverse stresses recovered as PlateModel::damage_at's.
struct ModalStressBasis {
  std::vector<double> omega;                  // the modes' [rad/s]
  std::vector<std::vector<double>> shape;     // their top-face shapes (TopFaceModes' numbering)
  std::vector<std::array<double, 2>> columns; // (x, y) in the plate's frame [m]
  std::size_t depths = 0;
  std::vector<std::size_t> nodes;
  std::vector<std::vector<PlyStress>> mode, residual; // [Pa per unit q; Pa/N]
};

// The dynamics between two steps, for checkpoints: every dof's displacement and velocity
// [m, m/s], the modal coordinates (modal method), the time [s], the steps and the work [J].
struct PlateState {
  std::vector<double> u, v, q, q_dot;
  double time = 0, work = 0, dt = 0;
  unsigned long step = 0;
};

class PlateModel {
public:
  explicit PlateModel(const PlateParameters& parameters); // on MPI_COMM_WORLD
  explicit PlateModel(const std::string& prm_file);
  ~PlateModel();
  PlateModel(const PlateModel&) = delete;
  PlateModel& operator=(const PlateModel&) = delete;

  // Forces for the next advance(), replacing the previous ones. Each rank passes its own
  // points (possibly none); every force is counted exactly once, wherever it lies. Points are
  // projected onto the top face (z = 0); x, y outside the plate is an error.
  using Vector = std::array<double, 3>; // x, y, z
  void set_point_forces(const std::vector<Vector>& points, const std::vector<Vector>& forces);
  // One step of dt with the forces held constant. The method is the file's, or for 'auto'
  // explicit if dt <= critical_time_step() and Newmark otherwise; a change of dt restarts it.
  void advance(double dt);
  // Displacement and velocity of the top face at this rank's points (z is set to 0).
  void evaluate_top_surface(const std::vector<Vector>& points, std::vector<Vector>& displacement,
                            std::vector<Vector>& velocity) const;

  // The top face as an interface mesh (plate_solver.h): its cell vertices along x and y, nodal
  // forces along z on its Q2 nodes (the same vector on every rank), and the nodes' motion.
  const std::vector<double>& top_x_vertices() const;
  const std::vector<double>& top_y_vertices() const;
  void set_top_face_load(const std::vector<double>& fz);
  // dir/plate_NNNN.pvtu and its pieces: displacement, velocity, applied load, stress, and
  // top_pressure [Pa] given on the top-face nodes (as set_top_face_load's); returns the
  // pvtu's name. Collective.
  std::string write_vtu(const std::string& dir, unsigned int counter,
                        const std::vector<double>& top_pressure) const;
  void top_face_motion(std::vector<double>& w, std::vector<double>& w_dot) const;
  // Starts the dynamics for steps of dt with the file's method (or auto's choice, as advance()
  // would) and returns its stable step [s]: the explicit critical step, or infinity for
  // Newmark and modal.
  double start(double dt);
  const PlateParameters& parameters() const;
  // The reduction above for the modes below frequency_cutoff [Hz] (collective; one static
  // solve per free top-face node).
  TopFaceModes top_face_modes(double frequency_cutoff);

  double kinetic_energy() const;
  double strain_energy() const;
  double work_received() const; // sum over steps of force . displacement increment
  double critical_time_step();  // explicit stability limit [s]
  double time() const;
  TimeMethod method() const;       // the one start() chose
  std::string method_used() const; // and why
  double mass() const;
  unsigned long degrees_of_freedom() const; // of the whole mesh, over every rank
  // The state of the dynamics started by start(dt), and back into a model started with the
  // same dt: it then steps on bit for bit. One rank only (throws std::logic_error on more:
  // the dofs are spread over them).
  PlateState dynamic_state() const;
  void restore_dynamic_state(const PlateState& s);

  // The failure indices under the present displacement at columns (x, y) of the plate [m]:
  // each ply's stresses with the transverse ones recovered through the thickness
  // (PlateSolver::recovered_stress_at), judged by the material's criteria (ply_damage.h).
  // Every rank passes its own columns (maybe none). Collective.
  DamageMap damage_at(const std::vector<std::array<double, 2>>& columns) const;

  // The basis above for the modes below frequency_cutoff [Hz] (computed unless the model has
  // them from top_face_modes), on `columns` (every rank passes all of them) with the residual
  // answers of the top-face `nodes`: one static solve and one recovery each. The model's
  // displacement is left as it was. Collective.
  ModalStressBasis modal_stress_basis(double frequency_cutoff,
                                      const std::vector<std::array<double, 2>>& columns,
                                      const std::vector<std::size_t>& nodes);

  PlateSolver& solver() { return *solver_; }

private:
  std::unique_ptr<PlateSolver> solver_;
  std::string method_reason_;
};

} // namespace softimpact::fem
