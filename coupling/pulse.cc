#include "coupling/pulse.h"

namespace softimpact::coupling {

Pulse pulse_of(const std::vector<double>& window_end, const std::vector<double>& force, double peak,
               double window) {
  Pulse p;
  const double floor = pulse_fraction * peak;
  for (std::size_t k = 0; k < force.size(); ++k) {
    if (!(force[k] > floor))
      continue;
    if (!p.any)
      p.start = window_end[k] - window;
    p.any = true;
    p.end = window_end[k];
    const double prev = k > 0 ? force[k - 1] : 0.0,
                 next = k + 1 < force.size() ? force[k + 1] : 0.0;
    if (force[k] > prev && force[k] >= next)
      ++p.maxima;
  }
  return p;
}

} // namespace softimpact::coupling
