#include "coupling/plate_body.h"

#include "fem/plate_model.h"
#include "fem/ranks.h"

#include <cmath>
#include <sstream>

namespace softimpact::coupling {

std::array<double, 2> impact_point_on_face(const std::vector<double>& x,
                                           const std::vector<double>& y,
                                           std::array<double, 2> impact_point) {
  return {{0.5 * (x.front() + x.back()) + impact_point[0],
           0.5 * (y.front() + y.back()) + impact_point[1]}};
}

InterfaceMesh centred_face(const std::vector<double>& x, const std::vector<double>& y,
                           std::array<double, 2> impact_point) {
  const std::array<double, 2> o = impact_point_on_face(x, y, impact_point);
  return InterfaceMesh(x, y).rescaled(o[0], o[1], 1.0);
}

long exchange_step_parts(fem::PlateModel& plate, double step) {
  if (plate.parameters().method != fem::TimeMethod::automatic)
    return 1;
  const double critical = plate.critical_time_step();
  if (!(step > critical))
    return 1;
  // The margin keeps step / m within the critical step whatever the rounding of the quotient.
  const double m = std::ceil(step / critical * (1 + 1e-12));
  return m <= most_step_parts ? static_cast<long>(m) : 1;
}

PlateBody::PlateBody(fem::PlateModel& plate, double dt, std::array<double, 2> impact_point)
    : plate_(plate), impact_point_(impact_point),
      mesh_(centred_face(plate.top_x_vertices(), plate.top_y_vertices(), impact_point)),
      stable_step_(plate.start(dt)) {}

std::string PlateBody::name() const {
  return "plate";
}

std::string PlateBody::stepping() const {
  std::ostringstream o;
  if (plate_.method() == fem::TimeMethod::newmark)
    o << "warning: the exchange with Newmark's plate drifts once the grains' contacts are stiff "
         "against the face (its modes above 1 / step answer without inertia; docs/coupling.md), "
         "and the run watches its ledger; ";
  return o.str() + plate_.method_used();
}

void PlateBody::advance(double dt, const std::vector<double>& nodal_force) {
  plate_.set_top_face_load(nodal_force);
  plate_.advance(dt);
}

void PlateBody::surface(std::vector<double>& w, std::vector<double>& w_dot) const {
  plate_.top_face_motion(w, w_dot);
}

double PlateBody::kinetic_energy() const {
  return plate_.kinetic_energy();
}
double PlateBody::strain_energy() const {
  return plate_.strain_energy();
}
double PlateBody::work_received() const {
  return plate_.work_received();
}
double PlateBody::mass() const {
  return plate_.mass();
}

std::array<double, 2> PlateBody::face_origin() const {
  return impact_point_on_face(plate_.top_x_vertices(), plate_.top_y_vertices(), impact_point_);
}

std::string PlateBody::write_vtu(const std::string& dir, unsigned int counter,
                                 const std::vector<double>& face_pressure) const {
  return plate_.write_vtu(dir, counter, face_pressure);
}

bool PlateBody::can_checkpoint() const {
  return fem::process_count() == 1;
}

void PlateBody::save_state(dem::StateWriter& w) const {
  const fem::PlateState s = plate_.dynamic_state();
  w.section("plate");
  for (const std::vector<double>* v : {&s.u, &s.v, &s.q, &s.q_dot})
    w.put(*v);
  for (double x : {s.time, s.work, s.dt})
    w.put(x);
  w.put<std::uint64_t>(s.step);
}

void PlateBody::restore_state(dem::StateReader& r) {
  r.section("plate");
  fem::PlateState s;
  for (std::vector<double>* v : {&s.u, &s.v, &s.q, &s.q_dot})
    r.get(*v);
  for (double* x : {&s.time, &s.work, &s.dt})
    r.get(*x);
  s.step = r.get<std::uint64_t>();
  try {
    plate_.restore_dynamic_state(s);
  } catch (const std::exception& e) {
    throw dem::StateError(e.what());
  }
}

} // namespace softimpact::coupling
