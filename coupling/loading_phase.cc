#include "coupling/loading_phase.h"

#include "coupling/spread.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace softimpact::coupling {

namespace {
double at(const std::vector<double>& x, std::size_t k) {
  return k < x.size() ? x[k] : 0.0;
}
} // namespace

double LoadingPhase::bound() const {
  return std::abs(mean) + standard_error;
}

LoadingPhase loading_phase_difference(const std::vector<std::vector<double>>& candidate,
                                      const std::vector<std::vector<double>>& reference) {
  const std::size_t bags = reference.size();
  if (bags < 2 || candidate.size() != bags)
    throw std::invalid_argument("loading_phase_difference: needs the same two bags or more");
  std::size_t windows = 0;
  for (const auto& r : reference)
    windows = std::max(windows, r.size());
  std::vector<double> mean_reference(windows, 0.0);
  for (const auto& r : reference)
    for (std::size_t k = 0; k < windows; ++k)
      mean_reference[k] += at(r, k) / static_cast<double>(bags);
  LoadingPhase out;
  out.bags = bags;
  out.peak_window = static_cast<std::size_t>(
      std::max_element(mean_reference.begin(), mean_reference.end()) - mean_reference.begin());
  const double peak = windows ? mean_reference[out.peak_window] : 0.0;
  if (!(peak > 0))
    throw std::invalid_argument("loading_phase_difference: the reference never loads");
  for (std::size_t k = 0; k <= out.peak_window; ++k) {
    std::vector<double> d;
    for (std::size_t s = 0; s < bags; ++s)
      d.push_back((at(candidate[s], k) - at(reference[s], k)) / peak);
    const Spread x = spread_of(d);
    if (k == 0 || std::abs(x.mean) + x.standard_error() > out.bound()) {
      out.worst_window = k;
      out.mean = x.mean;
      out.standard_error = x.standard_error();
    }
  }
  return out;
}

std::vector<double> window_means(const std::vector<double>& t, const std::vector<double>& x,
                                 const std::vector<double>& window_end, double window) {
  std::vector<double> out;
  std::size_t i = 0;
  double last = 0;
  for (const double end : window_end) {
    double sum = 0;
    std::size_t n = 0;
    for (; i < t.size() && t[i] <= end; ++i) {
      if (t[i] > end - window) {
        sum += x[i];
        ++n;
      }
      last = x[i];
    }
    out.push_back(n > 0 ? sum / static_cast<double>(n) : last);
  }
  return out;
}

} // namespace softimpact::coupling
