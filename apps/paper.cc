// `softimpact paper`: the seven rigid-target runs of Table 1, their figures and a report that
// checks the paper's seven statements (spec/model.md section 7) against our numbers.
#include "apps/checkpoint.h"
#include "apps/commands.h"
#include "apps/parameters.h"
#include "apps/pulse.h"
#include "apps/resources.h"
#include "apps/result_folder.h"
#include "apps/statements.h"
#include "apps/stop_request.h"
#include "apps/study.h"
#include "coupling/job_ranks.h"
#include "dem/io.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <initializer_list>
#include <iomanip>
#include <iostream>
#include <limits>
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
  const Pulse p = pulse_of(r.window_time, r.window_force, r.peak_force, 0.0);
  return {p.any ? p.end - r.first_contact : 0.0, p.maxima};
}

// How a run ended, as the report and the ensemble print it.
std::string stop_label(const coupling::ImpactResult& r) {
  return r.stop == coupling::StopReason::max_steps ? "step cap" : to_string(r.stop);
}

// What the statements read of each test.
std::map<int, TestMeasures> measures_of(const std::map<int, SummaryRow>& rows,
                                        const std::map<int, Shape>& shape) {
  std::map<int, TestMeasures> m;
  for (const auto& [id, w] : rows) {
    const coupling::ImpactResult& r = w.result;
    m[id] = {r.peak_force,   r.t_max,           shape.at(id).pulse,
             r.contact_time, r.incident_energy, shape.at(id).maxima};
  }
  return m;
}

std::string report(const std::map<int, SummaryRow>& rows, const std::map<int, Shape>& shape,
                   double window, const dem::CompactionReport& cube, double wall_total,
                   const coupling::ImpactParameters& stop, int jobs, std::uint64_t seed) {
  std::ostringstream o;
  o << std::setprecision(4);

  o << "# Reproduction of French (2009), Table 1, on a rigid target\n\n"
    << "Written by `softimpact paper`. Every number below comes from this run. Times are in "
       "T_c, forces in K_moy r_moy, masses in M_moy; windows of "
    << window << " T_c.\n\n";
  o << "Bag seed " << seed
    << " (radius draws and grid jitter of the cube). Compacted cube: solid fraction "
    << cube.core_solid_fraction << " in its core (" << cube.solid_fraction
    << " over the whole box), " << cube.contacts_per_grain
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
      << stop_label(r) << " | " << r.wall_seconds << " |\n";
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
  for (const Statement& st : paper_statements(measures_of(rows, shape), window))
    o << st.text << "\n";
  o << "\nA statement that does not hold is reported as such: the model is not tuned to force "
       "it. See docs/reproduction.md for the discussion of the construction choices that govern "
       "each one.\n";
  return o.str();
}

// One study: the tests on the scene's bag, side by side `jobs` at a time, with their files,
// figures and report in dir. Returns each test's row and shape.
struct Study {
  std::map<int, SummaryRow> rows;
  std::map<int, Shape> shapes;
};

Study run_study(const Scene& base, const std::vector<int>& tests, int jobs, const std::string& out,
                const Checkpoints& saves, const std::string& name) {
  ResultFolder folder(out); // the study replaces `out` once whole
  const std::string& dir = folder.path();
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
  std::mutex log;
  const std::vector<std::exception_ptr> errors =
      run_side_by_side(jobs, order.size(), [&](std::size_t k) {
        Job& j = work[order[k]];
        const std::string label = "test " + std::to_string(j.id);
        const std::string prefix = "test" + std::to_string(j.id) + "_";
        const std::string saved = name + "test" + std::to_string(j.id); // its checkpoints
        if (saves.has(saved + ".done")) { // finished before the command was stopped
          j.row.result = finished_run(saves, saved, dir);
          return;
        }
        RunFiles files{true, true, prefix, /*progress=*/jobs == 1};
        files.checkpoints = &saves;
        files.checkpoint_name = saved;
        j.row.result = run_impact(j.scene, j.bag, dir, files, label);
        if (saves.on())
          keep_finished_run(saves, saved, dir, prefix, j.row.result);
        if (jobs > 1) {
          std::lock_guard<std::mutex> lock(log);
          std::cerr << label << ": " << j.row.result.steps << " steps, "
                    << j.row.result.wall_seconds << " s\n";
        }
      });
  // The runs were stopped too (those that had started saved their states), or never started.
  saves.stop_runs_if_asked();
  for (std::size_t k = 0; k < order.size(); ++k)
    work[order[k]].error = errors[k];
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
    f << report(rows, shapes, base.impact.window, cube.report, total, base.impact, jobs,
                base.grains.seed);
  });
  run_plot("plot_paper.py", {dir});
  // Every test's load picture in one call (a start of Python and matplotlib costs 0.8 s).
  std::vector<std::string> loads;
  for (int id : tests)
    for (const std::string& a :
         {dir + "/test" + std::to_string(id) + "_rings.csv",
          dir + "/test" + std::to_string(id) + "_loads.png", "test " + std::to_string(id)})
      loads.push_back(a);
  run_plot("plot_loads.py", loads);
  std::string figures;
  for (const char* f : {"fig3a.png", "fig3b.png", "fig4.png"})
    if (std::filesystem::exists(dir + "/" + f))
      figures += std::string(", ") + f; // a figure needs at least one of its tests
  folder.commit();
  std::cout << "paper study: " << rows.size() << " tests in " << std::setprecision(3) << total
            << " s (" << jobs << " at a time); wrote " << out << "/summary.csv, report.md"
            << figures << "\n";
  return {std::move(rows), std::move(shapes)};
}

// "mean ± sd" of a spread, to four digits.
std::string mean_sd(const Spread& s) {
  std::ostringstream o;
  o << std::setprecision(4) << s.mean << " ± " << s.sd;
  return o.str();
}

// What the ensemble reads of one seed's study: each test's measures, steps and stop. Under
// mpirun the ranks send it to rank 0 as text (doubles to 17 digits: the same bits back).
struct SeedMeasures {
  int seed = 0;
  std::map<int, TestMeasures> tests;
  std::map<int, long> steps;
  std::map<int, std::string> stop;
};

SeedMeasures seed_measures(int seed, const Study& st) {
  SeedMeasures m{seed, measures_of(st.rows, st.shapes), {}, {}};
  for (const auto& [id, row] : st.rows) {
    m.steps[id] = row.result.steps;
    m.stop[id] = stop_label(row.result);
  }
  return m;
}

// A line per test: id, the measures, steps, then the stop (which may hold spaces).
std::string as_text(const SeedMeasures& m) {
  std::ostringstream o;
  o << std::setprecision(17) << "seed " << m.seed << '\n';
  for (const auto& [id, t] : m.tests)
    o << id << ' ' << t.peak << ' ' << t.t_max << ' ' << t.pulse << ' ' << t.contact << ' '
      << t.incident_energy << ' ' << t.maxima << ' ' << m.steps.at(id) << ' ' << m.stop.at(id)
      << '\n';
  return o.str();
}

// Every seed's measures in a rank's text (as_text, one after the other).
std::vector<SeedMeasures> from_text(const std::string& text) {
  std::vector<SeedMeasures> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::istringstream l(line);
    if (line.rfind("seed ", 0) == 0) {
      out.emplace_back();
      l.ignore(5) >> out.back().seed;
      continue;
    }
    int id = 0;
    TestMeasures t;
    long steps = 0;
    std::string stop;
    l >> id >> t.peak >> t.t_max >> t.pulse >> t.contact >> t.incident_energy >> t.maxima >> steps;
    std::getline(l >> std::ws, stop);
    if (!l || out.empty())
      throw std::runtime_error("paper: a rank sent an unreadable line: " + line);
    out.back().tests[id] = t;
    out.back().steps[id] = steps;
    out.back().stop[id] = stop;
  }
  return out;
}

// ensemble.csv (one row per seed and test) and ensemble.md: how many seeds each statement
// holds for, each test's spread over the seeds, and the quantities behind statements 4 and 6
// seed by seed.
void write_ensemble(const std::string& dir, const std::vector<SeedMeasures>& bags, double window) {
  std::vector<int> seeds;
  std::vector<std::map<int, TestMeasures>> measures;
  for (const SeedMeasures& b : bags) {
    seeds.push_back(b.seed);
    measures.push_back(b.tests);
  }
  dem::write_atomically(dir + "/ensemble.csv", [&](std::ostream& f) {
    f << "seed,test,peak_force,t_max,pulse,maxima,contact_time,steps,stop\n"
      << std::setprecision(10);
    for (std::size_t k = 0; k < seeds.size(); ++k)
      for (const auto& [id, m] : measures[k])
        f << seeds[k] << ',' << id << ',' << m.peak << ',' << m.t_max << ',' << m.pulse << ','
          << m.maxima << ',' << m.contact << ',' << bags[k].steps.at(id) << ','
          << bags[k].stop.at(id) << '\n';
  });
  dem::write_atomically(dir + "/ensemble.md", [&](std::ostream& f) {
    f << std::setprecision(4);
    f << "# The paper's statements over an ensemble of bags\n\n"
      << "Written by `softimpact paper --seeds`. Each seed draws its own grain radii and grid "
         "jitter, so it compacts its own cube and carves its own bags from it; everything "
         "else is the paper's scene. Each seed's study (summary, report, figures) is in "
         "`seed<N>/`. Seeds:";
    for (int s : seeds)
      f << ' ' << s;
    f << ".\n\n| statement | holds for |\n|---|---|\n";
    std::map<int, int> holds, decided;
    for (const auto& m : measures)
      for (const Statement& st : paper_statements(m, window)) {
        ++decided[st.number];
        holds[st.number] += st.holds ? 1 : 0;
      }
    for (const auto& [number, n] : decided)
      f << "| " << number << " | " << holds[number] << " of " << n << " seeds |\n";
    f << "\nPer test, mean ± sample standard deviation over the seeds (times in T_c, forces "
         "in K_moy r_moy):\n\n| test | peak | t_max | pulse | contact | maxima |\n"
         "|---|---|---|---|---|---|\n";
    for (const auto& [id, unused] : measures.front()) {
      (void)unused;
      std::vector<double> peak, t_max, pulse, contact, maxima;
      for (const auto& m : measures) {
        const TestMeasures& t = m.at(id);
        peak.push_back(t.peak);
        t_max.push_back(t.t_max);
        pulse.push_back(t.pulse);
        contact.push_back(t.contact);
        maxima.push_back(t.maxima);
      }
      f << "| " << id << " | " << mean_sd(spread_of(peak)) << " | " << mean_sd(spread_of(t_max))
        << " | " << mean_sd(spread_of(pulse)) << " | " << mean_sd(spread_of(contact)) << " | "
        << mean_sd(spread_of(maxima)) << " |\n";
    }
    auto has = [&](std::initializer_list<int> ids) {
      for (int i : ids)
        if (!measures.front().count(i))
          return false;
      return true;
    };
    if (has({1, 6, 4, 7})) {
      f << "\n## Statement 4: damping does not change the contact duration\n\n"
           "Pulse differences, |a - b| / max(a, b); the statement holds when both are below "
           "20 %.\n\n| seed | pulse 1 / 6 | difference | pulse 4 / 7 | difference |\n"
           "|---|---|---|---|---|\n";
      std::vector<double> a16, a47;
      for (std::size_t k = 0; k < seeds.size(); ++k) {
        const auto& m = measures[k];
        a16.push_back(100 * relative_difference(m.at(1).pulse, m.at(6).pulse));
        a47.push_back(100 * relative_difference(m.at(4).pulse, m.at(7).pulse));
        f << "| " << seeds[k] << " | " << m.at(1).pulse << " / " << m.at(6).pulse << " | "
          << a16.back() << " % | " << m.at(4).pulse << " / " << m.at(7).pulse << " | " << a47.back()
          << " % |\n";
      }
      f << "| mean ± sd | | " << mean_sd(spread_of(a16)) << " % | | " << mean_sd(spread_of(a47))
        << " % |\n";
    }
    if (has({1, 6})) {
      f << "\n## Statement 6: at R = 23, v0 = 0.005, high damping gives a later T_max and a "
           "higher peak\n\nWindows of "
        << window
        << " T_c: a difference of t_max below one window is below the resolution.\n\n"
           "| seed | t_max 1 | t_max 6 | 6 - 1 | peak 1 | peak 6 | 6 / 1 |\n"
           "|---|---|---|---|---|---|---|\n";
      std::vector<double> dt, ratio;
      for (std::size_t k = 0; k < seeds.size(); ++k) {
        const auto& m = measures[k];
        dt.push_back(m.at(6).t_max - m.at(1).t_max);
        ratio.push_back(m.at(6).peak / m.at(1).peak);
        f << "| " << seeds[k] << " | " << m.at(1).t_max << " | " << m.at(6).t_max << " | "
          << dt.back() << " | " << m.at(1).peak << " | " << m.at(6).peak << " | " << ratio.back()
          << " |\n";
      }
      f << "| mean ± sd | | | " << mean_sd(spread_of(dt)) << " | | | " << mean_sd(spread_of(ratio))
        << " |\n";
    }
  });
}

// Every seed's cube (if not cached) and tests: what the study asks of the machine.
std::vector<RunDemand> demand(const Scene& base, const std::vector<int>& tests,
                              const std::vector<int>& seeds) {
  std::vector<RunDemand> d;
  for (int seed : seeds) {
    Scene s = base;
    s.grains.seed = static_cast<std::uint64_t>(seed);
    s.snapshots = false; // the study writes no ParaView series
    for (RunDemand& c : cube_demand(s, 23.0))
      d.push_back(std::move(c));
    for (int id : tests)
      d.push_back(run_demand(paper_scene(s, id), true));
  }
  return d;
}

// Tests side by side on this rank: the machine's share of the cores under mpirun, unless
// --jobs says.
int jobs_per_rank(int jobs, bool given) {
  return given ? jobs : std::max(1, jobs / coupling::job_ranks_here());
}

struct RankJobs {
  int tests, cubes; // side by side on this rank: tests of a study, bags' cubes to compact
};

// The studies of several bags, each rank's share of the seeds (every ranks-th from its rank),
// then the ensemble from rank 0.
int run_ensemble(const Scene& base, const std::vector<int>& tests, const std::vector<int>& seeds,
                 RankJobs rank_jobs, const std::string& dir, const Checkpoints& saves) {
  const int ranks = coupling::job_size(), rank = coupling::job_rank();
  // An ensemble of an earlier call must not outlive a failure of this one.
  auto clear_ensemble = [&] {
    if (rank != 0)
      return;
    make_directory(dir); // each seed's study a result folder of its own inside
    mark_as_result(dir);
    std::filesystem::remove(dir + "/ensemble.md");
    std::filesystem::remove(dir + "/ensemble.csv");
  };
  coupling::on_every_job_rank_or_throw(coupling::caught(clear_ensemble), "paper");
  // The ensemble's folder is not staged (each seed's study is): a stop says what it holds.
  auto stopped_in = [&](const Stopped& e) {
    return Stopped(e.signal, e.note,
                   dir + " keeps each seed's study whole (this call's or an earlier one's) and "
                         "no ensemble.md or ensemble.csv, which a finished call writes");
  };
  // This rank's bags' cubes first, side by side: a cold cache fills in parallel.
  auto fill_my_cubes = [&] {
    std::vector<Scene> bags;
    for (std::size_t k = static_cast<std::size_t>(rank); k < seeds.size();
         k += static_cast<std::size_t>(ranks)) {
      bags.push_back(base);
      bags.back().grains.seed = static_cast<std::uint64_t>(seeds[k]);
    }
    try {
      fill_cube_cache(bags, 23.0, rank_jobs.cubes);
    } catch (const Stopped& e) {
      throw stopped_in(e);
    }
  };
  coupling::on_every_job_rank_or_throw(coupling::caught(fill_my_cubes), "paper");
  std::string mine; // this rank's bags' measures, for rank 0
  auto run_my_seeds = [&] {
    for (std::size_t k = static_cast<std::size_t>(rank); k < seeds.size();
         k += static_cast<std::size_t>(ranks)) {
      Scene s = base;
      s.grains.seed = static_cast<std::uint64_t>(seeds[k]);
      std::cerr << "seed " << seeds[k] << " (" << k + 1 << " of " << seeds.size() << ")\n";
      const std::string seed = "seed" + std::to_string(seeds[k]);
      try {
        const Study st = run_study(s, tests, rank_jobs.tests, dir + "/" + seed, saves, seed + "_");
        mine += as_text(seed_measures(seeds[k], st));
      } catch (const Stopped& e) {
        throw stopped_in(e);
      }
    }
  };
  coupling::on_every_job_rank_or_throw(coupling::caught(run_my_seeds), "paper");
  const std::vector<std::string> sent = coupling::gathered_at_first_job_rank(mine);
  if (rank != 0)
    return 0;
  std::map<int, SeedMeasures> by_seed;
  for (const std::string& text : sent)
    for (SeedMeasures& m : from_text(text))
      by_seed[m.seed] = std::move(m);
  std::vector<SeedMeasures> bags;
  for (int seed : seeds)
    bags.push_back(by_seed.at(seed));
  write_ensemble(dir, bags, base.impact.window);
  std::cout << "ensemble of " << seeds.size() << " bags"
            << (ranks > 1 ? " on " + std::to_string(ranks) + " ranks" : "") << ": wrote " << dir
            << "/ensemble.md and ensemble.csv (each seed's study in " << dir << "/seed<N>)\n";
  return 0;
}

} // namespace

int paper_command(const Args& given) {
  // --resume OUT: the arguments it was started with (apps/checkpoint.h).
  const CommandLine line =
      command_line("paper", given, {"--threads", "--jobs", "--checkpoint-every", "--max-hours"},
                   {"--no-limits"});
  const Options o(line.args,
                  {"--out", "--tests", "--cache-dir", "--dt", "--threads", "--jobs", "--max-steps",
                   "--target-overlap", "--stop-fraction", "--seeds", "--max-hours",
                   "--checkpoint-every"},
                  {"--repulsive-only", "--no-limits"}, 0);
  if (!o.has("--out"))
    throw UsageError("--out DIR is required (softimpact paper --out DIR)");
  const std::string dir = o.get("--out");
  check_output_directory(dir, "--out");
  const Checkpoints saves(checkpoint_policy(o), "paper", dir, line, "", "", "");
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
  const int side_by_side =
      static_cast<int>(o.get_whole("--jobs", std::max(1, cores / base.threads), 1, 64));
  const int jobs = std::min<int>(side_by_side, static_cast<int>(tests.size()));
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
  // An ensemble of bags: each seed draws its own radii and grid jitter, so its own cube (and
  // bags). A bag is chaotic (docs/speed_accuracy.md): a verdict that one bag gives may not
  // survive another, and the spread over seeds says which ones do.
  const std::vector<int> seeds = distinct_seeds(o, static_cast<int>(base.grains.seed));
  // Under mpirun the bags are spread over the ranks, each rank's study the bits of a serial
  // one, and rank 0 writes the ensemble.
  coupling::on_every_job_rank_or_throw(coupling::caught([&] {
                                         check_fits_here(o, demand(base, tests, seeds),
                                                         jobs * coupling::job_size(), dir);
                                       }),
                                       "paper");
  const int rank_jobs = jobs_per_rank(jobs, o.has("--jobs")); // collective: every rank asks
  const int rank_cubes = jobs_per_rank(side_by_side, o.has("--jobs")); // bags' cubes at a time
  try {
    if (seeds.size() == 1) {
      base.grains.seed = static_cast<std::uint64_t>(seeds.front());
      if (coupling::job_rank() == 0) // one bag: one rank
        run_study(base, tests, rank_jobs, dir, saves, "");
    } else {
      run_ensemble(base, tests, seeds, {rank_jobs, rank_cubes}, dir, saves);
    }
  } catch (const dem::Diverged&) {
    saves.remove(); // it would diverge again
    throw;
  }
  if (coupling::job_rank() == 0)
    saves.remove();
  return 0;
}

} // namespace softimpact::app
