// `softimpact bench`: DEM throughput, side by side with LAMMPS (Debian's `lmp`, when
// installed) on the same bag, laws, dt and step count; thread and size scaling; memory.
// A benchmark, not a test: the ratios come from runs made one after the other in one call.
#include "apps/child_process.h"
#include "apps/commands.h"
#include "apps/parameters.h"
#include "apps/result_folder.h"
#include "apps/study.h"
#include "dem/contact_law.h"
#include "dem/io.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <sys/resource.h>
#include <thread>

namespace softimpact::app {

namespace {

namespace fs = std::filesystem;

struct Shape {
  double peak = 0, contact = 0;
};

// Peak of the windowed force and the span of windows above 2 % of it.
Shape shape_of(const std::vector<double>& t, const std::vector<double>& f, double window) {
  Shape s;
  for (double v : f)
    s.peak = std::max(s.peak, v);
  double first = -1, last = -1;
  for (std::size_t k = 0; k < f.size(); ++k)
    if (f[k] > pulse_fraction * s.peak) {
      if (first < 0)
        first = t[k] - window;
      last = t[k];
    }
  s.contact = first < 0 ? 0 : last - first;
  return s;
}

struct LammpsRun {
  bool ran = false;
  std::string why;
  double loop_seconds = 0;
  long steps = 0;
  std::vector<double> t, f; // window forces from the bag's momentum change
};

// Tension-only joints: LAMMPS's bond_style table with one table per rest-length bin.
constexpr int rest_bins = 64;

LammpsRun run_lammps(const dem::Impactor& bag, const Scene& s, long steps, const std::string& dir) {
  LammpsRun out;
  if (!on_path("lmp")) {
    out.why = "lmp not installed (apt-get install lammps)";
    return out;
  }
  fs::create_directories(dir);
  const auto& p = bag.particles;
  const double h0 = s.carve.radius + s.impact.gap;
  double rmin = 1e300, rmax = 0;
  for (double L : bag.joints.rest_length) {
    rmin = std::min(rmin, L);
    rmax = std::max(rmax, L);
  }
  const double bin = (rmax - rmin) / rest_bins + 1e-12;
  auto bin_of = [&](double L) { return std::min(rest_bins - 1, int((L - rmin) / bin)); };
  {
    std::ofstream d(dir + "/bag.data");
    d << std::setprecision(17) << "SoftImpact bag\n\n"
      << p.size() << " atoms\n1 atom types\n"
      << bag.joints.size() << " bonds\n"
      << rest_bins << " bond types\n\n"
      << "-200 200 xlo xhi\n-200 200 ylo yhi\n-10 400 zlo zhi\n\nAtoms # hybrid sphere bond\n\n";
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double density = p.mass[i] / (4.0 / 3.0 * M_PI * std::pow(p.radius[i], 3));
      d << i + 1 << " 1 " << p.x[i] << ' ' << p.y[i] << ' ' << p.z[i] + h0 << ' ' << 2 * p.radius[i]
        << ' ' << density << " 1\n";
    }
    d << "\nVelocities\n\n";
    for (std::size_t i = 0; i < p.size(); ++i)
      d << i + 1 << " 0 0 " << -s.impact.speed << " 0 0 0\n";
    d << "\nBonds\n\n";
    for (std::size_t b = 0; b < bag.joints.size(); ++b)
      d << b + 1 << ' ' << bin_of(bag.joints.rest_length[b]) + 1 << ' ' << bag.joints.i[b] + 1
        << ' ' << bag.joints.j[b] + 1 << '\n';
  }
  {
    // Each table: zero force below its rest length, k (r - L) pulling above.
    std::ofstream t(dir + "/joints.table");
    t << std::setprecision(17);
    const double k = dem::series_stiffness(p.stiffness[0], p.stiffness[0]);
    for (int b = 0; b < rest_bins; ++b) {
      const double L = rmin + (b + 0.5) * bin;
      t << "J" << b << "\nN 400\n\n";
      for (int n = 0; n < 400; ++n) {
        const double r = 0.5 + 4.0 * n / 399.0;
        const double st = std::max(0.0, r - L);
        t << n + 1 << ' ' << r << ' ' << 0.5 * k * st * st << ' ' << -k * st << '\n';
      }
      t << '\n';
    }
  }
  const double K = p.stiffness[0];
  // gran/hooke applies m_eff * gamma_n * v_n: gamma_n = 2 alpha sqrt(k / m_eff) matches eq. 6
  // for the unit grain pair (k = K/2, m_eff = 1/2); the wall uses m_eff = m_i.
  const double gamma_pair = 2 * s.contact.alpha * std::sqrt((K / 2) / 0.5);
  const double gamma_wall = 2 * s.contact.alpha * std::sqrt(K / 1.0);
  const long every = coupling::steps_per_window(s.impact.window, s.impact.dt);
  {
    std::ofstream in(dir + "/in.bag");
    in << std::setprecision(17) << "units lj\natom_style hybrid sphere bond\n"
       << "boundary m m m\ncomm_modify vel yes\nnewton on\n"
       << "read_data bag.data\n"
       << "pair_style gran/hooke " << K / 2 << " 0 " << gamma_pair << " 0 0 0\n"
       << "pair_coeff * *\n"
       << "bond_style table linear 400\n";
    for (int b = 0; b < rest_bins; ++b)
      in << "bond_coeff " << b + 1 << " joints.table J" << b << "\n";
    in << "special_bonds lj/coul 1 1 1\n"
       << "neighbor " << dem::default_skin << " bin\nneigh_modify delay 0 every 1 check yes\n"
       << "fix integrate all nve/sphere\n"
       << "fix plane all wall/gran hooke " << K << " 0 " << gamma_wall << " 0 0 0 zplane 0 NULL\n"
       << "timestep " << s.impact.dt << "\n"
       << "variable pz equal mass(all)*vcm(all,z)\n"
       << "thermo_style custom step v_pz\nthermo " << every
       << "\nthermo_modify format float %.17g lost ignore\n"
       << "run " << steps << "\n";
  }
  if (run_program({"lmp", "-in", "in.bag", "-log", "log.lammps", "-screen", "none"}, dir) != 0) {
    out.why = "lmp failed: see " + dir + "/log.lammps";
    return out;
  }
  std::ifstream log(dir + "/log.lammps");
  std::string line;
  bool table = false;
  double last_pz = NAN;
  while (std::getline(log, line)) {
    if (line.rfind("Loop time of", 0) == 0) {
      std::sscanf(line.c_str(), "Loop time of %lf", &out.loop_seconds);
      table = false;
    }
    if (line.find("Step") != std::string::npos && line.find("v_pz") != std::string::npos) {
      table = true;
      continue;
    }
    if (table) {
      long step;
      double pz;
      if (std::sscanf(line.c_str(), "%ld %lf", &step, &pz) == 2) {
        if (!std::isnan(last_pz)) {
          out.t.push_back(step * s.impact.dt);
          out.f.push_back((pz - last_pz) / s.impact.window);
        }
        last_pz = pz;
        out.steps = step;
      }
    }
  }
  out.ran = out.loop_seconds > 0;
  if (!out.ran)
    out.why = "no loop time in " + dir + "/log.lammps";
  return out;
}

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

} // namespace

int bench_command(const Args& args) {
  const Options o(args,
                  {"--out", "--tests", "--threads", "--radii", "--size-steps", "--size-rounds",
                   "--cache-dir", "--repeats"},
                  {"--no-lammps"}, 0);
  if (!o.has("--out"))
    throw UsageError("--out DIR is required");
  const std::string dir = o.get("--out");
  check_output_directory(dir, "--out");
  const std::vector<int> tests = o.get_int_list("--tests", {3, 4}, 1, 7);
  const std::vector<int> threads = o.get_int_list("--threads", {1, 2}, 1, 256);
  // Every figure is a ratio to the one-thread run (LAMMPS runs on one core), so the list
  // starts with it; each count once, in increasing order, gives each its own column.
  bool increasing = !threads.empty() && threads.front() == 1;
  for (std::size_t k = 1; k < threads.size(); ++k)
    increasing = increasing && threads[k] > threads[k - 1];
  if (!increasing) {
    std::string given;
    for (int th : threads)
      given += (given.empty() ? "" : ",") + std::to_string(th);
    throw UsageError("option --threads: " + given +
                     " is not allowed; give increasing thread counts that start with 1 (the "
                     "run every figure is compared with), e.g. 1,2");
  }
  const std::vector<double> radii = o.get_double_list("--radii", {9, 17, 23, 40}, 1, 200);
  const long size_steps = static_cast<long>(o.get_whole("--size-steps", 3000, 10, 1e8));
  const int size_rounds = static_cast<int>(o.get_whole("--size-rounds", 3, 1, 100));
  const int repeats = static_cast<int>(o.get_whole("--repeats", 2, 1, 20));
  Scene base = default_scene();
  if (o.has("--cache-dir"))
    base.cache_directory = o.get("--cache-dir");
  // Cubes compact with every thread asked for (their bits do not depend on it).
  base.threads = *std::max_element(threads.begin(), threads.end());
  make_directory(dir);
  mark_as_result(dir); // written in place (its report names the LAMMPS logs by path)
  std::ostringstream md;
  md << std::setprecision(4);
  const double round_trip_start = line_round_trip_ns();
  md << "Machine: " << cpu_model() << ", " << std::thread::hardware_concurrency()
     << " logical CPUs; every figure below is from this one run of `softimpact bench`.\n\n";
  md << "## Side by side with LAMMPS (whole impact run, same bag, laws, dt, steps)\n\n"
     << "| test | grains | steps | ours 1 thread, first run (s) | Mps/s | LAMMPS (s) | Mps/s | "
        "ratio | ";
  for (int th : threads)
    if (th > 1)
      md << "ours " << th << " threads (s) | speed-up (fastest of " << repeats << " each) | ";
  md << "peak ours / LAMMPS | pulse ours / LAMMPS |\n|";
  for (int c = 0; c < 10 + 2 * int(threads.size() - 1); ++c)
    md << "---|";
  md << "\n";
  const dem::CompactedCube cube = obtain_cube(base, 23.0, true);
  std::ostringstream side_by_side, every_run;
  side_by_side << std::setprecision(4);
  every_run << std::setprecision(4);
  for (int test : tests) {
    Scene s = paper_scene(base, test);
    const dem::Impactor bag = obtain_impactor(s, &cube);
    // Each thread count runs `repeats` times, the counts alternating, so that a slow minute
    // of the machine does not fall on one of them only; the speed-up compares the fastest
    // runs, LAMMPS the first one-thread run (LAMMPS runs once). Before each run, the round
    // trip of a cache line between two threads shows the state of the machine.
    std::map<int, coupling::ImpactResult> ours;
    std::map<int, double> fastest;
    bool same_bits = true;
    every_run << "- test " << test << ":";
    for (int r = 0; r < repeats; ++r)
      for (int th : threads) {
        s.threads = th;
        const double trip = line_round_trip_ns();
        coupling::ImpactResult res = run_impact(s, bag, dir, RunFiles{false, false, ""}, "ours");
        std::cerr << "test " << test << ", " << th << " thread(s): " << res.wall_seconds << " s, "
                  << res.particle_steps_per_second / 1e6 << " Mps/s (round trip " << trip
                  << " ns)\n";
        every_run << " " << th << " thread(s) " << res.wall_seconds << " s (" << trip << " ns);";
        fastest[th] = r == 0 ? res.wall_seconds : std::min(fastest[th], res.wall_seconds);
        if (r == 0)
          ours[th] = std::move(res);
        else
          same_bits = same_bits && res.step_force == ours[th].step_force;
      }
    const auto& one = ours[threads.front()];
    for (int th : threads)
      same_bits = same_bits && ours[th].step_force == one.step_force;
    every_run << (same_bits ? " every run has the same bits.\n"
                            : " the runs DIFFER in their bits.\n");
    const Shape a = shape_of(one.window_time, one.window_force, s.impact.window);
    LammpsRun l;
    if (o.has("--no-lammps"))
      l.why = "--no-lammps";
    else
      l = run_lammps(bag, s, one.steps, dir + "/lammps_test" + std::to_string(test));
    const double n = bag.particles.size();
    md << "| " << test << " | " << n << " | " << one.steps << " | " << one.wall_seconds << " | "
       << one.particle_steps_per_second / 1e6 << " | ";
    if (l.ran)
      md << l.loop_seconds << " | " << n * l.steps / l.loop_seconds / 1e6 << " | "
         << l.loop_seconds / one.wall_seconds << " | ";
    else
      md << "- | - | - (" << l.why << ") | ";
    for (int th : threads)
      if (th > 1)
        md << fastest[th] << " | " << fastest[threads.front()] / fastest[th] << " | ";
    if (l.ran) {
      const Shape b = shape_of(l.t, l.f, s.impact.window);
      md << a.peak / b.peak << " (" << a.peak << " / " << b.peak << ") | " << a.contact / b.contact
         << " (" << a.contact << " / " << b.contact << ") |\n";
    } else {
      md << a.peak << " / - | " << a.contact << " / - |\n";
    }
    std::cerr << md.str().substr(md.str().rfind("\n| " + std::to_string(test)) + 1);
    // Two copies of the run at once, one thread each: what a sweep gets from the cores
    // (independent runs share no data).
    if (threads.size() > 1 && std::thread::hardware_concurrency() > 1) {
      s.threads = 1;
      coupling::ImpactResult side[2];
      const double t0 = wall_clock();
      std::exception_ptr failed;
      std::thread other([&] {
        try {
          side[1] = run_impact(s, bag, dir, RunFiles{false, false, "", false}, "");
        } catch (...) {
          failed = std::current_exception();
        }
      });
      try {
        side[0] = run_impact(s, bag, dir, RunFiles{false, false, "", false}, "");
      } catch (...) {
        other.join();
        throw;
      }
      other.join();
      if (failed)
        std::rethrow_exception(failed);
      const double both = wall_clock() - t0;
      // Against the fastest one-thread run, as the speed-up: a slow first run would flatter it.
      const double alone = fastest[threads.front()];
      side_by_side << "| " << test << " | " << alone << " | " << both << " | " << 2 * alone / both
                   << " | "
                   << (side[0].step_force == one.step_force && side[1].step_force == one.step_force
                           ? "yes"
                           : "NO")
                   << " |\n";
    }
  }
  md << "\nEvery run of ours (round trip of a cache line between two threads just before it):\n"
     << every_run.str();
  if (!side_by_side.str().empty())
    md << "\n## Two runs side by side, one thread each (a sweep on two cores)\n\n"
       << "| test | one run alone, fastest above (s) | two runs at once (s) | throughput, two runs "
          "/ one | "
          "same bits as alone |\n|---|---|---|---|---|\n"
       << side_by_side.str();

  // The sizes run in rounds, one after the other within each round, and each keeps its fastest
  // round: on a shared machine a long run (R = 40) is more likely than a short one to meet a
  // slow minute, and a single pass would compare the minutes more than the sizes.
  md << "\n## Cost per particle-step against bag size (" << size_steps
     << " steps from the start of test 3's scene, v0 = 0.02, alpha = 0.01; fastest of "
     << size_rounds << " rounds, the sizes one after the other in each)\n\n"
     << "| R | grains | joints | threads | s (fastest) | every round (s) | ns per particle-step | "
        "bytes per grain (accounted) |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  const double rmax = *std::max_element(radii.begin(), radii.end());
  const dem::CompactedCube big = rmax > 23 ? obtain_cube(base, rmax, true) : cube;
  struct SizeRun {
    double radius;
    int threads;
    std::size_t grains, joints;
    std::vector<double> seconds;
    double ns = 0, bytes = 0;
  };
  std::vector<dem::Impactor> bags;
  std::vector<SizeRun> size_runs;
  for (double r : radii) {
    Scene s = base;
    s.carve.radius = r;
    bags.push_back(obtain_impactor(s, &big));
    for (int th : threads)
      size_runs.push_back({r, th, bags.back().particles.size(), bags.back().joints.size(), {}});
  }
  for (int round = 0; round < size_rounds; ++round)
    for (std::size_t k = 0; k < size_runs.size(); ++k) {
      SizeRun& run = size_runs[k];
      Scene s = base;
      s.carve.radius = run.radius;
      s.impact.max_steps = size_steps;
      s.threads = run.threads;
      const auto res =
          run_impact(s, bags[k / threads.size()], dir, RunFiles{false, false, ""}, "size");
      run.seconds.push_back(res.wall_seconds);
      const double ns = 1e9 * res.wall_seconds / (double(run.grains) * res.steps);
      run.ns = round == 0 ? ns : std::min(run.ns, ns);
      run.bytes = double(res.memory_bytes) / run.grains;
    }
  for (const SizeRun& run : size_runs) {
    md << "| " << run.radius << " | " << run.grains << " | " << run.joints << " | " << run.threads
       << " | " << *std::min_element(run.seconds.begin(), run.seconds.end()) << " | ";
    for (std::size_t r = 0; r < run.seconds.size(); ++r)
      md << (r ? ", " : "") << run.seconds[r];
    md << " | " << run.ns << " | " << run.bytes << " |\n";
  }
  // The spread of the cost over the sizes, per thread count.
  for (int th : threads) {
    double lo = 0, hi = 0, r_lo = 0, r_hi = 0;
    bool first = true;
    for (const SizeRun& run : size_runs)
      if (run.threads == th) {
        if (first || run.ns < lo)
          lo = run.ns, r_lo = run.radius;
        if (first || run.ns > hi)
          hi = run.ns, r_hi = run.radius;
        first = false;
      }
    if (!first)
      md << "\n"
         << th << " thread(s): the costliest size (R = " << r_hi << ") costs " << hi / lo
         << " times the cheapest (R = " << r_lo << ") per particle-step.";
  }
  md << "\n";
  md << "\nRound trip of a cache line between two threads (what data written by one thread "
        "costs the other): "
     << round_trip_start << " ns at the start of this bench, " << line_round_trip_ns()
     << " ns at its end.\n";
  md << "\nPeak resident memory of this process (cubes and all): " << peak_rss_mb() << " MB.\n";
  dem::write_atomically(dir + "/bench.md", [&](std::ostream& f) { f << md.str(); });
  std::cout << md.str();
  return 0;
}

} // namespace softimpact::app
