#include "studies/throughput_bench.h"

#include "coupling/bags.h"
#include "coupling/progress_line.h"
#include "coupling/pulse.h"
#include "coupling/result_folder.h"
#include "coupling/scene_run.h"
#include "dem/io.h"
#include "studies/lammps_peer.h"
#include "studies/paper_tests.h"
#include "studies/side_by_side.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <sys/resource.h>
#include <thread>

namespace softimpact::studies {

using namespace coupling;

namespace {

std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  for (std::string line; std::getline(f, line);)
    if (line.rfind("model name", 0) == 0)
      return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

// The round trip of one cache line between two threads, in ns (best of five runs; 0 with a
// single CPU): the price of a force or a position that one thread wrote and the other reads.
// On a shared VM it changes with where the host puts the vCPUs, and with it what two threads
// gain on one bag (docs/performance.md), so the bench reports it beside that figure.
double line_round_trip_ns() {
  if (std::thread::hardware_concurrency() < 2)
    return 0;
  double best = 0;
  for (int run = 0; run < 5; ++run) {
    alignas(64) std::atomic<long> flag{0};
    constexpr long trips = 20000;
    std::thread other([&] {
      for (long k = 0; k < trips; ++k) {
        while (flag.load(std::memory_order_acquire) != 2 * k + 1) {
        }
        flag.store(2 * k + 2, std::memory_order_release);
      }
    });
    const double t0 = wall_clock();
    for (long k = 0; k < trips; ++k) {
      flag.store(2 * k + 1, std::memory_order_release);
      while (flag.load(std::memory_order_acquire) != 2 * k + 2) {
      }
    }
    const double ns = 1e9 * (wall_clock() - t0) / trips;
    other.join();
    best = run == 0 ? ns : std::min(best, ns);
  }
  return best;
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

std::string side_by_side_header(const ThroughputBench& b) {
  std::ostringstream md;
  md << "## Side by side with LAMMPS (whole impact run, same bag, laws, dt, steps)\n\n"
     << "| test | grains | steps | ours 1 thread, first run (s) | Mps/s | LAMMPS (s) | Mps/s | "
        "ratio | ";
  for (int th : b.threads)
    if (th > 1)
      md << "ours " << th << " threads (s) | speed-up (fastest of " << b.repeats << " each) | ";
  md << "peak ours / LAMMPS | pulse ours / LAMMPS | first window ours / LAMMPS |\n|";
  for (int c = 0; c < 11 + 2 * int(b.threads.size() - 1); ++c)
    md << "---|";
  md << "\n";
  return md.str();
}

// Our runs of one bag: each thread count `repeats` times, the counts alternating, so that a
// slow minute of the machine does not fall on one of them only. Before each run, the round
// trip of a cache line between two threads shows the state of the machine.
struct OursRuns {
  std::map<int, coupling::ImpactResult> first; // each count's first run
  std::map<int, double> fastest;               // each count's fastest wall time
  bool same_bits = true;
  std::string listing; // every run, for the report
};

OursRuns ours_at_each_count(const ThroughputBench& b, Scene s, const dem::Impactor& bag, int test) {
  OursRuns o;
  std::ostringstream every;
  every << std::setprecision(4) << "- test " << test << ":";
  for (int r = 0; r < b.repeats; ++r)
    for (int th : b.threads) {
      s.threads = th;
      const double trip = line_round_trip_ns();
      coupling::ImpactResult res = run_impact(s, bag, b.dir, RunFiles{false, false, ""}, "ours");
      std::cerr << "test " << test << ", " << th << " thread(s): " << res.wall_seconds << " s, "
                << res.particle_steps_per_second / 1e6 << " Mps/s (round trip " << trip << " ns)\n";
      every << " " << th << " thread(s) " << res.wall_seconds << " s (" << trip << " ns);";
      o.fastest[th] = r == 0 ? res.wall_seconds : std::min(o.fastest[th], res.wall_seconds);
      if (r == 0)
        o.first[th] = std::move(res);
      else
        o.same_bits = o.same_bits && res.step_force == o.first[th].step_force;
    }
  const auto& one = o.first[b.threads.front()];
  for (int th : b.threads)
    o.same_bits = o.same_bits && o.first[th].step_force == one.step_force;
  every << (o.same_bits ? " every run has the same bits.\n" : " the runs DIFFER in their bits.\n");
  o.listing = every.str();
  return o;
}

// Two copies of the run at once, one thread each: what a sweep gets from the cores
// (independent runs share no data). A row of the report's table.
std::string two_runs_at_once(const ThroughputBench& b, Scene s, const dem::Impactor& bag, int test,
                             const OursRuns& ours) {
  s.threads = 1;
  coupling::ImpactResult side[2];
  const double t0 = wall_clock();
  const auto errors = run_side_by_side(2, 2, [&](std::size_t k) {
    side[k] = run_impact(s, bag, b.dir, RunFiles{false, false, "", false}, "");
  });
  for (const std::exception_ptr& e : errors)
    if (e)
      std::rethrow_exception(e);
  const double both = wall_clock() - t0;
  // Against the fastest one-thread run, as the speed-up: a slow first run would flatter it.
  const double alone = ours.fastest.at(b.threads.front());
  const auto& one = ours.first.at(b.threads.front());
  const bool same = side[0].step_force == one.step_force && side[1].step_force == one.step_force;
  std::ostringstream row;
  row << std::setprecision(4) << "| " << test << " | " << alone << " | " << both << " | "
      << 2 * alone / both << " | " << (same ? "yes" : "NO") << " |\n";
  return row.str();
}

// One row of the side-by-side table: our runs of the test's bag and LAMMPS's.
std::string side_by_side_row(const ThroughputBench& b, int test, const dem::Impactor& bag,
                             const OursRuns& ours, const LammpsRun& l, double window) {
  const auto& one = ours.first.at(b.threads.front());
  const double n = bag.particles.size();
  std::ostringstream md;
  md << std::setprecision(4) << "| " << test << " | " << n << " | " << one.steps << " | "
     << one.wall_seconds << " | " << one.particle_steps_per_second / 1e6 << " | ";
  if (l.ran)
    md << l.loop_seconds << " | " << n * l.steps / l.loop_seconds / 1e6 << " | "
       << l.loop_seconds / one.wall_seconds << " | ";
  else
    md << "- | - | - (" << l.why << ") | ";
  for (int th : b.threads)
    if (th > 1)
      md << ours.fastest.at(th) << " | " << ours.fastest.at(b.threads.front()) / ours.fastest.at(th)
         << " | ";
  const auto peak_of = [](const std::vector<double>& f) {
    return f.empty() ? 0.0 : *std::max_element(f.begin(), f.end());
  };
  const double peak_a = peak_of(one.window_force);
  const double pulse_a = pulse_of(one.window_time, one.window_force, peak_a, window).span();
  if (l.ran) {
    const double peak_b = peak_of(l.f), pulse_b = pulse_of(l.t, l.f, peak_b, window).span();
    md << peak_a / peak_b << " (" << peak_a << " / " << peak_b << ") | " << pulse_a / pulse_b
       << " (" << pulse_a << " / " << pulse_b << ") | ";
    // The first window comes before the chaos acts (a bag's peak moves by several per cent
    // with a last-bit change, docs/speed_accuracy.md): there the two codes meet or not.
    if (!one.window_force.empty() && !l.f.empty())
      md << std::setprecision(6) << one.window_force[0] / l.f[0] << std::setprecision(4) << " ("
         << one.window_force[0] << " / " << l.f[0] << ") |\n";
    else
      md << "- |\n";
  } else {
    md << peak_a << " / - | " << pulse_a << " / - | - |\n";
  }
  return md.str();
}

// The cost per particle-step against the bag's size. The sizes run in rounds, one after the
// other within each round, and each keeps its fastest round: on a shared machine a long run
// (R = 40) is more likely than a short one to meet a slow minute, and a single pass would
// compare the minutes more than the sizes.
struct SizeRun {
  double radius;
  int threads;
  std::size_t grains, joints;
  std::vector<double> seconds;
  double ns = 0, bytes = 0;
};

std::vector<SizeRun> size_runs(const ThroughputBench& b, const dem::CompactedCube& cube) {
  const double rmax = *std::max_element(b.radii.begin(), b.radii.end());
  const dem::CompactedCube big = rmax > 23 ? obtain_cube(b.base, rmax, true) : cube;
  std::vector<dem::Impactor> bags;
  std::vector<SizeRun> runs;
  for (double r : b.radii) {
    Scene s = b.base;
    s.carve.radius = r;
    bags.push_back(obtain_impactor(s, &big));
    for (int th : b.threads)
      runs.push_back({r, th, bags.back().particles.size(), bags.back().joints.size(), {}});
  }
  for (int round = 0; round < b.size_rounds; ++round)
    for (std::size_t k = 0; k < runs.size(); ++k) {
      SizeRun& run = runs[k];
      Scene s = b.base;
      s.carve.radius = run.radius;
      s.impact.max_steps = b.size_steps;
      s.threads = run.threads;
      const auto res =
          run_impact(s, bags[k / b.threads.size()], b.dir, RunFiles{false, false, ""}, "size");
      run.seconds.push_back(res.wall_seconds);
      const double ns = 1e9 * res.wall_seconds / (double(run.grains) * res.steps);
      run.ns = round == 0 ? ns : std::min(run.ns, ns);
      run.bytes = double(res.memory_bytes) / run.grains;
    }
  return runs;
}

std::string size_study(const ThroughputBench& b, const dem::CompactedCube& cube) {
  std::ostringstream md;
  md << std::setprecision(4) << "\n## Cost per particle-step against bag size (" << b.size_steps
     << " steps from the start of test 3's scene, v0 = 0.02, alpha = 0.01; fastest of "
     << b.size_rounds << " rounds, the sizes one after the other in each)\n\n"
     << "| R | grains | joints | threads | s (fastest) | every round (s) | ns per particle-step | "
        "bytes per grain (accounted) |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  const std::vector<SizeRun> runs = size_runs(b, cube);
  for (const SizeRun& run : runs) {
    md << "| " << run.radius << " | " << run.grains << " | " << run.joints << " | " << run.threads
       << " | " << *std::min_element(run.seconds.begin(), run.seconds.end()) << " | ";
    for (std::size_t r = 0; r < run.seconds.size(); ++r)
      md << (r ? ", " : "") << run.seconds[r];
    md << " | " << run.ns << " | " << run.bytes << " |\n";
  }
  // The spread of the cost over the sizes, per thread count.
  for (int th : b.threads) {
    const SizeRun *lo = nullptr, *hi = nullptr;
    for (const SizeRun& run : runs)
      if (run.threads == th) {
        if (!lo || run.ns < lo->ns)
          lo = &run;
        if (!hi || run.ns > hi->ns)
          hi = &run;
      }
    if (lo)
      md << "\n"
         << th << " thread(s): the costliest size (R = " << hi->radius << ") costs "
         << hi->ns / lo->ns << " times the cheapest (R = " << lo->radius << ") per particle-step.";
  }
  md << "\n";
  return md.str();
}

} // namespace

std::string run_throughput_bench(const ThroughputBench& b) {
  make_directory(b.dir);
  mark_as_result(b.dir); // written in place (its report names the LAMMPS logs by path)
  std::ostringstream md;
  md << std::setprecision(4);
  const double round_trip_start = line_round_trip_ns();
  md << "Machine: " << cpu_model() << ", " << std::thread::hardware_concurrency()
     << " logical CPUs; every figure below is from this one run of `softimpact bench`.\n\n"
     << side_by_side_header(b);
  const dem::CompactedCube cube = obtain_cube(b.base, 23.0, true);
  std::string every_run, two_at_once, tables;
  for (int test : b.tests) {
    Scene s = paper_scene(b.base, test);
    const dem::Impactor bag = obtain_impactor(s, &cube);
    const OursRuns ours = ours_at_each_count(b, s, bag, test);
    every_run += ours.listing;
    LammpsRun l;
    l.why = "--no-lammps";
    if (b.lammps)
      l = run_lammps(bag, s, ours.first.at(b.threads.front()).steps,
                     b.dir + "/lammps_test" + std::to_string(test));
    if (l.ran)
      tables += " test " + std::to_string(test) + ", " + std::to_string(l.joint_tables) + ";";
    const std::string row = side_by_side_row(b, test, bag, ours, l, s.impact.window);
    md << row;
    std::cerr << row;
    if (b.threads.size() > 1 && std::thread::hardware_concurrency() > 1)
      two_at_once += two_runs_at_once(b, s, bag, test, ours);
  }
  if (!tables.empty())
    md << "\nLAMMPS's joints are `bond_style table` entries, one table per distinct rest length ("
       << tables.substr(1, tables.size() - 2)
       << "), each exact at its rest length: no rest length is rounded. The first windows come "
          "before the chaos: a bag's peak moves by several per cent with a last-bit change "
          "(docs/speed_accuracy.md).\n";
  md << "\nEvery run of ours (round trip of a cache line between two threads just before it):\n"
     << every_run;
  if (!two_at_once.empty())
    md << "\n## Two runs side by side, one thread each (a sweep on two cores)\n\n"
       << "| test | one run alone, fastest above (s) | two runs at once (s) | throughput, two runs "
          "/ one | "
          "same bits as alone |\n|---|---|---|---|---|\n"
       << two_at_once;
  md << size_study(b, cube);
  md << "\nRound trip of a cache line between two threads (what data written by one thread "
        "costs the other): "
     << round_trip_start << " ns at the start of this bench, " << line_round_trip_ns()
     << " ns at its end.\n";
  md << "\nPeak resident memory of this process (cubes and all): " << peak_rss_mb() << " MB.\n";
  dem::write_atomically(b.dir + "/bench.md", [&](std::ostream& f) { f << md.str(); });
  return md.str();
}

} // namespace softimpact::studies
