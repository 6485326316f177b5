#pragma once
// The paper's "macroscopic" contact force (section 3.3): over windows of length T, the
// impulse the target gave the impactor in (t_(k-1), t_k], divided by T, with t_k = k T from
// the start of the run. Velocity Verlet delivers the force F_n at t_n in two halves, dt/2 in
// the step that ends at t_n and dt/2 in the next one, and a contact's event impulse inside its
// step: so a window holds dt F_n for the steps inside it, dt/2 F for each of its two edges, and
// its steps' event impulses. That is the impactor's momentum change over the window to
// round-off, which converges at second order in dt (the force at the window's end counted
// whole, as the step's, would be first order). A half that the run's last step leaves for the
// next window is never delivered, and is not counted.
#include "dem/state_stream.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace softimpact::coupling {

// Steps per window; throws unless the window is a whole number of steps.
inline long steps_per_window(double window, double dt) {
  const double q = window / dt;
  const long n = std::lround(q);
  if (n < 1 || std::abs(q - n) > 1e-9 * q)
    throw std::invalid_argument("the force window (" + std::to_string(window) +
                                ") must be a whole multiple of the time step (" +
                                std::to_string(dt) + ")");
  return n;
}

// Window of step n >= 1: the k with (k-1) T < n dt <= k T, counted from 0; step 0 (t = 0)
// opens window 0.
inline long window_of_step(long step, long per_window) {
  return step == 0 ? 0 : (step - 1) / per_window;
}

// The share of the impulse dt F of the force at the end of step n that step n's own window
// holds: half on a window's edge, where the other half goes to the next window (none at t = 0).
inline double own_share(long step, long per_window) {
  return step % per_window == 0 ? 0.5 : 1.0;
}
inline bool shares_with_next_window(long step, long per_window) {
  return step > 0 && step % per_window == 0;
}

class WindowAverage {
public:
  WindowAverage(double window, double dt)
      : window_(window), dt_(dt), per_window_(steps_per_window(window, dt)) {}

  // The target's force at the end of step n (t = n dt; n = 0 for the force at the start) and
  // the event impulses of step n.
  void add(long step, double force, double event_impulse = 0.0) {
    const long k = window_of_step(step, per_window_);
    if (static_cast<long>(impulse_.size()) <= k)
      impulse_.resize(k + 1, 0.0);
    const double own = own_share(step, per_window_) * dt_ * force;
    impulse_[k] += carried_ + own + event_impulse;
    carried_ = shares_with_next_window(step, per_window_) ? own : 0.0;
  }
  std::size_t size() const { return impulse_.size(); }
  double time(std::size_t k) const { return (k + 1) * window_; } // t_k, end of the window
  double force(std::size_t k) const { return impulse_[k] / window_; }
  double impulse(std::size_t k) const { return impulse_[k]; }
  double window() const { return window_; }
  long per_window() const { return per_window_; }
  // The impulses so far, for checkpoints (coupling/run_state.cc).
  void save_state(dem::StateWriter& w) const;
  void restore_state(dem::StateReader& r);

private:
  double window_, dt_;
  long per_window_;
  std::vector<double> impulse_;
  double carried_ = 0; // the half of an edge's impulse that belongs to the next window
};

} // namespace softimpact::coupling
