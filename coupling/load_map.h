#pragma once
// Spatio-temporal load on the target: per force window, the impulse received in rings around
// the impact axis and on a square x-y grid centred on it. Divided by the window length these
// are the window-averaged forces of section 3.3, resolved in space.
#include "coupling/target.h"
#include "dem/io.h"

#include <iosfwd>
#include <vector>

namespace softimpact::coupling {

struct LoadMapParameters {
  double centre_x = 0, centre_y = 0; // impact axis
  double ring_width = 1.0;           // r_moy
  int rings = 50;                    // the last ring also collects everything beyond
  double cell = 2.0;                 // grid cell size
  int cells_per_side = 50;           // grid covers cells_per_side * cell, centred on the axis
};

// The parameters with rings 0 / cells 0 sized to cover a bag of radius `extent` (R + e):
// rings out to 2 extent, a grid 4 extent wide.
LoadMapParameters sized_for(LoadMapParameters p, double extent);

class LoadMap {
public:
  LoadMap(const LoadMapParameters& p, double window, double dt);

  // The contacts' forces at the end of step n (t = n dt; n = 0 at the start).
  void add(long step, const std::vector<ContactRecord>& contacts);
  // One impulse (pressing the target down) at (x, y) in step `step`.
  void add_impulse(long step, double x, double y, double impulse);

  std::size_t windows() const { return ring_impulse_.size(); }
  const LoadMapParameters& parameters() const { return p_; }
  // Window-averaged force on ring r / grid cell (ix, iy) in window k.
  double ring_force(std::size_t k, int r) const { return ring_impulse_[k][r] / window_; }
  double cell_force(std::size_t k, int ix, int iy) const {
    return grid_impulse_[k][iy * p_.cells_per_side + ix] / window_;
  }
  double window_force(std::size_t k) const; // sum over the rings
  // The impulses so far, for checkpoints (coupling/run_state.cc).
  void save_state(dem::StateWriter& w) const;
  void restore_state(dem::StateReader& r);

  // rings.csv: t,ring,r_inner,r_outer,force,pressure (pressure = force / ring area).
  void write_rings_csv(std::ostream& out) const;
  // grid.csv: t,ix,iy,x,y,force (cell centres; only windows that carry load).
  void write_grid_csv(std::ostream& out) const;
  // Window k's grid for ParaView: quads on z = 0 with each cell's force and pressure, in the
  // frame's units (pressure: force / length^2), shifted by its (x0, y0).
  void write_grid_vtu(std::ostream& out, std::size_t k, const dem::VtuFrame& frame) const;

private:
  void deposit(std::size_t window, double x, double y, double impulse);
  LoadMapParameters p_;
  double window_, dt_;
  long per_window_;
  std::vector<std::vector<double>> ring_impulse_, grid_impulse_;
  std::vector<double> carried_; // x, y, impulse of an edge's halves that belong to the next window
};

} // namespace softimpact::coupling
