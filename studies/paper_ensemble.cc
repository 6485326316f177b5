#include "studies/paper_ensemble.h"

#include "coupling/bags.h"
#include "coupling/job_ranks.h"
#include "coupling/relative_error.h"
#include "coupling/result_folder.h"
#include "coupling/spread.h"
#include "coupling/stop_request.h"
#include "dem/io.h"
#include "studies/paper_study.h"
#include "studies/statements.h"

#include <filesystem>
#include <initializer_list>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace softimpact::studies {

using namespace coupling;

namespace {

// What the ensemble reads of one seed's study: each test's measures, steps and stop. Under
// mpirun the ranks send it to rank 0 as text (doubles to 17 digits: the same bits back).
struct SeedMeasures {
  int seed = 0;
  std::map<int, TestMeasures> tests;
  std::map<int, long> steps;
  std::map<int, std::string> stop;
};

SeedMeasures seed_measures(int seed, const PaperStudy& st) {
  SeedMeasures m{seed, measures_of(st), {}, {}};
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

} // namespace

// The studies of several bags, each rank's share of the seeds (every ranks-th from its rank),
// then the ensemble from rank 0.
void run_paper_ensemble(const Scene& base, const std::vector<int>& tests,
                        const std::vector<int>& seeds, RankJobs rank_jobs, const std::string& dir,
                        const Checkpoints& saves) {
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
    for (std::size_t k : coupling::this_ranks_share(seeds.size()))
      bags.push_back(with_bag_seed(base, seeds[k]));
    try {
      fill_cube_cache(bags, 23.0, rank_jobs.cubes);
    } catch (const Stopped& e) {
      throw stopped_in(e);
    }
  };
  coupling::on_every_job_rank_or_throw(coupling::caught(fill_my_cubes), "paper");
  std::string mine; // this rank's bags' measures, for rank 0
  auto run_my_seeds = [&] {
    for (std::size_t k : coupling::this_ranks_share(seeds.size())) {
      const Scene s = with_bag_seed(base, seeds[k]);
      std::cerr << "seed " << seeds[k] << " (" << k + 1 << " of " << seeds.size() << ")\n";
      const std::string seed = "seed" + std::to_string(seeds[k]);
      try {
        const PaperStudy st =
            run_paper_study(s, tests, rank_jobs.tests, dir + "/" + seed, saves, seed + "_");
        mine += as_text(seed_measures(seeds[k], st));
      } catch (const Stopped& e) {
        throw stopped_in(e);
      }
    }
  };
  coupling::on_every_job_rank_or_throw(coupling::caught(run_my_seeds), "paper");
  const std::vector<std::string> sent = coupling::gathered_at_first_job_rank(mine);
  if (rank != 0)
    return;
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
}

} // namespace softimpact::studies
