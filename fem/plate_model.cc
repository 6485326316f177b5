#include "fem/plate_model.h"

#include "fem/plate_solver.h"

#include <cmath>
#include <limits>

namespace softimpact::fem {
namespace {
using Vector = PlateModel::Vector;
std::vector<Point3> to_points(const std::vector<Vector>& p, bool on_top) {
  std::vector<Point3> out;
  out.reserve(p.size());
  for (const auto& x : p)
    out.emplace_back(x[0], x[1], on_top ? 0.0 : x[2]);
  return out;
}
std::vector<Tensor1> to_tensors(const std::vector<Vector>& f) {
  std::vector<Tensor1> out(f.size());
  for (std::size_t i = 0; i < f.size(); ++i)
    out[i] = Tensor1({f[i][0], f[i][1], f[i][2]});
  return out;
}
void to_vectors(const std::vector<Tensor1>& in, std::vector<Vector>& out) {
  out.resize(in.size());
  for (std::size_t i = 0; i < in.size(); ++i)
    out[i] = {{in[i][0], in[i][1], in[i][2]}};
}
} // namespace

SpringEquivalent spring_equivalent(const PlateParameters& p, double x, double y) {
  ensure_mpi();
  PlateSolver plate(p, MPI_COMM_WORLD);
  const double force = 1.0e3;
  const Point3 at(0.5 * p.length_x + x, 0.5 * p.length_y + y, 0.0);
  std::vector<Point3> points;
  std::vector<Tensor1> forces;
  if (process_rank() == 0) { // the ranks' loads add up
    points.push_back(at);
    Tensor1 down;
    down[2] = -force;
    forces.push_back(down);
  }
  plate.set_load_pattern(plate.assemble_point_forces(points, forces));
  plate.set_pattern_scale(1.0);
  plate.solve_static();
  const Point3 below(at[0], at[1], -0.5 * p.thickness);
  const double w = std::abs(plate.displacement_at({below})[0][2]);
  const double f1 = plate.compute_modes(1).at(0);
  const double free_share = p.support == SupportType::clamped_window
                                ? p.window_x * p.window_y / (p.length_x * p.length_y)
                                : 1.0;
  return {force / w, f1, plate.mass() * free_share};
}

PlateModel::PlateModel(const PlateParameters& parameters) {
  ensure_mpi();
  solver_ = std::make_unique<PlateSolver>(parameters, MPI_COMM_WORLD);
}
PlateModel::PlateModel(const std::string& prm_file) : PlateModel(read_plate_parameters(prm_file)) {}
PlateModel::~PlateModel() = default;

void PlateModel::set_point_forces(const std::vector<Vector>& points,
                                  const std::vector<Vector>& forces) {
  // Contact points lie on the top face up to the contact overlap: they are projected onto
  // z = 0 (a point a hair above the face would otherwise be outside the solid).
  solver_->set_point_forces(to_points(points, true), to_tensors(forces));
}

PlateState PlateModel::dynamic_state() const {
  return solver_->dynamic_state();
}

void PlateModel::restore_dynamic_state(const PlateState& s) {
  solver_->restore_dynamic_state(s);
}

void PlateModel::advance(double dt) {
  if (solver_->time_step() != dt)
    start(dt);
  solver_->advance();
}

void PlateModel::evaluate_top_surface(const std::vector<Vector>& points,
                                      std::vector<Vector>& displacement,
                                      std::vector<Vector>& velocity) const {
  const auto p = to_points(points, true);
  to_vectors(solver_->displacement_at(p), displacement);
  to_vectors(solver_->velocity_at(p), velocity);
}

const std::vector<double>& PlateModel::top_x_vertices() const {
  return solver_->top_x_vertices();
}
const std::vector<double>& PlateModel::top_y_vertices() const {
  return solver_->top_y_vertices();
}
std::string PlateModel::write_vtu(const std::string& dir, unsigned int counter,
                                  const std::vector<double>& top_pressure) const {
  return solver_->write_vtu(dir, counter, &top_pressure);
}
void PlateModel::set_top_face_load(const std::vector<double>& fz) {
  solver_->set_top_face_load(fz);
}
void PlateModel::top_face_motion(std::vector<double>& w, std::vector<double>& w_dot) const {
  solver_->top_face_motion(w, w_dot);
}
double PlateModel::start(double dt) {
  const TimeMethod asked = solver_->parameters().method;
  // Newmark and modal need no explicit critical step (a power iteration): skip it.
  const double dt_crit = asked == TimeMethod::newmark || asked == TimeMethod::modal
                             ? std::numeric_limits<double>::infinity()
                             : solver_->critical_time_step();
  const TimeMethod m = choose_time_method(solver_->parameters(), dt, dt_crit, &method_reason_);
  if (m == TimeMethod::explicit_central_difference &&
      solver_->parameters().explicit_values == StiffnessValues::single)
    method_reason_ += "; the stiffness's values in float (Transient/Explicit stiffness values)";
  solver_->start_dynamics(m, dt);
  return m == TimeMethod::explicit_central_difference ? dt_crit
                                                      : std::numeric_limits<double>::infinity();
}

TopFaceModes PlateModel::top_face_modes(double frequency_cutoff) {
  return solver_->top_face_modes(frequency_cutoff);
}

const PlateParameters& PlateModel::parameters() const {
  return solver_->parameters();
}

double PlateModel::kinetic_energy() const {
  return solver_->kinetic_energy();
}
double PlateModel::strain_energy() const {
  return solver_->strain_energy();
}
double PlateModel::work_received() const {
  return solver_->work_received();
}
double PlateModel::critical_time_step() {
  return solver_->critical_time_step();
}
double PlateModel::time() const {
  return solver_->time();
}
double PlateModel::mass() const {
  return solver_->mass();
}
unsigned long PlateModel::degrees_of_freedom() const {
  return solver_->n_dofs();
}
TimeMethod PlateModel::method() const {
  return solver_->method();
}
std::string PlateModel::method_used() const {
  return std::string(to_string(solver_->method())) + " (" + method_reason_ + ")";
}

DamageMap PlateModel::damage_at(const std::vector<std::array<double, 2>>& columns) const {
  return damage_map(solver_->parameters(), columns, solver_->damage_stresses(columns));
}

ModalStressBasis PlateModel::modal_stress_basis(double frequency_cutoff,
                                                const std::vector<std::array<double, 2>>& columns,
                                                const std::vector<std::size_t>& nodes) {
  return solver_->modal_stress_basis(frequency_cutoff, columns, nodes);
}

} // namespace softimpact::fem
