#include "coupling/scene_run.h"

#include "coupling/progress_line.h"
#include "coupling/result_folder.h"
#include "coupling/run_files.h"
#include "coupling/snapshots.h"
#include "coupling/stop_request.h"
#include "coupling/target_choice.h"
#include "dem/cube_cache.h"
#include "dem/io.h"
#include "dem/system.h"

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

namespace softimpact::coupling {

namespace fs = std::filesystem;

namespace {

// A run's checkpoints: its state (the run's and its frames') saved when due and when asked to
// stop, and restored when the command resumes; stops between steps.
class RunSaver {
public:
  // deflection: the samples of the deflection under the impact point so far.
  RunSaver(const Checkpoints* saves, const std::string& name, coupling::ImpactRun& run,
           Snapshots* series, DamageWatch* damage, std::vector<std::array<double, 2>>& deflection)
      : saves_(saves), file_(name + ".state"), run_(run), series_(series), damage_(damage),
        deflection_(deflection), clock_(saves ? saves->policy() : CheckpointPolicy{}) {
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
    w.put<std::uint8_t>(damage_ != nullptr);
    if (damage_)
      damage_->save_state(w);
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
      if ((r.get<std::uint8_t>() != 0) != (damage_ != nullptr))
        throw dem::StateError("it was saved with the damage watch set otherwise");
      if (damage_)
        damage_->restore_state(r);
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
  DamageWatch* damage_;
  std::vector<std::array<double, 2>>& deflection_;
  SaveClock clock_;
  long kill_at_ = -1;
};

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
  const std::string note = e.body().exchange_note();
  if (!note.empty())
    std::cout << "  " << note << "\n";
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
  if (s.target.type != TargetType::rigid_plane) // auto's pick too, whichever it is
    dem::write_atomically(dir + "/" + files.prefix + "target.csv", [&](std::ostream& o) {
      o << "target,degrees_of_freedom\n"
        << target.target().name() << ',' << target.degrees_of_freedom() << '\n';
    });
}

// The damage on the columns within 1.5 bag radii of the impact point (docs/damage.md), where
// the files are written or this process takes part in the writer's plate; null otherwise.
std::unique_ptr<DamageWatch> damage_watch(const Scene& s, const RunFiles& files,
                                          coupling::BuiltTarget& target) {
  if (!s.damage || !files.damage || !(files.force || !files.writer))
    return nullptr;
  return target.watch_damage(1.5 * (s.carve.radius + s.carve.shell_half_width) * s.units.length);
}

// damage.csv, onset.csv, damage_map.csv, and the onsets on the terminal.
void write_damage(const DamageWatch& damage, const std::string& dir, const RunFiles& files,
                  const coupling::ImpactResult& r, const coupling::PhysicalScales& units) {
  std::vector<double> force(r.window_force);
  for (double& f : force)
    f *= units.force();
  damage.write(dir, files.prefix, force);
  if (files.progress)
    std::cout << "  damage onset (onset.csv):\n" << damage.summary(force);
}

} // namespace

Scene stepped_for(const Scene& scene, const BuiltTarget& target) {
  Scene s = scene;
  s.impact.dt /= target.step_parts();
  s.impact.max_steps *= target.step_parts();
  return s;
}

std::unique_ptr<coupling::BuiltTarget> scene_target(const Scene& s, const dem::ParticleSet& bag) {
  try {
    coupling::TargetChoice choice = s.target;
    choice.cache_directory = dem::cube_cache_directory(s.cache_directory);
    return coupling::build_target(choice, s.units, s.impact.dt,
                                  {dem::total_mass(bag), s.carve.radius, s.impact.speed});
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

coupling::ImpactResult run_impact(const Scene& scene, const dem::Impactor& bag,
                                  const std::string& dir, const RunFiles& files,
                                  const std::string& label) {
  dem::DemSystem sys;
  sys.particles = bag.particles;
  sys.joints = bag.joints;
  sys.model = scene.contact;
  sys.set_threads(scene.threads);
  const std::unique_ptr<coupling::BuiltTarget> target = scene_target(scene, sys.particles);
  const Scene s = stepped_for(scene, *target);
  coupling::ImpactRun run = [&] {
    try {
      return coupling::ImpactRun(sys, target->target(), s.impact, s.carve.radius);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what()); // a scene the run refuses: before any output
    }
  }();
  // The folder is a result folder's stage (coupling/result_folder.h), which a failure removes.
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
  if (files.progress && s.target.type != TargetType::rigid_plane)
    std::cout << "target: " << target->describe() << "\n";
  coupling::ElasticTarget* e = target->elastic();
  const long every = e ? std::max(10L, e->exchange_period()) : 0;
  const long per_window = coupling::steps_per_window(s.impact.window, s.impact.dt);
  const std::unique_ptr<DamageWatch> damage = damage_watch(s, files, *target);
  if (series)
    series->show_damage(damage.get());
  if (e || series || damage)
    run.set_step_observer([&, dt = s.impact.dt](long n, const coupling::TargetStep&) {
      if (e && n % every == 0)
        deflection.push_back({{n * dt, e->centre_deflection()}});
      if (n % per_window != 0)
        return;
      const auto window = static_cast<std::size_t>(n / per_window - 1);
      if (damage)
        damage->take(window, n * dt * s.units.time());
      if (series)
        series->take(window, n * dt, sys);
    });

  const coupling::LoadMapParameters lp =
      coupling::sized_for(s.loads, s.carve.radius + s.carve.shell_half_width);
  coupling::LoadMap map(lp, s.impact.window, s.impact.dt);
  if (files.loads)
    run.set_load_map(&map);

  RunSaver saver(saves, files.checkpoint_name, run, series.get(), damage.get(), deflection);
  run.set_between_steps([&](long n) { saver.between_steps(n); });

  ProgressLine line(label);
  run.set_progress([&](const coupling::Progress& p) {
    if (!files.progress)
      return;
    std::ostringstream o;
    o << "t = " << std::setprecision(5) << p.t << ", F = " << std::setprecision(3) << p.force;
    line.update(std::min(0.99, p.step / p.expected_steps), o.str());
  });
  run.set_warning([&](const std::string& w) {
    line.finish();
    std::cerr << label << ": warning: " << w << "\n";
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
  if (damage && files.force)
    write_damage(*damage, dir, files, r, s.units);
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
      dem::write_text_atomically(dir + "/" + file, text);
    }
    return result;
  } catch (const dem::StateError& e) {
    throw UsageError("the checkpoint file '" + saves.path(name + ".done") +
                     "' does not read: " + e.what());
  }
}

} // namespace softimpact::coupling
