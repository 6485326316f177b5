// `softimpact paper`: the seven rigid-target runs of Table 1, their figures and a report that
// checks the paper's seven statements (spec/model.md section 7) against our numbers.
#include "apps/commands.h"
#include "apps/parameters.h"
#include "apps/study.h"
#include "dem/io.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

namespace softimpact::app {

namespace {

// Shape measures of one force history, read off the windowed curve.
struct Shape {
  double pulse = 0; // first contact to the end of the last window above 2 % of the peak
  int maxima = 0;   // local maxima above 2 % of the peak: the oscillations
};

Shape shape_of(const coupling::ImpactResult& r) {
  Shape s;
  const auto& F = r.window_force;
  const double floor = pulse_fraction * r.peak_force;
  for (std::size_t k = 0; k < F.size(); ++k) {
    if (F[k] > floor)
      s.pulse = r.window_time[k] - r.first_contact;
    const double prev = k > 0 ? F[k - 1] : 0.0, next = k + 1 < F.size() ? F[k + 1] : 0.0;
    if (F[k] > floor && F[k] > prev && F[k] >= next)
      ++s.maxima;
  }
  return s;
}

std::string yes_no(bool b) {
  return b ? "**holds**" : "**does not hold**";
}

double rel(double a, double b) {
  return std::abs(a - b) / std::max(std::abs(a), std::abs(b));
}

std::string report(const std::map<int, SummaryRow>& rows, const std::map<int, Shape>& shape,
                   double window, const dem::CompactionReport& cube, double wall_total,
                   const coupling::ImpactParameters& stop, int jobs) {
  std::ostringstream o;
  o << std::setprecision(4);
  auto has = [&](std::initializer_list<int> ids) {
    for (int i : ids)
      if (!rows.count(i))
        return false;
    return true;
  };
  auto R = [&](int i) -> const coupling::ImpactResult& { return rows.at(i).result; };
  auto P = [&](int i) { return shape.at(i).pulse; };

  o << "# Reproduction of French (2009), Table 1, on a rigid target\n\n"
    << "Written by `softimpact paper`. Every number below comes from this run. Times are in "
       "T_c, forces in K_moy r_moy, masses in M_moy; windows of "
    << window << " T_c.\n\n";
  o << "Compacted cube: solid fraction " << cube.core_solid_fraction << " in its core ("
    << cube.solid_fraction << " over the whole box), " << cube.contacts_per_grain
    << " contacts per grain, mean residual overlap " << cube.mean_overlap << " r_moy, "
    << cube.steps << " compaction steps" << (cube.converged ? "" : " (NOT converged)") << ".\n\n";
  o << "| test | R | v0 | alpha | grains | M_T (ours) | M_T (paper) | diff | E_inc | peak | "
       "t_max | contact | pulse | maxima | rebound v | stop | wall s |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [id, w] : rows) {
    const PaperTest& t = paper_test(id);
    const auto& r = w.result;
    o << "| " << id << " | " << t.radius << " | " << t.speed << " | " << t.alpha << " | "
      << w.particles << " | " << r.total_mass << " | " << t.mass << " | " << std::showpos
      << 100 * (r.total_mass / t.mass - 1) << std::noshowpos << " % | " << r.incident_energy
      << " | " << r.peak_force << " | " << r.t_max << " | " << r.contact_time << " | "
      << shape.at(id).pulse << " | " << shape.at(id).maxima << " | " << r.rebound_velocity << " | "
      << (r.stop == coupling::StopReason::max_steps ? "step cap" : to_string(r.stop)) << " | "
      << r.wall_seconds << " |\n";
  }
  o << "\nDefinitions: *peak* is the largest window force; *t_max* runs from the first contact "
       "to the end of that window; *contact* runs from the first to the last step with any "
       "grain on the target; *pulse* from the first contact to the end of the last window above "
       "2 % of the peak (grains that linger or bounce back after the bag has left make "
       "*contact* long without load); *maxima* counts the local maxima of the windowed curve "
       "above 2 % of the peak; *stop* says how the run ended: *released* (no force at all for "
       "Delta T_arret = "
    << stop.stop_after_release << " T_c), *unloaded* (every window of Delta T_arret at most "
    << 100 * stop.stop_force_fraction
    << " % of the peak; 0 % means the paper's rule alone) or *step cap*. A run that stops "
       "unloaded is the same run, bit for bit, as with the paper's rule up to that point, so "
       "peak, t_max, pulse and maxima are those of the paper's rule unless the load rises "
       "above 2 % of the peak again after the stop (docs/reproduction.md compares both rules); "
       "*contact*, impulse and rebound velocity stop counting there. Whole study: "
    << wall_total << " s of wall time, " << jobs << " test(s) at a time.\n\n";

  o << "## The paper's statements\n\n";
  // 1. Oscillations, more with longer contact.
  if (rows.size() >= 3) {
    std::vector<std::pair<double, int>> v;
    for (const auto& [id, s] : shape)
      v.emplace_back(s.pulse, s.maxima);
    std::sort(v.begin(), v.end());
    int concordant = 0, discordant = 0;
    for (std::size_t a = 0; a < v.size(); ++a)
      for (std::size_t b = a + 1; b < v.size(); ++b) {
        if (v[b].second > v[a].second)
          ++concordant;
        else if (v[b].second < v[a].second)
          ++discordant;
      }
    const int most = std::max_element(v.begin(), v.end(), [](auto& a, auto& b) {
                       return a.second < b.second;
                     })->second;
    const bool ok = most >= 2 && concordant > discordant;
    o << "1. *Curves oscillate, more so the longer the contact.* " << yes_no(ok) << ": up to "
      << most << " maxima per curve; over pairs of tests ordered by pulse length, " << concordant
      << " pairs have more maxima with the longer pulse, " << discordant << " fewer.\n";
  }
  if (has({1, 2, 3})) {
    const bool shorter = P(1) > P(2) && P(2) > P(3);
    const bool higher = R(1).peak_force < R(2).peak_force && R(2).peak_force < R(3).peak_force;
    const double spread = std::max({R(1).t_max, R(2).t_max, R(3).t_max}) -
                          std::min({R(1).t_max, R(2).t_max, R(3).t_max});
    const bool same = spread <= window;
    o << "2. *Faster impact (tests 1, 2, 3): shorter contact, higher peak, same T_max.* "
      << yes_no(shorter && higher && same) << ": pulse " << P(1) << ", " << P(2) << ", " << P(3)
      << " (" << (shorter ? "shorter" : "not monotone") << "); peak " << R(1).peak_force << ", "
      << R(2).peak_force << ", " << R(3).peak_force << " (" << (higher ? "higher" : "not monotone")
      << "); t_max " << R(1).t_max << ", " << R(2).t_max << ", " << R(3).t_max << " (spread "
      << spread << (same ? " <= " : " > ") << "one window " << window << ").\n";
  }
  if (has({3, 4, 5})) {
    const bool longer = P(4) < P(5) && P(5) < P(3);
    const bool higher = R(4).peak_force < R(5).peak_force && R(5).peak_force < R(3).peak_force;
    const bool later = R(4).t_max < R(5).t_max && R(5).t_max < R(3).t_max;
    const bool dirac = P(4) < P(5) && P(4) < P(3);
    o << "3. *Larger bag (tests 4, 5, 3): longer contact, higher peak, later T_max; test 4 near "
         "a Dirac pulse.* "
      << yes_no(longer && higher && later && dirac) << ": pulse " << P(4) << ", " << P(5) << ", "
      << P(3) << "; peak " << R(4).peak_force << ", " << R(5).peak_force << ", " << R(3).peak_force
      << "; t_max " << R(4).t_max << ", " << R(5).t_max << ", " << R(3).t_max << "; test 4 has "
      << (dirac ? "the" : "not the") << " shortest pulse of the three.\n";
  }
  if (has({1, 6, 4, 7})) {
    const double a = rel(P(1), P(6)), b = rel(P(4), P(7));
    o << "4. *Damping does not change the contact duration (1/6, 4/7).* "
      << yes_no(a < 0.2 && b < 0.2) << " (within 20 %): pulse " << P(1) << " vs " << P(6) << " ("
      << 100 * a << " %), " << P(4) << " vs " << P(7) << " (" << 100 * b
      << " %); first-to-last-touch contact " << R(1).contact_time << " vs " << R(6).contact_time
      << ", " << R(4).contact_time << " vs " << R(7).contact_time << ".\n";
  }
  if (has({4, 7}))
    o << "5. *R = 9, v0 = 0.02: higher peak with low damping.* "
      << yes_no(R(4).peak_force > R(7).peak_force) << ": " << R(4).peak_force << " (alpha 0.01) vs "
      << R(7).peak_force << " (alpha 0.9).\n";
  if (has({1, 6}))
    o << "6. *R = 23, v0 = 0.005: high damping gives a later T_max and a higher peak.* "
      << yes_no(R(6).t_max > R(1).t_max && R(6).peak_force > R(1).peak_force) << ": t_max "
      << R(1).t_max << " (alpha 0.01) vs " << R(6).t_max << " (alpha 0.9); peak " << R(1).peak_force
      << " vs " << R(6).peak_force << ".\n";
  if (has({1, 6, 4, 7})) {
    const double e = rel(R(1).incident_energy, R(4).incident_energy);
    const double peaks = R(4).peak_force / R(1).peak_force;
    const double pulses = P(1) / P(4);
    const bool ok = e < 0.35 && (peaks > 2 || peaks < 0.5 || pulses > 2 || pulses < 0.5);
    o << "7. *Incident energy alone does not fix the response.* " << yes_no(ok) << ": E_incident "
      << R(1).incident_energy << " (test 1) vs " << R(4).incident_energy << " (test 4), " << 100 * e
      << " % apart, yet the peak differs by a factor " << peaks << " and the pulse by a factor "
      << pulses << ".\n";
  }
  o << "\nA statement that does not hold is reported as such: the model is not tuned to force "
       "it. See docs/reproduction.md for the discussion of the construction choices that govern "
       "each one.\n";
  return o.str();
}

} // namespace

int paper_command(const Args& args) {
  const Options o(args,
                  {"--out", "--tests", "--cache-dir", "--dt", "--threads", "--jobs", "--max-steps",
                   "--target-overlap", "--stop-fraction"},
                  {"--repulsive-only"}, 0);
  if (!o.has("--out"))
    throw UsageError("--out DIR is required (softimpact paper --out DIR)");
  const std::string dir = o.get("--out");
  std::vector<int> tests = o.get_int_list("--tests", {1, 2, 3, 4, 5, 6, 7}, 1, 7);
  std::sort(tests.begin(), tests.end());
  tests.erase(std::unique(tests.begin(), tests.end()), tests.end());
  Scene base = default_scene();
  if (o.has("--cache-dir"))
    base.cache_directory = o.get("--cache-dir");
  base.impact.dt = o.get_double("--dt", base.impact.dt, 1e-4, 10);
  base.threads = static_cast<int>(o.get_whole("--threads", base.threads, 1, 256));
  // Tests run side by side, one thread each by default: independent runs share nothing, so
  // each keeps its core's speed and its bits.
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = std::min<int>(
      static_cast<int>(o.get_whole("--jobs", std::max(1, cores / base.threads), 1, 64)),
      static_cast<int>(tests.size()));
  // The paper stops "after a maximal number of iterations" too: with the paper's rule alone
  // (--stop-fraction 0), alpha = 0.9 keeps grains stuck to the target for ever
  // (docs/reproduction.md); 250000 steps is 1.5 times the longest contact that ends by itself.
  base.impact.max_steps = static_cast<long>(o.get_whole("--max-steps", 250000, 1, 1e9));
  // A run also stops once its load has died out: windows at or below 1 % of the peak for
  // Delta T_arret. Below the 2 % that bounds the pulse, so the stop cannot fall inside it.
  base.impact.stop_force_fraction = o.get_double("--stop-fraction", 0.01, 0, 0.019);
  if (o.has("--repulsive-only"))
    base.contact.min_force = 0.0;
  // How much compaction pressure the carved bag keeps (docs/reproduction.md).
  base.compaction.target_overlap =
      o.get_double("--target-overlap", base.compaction.target_overlap, 1e-6, 0.1);
  steps_per_window_or_throw(base.impact.window, base.impact.dt);
  make_directory(dir);

  const double t0 = wall_clock();
  const dem::CompactedCube cube = obtain_cube(base, 23.0, true);
  struct Job {
    int id;
    Scene scene;
    dem::Impactor bag;
    SummaryRow row;
    std::exception_ptr error;
  };
  std::vector<Job> work;
  for (int id : tests) {
    const PaperTest& t = paper_test(id);
    Scene s = base;
    s.carve.radius = t.radius;
    s.impact.speed = t.speed;
    s.contact.alpha = t.alpha;
    dem::Impactor bag = obtain_impactor(s, &cube);
    std::cerr << "test " << id << ": R = " << t.radius << ", v0 = " << t.speed
              << ", alpha = " << t.alpha << ", " << bag.particles.size() << " grains\n";
    SummaryRow row{
        id, t.radius, t.speed, t.alpha, bag.particles.size(), bag.envelope_count, bag.joints.size(),
        {}};
    work.push_back({id, s, std::move(bag), std::move(row), nullptr});
  }
  // Longest first (grains over speed: slow impacts last longest), so that the short ones
  // fill in behind.
  std::vector<std::size_t> order(work.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    order[k] = k;
  auto cost = [&](std::size_t k) {
    return work[k].bag.particles.size() / work[k].scene.impact.speed;
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cost(a) > cost(b); });
  std::atomic<std::size_t> next{0};
  std::mutex log;
  auto worker = [&] {
    for (std::size_t k; (k = next++) < order.size();) {
      Job& j = work[order[k]];
      try {
        const std::string label = "test " + std::to_string(j.id);
        j.row.result = run_impact(
            j.scene, j.bag, dir,
            RunFiles{true, true, "test" + std::to_string(j.id) + "_", /*progress=*/jobs == 1},
            label);
        if (jobs > 1) {
          std::lock_guard<std::mutex> lock(log);
          std::cerr << label << ": " << j.row.result.steps << " steps, "
                    << j.row.result.wall_seconds << " s\n";
        }
      } catch (...) {
        j.error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  try {
    for (int t = 1; t < jobs; ++t)
      pool.emplace_back(worker);
  } catch (...) { // no more threads: the ones started and this one finish the work
  }
  worker();
  for (std::thread& t : pool)
    t.join();
  std::map<int, SummaryRow> rows;
  std::map<int, Shape> shapes;
  for (Job& j : work) {
    if (j.error)
      std::rethrow_exception(j.error);
    shapes[j.id] = shape_of(j.row.result);
    print_summary(j.row, j.scene.units);
    rows[j.id] = std::move(j.row);
  }
  std::vector<SummaryRow> list;
  for (auto& [id, w] : rows)
    list.push_back(w);
  write_summary_csv(dir + "/summary.csv", list);
  const double total = wall_clock() - t0;
  dem::write_atomically(dir + "/report.md", [&](std::ostream& f) {
    f << report(rows, shapes, base.impact.window, cube.report, total, base.impact, jobs);
  });
  run_plot("plot_paper.py", {dir});
  for (int id : tests)
    run_plot("plot_loads.py",
             {dir + "/test" + std::to_string(id) + "_rings.csv",
              dir + "/test" + std::to_string(id) + "_loads.png", "test " + std::to_string(id)});
  std::string figures;
  for (const char* f : {"fig3a.png", "fig3b.png", "fig4.png"})
    if (std::filesystem::exists(dir + "/" + f))
      figures += std::string(", ") + f; // a figure needs at least one of its tests
  std::cout << "paper study: " << rows.size() << " tests in " << std::setprecision(3) << total
            << " s (" << jobs << " at a time); wrote " << dir << "/summary.csv, report.md"
            << figures << "\n";
  return 0;
}

} // namespace softimpact::app
