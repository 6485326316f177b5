#include "studies/rung_results.h"

#include "coupling/loading_phase.h"
#include "coupling/model_ladder.h"
#include "coupling/pulse.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace softimpact::studies {

namespace fs = std::filesystem;
using namespace coupling;

std::vector<std::string> costliest_first() {
  const std::vector<std::string>& r = coupling::ladder_rungs();
  return {r.rbegin(), r.rend()};
}

std::string rung_folder(const std::string& rung) {
  std::string f = rung;
  std::replace(f.begin(), f.end(), ' ', '_');
  return f;
}

std::map<std::string, std::string> first_row(const std::string& path) {
  std::ifstream in(path);
  std::string header, row;
  if (!std::getline(in, header) || !std::getline(in, row))
    throw std::runtime_error("cannot read " + path);
  std::map<std::string, std::string> out;
  std::istringstream h(header), r(row);
  for (std::string key, value; std::getline(h, key, ',') && std::getline(r, value, ',');)
    out[key] = value;
  return out;
}

double number_in(const std::map<std::string, std::string>& row, const std::string& key,
                 const std::string& path) {
  const auto it = row.find(key);
  try {
    if (it != row.end())
      return std::stod(it->second);
  } catch (const std::exception&) {
  }
  throw std::runtime_error(path + " has no number '" + key + "'");
}

namespace {

// The column named `name` of every data row; a missing file, column or number, or no row at
// all, is an error naming the file.
std::vector<double> column(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line))
    throw std::runtime_error("coupled: cannot read " + path);
  std::istringstream h(line);
  std::size_t c = 0;
  for (std::string key; std::getline(h, key, ','); ++c)
    if (key == name)
      break;
  std::vector<double> out;
  for (long row = 2; std::getline(in, line); ++row) {
    std::istringstream r(line);
    std::string cell;
    for (std::size_t k = 0; k <= c; ++k)
      if (!std::getline(r, cell, ','))
        throw std::runtime_error("coupled: " + path + " line " + std::to_string(row) +
                                 " has no column '" + name + "'");
    try {
      out.push_back(std::stod(cell));
    } catch (const std::exception&) {
      throw std::runtime_error("coupled: " + path + " line " + std::to_string(row) + ": '" + cell +
                               "' is not a number");
    }
  }
  if (out.empty())
    throw std::runtime_error("coupled: " + path + " has no rows");
  return out;
}

} // namespace

std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream in(line + ",");
  for (std::string c; std::getline(in, c, ',');)
    cells.push_back(c);
  return cells;
}

RungResult read_rung(const std::string& dir, const std::string& rung, const PhysicalScales& u) {
  RungResult r;
  r.rung = rung;
  const std::string summary = dir + "/summary.csv";
  const auto row = first_row(summary);
  auto s = [&](const std::string& key) { return number_in(row, key, "coupled: " + summary); };
  r.peak = s("peak_force");
  r.impulse = s("impulse");
  r.peak_n = r.peak * u.force();
  r.t_max_ms = s("t_max") * u.time() * 1e3;
  r.impulse_ns = r.impulse * u.force() * u.time();
  r.steps = static_cast<long>(s("steps"));
  r.wall = s("wall_seconds");
  // The pulse: the span of the windows above 2 % of the peak (window ends in force.csv).
  r.t = column(dir + "/force.csv", "t");
  r.force = column(dir + "/force.csv", "F");
  const double window = r.t.size() > 1 ? r.t[1] - r.t[0] : r.t.empty() ? 0.0 : r.t[0];
  r.pulse_ms = pulse_of(r.t, r.force, r.peak, window).span() * u.time() * 1e3;
  if (fs::exists(dir + "/target.csv"))
    r.dofs = static_cast<unsigned long>(column(dir + "/target.csv", "degrees_of_freedom").front());
  if (fs::exists(dir + "/deflection.csv")) {
    const std::vector<double> w = column(dir + "/deflection.csv", "w_m");
    for (double x : w)
      r.deflection_mm = std::max(r.deflection_mm, x * 1e3);
    r.deflection = window_means(column(dir + "/deflection.csv", "t"), w, r.t, window);
  }
  r.ledger = s("ledger_error"); // the run's own, of the incident energy as every command's
  return r;
}

} // namespace softimpact::studies
