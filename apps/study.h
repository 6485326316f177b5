#pragma once
// What the commands share: the compacted cube (cached on disk), bags, one impact run with its
// files, and a progress line for terminals.
#include "apps/checkpoint.h"
#include "apps/parameters.h"
#include "coupling/impact_run.h"
#include "dem/impactor_builder.h"

#include <array>
#include <exception>
#include <functional>
#include <string>
#include <vector>

namespace softimpact::app {

// One row of the paper's Table 1 (the mass of test 2 is read as 9301.3: model.md).
struct PaperTest {
  int id;
  double speed, radius, alpha, mass, energy;
};
// Test id 1..7.
const PaperTest& paper_test(int id);
// The scene of a paper test: the defaults with its radius, speed and damping.
Scene paper_scene(const Scene& base, int id);

// Grains per side of the cube a scene uses: as set, or sized for max(R, 23) so that every bag
// up to the paper's size is carved from the paper's cube.
int cube_grains_per_side(const Scene& s, double largest_radius);

// Where the cache keeps the cube of a scene (which may not be there yet).
std::string cube_path(const Scene& s, double largest_radius);

// The compacted cube: read from the cache when one with the same construction parameters is
// there, else compacted and stored. progress: the terminal's progress line (off where several
// cubes compact at once).
dem::CompactedCube obtain_cube(const Scene& s, double largest_radius, bool verbose,
                               bool progress = true);

// The cubes of these scenes' bags that the cache lacks, compacted `jobs` at a time, each on a
// thread of its own (a cube's bits do not depend on what runs beside it), and cached: a cold
// cache of an ensemble fills in about 1 / jobs of the time (one at a time, with the progress
// line, when jobs or the missing cubes are one). Once every started cube has finished,
// rethrows the first failure (a stop included).
void fill_cube_cache(const std::vector<Scene>& scenes, double largest_radius, int jobs);

// The scene's bag: loaded from its files, or carved from the cube.
dem::Impactor obtain_impactor(const Scene& s, const dem::CompactedCube* cube);

struct RunFiles {
  bool force = true, loads = true;
  std::string prefix;   // e.g. "test3_" in the paper study
  bool progress = true; // the progress line (off when runs go side by side)
  // The ParaView time series (apps/snapshots.h), when the scene asks for it (Run/Snapshots);
  // writer false: this process only takes part in the plate's (MPI ranks other than 0).
  bool snapshots = false, writer = true;
  // Checkpoints (apps/checkpoint.h), null or off: none; the run's state is saved as
  // checkpoint_name.state (and restored from it when the command resumes).
  const Checkpoints* checkpoints = nullptr;
  std::string checkpoint_name = "run";
};

// Runs the scene's impact with its bag; writes <prefix>force.csv, <prefix>rings.csv,
// <prefix>grid.csv into dir (each written whole or not at all).
coupling::ImpactResult run_impact(const Scene& s, const dem::Impactor& bag, const std::string& dir,
                                  const RunFiles& files, const std::string& label);

// A study's finished run in its checkpoints: its result and the files run_impact wrote with
// `prefix` in dir, kept as `name`.done; and back, the files written into dir again.
void keep_finished_run(const Checkpoints& saves, const std::string& name, const std::string& dir,
                       const std::string& prefix, const coupling::ImpactResult& r);
coupling::ImpactResult finished_run(const Checkpoints& saves, const std::string& name,
                                    const std::string& dir);

void write_force_csv(const std::string& path, const coupling::ImpactResult& r);
// energy.csv: the ledger samples.
void write_energy_csv(const std::string& path, const coupling::ImpactResult& r);
// t and the downward deflection under the impact point, in T_c and r_moy, then in s and m.
void write_deflection_csv(const std::string& path,
                          const std::vector<std::array<double, 2>>& deflection,
                          const PhysicalScales& units);

struct SummaryRow {
  int test = 0;
  double radius = 0, speed = 0, alpha = 0;
  std::size_t particles = 0, envelope = 0, joints = 0;
  coupling::ImpactResult result;
};
// summary.csv with the paper study's columns.
void write_summary_csv(const std::string& path, const std::vector<SummaryRow>& rows);
// A human summary of one run, on stdout.
void print_summary(const SummaryRow& row, const PhysicalScales& units);

// Seconds on a monotonic clock.
double wall_clock();

// Runs job(0), ..., job(count - 1), up to `jobs` at a time (this thread and jobs - 1 more, or
// fewer if no more threads can be had), taking them in index order; none starts once a stop
// signal has come (apps/stop_request.h). Returns what each job threw (null for those that did
// not; Stopped for those that never started), once all are done.
std::vector<std::exception_ptr> run_side_by_side(int jobs, std::size_t count,
                                                 const std::function<void(std::size_t)>& job);
// Throws UsageError unless the force window is a whole number of time steps.
void steps_per_window_or_throw(double window, double dt);

// The folder of the running softimpact binary (its plots are in ../share/softimpact).
std::string executable_dir();

// Makes dir (and parents); throws UsageError naming it if impossible.
void make_directory(const std::string& dir);

// Runs the plotting script `name` (in share/softimpact next to the binary) with args; returns
// false with a warning if python/matplotlib is missing or the script fails.
bool run_plot(const std::string& name, const std::vector<std::string>& args);

// A progress line with elapsed and estimated time left, on a terminal only (stderr).
class ProgressLine {
public:
  explicit ProgressLine(std::string label);
  ~ProgressLine();
  void update(double fraction, const std::string& detail);
  void finish();
  static bool enabled();

private:
  std::string label_;
  double start_;
  double last_ = -1;
  bool shown_ = false;
};

} // namespace softimpact::app
