#include "coupling/scene.h"

#include "coupling/scene_file.h"

#include "coupling/window_average.h"

#include "coupling/parameter_table.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iterator>
#include <limits>
#include <sstream>
#include <type_traits>
#include <utility>
#include <vector>

namespace softimpact::coupling {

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

// One entry of a scene file bound to its field, so that each entry is named once: declared
// with the field's default (or the text given) and read back into the field.
struct Entry {
  const char* section;
  const char* name;
  Pattern pattern;
  const char* documentation;
  std::function<std::string(const Scene&)> shown;          // the field as the entry's text
  std::function<void(const ParameterTable&, Scene&)> read; // the entry's value into the field
  const char* default_text = nullptr; // null: the field's value in the default Scene
};

// An entry whose field is a number, a flag or a text: `field` gives the field of a scene.
template <class Field>
Entry bound(const char* section, const char* name, Field field, Pattern pattern,
            const char* documentation, const char* default_text = nullptr) {
  using T = std::remove_reference_t<decltype(field(std::declval<Scene&>()))>;
  Entry e{section, name, pattern, documentation, nullptr, nullptr, default_text};
  e.shown = [field](const Scene& s) {
    Scene copy = s;
    const T& v = field(copy);
    if constexpr (std::is_same_v<T, double>)
      return num(v);
    else if constexpr (std::is_same_v<T, bool>)
      return std::string(v ? "true" : "false");
    else if constexpr (std::is_same_v<T, std::string>)
      return v;
    else
      return std::to_string(v);
  };
  e.read = [field, name](const ParameterTable& prm, Scene& s) {
    if constexpr (std::is_same_v<T, double>)
      field(s) = prm.real(name);
    else if constexpr (std::is_same_v<T, bool>)
      field(s) = prm.flag(name);
    else if constexpr (std::is_same_v<T, std::string>)
      field(s) = prm.text(name);
    else
      field(s) = static_cast<T>(prm.integer(name));
  };
  return e;
}

std::vector<Entry> impactor_entries() {
  const char* in = "Impactor";
  return {
      bound(
          in, "Radius", [](Scene& s) -> double& { return s.carve.radius; },
          Pattern::real(0.5, 1000), "R, mean radius of the bag, in r_moy (paper: 9, 17, 23)"),
      bound(
          in, "Shell half width", [](Scene& s) -> double& { return s.carve.shell_half_width; },
          Pattern::real(0, 100),
          "e: grains with R + e - d > 0 are kept; the envelope is R - e <= d <= R + e"),
      bound(
          in, "Joint tolerance", [](Scene& s) -> double& { return s.carve.joint_tolerance; },
          Pattern::real(0, 1),
          "gap below which two envelope grains count as touching (0: overlap only)"),
      bound(
          in, "Radius spread", [](Scene& s) -> double& { return s.grains.radius_spread; },
          Pattern::real(0, 0.3), "standard deviation of the grain radius, in r_moy"),
      bound(
          in, "Radius truncation", [](Scene& s) -> double& { return s.grains.radius_truncation; },
          Pattern::real(0.1, 5), "draws beyond this many deviations are redrawn"),
      bound(
          in, "Seed", [](Scene& s) -> std::uint64_t& { return s.grains.seed; }, Pattern::integer(0),
          "seed of the radius draws and grid jitter: the same seed gives the same bag"),
      bound(
          in, "Particles file", [](Scene& s) -> std::string& { return s.particles_file; },
          Pattern::text(), "particles.csv of a bag to load instead of building one"),
      bound(
          in, "Joints file", [](Scene& s) -> std::string& { return s.joints_file; },
          Pattern::text(), "joints.csv that goes with the particles file"),
  };
}

std::vector<Entry> compaction_entries() {
  const char* in = "Compaction";
  return {
      bound(
          in, "Grains per side", [](Scene& s) -> int& { return s.compaction.grains_per_side; },
          Pattern::integer(0, 400),
          "the grid holds n^3 grains; 0: large enough for R (and for R = 23, so that "
          "every scene up to the paper's size shares the paper's cube)",
          "0"),
      bound(
          in, "Target overlap", [](Scene& s) -> double& { return s.compaction.target_overlap; },
          Pattern::real(1e-6, 0.1), "mean overlap per contact at which the growth stops, in r_moy"),
      bound(
          in, "Damping ratio", [](Scene& s) -> double& { return s.compaction.alpha; },
          Pattern::real(0, 0.99), "contact damping while compacting"),
      bound(
          in, "Drag", [](Scene& s) -> double& { return s.compaction.drag; }, Pattern::real(0, 2),
          "global viscous drag rate while compacting, in 1/T_c (above 2 the "
          "explicit compaction step diverged)"),
      bound(
          in, "Max steps", [](Scene& s) -> long& { return s.compaction.max_steps; },
          Pattern::integer(1), "cap on the compaction steps"),
      bound(
          in, "Cache directory", [](Scene& s) -> std::string& { return s.cache_directory; },
          Pattern::text(),
          "where compacted cubes are kept (empty: $SOFTIMPACT_CACHE or "
          "~/.cache/softimpact)"),
  };
}

std::vector<Entry> contact_entries() {
  const char* in = "Contact";
  Entry repulsive{
      in,
      "Repulsive only",
      Pattern::flag(),
      "false: the paper's law as written (the dashpot may pull at the end of a "
      "damped contact); true: a contact force never pulls",
      [](const Scene& s) { return std::string(s.contact.min_force == 0 ? "true" : "false"); },
      [](const ParameterTable& prm, Scene& s) {
        s.contact.min_force =
            prm.flag("Repulsive only") ? 0.0 : -std::numeric_limits<double>::infinity();
      },
      "false"};
  return {
      bound(
          in, "Damping ratio", [](Scene& s) -> double& { return s.contact.alpha; },
          Pattern::real(0, 0.99), "alpha of eq. 6 (paper: 0.01 or 0.9)"),
      bound(
          in, "Stiffness", [](Scene& s) -> double& { return s.grains.stiffness; },
          Pattern::real(1e-6, 1e6), "K_i of every grain, in K_moy"),
      repulsive,
  };
}

std::vector<Entry> run_entries() {
  const char* in = "Run";
  return {
      bound(
          in, "Impact speed", [](Scene& s) -> double& { return s.impact.speed; },
          Pattern::real(0, 10), "|v0|, in r_moy / T_c (paper: 0.005, 0.013, 0.02)"),
      bound(
          in, "Initial gap", [](Scene& s) -> double& { return s.impact.gap; },
          Pattern::real(0, 1e6), "h0 = R + gap: height of the bag centre at t = 0, in r_moy"),
      bound(
          in, "Time step", [](Scene& s) -> double& { return s.impact.dt; }, Pattern::real(1e-6, 10),
          "dt, in T_c"),
      bound(
          in, "Allow unstable time step",
          [](Scene& s) -> bool& { return s.impact.allow_unstable_dt; }, Pattern::flag(),
          "run even when dt exceeds the estimated critical step (to study failure)"),
      bound(
          in, "Force window", [](Scene& s) -> double& { return s.impact.window; },
          Pattern::real(1e-6, 1e9),
          "Delta T of the force average, in T_c; a whole multiple of the time step"),
      bound(
          in, "Stop time after release",
          [](Scene& s) -> double& { return s.impact.stop_after_release; }, Pattern::real(1e-6, 1e9),
          "Delta T_arret: stop once the target felt no force for this long"),
      bound(
          in, "Stop force fraction",
          [](Scene& s) -> double& { return s.impact.stop_force_fraction; },
          Pattern::real(0, 0.999999),
          "0: the paper's rule (no force at all for Delta T_arret); f > 0: also stop "
          "once the windows of a span Delta T_arret carry at most f times the peak"),
      bound(
          in, "Ledger warning", [](Scene& s) -> double& { return s.impact.ledger_warning; },
          Pattern::real(1e-9, 1),
          "warn once the energy ledger is off by this fraction of the incident energy"),
      bound(
          in, "Ledger limit", [](Scene& s) -> double& { return s.impact.ledger_limit; },
          Pattern::real(1e-9, 1e3),
          "stop the run as diverged (exit 3) once the energy ledger is off by this fraction of "
          "the larger of the incident and the initial energy; at least the Ledger warning"),
      bound(
          in, "Max steps", [](Scene& s) -> long& { return s.impact.max_steps; },
          Pattern::integer(1), "cap on the impact steps"),
      bound(
          in, "Output directory", [](Scene& s) -> std::string& { return s.output_directory; },
          Pattern::text(), "where the run writes its files"),
      bound(
          in, "Snapshots", [](Scene& s) -> bool& { return s.snapshots; }, Pattern::flag(),
          "run: write impact.pvd, the ParaView time series of the grains, the load "
          "on the target and the plate, one frame per force window (vtk/)"),
      bound(
          in, "Damage", [](Scene& s) -> bool& { return s.damage; }, Pattern::flag(),
          "on the full plate: the failure indices of every ply at the end of each force "
          "window, damage.csv and onset.csv (docs/damage.md)"),
  };
}

std::vector<Entry> target_entries() {
  const char* in = "Target";
  Entry type{in,
             "Type",
             Pattern::choice(coupling::target_types_joined("|")),
             "what the bag hits: the paper's rigid plane z = 0, a plane on a spring and "
             "mass (the plate's first mode), the plate's modes below the plate file's "
             "cut-off with the residual flexibility of the rest, the full deal.II plate, "
             "or auto: the cheapest rung expected within Tolerance (all but the first "
             "need Units)",
             [](const Scene& s) { return coupling::name_of(s.target.type); },
             [](const ParameterTable& prm, Scene& s) {
               s.target.type = coupling::target_type(prm.text("Type"), "Target/Type");
             }};
  return {
      type,
      bound(
          in, "Plate file", [](Scene& s) -> std::string& { return s.target.plate_file; },
          Pattern::text(),
          "the plate's parameter file (softimpact plate --print-parameters); empty: "
          "the default composite coupon"),
      bound(
          in, "Spring stiffness", [](Scene& s) -> double& { return s.target.spring_stiffness; },
          Pattern::real(0, big),
          "spring mass: k in N/m; 0: the plate's static stiffness at the impact point"),
      bound(
          in, "Spring mass", [](Scene& s) -> double& { return s.target.spring_mass; },
          Pattern::real(0, big),
          "spring mass: m in kg; 0: k / (2 pi f1)^2, f1 the plate's first frequency"),
      bound(
          in, "Coupling rate", [](Scene& s) -> long& { return s.target.rate; },
          Pattern::integer(1, 100000),
          "DEM steps per step of the target (the plate's step is this many DEM steps)"),
      bound(
          in, "Tolerance", [](Scene& s) -> double& { return s.target.tolerance; },
          Pattern::real(1e-6, 1),
          "auto: the relative error of the peak force the scene accepts against the "
          "full plate"),
      bound(
          in, "Impact point x", [](Scene& s) -> double& { return s.target.impact_point[0]; },
          Pattern::real(-big, big),
          "where the bag's axis meets the plate, in m from the centre of its free "
          "span along x (every target but the rigid plane, which is the same everywhere)"),
      bound(
          in, "Impact point y", [](Scene& s) -> double& { return s.target.impact_point[1]; },
          Pattern::real(-big, big), "the same along y"),
  };
}

std::vector<Entry> load_map_and_units_entries() {
  const char* map = "Load map";
  const char* units = "Units";
  return {
      bound(
          map, "Ring width", [](Scene& s) -> double& { return s.loads.ring_width; },
          Pattern::real(1e-3, 1e6), "width of the rings around the impact axis, in r_moy"),
      bound(
          map, "Rings", [](Scene& s) -> int& { return s.loads.rings; }, Pattern::integer(0, 100000),
          "number of rings (0: enough to cover 2 (R + e))", "0"),
      bound(
          map, "Cell size", [](Scene& s) -> double& { return s.loads.cell; },
          Pattern::real(1e-3, 1e6), "side of the x-y grid cells, in r_moy"),
      bound(
          map, "Cells per side", [](Scene& s) -> int& { return s.loads.cells_per_side; },
          Pattern::integer(0, 10000), "grid cells per side (0: enough to cover 4 (R + e))", "0"),
      bound(
          units, "Length", [](Scene& s) -> double& { return s.units.length; },
          Pattern::real(0, big), "r_moy in m; 0 for a non-dimensional run (then all three are 0)"),
      bound(
          units, "Mass", [](Scene& s) -> double& { return s.units.mass; }, Pattern::real(0, big),
          "M_moy in kg"),
      bound(
          units, "Stiffness", [](Scene& s) -> double& { return s.units.stiffness; },
          Pattern::real(0, big), "K_moy in N/m"),
  };
}

// Every entry of a scene file, each bound once.
const std::vector<Entry>& entries() {
  static const std::vector<Entry> all = [] {
    std::vector<Entry> e;
    for (auto* section : {impactor_entries, compaction_entries, contact_entries, run_entries,
                          target_entries, load_map_and_units_entries})
      for (Entry& x : section())
        e.push_back(std::move(x));
    return e;
  }();
  return all;
}

void declare(ParameterTable& prm) {
  const Scene d;
  for (const Entry& e : entries()) {
    prm.enter(e.section);
    prm.declare(e.name, e.default_text ? e.default_text : e.shown(d), e.pattern, e.documentation);
    prm.leave();
  }
}

Scene extract(ParameterTable& prm) {
  Scene s;
  for (const Entry& e : entries()) {
    prm.enter(e.section);
    e.read(prm, s);
    prm.leave();
  }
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
  if (s.impact.ledger_warning > s.impact.ledger_limit)
    fail("Run/Ledger warning = " + std::to_string(s.impact.ledger_warning) +
         " must be at most Run/Ledger limit = " + std::to_string(s.impact.ledger_limit));
  if (s.carve.shell_half_width >= s.carve.radius)
    fail("Impactor/Shell half width = " + std::to_string(s.carve.shell_half_width) +
         " must be smaller than Impactor/Radius = " + std::to_string(s.carve.radius));
  const int n = s.compaction.grains_per_side;
  const double outer = s.carve.radius + s.carve.shell_half_width;
  if (s.particles_file.empty() && n > 0 && outer > 0.5 * dem::largest_cube_side(n))
    fail("Impactor/Radius + Shell half width = " + std::to_string(outer) +
         " cannot fit in the cube of Compaction/Grains per side = " + std::to_string(n) +
         " (half-side at most " + std::to_string(0.5 * dem::largest_cube_side(n)) +
         "); allowed: Grains per side of at least " +
         std::to_string(dem::grains_per_side_for(s.carve.radius, s.carve.shell_half_width)) +
         ", or 0 to size the cube for the radius");
  if (s.grains.radius_spread * s.grains.radius_truncation >= 0.9)
    fail("Impactor/Radius spread x Radius truncation = " +
         std::to_string(s.grains.radius_spread * s.grains.radius_truncation) +
         " must stay below 0.9 so that every radius is positive");
  const int set = (s.units.length > 0) + (s.units.mass > 0) + (s.units.stiffness > 0);
  if (set != 0 && set != 3)
    fail("Units: set all of Length, Mass and Stiffness (> 0) or none of them");
  // Each entry in range can still give scales out of the range of doubles (a mass of 1e-320
  // kg gives T_c = 0 and speeds of inf m/s): the scales the run uses must be finite and > 0.
  const PhysicalScales& u = s.units;
  const double scales[] = {u.time(), u.force(), u.energy(), u.velocity()};
  if (set == 3 && !std::all_of(std::begin(scales), std::end(scales),
                               [](double x) { return std::isfinite(x) && x > 0; })) {
    std::ostringstream o;
    o << "Units/Length = " << u.length << ", Mass = " << u.mass << ", Stiffness = " << u.stiffness
      << " give T_c = " << u.time() << " s, K r = " << u.force() << " N, r / T_c = " << u.velocity()
      << " m/s (allowed: units whose time, force, energy and speed scales are finite and > 0)";
    fail(o.str());
  }
  if (s.target.type != coupling::TargetType::rigid_plane && set != 3)
    fail("Target/Type = " + coupling::name_of(s.target.type) +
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
    prm.parse(scene.text, scene.label, scene.origins);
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
  return "# Every entry of a scene file: its meaning, type and range, and its default.\n"
         "# A line 'include FILE' reads FILE in its place. A relative path, in an include line\n"
         "# or in an entry that names a file (Particles file, Joints file, Plate file), is taken\n"
         "# from the folder of the file it is written in; output folders from the working "
         "one.\n\n" +
         prm.documented();
}

void steps_per_window_or_throw(double window, double dt) {
  try {
    coupling::steps_per_window(window, dt);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

std::vector<std::string> named_files(const Scene& s) {
  std::vector<std::string> files;
  for (const std::string* f : {&s.particles_file, &s.joints_file})
    if (!f->empty())
      files.push_back(*f);
  // The rigid plane reads no plate file, whatever the scene names.
  if (s.target.type != TargetType::rigid_plane && !s.target.plate_file.empty())
    files.push_back(s.target.plate_file);
  return files;
}

Scene with_bag_seed(const Scene& s, int seed) {
  Scene bag = s;
  bag.grains.seed = static_cast<std::uint64_t>(seed);
  return bag;
}

} // namespace softimpact::coupling
