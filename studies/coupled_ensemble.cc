#include "studies/coupled_ensemble.h"

#include "coupling/loading_phase.h"
#include "coupling/spread.h"
#include "dem/io.h"
#include "studies/plots.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace softimpact::studies {

using namespace coupling;

namespace {

// The measures a reader compares across targets, by name, from one target's result.
const std::vector<std::pair<std::string, double RungResult::*>>& measures() {
  static const std::vector<std::pair<std::string, double RungResult::*>> m = {
      {"peak force", &RungResult::peak_n},
      {"time of the peak", &RungResult::t_max_ms},
      {"pulse", &RungResult::pulse_ms},
      {"impulse", &RungResult::impulse_ns},
      {"largest deflection", &RungResult::deflection_mm}};
  return m;
}

// Over the seeds: a / b - 1 of one measure of two targets (rows k and ref), in per cent.
Spread relative_spread(const std::vector<SeedRun>& seeds, std::size_t k, std::size_t ref,
                       double RungResult::*x) {
  std::vector<double> d;
  for (const SeedRun& r : seeds)
    d.push_back(100 * (r.rows[k].*x / (r.rows[ref].*x) - 1));
  return spread_of(d);
}

// A table of every target's difference from the reference row `ref`, per measure, over the
// seeds (mean ± standard error, in per cent); measures the reference lacks are left out.
void difference_table(std::ostream& o, const std::vector<SeedRun>& seeds, std::size_t ref) {
  const std::vector<RungResult>& rows = seeds.front().rows;
  std::vector<std::pair<std::string, double RungResult::*>> m;
  for (const auto& x : measures())
    if (rows[ref].*x.second != 0)
      m.push_back(x);
  o << "| target |";
  for (const auto& x : m)
    o << ' ' << x.first << " [%] |";
  o << "\n|---|";
  for (std::size_t k = 0; k < m.size(); ++k)
    o << "---|";
  o << '\n';
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (k == ref)
      continue;
    o << "| " << rows[k].rung << " |";
    for (const auto& x : m) {
      if (rows[k].*x.second == 0) { // the rigid plane's deflection
        o << " (none) |";
        continue;
      }
      o << ' ' << std::showpos << mean_se(relative_spread(seeds, k, ref, x.second), 2)
        << std::noshowpos << " |";
    }
    o << '\n';
  }
}

// Each rung's windows against the full plate's up to its ensemble-mean peak
// (coupling/loading_phase.h): the force, and the centre deflection averaged over the same windows.
void loading_phase_table(std::ostream& o, const std::vector<SeedRun>& seeds, std::size_t plate) {
  auto worst = [&](std::size_t k, std::vector<double> RungResult::*x) {
    std::vector<std::vector<double>> a, b;
    for (const SeedRun& r : seeds) {
      a.push_back(r.rows[k].*x);
      b.push_back(r.rows[plate].*x);
    }
    const LoadingPhase d = loading_phase_difference(a, b);
    std::ostringstream w;
    w << std::showpos << std::fixed << std::setprecision(2) << 100 * d.mean << std::noshowpos
      << " ± " << 100 * d.standard_error << " (window " << d.worst_window + 1 << " of "
      << d.peak_window + 1 << ")";
    return w.str();
  };
  o << "| target | force [% of the mean peak window] | centre deflection [% of its mean peak "
       "window] |\n|---|---|---|\n";
  for (std::size_t k = 0; k < plate; ++k)
    o << "| " << seeds.front().rows[k].rung << " | " << worst(k, &RungResult::force) << " | "
      << (seeds.front().rows[k].deflection.empty() ? "(none)" : worst(k, &RungResult::deflection))
      << " |\n";
}

} // namespace

void write_coupled_ensemble(const std::string& dir, const std::vector<SeedRun>& seeds,
                            double tolerance, double ledger_bound) {
  dem::write_atomically(dir + "/ensemble.csv", [&](std::ostream& o) {
    o << "seed,target,peak_force_N,t_max_ms,pulse_ms,impulse_Ns,max_deflection_mm,ledger_error,"
         "steps,wall_seconds\n"
      << std::setprecision(8);
    for (const SeedRun& r : seeds)
      for (const RungResult& x : r.rows)
        o << r.seed << ',' << x.rung << ',' << x.peak_n << ',' << x.t_max_ms << ',' << x.pulse_ms
          << ',' << x.impulse_ns << ',' << x.deflection_mm << ',' << x.ledger << ',' << x.steps
          << ',' << x.wall << '\n';
  });
  write_criteria(dir + "/criteria.csv", seeds);
  const std::vector<RungResult>& rows = seeds.front().rows;
  const std::size_t plate = rows.size() - 1; // the ladder's last rung: the reference
  dem::write_atomically(dir + "/report.md", [&](std::ostream& o) {
    o << "# The bag on the plate over " << seeds.size() << " bags\n\nSeeds";
    for (const SeedRun& r : seeds)
      o << ' ' << r.seed;
    o << "; each bag's own outputs in seed<N>/. Mean ± standard error over the seeds.\n\n"
      << "## The scene's criteria and auto's pick (seed " << seeds.front().seed
      << "; every seed's in criteria.csv)\n\n```\n"
      << seeds.front().criteria_text << "\n```\n\n"
      << ledger_warnings(seeds, ledger_bound) << "## Every target\n\n| target |";
    for (const auto& x : measures())
      o << ' ' << x.first << " |";
    o << " ledger error (largest) |\n|---|";
    for (std::size_t k = 0; k <= measures().size(); ++k)
      o << "---|";
    o << '\n';
    for (std::size_t k = 0; k < rows.size(); ++k) {
      o << "| " << rows[k].rung << " |";
      for (const auto& x : measures()) {
        std::vector<double> v;
        for (const SeedRun& r : seeds)
          v.push_back(r.rows[k].*x.second);
        o << ' ' << mean_se(spread_of(v), 4) << " |";
      }
      double worst = 0;
      for (const SeedRun& r : seeds)
        worst = std::max(worst, r.rows[k].ledger);
      o << ' ' << std::setprecision(3) << worst << " |\n";
    }
    o << "\nUnits: N, ms, ms, N s, mm. The pulse spans the force windows above 2 % of the peak.\n"
      << "\n## What the plate changes: each target against the rigid plane\n\n";
    difference_table(o, seeds, 0);
    o << "\n## Each rung against the full plate (the reference)\n\n";
    difference_table(o, seeds, plate);
    o << "\n## The loading phase: each rung against the full plate, window by window\n\n"
      << "Window by window up to the full plate's mean peak window, the rung's window less the "
         "full plate's, averaged over the bags (a single bag's loading phase is moved by its "
         "chaos once its peak comes late): the window where the mean, one standard error "
         "added, is largest.\n\n";
    loading_phase_table(o, seeds, plate);
    // auto's pick against what these bags measured: the pick holds where its mean peak
    // difference from the full plate, one standard error added, is within the tolerance.
    const std::size_t k = static_cast<std::size_t>(
        std::find_if(rows.begin(), rows.end(),
                     [&](const RungResult& x) { return x.rung == seeds.front().pick; }) -
        rows.begin());
    if (k == plate) {
      o << "\nauto picked the full plate (the reference) for a tolerance of " << 100 * tolerance
        << " %.\n";
    } else if (k < rows.size()) {
      const Spread d = relative_spread(seeds, k, plate, &RungResult::peak_n);
      const double bound = std::abs(d.mean) + d.standard_error();
      o << "\nauto picked " << rows[k].rung << " for a tolerance of " << 100 * tolerance
        << " %: these bags put its peak at " << mean_se(d, 2) << " % of the full plate's ("
        << (bound <= 100 * tolerance ? "within" : "outside") << " the tolerance, one "
        << "standard error added).\n";
    }
  });
  std::vector<std::string> plot = {dir + "/ensemble.png", dir + "/ensemble.csv"};
  run_plot("plot_coupled_ensemble.py", plot);
}

} // namespace softimpact::studies
