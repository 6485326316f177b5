#pragma once
// How far apart two measures or two force histories are, as the reports, the sweeps and the
// statements read it.
#include <cstddef>
#include <vector>

namespace softimpact::coupling {

// |a - b| / max(|a|, |b|): how far apart two durations or energies are; NaN when both are
// zero (two zero durations are not "the same duration").
double relative_difference(double a, double b);

// The relative L2 distance of two windowed histories over their first `upto` windows (0: all,
// the longer one's; a history shorter than that counts as zero past its end).
double relative_l2(const std::vector<double>& f, const std::vector<double>& ref,
                   std::size_t upto = 0);

} // namespace softimpact::coupling
