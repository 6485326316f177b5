#pragma once
// A force history's pulse: the span of its windows above pulse_fraction of its peak (lingering
// grains make first-to-last touch long without load), and the local maxima among them, its
// oscillations. The one reading of a pulse for paper's, bench's and coupled's reports.
#include <vector>

namespace softimpact::coupling {

constexpr double pulse_fraction = 0.02;

struct Pulse {
  bool any = false; // a window above the floor
  double start = 0; // the start of the first such window
  double end = 0;   // the end of the last
  int maxima = 0;   // local maxima above the floor
  double span() const { return any ? end - start : 0.0; }
};

// window_end[k]: the end of window k, each `window` long; force: the windows' mean forces.
Pulse pulse_of(const std::vector<double>& window_end, const std::vector<double>& force, double peak,
               double window);

} // namespace softimpact::coupling
