#include "apps/study.h"
#include "apps/stop_request.h"
#include "dem/stability.h"

#include "apps/snapshots.h"

#include "apps/child_process.h"

#include "coupling/target_choice.h"
#include "dem/cube_file.h"
#include "dem/io.h"
#include "dem/system.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <sstream>
#include <thread>
#include <unistd.h>

namespace softimpact::app {

namespace fs = std::filesystem;

static double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double wall_clock() {
  return now_seconds();
}

const PaperTest& paper_test(int id) {
  static const PaperTest table1[] = {
      {1, 0.005, 23, 0.01, 9301.3, 0.116}, {2, 0.013, 23, 0.01, 9301.3, 0.786},
      {3, 0.02, 23, 0.01, 9301.3, 1.86},   {4, 0.02, 9, 0.01, 714.8, 0.143},
      {5, 0.02, 17, 0.01, 4111.7, 0.82},   {6, 0.005, 23, 0.9, 9301.3, 0.116},
      {7, 0.02, 9, 0.9, 714.8, 0.143}};
  if (id < 1 || id > 7)
    throw UsageError("paper test " + std::to_string(id) + " does not exist (1 to 7)");
  return table1[id - 1];
}

Scene paper_scene(const Scene& base, int id) {
  const PaperTest& t = paper_test(id);
  Scene s = base;
  s.carve.radius = t.radius;
  s.impact.speed = t.speed;
  s.contact.alpha = t.alpha;
  return s;
}

void steps_per_window_or_throw(double window, double dt) {
  try {
    coupling::steps_per_window(window, dt);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

int cube_grains_per_side(const Scene& s, double largest_radius) {
  if (s.compaction.grains_per_side > 0)
    return s.compaction.grains_per_side;
  return dem::grains_per_side_for(std::max(largest_radius, 23.0), s.carve.shell_half_width);
}

void make_directory(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw UsageError("cannot create the output directory '" + dir + "': " + ec.message());
}

namespace {

std::string cache_directory(const Scene& s) {
  if (!s.cache_directory.empty())
    return s.cache_directory;
  if (const char* c = std::getenv("SOFTIMPACT_CACHE"); c && *c)
    return c;
  if (const char* h = std::getenv("HOME"); h && *h)
    return std::string(h) + "/.cache/softimpact";
  return ".softimpact-cache";
}

// Everything the compaction depends on, spelled out: the cache key and its check.
std::string cube_key(const Scene& s, int n) {
  std::ostringstream o;
  o << std::setprecision(17) << "v2 seed=" << s.grains.seed << " spread=" << s.grains.radius_spread
    << " trunc=" << s.grains.radius_truncation << " K=" << s.grains.stiffness << " n=" << n
    << " overlap=" << s.compaction.target_overlap << " alpha=" << s.compaction.alpha
    << " drag=" << s.compaction.drag << " growth=" << s.compaction.max_growth_rate
    << " dt=" << s.compaction.dt << " max=" << s.compaction.max_steps;
  return o.str();
}

} // namespace

std::string cube_path(const Scene& s, double largest_radius) {
  return cache_directory(s) + "/cube-" +
         dem::fnv1a_hex(cube_key(s, cube_grains_per_side(s, largest_radius))) + ".csv";
}

dem::CompactedCube obtain_cube(const Scene& s, double largest_radius, bool verbose, bool progress) {
  dem::CompactionParameters c = s.compaction;
  c.grains_per_side = cube_grains_per_side(s, largest_radius);
  c.threads = s.threads;
  const std::string key = cube_key(s, c.grains_per_side);
  const std::string dir = cache_directory(s);
  const std::string path = cube_path(s, largest_radius);
  // A cube file that fails its key, report or checksum (dem/cube_file.h) is reported and
  // compacted again.
  if (fs::exists(path)) {
    std::string why;
    dem::CompactedCube cube = dem::read_cube_file(path, key, c.grains_per_side, why);
    if (why.empty()) {
      if (verbose)
        std::cerr << "compacted cube: " << cube.grains.size() << " grains, from cache " << path
                  << "\n";
      return cube;
    }
    std::cerr << "warning: the cache file " << path << " " << why
              << ": compacting the cube again to replace it\n";
  }
  // Each message in one write: cubes may compact side by side (fill_cube_cache).
  if (verbose)
    std::cerr << "compacting a cube of " + std::to_string(c.grains_per_side) +
                     "^3 grains (once; cached in " + dir + ")\n";
  ProgressLine line("compaction");
  const double t0 = now_seconds();
  dem::CompactedCube cube = [&] {
    try {
      return dem::compact(s.grains, c, [&](long step, double) {
        // The run ends on convergence, typically within a fifth of the step cap.
        stop_if_asked();
        if (progress)
          line.update(std::min(0.99, step / (0.2 * c.max_steps)), "step " + std::to_string(step));
      });
    } catch (const dem::Diverged& e) {
      std::ostringstream o;
      o << "the compaction of the cube diverged (" << e.what()
        << ") with Contact/Stiffness = " << s.grains.stiffness
        << ", Impactor/Radius spread = " << s.grains.radius_spread
        << ", Compaction/Damping ratio = " << c.alpha << ", Compaction/Drag = " << c.drag
        << "; no cube was cached";
      throw dem::Diverged(o.str());
    }
  }();
  line.finish();
  const auto& r = cube.report;
  if (verbose) {
    std::ostringstream o;
    o << "compaction: " << r.steps << " steps in " << std::fixed << std::setprecision(1)
      << now_seconds() - t0 << std::defaultfloat << std::setprecision(4) << " s, solid fraction "
      << r.core_solid_fraction << " (core), " << r.solid_fraction << " (whole box), "
      << r.contacts_per_grain << " contacts per grain, mean overlap " << r.mean_overlap
      << (r.converged ? "" : "  [NOT converged: step cap reached]") << "\n";
    std::cerr << o.str();
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  try {
    dem::write_cube_file(path, key, cube);
  } catch (const std::exception& e) {
    std::cerr << "warning: could not cache the compacted cube: " << e.what() << "\n";
  }
  return cube;
}

void fill_cube_cache(const std::vector<Scene>& scenes, double largest_radius, int jobs) {
  std::vector<const Scene*> missing;
  std::vector<std::string> paths;
  for (const Scene& s : scenes) {
    const std::string path = cube_path(s, largest_radius);
    if (s.particles_file.empty() && !fs::exists(path) &&
        std::find(paths.begin(), paths.end(), path) == paths.end()) {
      missing.push_back(&s);
      paths.push_back(path);
    }
  }
  const std::size_t workers = std::min<std::size_t>(std::max(jobs, 1), missing.size());
  if (workers < 2) { // one cube or one core: one after the other, with the progress line
    for (const Scene* s : missing)
      obtain_cube(*s, largest_radius, true);
    return;
  }
  std::cerr << "compacting " << missing.size() << " cubes, " << workers << " at a time\n";
  std::atomic<std::size_t> next{0};
  std::atomic<bool> give_up{false}; // after a failure no cube starts
  std::vector<std::exception_ptr> failed(missing.size());
  std::vector<std::thread> team;
  for (std::size_t w = 0; w < workers; ++w)
    team.emplace_back([&] {
      for (std::size_t k = next++; k < missing.size() && !give_up; k = next++)
        try {
          obtain_cube(*missing[k], largest_radius, true, false);
        } catch (...) {
          failed[k] = std::current_exception();
          give_up = true;
        }
    });
  for (std::thread& t : team)
    t.join();
  for (const std::exception_ptr& e : failed)
    if (e)
      std::rethrow_exception(e);
}

dem::Impactor obtain_impactor(const Scene& s, const dem::CompactedCube* cube) {
  if (!s.particles_file.empty()) {
    dem::Impactor imp;
    imp.particles = dem::read_particles_csv(s.particles_file);
    imp.joints = dem::read_joints_csv(s.joints_file, imp.particles);
    for (auto e : imp.particles.envelope)
      imp.envelope_count += e;
    return imp;
  }
  return dem::carve(*cube, s.carve);
}

void write_force_csv(const std::string& path, const coupling::ImpactResult& r) {
  dem::write_atomically(path, [&](std::ostream& o) {
    o << "t,F\n" << std::setprecision(12);
    for (std::size_t k = 0; k < r.window_time.size(); ++k)
      o << r.window_time[k] << ',' << r.window_force[k] << '\n';
  });
}

void write_energy_csv(const std::string& path, const coupling::ImpactResult& r) {
  dem::write_atomically(path, [&](std::ostream& o) {
    o << "t,kinetic,contact_elastic,joint_elastic,target_elastic,dissipated,target_kinetic,"
         "target_strain,target_work,total\n"
      << std::setprecision(12);
    for (const auto& l : r.ledger)
      o << l.t << ',' << l.kinetic << ',' << l.contact_elastic << ',' << l.joint_elastic << ','
        << l.target_elastic << ',' << l.dissipated << ',' << l.target_kinetic << ','
        << l.target_strain << ',' << l.target_work << ',' << l.total() << '\n';
  });
}

void write_deflection_csv(const std::string& path,
                          const std::vector<std::array<double, 2>>& deflection,
                          const PhysicalScales& u) {
  dem::write_atomically(path, [&](std::ostream& o) {
    o << "t,w,t_s,w_m\n" << std::setprecision(10);
    for (const auto& d : deflection)
      o << d[0] << ',' << d[1] << ',' << d[0] * u.time() << ',' << d[1] * u.length << '\n';
  });
}

void write_summary_csv(const std::string& path, const std::vector<SummaryRow>& rows) {
  dem::write_atomically(path, [&](std::ostream& o) {
    o << "test,R,v0,alpha,n_particles,n_envelope,n_joints,M_T,E_incident,peak_force,t_max,"
         "contact_time,impulse,rebound_velocity,steps,wall_seconds\n"
      << std::setprecision(10);
    for (const SummaryRow& w : rows) {
      const auto& r = w.result;
      o << w.test << ',' << w.radius << ',' << w.speed << ',' << w.alpha << ',' << w.particles
        << ',' << w.envelope << ',' << w.joints << ',' << r.total_mass << ',' << r.incident_energy
        << ',' << r.peak_force << ',' << r.t_max << ',' << r.contact_time << ',' << r.impulse << ','
        << r.rebound_velocity << ',' << r.steps << ',' << std::setprecision(4) << r.wall_seconds
        << std::setprecision(10) << '\n';
    }
  });
}

void print_summary(const SummaryRow& w, const PhysicalScales& u) {
  const auto& r = w.result;
  std::ostringstream o;
  o << std::setprecision(6);
  o << "  bag: R = " << w.radius << ", " << w.particles << " grains (" << w.envelope
    << " in the envelope, " << w.joints << " joints), M_T = " << r.total_mass
    << ", E_incident = " << r.incident_energy << "\n";
  o << "  peak force " << r.peak_force << " at t_k = " << r.peak_time << " (t_max = " << r.t_max
    << " after first contact at " << r.first_contact << "), contact time " << r.contact_time
    << "\n";
  o << "  impulse " << r.impulse << " (momentum change " << r.momentum_change
    << "), rebound velocity " << r.rebound_velocity << ", energy ledger closes to "
    << r.ledger_max_error << " of E0\n";
  o << "  " << r.steps << " steps (" << to_string(r.stop) << ") in " << r.wall_seconds << " s, "
    << r.particle_steps_per_second / 1e6 << " million particle-steps/s, critical dt estimate "
    << r.stability.critical_dt << "\n";
  if (u.active())
    o << "  physical: T_c = " << u.time() << " s, peak force " << r.peak_force * u.force()
      << " N, contact time " << r.contact_time * u.time()
      << " s, v0 = " << w.speed * u.length / u.time() << " m/s\n";
  std::cout << o.str();
}

namespace {

// A run's checkpoints: its state (the run's and its frames') saved when due and when asked to
// stop, and restored when the command resumes; stops between steps.
class RunSaver {
public:
  // deflection: the samples of the deflection under the impact point so far.
  RunSaver(const Checkpoints* saves, const std::string& name, coupling::ImpactRun& run,
           Snapshots* series, std::vector<std::array<double, 2>>& deflection)
      : saves_(saves), file_(name + ".state"), run_(run), series_(series), deflection_(deflection),
        clock_(saves ? saves->policy() : CheckpointPolicy{}) {
    if (const char* k = std::getenv("SOFTIMPACT_TEST_KILL_AT_STEP"))
      kill_at_ = std::atol(k);
    if (saves_ && saves_->has(file_))
      restore();
  }

  void between_steps(long n) {
    const int stop = stop_signal(); // SIGINT, SIGTERM: through the stage's removal
    if (saves_ && (stop || clock_.due(n)))
      save();
    if (stop)
      throw Stopped(stop,
                    saves_ ? "; its state is saved: continue with `" + saves_->resume_hint() + "`"
                           : "");
    if (n == kill_at_) // a test's SIGKILL at a known step
      std::raise(SIGKILL);
  }

private:
  void save() const {
    dem::StateWriter w;
    run_.save_state(w);
    w.put(deflection_);
    w.put<std::uint8_t>(series_ != nullptr);
    if (series_)
      series_->save_state(w);
    saves_->save(file_, w.bytes());
  }
  void restore() {
    const std::string bytes = saves_->load(file_);
    try {
      dem::StateReader r(bytes);
      run_.restore_state(r);
      r.get(deflection_);
      if ((r.get<std::uint8_t>() != 0) != (series_ != nullptr))
        throw dem::StateError("it was saved with Run/Snapshots set otherwise");
      if (series_)
        series_->restore_state(r);
      if (!r.at_end())
        throw dem::StateError("it runs on past its end");
    } catch (const dem::StateError& e) {
      throw UsageError("the checkpoint file '" + saves_->path(file_) +
                       "' does not continue this run: " + e.what());
    }
  }
  const Checkpoints* saves_;
  std::string file_;
  coupling::ImpactRun& run_;
  Snapshots* series_;
  std::vector<std::array<double, 2>>& deflection_;
  SaveClock clock_;
  long kill_at_ = -1;
};

// The scene's target; one it refuses is bad input, before any output.
std::unique_ptr<coupling::BuiltTarget> scene_target(const Scene& s, const dem::ParticleSet& bag) {
  try {
    coupling::TargetChoice choice = s.target;
    choice.cache_directory = cache_directory(s);
    return coupling::build_target(choice, s.units, s.impact.dt,
                                  {dem::total_mass(bag), s.carve.radius, s.impact.speed});
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

void report_elastic_target(const coupling::ElasticTarget& e, const coupling::ImpactResult& r,
                           const std::vector<std::array<double, 2>>& deflection,
                           const coupling::PhysicalScales& units) {
  double deepest = 0;
  for (const auto& d : deflection)
    deepest = std::max(deepest, d[1]);
  std::cout << "  target took an impulse of " << r.target_impulse << " (impactor momentum change "
            << r.momentum_change << "); largest deflection " << deepest
            << " r_moy = " << deepest * units.length * 1e3 << " mm; " << e.grains_past_edge()
            << " grain-steps beyond the face's edge (grains that missed it)\n";
}

// force.csv, and for a deformable target deflection.csv and target.csv.
void write_run_files(const std::string& dir, const RunFiles& files, const Scene& s,
                     const coupling::ImpactResult& r,
                     const std::vector<std::array<double, 2>>& deflection,
                     coupling::BuiltTarget& target) {
  if (!files.force)
    return;
  write_force_csv(dir + "/" + files.prefix + "force.csv", r);
  if (!deflection.empty())
    write_deflection_csv(dir + "/" + files.prefix + "deflection.csv", deflection, s.units);
  if (s.target.type != "rigid plane")
    dem::write_atomically(dir + "/" + files.prefix + "target.csv", [&](std::ostream& o) {
      o << "target,degrees_of_freedom\n"
        << target.target().name() << ',' << target.degrees_of_freedom() << '\n';
    });
}

} // namespace

coupling::ImpactResult run_impact(const Scene& s, const dem::Impactor& bag, const std::string& dir,
                                  const RunFiles& files, const std::string& label) {
  dem::DemSystem sys;
  sys.particles = bag.particles;
  sys.joints = bag.joints;
  sys.model = s.contact;
  sys.set_threads(s.threads);
  const std::unique_ptr<coupling::BuiltTarget> target = scene_target(s, sys.particles);
  coupling::ImpactRun run = [&] {
    try {
      return coupling::ImpactRun(sys, target->target(), s.impact, s.carve.radius);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what()); // a scene the run refuses: before any output
    }
  }();
  // The folder is a result folder's stage (apps/result_folder.h), which a failure removes.
  if (files.force || files.loads)
    make_directory(dir);
  // The deflection under the impact point, at the target's steps (every 10 DEM steps at most).
  std::vector<std::array<double, 2>> deflection;
  const Checkpoints* saves =
      files.checkpoints && files.checkpoints->on() ? files.checkpoints : nullptr;
  if (saves && !run.can_checkpoint())
    throw UsageError("--checkpoint-every: the target '" + target->target().name() +
                     "' cannot save its state here (the plate's can be saved on one rank only)");
  std::unique_ptr<Snapshots> series;
  if (files.snapshots)
    series = std::make_unique<Snapshots>(dir, s, target->elastic(), files.writer,
                                         saves ? saves->path(files.checkpoint_name + ".vtk")
                                               : std::string());
  if (files.progress && s.target.type != "rigid plane")
    std::cout << "target: " << target->describe() << "\n";
  coupling::ElasticTarget* e = target->elastic();
  const long every = e ? std::max(10L, e->exchange_period()) : 0;
  const long per_window = coupling::steps_per_window(s.impact.window, s.impact.dt);
  if (e || series)
    run.set_step_observer([&, dt = s.impact.dt](long n, const coupling::TargetStep&) {
      if (e && n % every == 0)
        deflection.push_back({{n * dt, e->centre_deflection()}});
      if (series && n % per_window == 0)
        series->take(static_cast<std::size_t>(n / per_window - 1), n * dt, sys);
    });

  const coupling::LoadMapParameters lp =
      coupling::sized_for(s.loads, s.carve.radius + s.carve.shell_half_width);
  coupling::LoadMap map(lp, s.impact.window, s.impact.dt);
  if (files.loads)
    run.set_load_map(&map);

  RunSaver saver(saves, files.checkpoint_name, run, series.get(), deflection);
  run.set_between_steps([&](long n) { saver.between_steps(n); });

  ProgressLine line(label);
  run.set_progress([&](const coupling::Progress& p) {
    if (!files.progress)
      return;
    std::ostringstream o;
    o << "t = " << std::setprecision(5) << p.t << ", F = " << std::setprecision(3) << p.force;
    line.update(std::min(0.99, p.step / p.expected_steps), o.str());
  });
  coupling::ImpactResult r = [&] {
    try {
      return run.run();
    } catch (...) {
      series.reset(); // its frames go with it
      throw;
    }
  }();
  line.finish();
  if (const coupling::ElasticTarget* e = target->elastic(); e && files.progress)
    report_elastic_target(*e, r, deflection, s.units);
  write_run_files(dir, files, s, r, deflection, *target);
  if (series)
    series->finish(map);
  if (files.loads) {
    dem::write_atomically(dir + "/" + files.prefix + "rings.csv",
                          [&](std::ostream& o) { map.write_rings_csv(o); });
    dem::write_atomically(dir + "/" + files.prefix + "grid.csv",
                          [&](std::ostream& o) { map.write_grid_csv(o); });
  }
  return r;
}

void keep_finished_run(const Checkpoints& saves, const std::string& name, const std::string& dir,
                       const std::string& prefix, const coupling::ImpactResult& r) {
  dem::StateWriter w;
  coupling::save_result(w, r);
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename().string().rfind(prefix, 0) == 0)
      files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  w.put<std::uint64_t>(files.size());
  for (const std::string& f : files) {
    w.put(f);
    w.put(dem::file_bytes(dir + "/" + f));
  }
  saves.save(name + ".done", w.bytes());
  saves.drop(name + ".state");
}

coupling::ImpactResult finished_run(const Checkpoints& saves, const std::string& name,
                                    const std::string& dir) {
  const std::string bytes = saves.load(name + ".done");
  try {
    dem::StateReader r(bytes);
    coupling::ImpactResult result = coupling::restore_result(r);
    const auto files = r.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < files; ++k) {
      std::string file, text;
      r.get(file);
      r.get(text);
      if (file.empty() || file.find('/') != std::string::npos || file[0] == '.')
        throw dem::StateError("it names a file '" + file + "' outside its folder");
      dem::write_atomically(dir + "/" + file, [&](std::ostream& o) { o << text; });
    }
    return result;
  } catch (const dem::StateError& e) {
    throw UsageError("the checkpoint file '" + saves.path(name + ".done") +
                     "' does not read: " + e.what());
  }
}

std::string executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

std::vector<std::exception_ptr> run_side_by_side(int jobs, std::size_t count,
                                                 const std::function<void(std::size_t)>& job) {
  std::vector<std::exception_ptr> errors(count);
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    // Once a stop is asked for, no job starts: a job started after it (a child run that never
    // saw the signal) would run to its end before the command could stop.
    for (std::size_t k; !stop_signal() && (k = next++) < count;) {
      try {
        job(k);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  try {
    for (int t = 1; t < jobs && static_cast<std::size_t>(t) < count; ++t)
      pool.emplace_back(worker);
  } catch (...) { // no more threads: the ones started and this one finish the work
  }
  worker();
  for (std::thread& t : pool)
    t.join();
  // The jobs that never started were stopped too (next may have passed count: clamp).
  for (std::size_t k = std::min<std::size_t>(next, count); k < count; ++k)
    errors[k] = std::make_exception_ptr(Stopped(stop_signal()));
  return errors;
}

bool run_plot(const std::string& name, const std::vector<std::string>& args) {
#ifdef SOFTIMPACT_PYTHON
  const std::string python = SOFTIMPACT_PYTHON;
#else
  const std::string python;
#endif
  const std::string script = executable_dir() + "/../share/softimpact/" + name;
  if (python.empty() || !fs::exists(script)) {
    std::cerr << "warning: cannot draw " << name
              << " (no python3 with matplotlib found at build time, or script missing)\n";
    return false;
  }
  std::vector<std::string> argv = {python, script};
  argv.insert(argv.end(), args.begin(), args.end());
  const int rc = run_program(argv);
  if (rc != 0)
    std::cerr << "warning: plotting script " << name << " failed (" << how_it_ended(rc) << ")\n";
  return rc == 0;
}

bool ProgressLine::enabled() {
  return ::isatty(STDERR_FILENO) == 1;
}

ProgressLine::ProgressLine(std::string label) : label_(std::move(label)), start_(now_seconds()) {}

ProgressLine::~ProgressLine() {
  finish();
}

void ProgressLine::update(double fraction, const std::string& detail) {
  if (!enabled())
    return;
  const double t = now_seconds();
  if (t - last_ < 0.25)
    return;
  last_ = t;
  const double elapsed = t - start_;
  std::ostringstream o;
  o << "\r" << label_ << ": " << std::fixed << std::setprecision(0) << 100 * fraction << " % | "
    << detail << " | " << elapsed << " s";
  if (fraction > 0.02)
    o << ", about " << elapsed * (1 - fraction) / fraction << " s left";
  o << "\033[K";
  std::cerr << o.str() << std::flush;
  shown_ = true;
}

void ProgressLine::finish() {
  if (shown_)
    std::cerr << "\r\033[K" << std::flush;
  shown_ = false;
}

} // namespace softimpact::app
