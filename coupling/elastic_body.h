#pragma once
// The structure behind a deformable target, as the exchange sees it: its top face as an
// interface mesh, a step under nodal loads held constant over the step, and the motion of the
// face's nodes. SI units; the face's coordinates are measured from the impact point (the bag
// falls on x = y = 0). The plate (fem/) and the spring-mass plane implement it.
#include "coupling/interface_mesh.h"
#include "dem/state_stream.h"

#include <array>
#include <string>
#include <vector>

namespace softimpact::coupling {

// A grain's contact on the face: where [m, from the impact point] and its stiffness [N/m].
struct FaceContact {
  double x, y, stiffness;
};

class ElasticBody {
public:
  virtual ~ElasticBody() = default;
  virtual std::string name() const = 0;
  virtual const InterfaceMesh& interface() const = 0; // [m]
  // One step of dt [s] under nodal forces along z [N], one per interface node, held constant
  // over the step (the impulse of the step divided by dt: momentum is handed over exactly).
  virtual void advance(double dt, const std::vector<double>& nodal_force) = 0;
  // Displacement [m] and velocity [m/s] along z of the interface nodes, now.
  virtual void surface(std::vector<double>& w, std::vector<double>& w_dot) const = 0;
  virtual double kinetic_energy() const = 0; // [J]
  virtual double strain_energy() const = 0;  // [J]
  virtual double work_received() const = 0;  // sum of load . displacement increment [J]
  // What the body's own model lost [J] (the work it received that is neither kinetic nor
  // strain energy): none for a body without loss.
  virtual double dissipated_energy() const { return 0.0; }
  // A face that answers within its step without inertia (coupling/exchange_stability.h) is
  // given the grains' contacts of the step before it advances; others ignore them.
  virtual bool answers_within_a_step() const { return false; }
  virtual void take_face_contacts(const std::vector<FaceContact>& /*contacts*/) {}
  // One line on how the exchange went with the body, after a run (empty: nothing to say).
  virtual std::string exchange_note() const { return ""; }
  // Largest stable step of its integrator [s]; infinity when unconditionally stable.
  virtual double stable_step() const = 0;
  virtual double mass() const = 0; // [kg]
  // The impact point in the body's own frame [m] (its files' coordinates).
  virtual std::array<double, 2> face_origin() const { return {{0.0, 0.0}}; }
  // Writes the body's state for ParaView into dir (with the pressure on the interface nodes
  // [Pa] as a field) and returns the file's name relative to dir; empty: a body with no mesh
  // to show. Collective under MPI.
  virtual std::string write_vtu(const std::string& /*dir*/, unsigned int /*counter*/,
                                const std::vector<double>& /*face_pressure*/) const {
    return "";
  }
  // Checkpoints (coupling/run_state.cc): whether the body can save its state between its
  // steps, and that state, as bits.
  virtual bool can_checkpoint() const { return false; }
  virtual void save_state(dem::StateWriter& /*w*/) const {}
  virtual void restore_state(dem::StateReader& /*r*/) {}
};

} // namespace softimpact::coupling
