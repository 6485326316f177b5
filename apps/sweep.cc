// `softimpact sweep`: speed against accuracy. One paper test at a range of time steps, the
// error of the windowed force history against the finest step, the wall time, and where
// velocity Verlet fails.
#include "apps/commands.h"
#include "apps/parameters.h"
#include "apps/study.h"
#include "dem/io.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>

namespace softimpact::app {

namespace {

double relative_l2(const std::vector<double>& f, const std::vector<double>& ref) {
  double num = 0, den = 0;
  for (std::size_t k = 0; k < std::max(f.size(), ref.size()); ++k) {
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
  const int test = static_cast<int>(o.get_double("--test", 4, 1, 7));
  if (test != o.get_double("--test", 4, 1, 7))
    throw UsageError("option --test: a whole number from 1 to 7");
  std::vector<double> dts = o.get_double_list(
      "--dt", {0.01, 0.02, 0.05, 0.1, 0.2, 0.25, 0.4, 0.5, 0.625, 0.8, 1.0}, 1e-4, 10);
  std::sort(dts.begin(), dts.end());
  Scene s = default_scene();
  if (o.has("--cache-dir"))
    s.cache_directory = o.get("--cache-dir");
  static const double R[] = {23, 23, 23, 9, 17, 23, 9},
                      V[] = {0.005, 0.013, 0.02, 0.02, 0.02, 0.005, 0.02},
                      A[] = {0.01, 0.01, 0.01, 0.01, 0.01, 0.9, 0.9};
  s.carve.radius = R[test - 1];
  s.impact.speed = V[test - 1];
  s.contact.alpha = A[test - 1];
  s.impact.allow_unstable_dt = true; // the point is to find where it fails
  s.threads = static_cast<int>(o.get_double("--threads", s.threads, 1, 256));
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
  dem::write_atomically(dir + "/sweep.csv", [&](std::ostream& f) {
    f << "test,dt,status,error,wall_seconds,steps,peak_force,contact_time,critical_dt_estimate\n"
      << std::setprecision(8);
    for (const Point& p : pts) {
      f << test << ',' << p.dt << ',' << p.status << ',';
      if (p.status == "ok" && &p != &pts.front())
        f << relative_l2(p.r.window_force, ref);
      else if (p.status == "ok")
        f << 0;
      else
        f << "nan";
      f << ',' << p.r.wall_seconds << ',' << p.r.steps << ',' << p.r.peak_force << ','
        << p.r.contact_time << ',' << pts.front().r.stability.critical_dt << '\n';
    }
  });
  run_plot("plot_sweep.py", {dir + "/sweep.csv", dir + "/speed_accuracy.png"});
  std::cout << "wrote " << dir << "/sweep.csv and speed_accuracy.png\n";
  return 0;
}

} // namespace softimpact::app
