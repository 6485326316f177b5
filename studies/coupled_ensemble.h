#pragma once
// The coupled experiment over an ensemble of bags: ensemble.csv (a row per seed and target),
// criteria.csv (a row per seed) and report.md, each target's measures over the seeds and their
// differences from the rigid plane and from the full plate with their standard errors, the
// loading phases window by window, and auto's pick against what the bags measured.
#include "studies/coupled_outputs.h"

#include <string>
#include <vector>

namespace softimpact::studies {

void write_coupled_ensemble(const std::string& dir, const std::vector<SeedRun>& seeds,
                            double tolerance, double ledger_bound);

} // namespace softimpact::studies
