#include "apps/parameters.h"

#include "apps/scene_file.h"

#include "coupling/window_average.h"

#include "apps/parameter_table.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace softimpact::app {

// One thread unless asked: on a shared machine a second thread that gets preempted stalls
// every step at the next barrier (measured: 2 threads 3x slower than 1 while another job ran).
// The results are the same bits either way.
int default_threads() {
  return 1;
}

namespace {

constexpr double big = std::numeric_limits<double>::max();

std::string num(double v) {
  std::ostringstream o;
  o.precision(12);
  o << v;
  return o.str();
}

void declare_impactor(ParameterTable& prm, const Scene& d) {
  prm.declare("Radius", num(d.carve.radius), Pattern::real(0.5, 1000),
              "R, mean radius of the bag, in r_moy (paper: 9, 17, 23)");
  prm.declare("Shell half width", num(d.carve.shell_half_width), Pattern::real(0, 100),
              "e: grains with R + e - d > 0 are kept; the envelope is R - e <= d <= R + e");
  prm.declare("Joint tolerance", num(d.carve.joint_tolerance), Pattern::real(0, 1),
              "gap below which two envelope grains count as touching (0: overlap only)");
  prm.declare("Radius spread", num(d.grains.radius_spread), Pattern::real(0, 0.3),
              "standard deviation of the grain radius, in r_moy");
  prm.declare("Radius truncation", num(d.grains.radius_truncation), Pattern::real(0.1, 5),
              "draws beyond this many deviations are redrawn");
  prm.declare("Seed", std::to_string(d.grains.seed), Pattern::integer(0),
              "seed of the radius draws and grid jitter: the same seed gives the same bag");
  prm.declare("Particles file", "", Pattern::text(),
              "particles.csv of a bag to load instead of building one");
  prm.declare("Joints file", "", Pattern::text(), "joints.csv that goes with the particles file");
}

void declare_compaction(ParameterTable& prm, const Scene& d) {
  prm.declare("Grains per side", "0", Pattern::integer(0, 400),
              "the grid holds n^3 grains; 0: large enough for R (and for R = 23, so that "
              "every scene up to the paper's size shares the paper's cube)");
  prm.declare("Target overlap", num(d.compaction.target_overlap), Pattern::real(1e-6, 0.1),
              "mean overlap per contact at which the growth stops, in r_moy");
  prm.declare("Damping ratio", num(d.compaction.alpha), Pattern::real(0, 0.99),
              "contact damping while compacting");
  prm.declare("Drag", num(d.compaction.drag), Pattern::real(0, 2),
              "global viscous drag rate while compacting, in 1/T_c (above 2 the "
              "explicit compaction step diverged)");
  prm.declare("Max steps", std::to_string(d.compaction.max_steps), Pattern::integer(1),
              "cap on the compaction steps");
  prm.declare("Cache directory", "", Pattern::text(),
              "where compacted cubes are kept (empty: $SOFTIMPACT_CACHE or "
              "~/.cache/softimpact)");
}

void declare_contact(ParameterTable& prm, const Scene& d) {
  prm.declare("Damping ratio", num(d.contact.alpha), Pattern::real(0, 0.99),
              "alpha of eq. 6 (paper: 0.01 or 0.9)");
  prm.declare("Stiffness", num(d.grains.stiffness), Pattern::real(1e-6, 1e6),
              "K_i of every grain, in K_moy");
  prm.declare("Repulsive only", "false", Pattern::flag(),
              "false: the paper's law as written (the dashpot may pull at the end of a "
              "damped contact); true: a contact force never pulls");
}

void declare_run(ParameterTable& prm, const Scene& d) {
  prm.declare("Impact speed", num(d.impact.speed), Pattern::real(0, 10),
              "|v0|, in r_moy / T_c (paper: 0.005, 0.013, 0.02)");
  prm.declare("Initial gap", num(d.impact.gap), Pattern::real(0, 1e6),
              "h0 = R + gap: height of the bag centre at t = 0, in r_moy");
  prm.declare("Time step", num(d.impact.dt), Pattern::real(1e-6, 10), "dt, in T_c");
  prm.declare("Allow unstable time step", "false", Pattern::flag(),
              "run even when dt exceeds the estimated critical step (to study failure)");
  prm.declare("Force window", num(d.impact.window), Pattern::real(1e-6, 1e9),
              "Delta T of the force average, in T_c; a whole multiple of the time step");
  prm.declare("Stop time after release", num(d.impact.stop_after_release), Pattern::real(1e-6, 1e9),
              "Delta T_arret: stop once the target felt no force for this long");
  prm.declare("Stop force fraction", num(d.impact.stop_force_fraction), Pattern::real(0, 0.999999),
              "0: the paper's rule (no force at all for Delta T_arret); f > 0: also stop "
              "once the windows of a span Delta T_arret carry at most f times the peak");
  prm.declare("Max steps", std::to_string(d.impact.max_steps), Pattern::integer(1),
              "cap on the impact steps");
  prm.declare("Output directory", d.output_directory, Pattern::text(),
              "where the run writes its files");
  prm.declare("Snapshots", d.snapshots ? "true" : "false", Pattern::flag(),
              "run: write impact.pvd, the ParaView time series of the grains, the load "
              "on the target and the plate, one frame per force window (vtk/)");
}

void declare_target(ParameterTable& prm, const Scene& d) {
  prm.declare("Type", d.target.type, Pattern::choice(coupling::target_types_joined("|")),
              "what the bag hits: the paper's rigid plane z = 0, a plane on a spring and "
              "mass (the plate's first mode), the plate's modes below the plate file's "
              "cut-off with the residual flexibility of the rest, the full deal.II plate, "
              "or auto: the cheapest rung expected within Tolerance (all but the first "
              "need Units)");
  prm.declare("Plate file", "", Pattern::text(),
              "the plate's parameter file (softimpact plate --print-parameters); empty: "
              "the default composite coupon");
  prm.declare("Spring stiffness", "0", Pattern::real(0, big),
              "spring mass: k in N/m; 0: the plate's static stiffness at the impact point");
  prm.declare("Spring mass", "0", Pattern::real(0, big),
              "spring mass: m in kg; 0: k / (2 pi f1)^2, f1 the plate's first frequency");
  prm.declare("Coupling rate", "1", Pattern::integer(1, 100000),
              "DEM steps per step of the target (the plate's step is this many DEM steps)");
  prm.declare("Tolerance", "0.01", Pattern::real(1e-6, 1),
              "auto: the relative error of the peak force the scene accepts against the "
              "full plate");
  prm.declare("Impact point x", "0", Pattern::real(-big, big),
              "where the bag's axis meets the plate, in m from the centre of its free "
              "span along x (every target but the rigid plane, which is the same everywhere)");
  prm.declare("Impact point y", "0", Pattern::real(-big, big), "the same along y");
}

void declare_load_map(ParameterTable& prm, const Scene& d) {
  prm.declare("Ring width", num(d.loads.ring_width), Pattern::real(1e-3, 1e6),
              "width of the rings around the impact axis, in r_moy");
  prm.declare("Rings", "0", Pattern::integer(0, 100000),
              "number of rings (0: enough to cover 2 (R + e))");
  prm.declare("Cell size", num(d.loads.cell), Pattern::real(1e-3, 1e6),
              "side of the x-y grid cells, in r_moy");
  prm.declare("Cells per side", "0", Pattern::integer(0, 10000),
              "grid cells per side (0: enough to cover 4 (R + e))");
}

void declare_units(ParameterTable& prm) {
  prm.declare("Length", "0", Pattern::real(0, big),
              "r_moy in m; 0 for a non-dimensional run (then all three are 0)");
  prm.declare("Mass", "0", Pattern::real(0, big), "M_moy in kg");
  prm.declare("Stiffness", "0", Pattern::real(0, big), "K_moy in N/m");
}

// One section a function, in the order `softimpact parameters` lists them.
void declare(ParameterTable& prm) {
  const Scene d;
  prm.enter("Impactor");
  declare_impactor(prm, d);
  prm.leave();
  prm.enter("Compaction");
  declare_compaction(prm, d);
  prm.leave();
  prm.enter("Contact");
  declare_contact(prm, d);
  prm.leave();
  prm.enter("Run");
  declare_run(prm, d);
  prm.leave();
  prm.enter("Target");
  declare_target(prm, d);
  prm.leave();
  prm.enter("Load map");
  declare_load_map(prm, d);
  prm.leave();
  prm.enter("Units");
  declare_units(prm);
  prm.leave();
}

Scene extract(ParameterTable& prm) {
  Scene s;
  prm.enter("Impactor");
  s.carve.radius = prm.real("Radius");
  s.carve.shell_half_width = prm.real("Shell half width");
  s.carve.joint_tolerance = prm.real("Joint tolerance");
  s.grains.radius_spread = prm.real("Radius spread");
  s.grains.radius_truncation = prm.real("Radius truncation");
  s.grains.seed = static_cast<std::uint64_t>(prm.integer("Seed"));
  s.particles_file = prm.text("Particles file");
  s.joints_file = prm.text("Joints file");
  prm.leave();
  prm.enter("Compaction");
  s.compaction.grains_per_side = prm.integer("Grains per side");
  s.compaction.target_overlap = prm.real("Target overlap");
  s.compaction.alpha = prm.real("Damping ratio");
  s.compaction.drag = prm.real("Drag");
  s.compaction.max_steps = prm.integer("Max steps");
  s.cache_directory = prm.text("Cache directory");
  prm.leave();
  prm.enter("Contact");
  s.contact.alpha = prm.real("Damping ratio");
  s.grains.stiffness = prm.real("Stiffness");
  s.contact.min_force = prm.flag("Repulsive only") ? 0.0 : -std::numeric_limits<double>::infinity();
  prm.leave();
  prm.enter("Run");
  s.impact.speed = prm.real("Impact speed");
  s.impact.gap = prm.real("Initial gap");
  s.impact.dt = prm.real("Time step");
  s.impact.allow_unstable_dt = prm.flag("Allow unstable time step");
  s.impact.window = prm.real("Force window");
  s.impact.stop_after_release = prm.real("Stop time after release");
  s.impact.stop_force_fraction = prm.real("Stop force fraction");
  s.impact.max_steps = prm.integer("Max steps");
  s.output_directory = prm.text("Output directory");
  s.snapshots = prm.flag("Snapshots");
  prm.leave();
  prm.enter("Target");
  s.target.type = prm.text("Type");
  s.target.plate_file = prm.text("Plate file");
  s.target.spring_stiffness = prm.real("Spring stiffness");
  s.target.spring_mass = prm.real("Spring mass");
  s.target.rate = prm.integer("Coupling rate");
  s.target.tolerance = prm.real("Tolerance");
  s.target.impact_point = {{prm.real("Impact point x"), prm.real("Impact point y")}};
  prm.leave();
  prm.enter("Load map");
  s.loads.ring_width = prm.real("Ring width");
  s.loads.rings = prm.integer("Rings");
  s.loads.cell = prm.real("Cell size");
  s.loads.cells_per_side = prm.integer("Cells per side");
  prm.leave();
  prm.enter("Units");
  s.units.length = prm.real("Length");
  s.units.mass = prm.real("Mass");
  s.units.stiffness = prm.real("Stiffness");
  prm.leave();
  return s;
}

// Checks that tie several entries together, which the patterns cannot express.
void cross_check(const Scene& s, const std::string& where) {
  auto fail = [&](const std::string& m) { throw UsageError(where + ": " + m); };
  try {
    coupling::steps_per_window(s.impact.window, s.impact.dt);
  } catch (const std::invalid_argument&) {
    fail("Run/Force window = " + std::to_string(s.impact.window) +
         " must be a whole multiple of Run/Time step = " + std::to_string(s.impact.dt));
  }
  if (s.carve.shell_half_width >= s.carve.radius)
    fail("Impactor/Shell half width = " + std::to_string(s.carve.shell_half_width) +
         " must be smaller than Impactor/Radius = " + std::to_string(s.carve.radius));
  if (s.grains.radius_spread * s.grains.radius_truncation >= 0.9)
    fail("Impactor/Radius spread x Radius truncation = " +
         std::to_string(s.grains.radius_spread * s.grains.radius_truncation) +
         " must stay below 0.9 so that every radius is positive");
  const int set = (s.units.length > 0) + (s.units.mass > 0) + (s.units.stiffness > 0);
  if (set != 0 && set != 3)
    fail("Units: set all of Length, Mass and Stiffness (> 0) or none of them");
  if (s.target.type != "rigid plane" && set != 3)
    fail("Target/Type = " + s.target.type +
         " needs the physical units: set Units/Length, Mass and Stiffness (> 0)");
  if (s.particles_file.empty() != s.joints_file.empty())
    fail("Impactor/Particles file and Joints file go together: set both or neither");
}

} // namespace

Scene default_scene() {
  ParameterTable prm;
  declare(prm);
  Scene s = extract(prm);
  s.threads = default_threads();
  return s;
}

Scene read_scene(const std::string& path) {
  const SceneText scene = scene_text(path);
  ParameterTable prm;
  declare(prm);
  try {
    prm.parse(scene.text, scene.label);
  } catch (const ParameterError& e) {
    throw UsageError("in parameter file '" + path + "': " + e.what() +
                     "\n(`softimpact parameters` lists every entry with its allowed values)");
  }
  Scene s = extract(prm);
  s.threads = default_threads();
  cross_check(s, "in parameter file '" + path + "'");
  return s;
}

std::string documented_parameters() {
  ParameterTable prm;
  declare(prm);
  return "# Every entry of a scene file: its meaning, type and range, and its default.\n\n" +
         prm.documented();
}

} // namespace softimpact::app
