// The plate as a coupling target: point forces in, top-face displacement and velocity out.
// deal.II-free (pimpl): including this header does not pull in deal.II or MPI.
// MPI must be initialised by the caller (every rank constructs the model and calls every
// member: they are collective). Units SI. Top face at z = 0.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "plate_parameters.h"

namespace softimpact::fem {

class PlateSolver;

class PlateModel {
public:
  using Vec3 = std::array<double, 3>;

  explicit PlateModel(const PlateParameters& parameters); // on MPI_COMM_WORLD
  explicit PlateModel(const std::string& prm_file);
  ~PlateModel();
  PlateModel(const PlateModel&) = delete;
  PlateModel& operator=(const PlateModel&) = delete;

  // Forces for the next advance(), replacing the previous ones. Each rank passes its own
  // points (possibly none); every force is counted exactly once, wherever it lies. Points are
  // projected onto the top face (z = 0); x, y outside the plate is an error.
  void set_point_forces(const std::vector<Vec3>& points, const std::vector<Vec3>& forces);
  // One step of dt with the forces held constant. The method is the file's, or for 'auto'
  // explicit if dt <= critical_time_step() and Newmark otherwise; a change of dt restarts it.
  void advance(double dt);
  // Displacement and velocity of the top face at this rank's points (z is set to 0).
  void evaluate_top_surface(const std::vector<Vec3>& points, std::vector<Vec3>& displacement,
                            std::vector<Vec3>& velocity) const;

  double kinetic_energy() const;
  double strain_energy() const;
  double work_received() const; // sum over steps of force . displacement increment
  double critical_time_step();  // explicit stability limit [s]
  double time() const;
  std::string method_used() const; // and why
  double mass() const;

  PlateSolver& solver() { return *solver_; }

private:
  std::unique_ptr<PlateSolver> solver_;
  std::string method_reason_;
};

} // namespace softimpact::fem
