#pragma once
// The paper's "macroscopic" contact force (section 3.3): over windows of length T, the
// impulse the target received in (t_(k-1), t_k], divided by T, with t_k = k T from the start
// of the run. Step n (time n dt) contributes the impulse dt F_n; summed this way the windows
// add up exactly to the momentum the target gave the impactor (velocity Verlet's trapezoid,
// with no force at the first and last step).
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

// Window of step n >= 1: the k with (k-1) T < n dt <= k T, counted from 0.
inline long window_of_step(long step, long per_window) {
  return (step - 1) / per_window;
}

class WindowAverage {
public:
  WindowAverage(double window, double dt)
      : window_(window), dt_(dt), per_window_(steps_per_window(window, dt)) {}

  void add(long step, double force) {
    const long k = window_of_step(step, per_window_);
    if (static_cast<long>(impulse_.size()) <= k)
      impulse_.resize(k + 1, 0.0);
    impulse_[k] += dt_ * force;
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
};

} // namespace softimpact::coupling
