#pragma once
// One bag's outputs of the coupled experiment: summary.csv, report.md with auto's criteria and
// pick, criteria.csv, each target's histories in physical units, and the charts.
#include "coupling/model_ladder.h"
#include "coupling/scene.h"
#include "studies/rung_results.h"

#include <string>
#include <vector>

namespace softimpact::studies {

// One bag of the scene: its seed, auto's criteria and pick for it, and its targets' results.
struct SeedRun {
  int seed = 0;
  coupling::LadderCriteria criteria;
  std::string criteria_text, pick;
  std::vector<RungResult> rows; // the ladder's order, rigid plane first
};

// criteria.csv: a row per seed, auto's criteria and pick.
void write_criteria(const std::string& path, const std::vector<SeedRun>& seeds);

// One bag's outputs in `dir`: summary, report, criteria, each target's histories, the charts.
void write_seed_outputs(const std::string& dir, const SeedRun& r, const coupling::Scene& s);

// report.md's warnings: a section naming every bag's rung whose energy ledger is off by more
// than `bound` of the incident energy (Run/Ledger warning); empty when none is.
std::string ledger_warnings(const std::vector<SeedRun>& seeds, double bound);

// The last non-empty line of a child's log: its error message.
std::string last_line(const std::string& log);

} // namespace softimpact::studies
