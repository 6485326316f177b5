// `softimpact sweep`: speed against accuracy. One paper test at a range of time steps, the
// error of the windowed force history against the finest step, the wall time, and where
// velocity Verlet fails.
#include "apps/commands.h"
#include "coupling/bags.h"
#include "coupling/progress_line.h"
#include "coupling/relative_error.h"
#include "coupling/result_folder.h"
#include "coupling/run_files.h"
#include "coupling/scene.h"
#include "coupling/scene_run.h"
#include "dem/io.h"
#include "dem/random.h"
#include "studies/paper_tests.h"
#include "studies/plots.h"
#include "studies/side_by_side.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <iomanip>
#include <iostream>
#include <mutex>

namespace softimpact::app {

namespace {

struct Point {
  double dt;
  std::string status;
  coupling::ImpactResult r;
  std::string why;
};

// The bag with every position moved by a random 1e-6 r_moy (the size of the position error
// of a good step).
dem::Impactor nudged_bag(dem::Impactor bag) {
  dem::Random rng(12345);
  for (std::size_t i = 0; i < bag.particles.size(); ++i) {
    bag.particles.x[i] += 1e-6 * rng.uniform(-1, 1);
    bag.particles.y[i] += 1e-6 * rng.uniform(-1, 1);
    bag.particles.z[i] += 1e-6 * rng.uniform(-1, 1);
  }
  return bag;
}

// sweep.csv: each point's errors against the finest (the first), over the whole history and
// over its `loading` first windows, beside the chaos floor.
void write_sweep(const std::string& path, int test, const std::vector<Point>& pts, double floor_all,
                 double floor_loading, std::size_t loading) {
  const auto& ref = pts.front().r.window_force;
  dem::write_atomically(path, [&](std::ostream& f) {
    f << "test,dt,status,error,loading_error,peak_error,wall_seconds,steps,peak_force,"
         "contact_time,critical_dt_estimate,chaos_floor,chaos_floor_loading\n"
      << std::setprecision(8);
    const double ref_peak = pts.front().r.peak_force;
    for (const Point& p : pts) {
      f << test << ',' << p.dt << ',' << p.status << ',';
      if (p.status == "ok")
        f << relative_l2(p.r.window_force, ref) << ','
          << relative_l2(p.r.window_force, ref, loading) << ','
          << std::abs(p.r.peak_force / ref_peak - 1);
      else
        f << "nan,nan,nan";
      f << ',' << p.r.wall_seconds << ',' << p.r.steps << ',' << p.r.peak_force << ','
        << p.r.contact_time << ',' << pts.front().r.stability.critical_dt << ',' << floor_all << ','
        << floor_loading << '\n';
    }
  });
}

} // namespace

int sweep_command(const Args& args) {
  one_rank_only("sweep");
  const Options o(args, {"--out", "--test", "--dt", "--cache-dir", "--threads", "--jobs"}, {}, 0);
  if (!o.has("--out"))
    throw UsageError("--out DIR is required");
  const int test = static_cast<int>(o.get_whole("--test", 4, 1, 7));
  std::vector<double> dts = o.get_double_list(
      "--dt", {0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.25, 0.4, 0.5, 0.625, 0.8, 1.0}, 1e-4, 10);
  std::sort(dts.begin(), dts.end());
  Scene s = default_scene();
  if (o.has("--cache-dir"))
    s.cache_directory = o.get("--cache-dir");
  s = paper_scene(s, test);
  s.impact.allow_unstable_dt = true; // the point is to find where it fails
  s.threads = static_cast<int>(o.get_whole("--threads", s.threads, 1, 256));
  for (double dt : dts)
    steps_per_window_or_throw(s.impact.window, dt);
  // Runs side by side, --jobs at a time (one thread each by default; jobs times threads above
  // the cores oversubscribes them): each point's wall time then includes sharing the machine
  // with the others (on this VM two runs at once keep 80 to 99 % of their speed
  // alone, docs/performance.md), so the default keeps every run alone.
  const int jobs = static_cast<int>(o.get_whole("--jobs", 1, 1, 64));
  const std::string out = o.get("--out");
  check_output_directory(out, "--out");
  ResultFolder folder(out); // replaces `out` once whole
  const std::string& dir = folder.path();
  const dem::CompactedCube cube = obtain_cube(s, 23.0, true);
  const dem::Impactor bag = obtain_impactor(s, &cube);

  // The points, and the finest step once more from positions moved by a random 1e-6 r_moy
  // (the size of the position error of a good step): how far two equally exact runs drift
  // apart, since a bag of grains is chaotic. No time step can do better than that floor.
  std::vector<Point> pts;
  for (double dt : dts)
    pts.push_back({dt, "ok", {}, ""});
  const dem::Impactor nudged = nudged_bag(bag);
  coupling::ImpactResult perturbed;
  // Jobs: the points from the finest (the longest) down, and the perturbed run second, so that
  // the two longest runs start first.
  std::vector<int> order; // point index, or -1 for the perturbed run
  for (std::size_t k = 0; k < pts.size(); ++k) {
    order.push_back(static_cast<int>(k));
    if (k == 0)
      order.push_back(-1);
  }
  // Whether the finest run diverged (then there is no reference, and the perturbed run, when
  // it has not started yet, is skipped).
  std::atomic<bool> finest_diverged{false};
  std::mutex log;
  const std::vector<std::exception_ptr> errors =
      run_side_by_side(jobs, order.size(), [&](std::size_t k) {
        Scene si = s;
        if (order[k] < 0) {
          if (finest_diverged)
            return;
          si.impact.dt = dts.front();
          perturbed =
              run_impact(si, nudged, dir, RunFiles{false, false, "", jobs == 1}, "perturbed");
          return;
        }
        Point& p = pts[order[k]];
        si.impact.dt = p.dt;
        try {
          p.r = run_impact(si, bag, dir, RunFiles{false, false, "", jobs == 1},
                           "dt " + std::to_string(p.dt));
        } catch (const coupling::BlowUpError& e) {
          p.status = "diverged";
          p.why = e.what();
          if (order[k] == 0)
            finest_diverged = true;
        }
        std::lock_guard<std::mutex> lock(log);
        std::cerr << "dt " << p.dt << ": " << p.status << (p.why.empty() ? "" : " (" + p.why + ")")
                  << ", " << p.r.wall_seconds << " s\n";
      });
  if (pts.front().status != "ok")
    throw std::runtime_error("the finest time step diverged: no reference");
  for (const std::exception_ptr& e : errors)
    if (e)
      std::rethrow_exception(e);
  const auto& ref = pts.front().r.window_force;
  // The loading phase: up to the reference's peak window.
  const std::size_t loading = std::max_element(ref.begin(), ref.end()) - ref.begin() + 1;
  const double floor_all = relative_l2(perturbed.window_force, ref);
  const double floor_loading = relative_l2(perturbed.window_force, ref, loading);
  std::cerr << "perturbed reference: history " << floor_all << ", loading " << floor_loading
            << "\n";
  write_sweep(dir + "/sweep.csv", test, pts, floor_all, floor_loading, loading);
  run_plot("plot_sweep.py", {dir + "/sweep.csv", dir + "/speed_accuracy.png"});
  folder.commit();
  std::cout << "wrote " << out << "/sweep.csv and speed_accuracy.png\n";
  return 0;
}

} // namespace softimpact::app
