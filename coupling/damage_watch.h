#pragma once
// What an impact does to its plate, force window by force window (docs/damage.md): at the end
// of every window the failure indices through the plate's thickness under and around the bag,
// each mode's nearest approach to onset with its place, and when each mode first reaches it.
// Plain C++: the plate's library provides the watch (coupling/plate_damage.h) through
// BuiltTarget::watch_damage; a target without ply stresses has none.
#include "dem/state_stream.h"

#include <cstddef>
#include <string>
#include <vector>

namespace softimpact::coupling {

class DamageWatch {
public:
  virtual ~DamageWatch() = default;
  // At the end of force window k, t [s] from the start of the run. Collective under MPI.
  virtual void take(std::size_t window, double t) = 0;
  // <prefix>damage.csv, <prefix>onset.csv and <prefix>damage_map.csv (the envelope of every
  // ply's index on every column) into dir, each window with its mean force on the
  // plate [N] (window_force[k], from the run's windows).
  virtual void write(const std::string& dir, const std::string& prefix,
                     const std::vector<double>& window_force) const = 0;
  // The latest window's indices and their envelope so far, for ParaView: dir/plies (a
  // hexahedron per ply of each column's cell) and dir/interfaces (a quadrilateral per ply
  // interface, where the plate has any); returns the names written. Nothing before a window
  // is taken.
  virtual std::vector<std::string> write_vtu(const std::string& dir, const std::string& plies,
                                             const std::string& interfaces) const = 0;
  // A few lines for the terminal and the report: each mode's onset, or how far from it.
  virtual std::string summary(const std::vector<double>& window_force) const = 0;
  // Checkpoints: the windows taken so far.
  virtual void save_state(dem::StateWriter& w) const = 0;
  virtual void restore_state(dem::StateReader& r) = 0;
};

} // namespace softimpact::coupling
