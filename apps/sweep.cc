// `softimpact sweep`: speed against accuracy. One paper test at a range of time steps, the
// error of the windowed force history against the finest step, the wall time, and where
// velocity Verlet fails.
#include "apps/commands.h"
#include "apps/parameters.h"
#include "apps/study.h"
#include "dem/io.h"
#include "dem/random.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>

namespace softimpact::app {

namespace {

// Relative L2 distance of two windowed histories over their first `upto` windows (all: 0).
double relative_l2(const std::vector<double>& f, const std::vector<double>& ref,
                   std::size_t upto = 0) {
  double num = 0, den = 0;
  const std::size_t n = upto ? upto : std::max(f.size(), ref.size());
  for (std::size_t k = 0; k < n; ++k) {
    const double a = k < f.size() ? f[k] : 0.0, b = k < ref.size() ? ref[k] : 0.0;
    num += (a - b) * (a - b);
    den += b * b;
  }
  return std::sqrt(num / den);
}

struct Point {
  double dt;
  std::string status;
  coupling::ImpactResult r;
  std::string why;
};

} // namespace

int sweep_command(const Args& args) {
  const Options o(args, {"--out", "--test", "--dt", "--cache-dir", "--threads"}, {}, 0);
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
  const std::string dir = o.get("--out");
  make_directory(dir);
  const dem::CompactedCube cube = obtain_cube(s, 23.0, true);
  const dem::Impactor bag = obtain_impactor(s, &cube);

  std::vector<Point> pts;
  for (double dt : dts) {
    Scene si = s;
    si.impact.dt = dt;
    Point p{dt, "ok", {}, ""};
    try {
      p.r = run_impact(si, bag, dir, RunFiles{false, false, ""}, "dt " + std::to_string(dt));
    } catch (const coupling::BlowUpError& e) {
      p.status = "diverged";
      p.why = e.what();
    }
    std::cerr << "dt " << dt << ": " << p.status << (p.why.empty() ? "" : " (" + p.why + ")")
              << ", " << p.r.wall_seconds << " s\n";
    pts.push_back(std::move(p));
  }
  if (pts.front().status != "ok")
    throw std::runtime_error("the finest time step diverged: no reference");
  const auto& ref = pts.front().r.window_force;
  // The loading phase: up to the reference's peak window.
  const std::size_t loading = std::max_element(ref.begin(), ref.end()) - ref.begin() + 1;
  // A bag of grains is chaotic: moving every grain by a random 1e-6 r_moy (the size of the
  // position error of a good step), at the finest step, shows how far two equally exact runs
  // drift apart. No time step can do better than that floor.
  double floor_all = 0, floor_loading = 0;
  {
    Scene si = s;
    si.impact.dt = dts.front();
    dem::Impactor nudged = bag;
    dem::Random rng(12345);
    for (std::size_t i = 0; i < nudged.particles.size(); ++i) {
      nudged.particles.x[i] += 1e-6 * rng.uniform(-1, 1);
      nudged.particles.y[i] += 1e-6 * rng.uniform(-1, 1);
      nudged.particles.z[i] += 1e-6 * rng.uniform(-1, 1);
    }
    const auto r = run_impact(si, nudged, dir, RunFiles{false, false, ""}, "perturbed");
    floor_all = relative_l2(r.window_force, ref);
    floor_loading = relative_l2(r.window_force, ref, loading);
    std::cerr << "perturbed reference: history " << floor_all << ", loading " << floor_loading
              << "\n";
  }
  dem::write_atomically(dir + "/sweep.csv", [&](std::ostream& f) {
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
  run_plot("plot_sweep.py", {dir + "/sweep.csv", dir + "/speed_accuracy.png"});
  std::cout << "wrote " << dir << "/sweep.csv and speed_accuracy.png\n";
  return 0;
}

} // namespace softimpact::app
