#pragma once
// The deal.II plate (fem/) as the structure behind a deformable target: its top face is the
// interface mesh, measured from the impact point (the face's centre, or a point off it).
// deal.II-free: the plate is reached through fem/plate_model.h. Every rank runs the same DEM and
// exchange (the DEM is replicated), so the nodal loads and the face's motion are the same on every
// rank.
#include "coupling/elastic_body.h"

#include <memory>

namespace softimpact::fem {
class PlateModel;
}

namespace softimpact::coupling {

// The impact point in the face's own coordinates (its vertices'), from its offset from the
// face's centre.
std::array<double, 2> impact_point_on_face(const std::vector<double>& x,
                                           const std::vector<double>& y,
                                           std::array<double, 2> impact_point);

// The plate's top face as an interface mesh measured from the impact point, from its cells'
// vertices along x and y; impact_point: from the face's centre, in the vertices' units.
InterfaceMesh centred_face(const std::vector<double>& x, const std::vector<double>& y,
                           std::array<double, 2> impact_point = {{0.0, 0.0}});

// The parts a coupled plate's step of `step` [s] is cut into so that a plate file's
// `Method = auto` steps explicitly, exchanged with the impactor at every part: with the step past
// the explicit critical step, as many as bring each part within it, up to most_step_parts
// (beyond, 1: auto's Newmark); 1 otherwise. A scene's run cuts its DEM step by as many
// (coupling::stepped_for; the body steps every `rate` of them as before), and a program that
// builds its own PlateBody should too. Newmark would be stable alone, but its modes above 1 / step
// answer a grain's force within the step without inertia, and the explicit exchange with such a
// face drifts or diverges; explicit sub-steps of the plate under one force drifted too (up to
// 1.9 % of the incident energy on the finer meshes, docs/coupling.md), where the same plate
// exchanged at every one of its steps closes. Up to most_step_parts the parts cost less than
// Newmark's solve.
constexpr long most_step_parts = 16;
long exchange_step_parts(fem::PlateModel& plate, double step);

class PlateBody final : public ElasticBody {
public:
  // dt: the body's step [s], fixed for the run (the plate's `auto` chooses its method from it:
  // explicit within the critical step, else Newmark, which the exchange warns of; a coupled run
  // cuts its step by exchange_step_parts first); impact_point: from the top face's centre [m].
  PlateBody(fem::PlateModel& plate, double dt, std::array<double, 2> impact_point = {{0.0, 0.0}});
  std::string name() const override;
  // How the plate steps, and why (the plate's method and auto's reasons).
  std::string stepping() const;
  const InterfaceMesh& interface() const override { return mesh_; }
  void advance(double dt, const std::vector<double>& nodal_force) override;
  void surface(std::vector<double>& w, std::vector<double>& w_dot) const override;
  double kinetic_energy() const override;
  double strain_energy() const override;
  double work_received() const override;
  double stable_step() const override { return stable_step_; }
  double mass() const override;
  std::array<double, 2> face_origin() const override;
  std::string write_vtu(const std::string& dir, unsigned int counter,
                        const std::vector<double>& face_pressure) const override;
  // The plate's dynamics (every dof's displacement and velocity, the modal coordinates, time,
  // steps, work), on one rank: on more, its dofs are spread over them.
  bool can_checkpoint() const override;
  void save_state(dem::StateWriter& w) const override;
  void restore_state(dem::StateReader& r) override;

private:
  fem::PlateModel& plate_;
  std::array<double, 2> impact_point_;
  InterfaceMesh mesh_;
  double stable_step_;
};

} // namespace softimpact::coupling
