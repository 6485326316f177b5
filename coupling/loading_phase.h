#pragma once
// Two targets' histories compared over a bag ensemble up to the peak: a single bag's loading
// phase is moved by its chaos once the peak comes late (docs/speed_accuracy.md), so the
// comparison is made window by window on the differences' mean over the bags, with its
// standard error, up to the reference's ensemble-mean peak window.
#include <cstddef>
#include <vector>

namespace softimpact::coupling {

struct LoadingPhase {
  std::size_t bags = 0;
  std::size_t peak_window = 0;  // the reference's ensemble-mean peak window (the last compared)
  std::size_t worst_window = 0; // the window where |mean| + standard error is largest
  double mean = 0;              // candidate - reference there, over the mean peak
  double standard_error = 0;    // of that mean, over the mean peak
  double bound() const;         // |mean| + standard_error
};

// candidate[s], reference[s]: bag s's windows (same length and spacing for both; windows a bag
// lacks past its end count as zero). Needs two bags or more, and a positive mean peak.
LoadingPhase loading_phase_difference(const std::vector<std::vector<double>>& candidate,
                                      const std::vector<std::vector<double>>& reference);

// The mean of a sampled history (t[i], x[i]) over each window (end - window, end]; a window
// with no sample gets the last sample before it (zero before the first).
std::vector<double> window_means(const std::vector<double>& t, const std::vector<double>& x,
                                 const std::vector<double>& window_end, double window);

} // namespace softimpact::coupling
