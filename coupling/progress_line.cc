#include "coupling/progress_line.h"

#include <chrono>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <unistd.h>

namespace softimpact::coupling {

double wall_clock() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool ProgressLine::enabled() {
  return ::isatty(STDERR_FILENO) == 1;
}

ProgressLine::ProgressLine(std::string label) : label_(std::move(label)), start_(wall_clock()) {}

ProgressLine::~ProgressLine() {
  finish();
}

void ProgressLine::update(double fraction, const std::string& detail) {
  if (!enabled())
    return;
  const double t = wall_clock();
  if (t - last_ < 0.25)
    return;
  last_ = t;
  const double elapsed = t - start_;
  std::ostringstream o;
  o << "\r" << label_ << ": " << std::fixed << std::setprecision(0) << 100 * fraction << " % | "
    << detail << " | " << elapsed << " s";
  if (fraction > 0.02)
    o << ", about " << elapsed * (1 - fraction) / fraction << " s left";
  o << "\033[K";
  std::cerr << o.str() << std::flush;
  shown_ = true;
}

void ProgressLine::finish() {
  if (shown_)
    std::cerr << "\r\033[K" << std::flush;
  shown_ = false;
}

} // namespace softimpact::coupling
