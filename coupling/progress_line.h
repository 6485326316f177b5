#pragma once
// A progress line with the elapsed time and an estimate of the time left, on a terminal only
// (stderr), for runs and compactions that take long; and the wall clock they read.
#include <string>

namespace softimpact::coupling {

// Seconds on a monotonic clock.
double wall_clock();

class ProgressLine {
public:
  explicit ProgressLine(std::string label);
  ~ProgressLine();
  void update(double fraction, const std::string& detail);
  void finish();
  static bool enabled();

private:
  std::string label_;
  double start_;
  double last_ = -1;
  bool shown_ = false;
};

} // namespace softimpact::coupling
