#pragma once
// One target's run of the coupled experiment as the experiment reads it back from the run's
// folder (summary.csv, force.csv, deflection.csv, energy.csv, target.csv), in physical units.
#include "coupling/physical_scales.h"

#include <map>
#include <string>
#include <vector>

namespace softimpact::studies {

// The ladder's rungs, the costliest first, so that the others share the second core with it.
std::vector<std::string> costliest_first();

// A rung's folder name: its name with '_' for ' '.
std::string rung_folder(const std::string& rung);

struct RungResult {
  std::string rung;
  double peak_n = 0, t_max_ms = 0, pulse_ms = 0, impulse_ns = 0, deflection_mm = 0, ledger = 0;
  double peak = 0, impulse = 0; // non-dimensional, as the paper gives them
  long steps = 0;
  unsigned long dofs = 0; // the target's unknowns (target.csv; none on the rigid plane)
  double wall = 0;
  std::vector<double> t, force;   // the force windows: their ends and means (non-dimensional)
  std::vector<double> deflection; // the centre deflection's mean over each force window [m]
};

// A line of a run's csv file as its cells, text (an empty last cell kept).
std::vector<std::string> csv_cells(const std::string& line);

// The first data row of a run's csv file (its summary.csv) as column -> text; a file without
// one is an error naming it.
std::map<std::string, std::string> first_row(const std::string& path);
// The number in column `key` of such a row; a missing column or number is an error naming
// `path`.
double number_in(const std::map<std::string, std::string>& row, const std::string& key,
                 const std::string& path);

// The run of `rung` in `dir`; a missing file, column or number is an error naming the file.
RungResult read_rung(const std::string& dir, const std::string& rung,
                     const coupling::PhysicalScales& u);

} // namespace softimpact::studies
