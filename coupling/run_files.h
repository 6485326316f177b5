#pragma once
// The files of one impact run: the force windows, the energy ledger, the deflection under the
// impact point and the summary row, each written whole or not at all (dem::write_atomically);
// and the run's summary for a terminal.
#include "coupling/impact_run.h"
#include "coupling/physical_scales.h"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace softimpact::coupling {

void write_force_csv(const std::string& path, const ImpactResult& r);
// energy.csv: the ledger samples.
void write_energy_csv(const std::string& path, const ImpactResult& r);
// t and the downward deflection under the impact point, in T_c and r_moy, then in s and m.
void write_deflection_csv(const std::string& path,
                          const std::vector<std::array<double, 2>>& deflection,
                          const PhysicalScales& units);

struct SummaryRow {
  int test = 0;
  double radius = 0, speed = 0, alpha = 0;
  std::size_t particles = 0, envelope = 0, joints = 0;
  ImpactResult result;
};
// summary.csv with the paper study's columns.
void write_summary_csv(const std::string& path, const std::vector<SummaryRow>& rows);
// A human summary of one run, on stdout.
void print_summary(const SummaryRow& row, const PhysicalScales& units);

} // namespace softimpact::coupling
