#include "apps/parameters.h"

#include "apps/scene_file.h"

#include "coupling/window_average.h"

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>

namespace softimpact::app {

using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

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

void declare_impactor(ParameterHandler& prm, const Scene& d) {
  prm.declare_entry("Radius", num(d.carve.radius), Patterns::Double(0.5, 1000),
                    "R, mean radius of the bag, in r_moy (paper: 9, 17, 23)");
  prm.declare_entry("Shell half width", num(d.carve.shell_half_width), Patterns::Double(0, 100),
                    "e: grains with R + e - d > 0 are kept; the envelope is R - e <= d <= R + e");
  prm.declare_entry("Joint tolerance", num(d.carve.joint_tolerance), Patterns::Double(0, 1),
                    "gap below which two envelope grains count as touching (0: overlap only)");
  prm.declare_entry("Radius spread", num(d.grains.radius_spread), Patterns::Double(0, 0.3),
                    "standard deviation of the grain radius, in r_moy");
  prm.declare_entry("Radius truncation", num(d.grains.radius_truncation), Patterns::Double(0.1, 5),
                    "draws beyond this many deviations are redrawn");
  prm.declare_entry("Seed", std::to_string(d.grains.seed), Patterns::Integer(0),
                    "seed of the radius draws and grid jitter: the same seed gives the same bag");
  prm.declare_entry("Particles file", "", Patterns::Anything(),
                    "particles.csv of a bag to load instead of building one");
  prm.declare_entry("Joints file", "", Patterns::Anything(),
                    "joints.csv that goes with the particles file");
}

void declare_compaction(ParameterHandler& prm, const Scene& d) {
  prm.declare_entry("Grains per side", "0", Patterns::Integer(0, 400),
                    "the grid holds n^3 grains; 0: large enough for R (and for R = 23, so that "
                    "every scene up to the paper's size shares the paper's cube)");
  prm.declare_entry("Target overlap", num(d.compaction.target_overlap), Patterns::Double(1e-6, 0.1),
                    "mean overlap per contact at which the growth stops, in r_moy");
  prm.declare_entry("Damping ratio", num(d.compaction.alpha), Patterns::Double(0, 0.99),
                    "contact damping while compacting");
  prm.declare_entry("Drag", num(d.compaction.drag), Patterns::Double(0, 2),
                    "global viscous drag rate while compacting, in 1/T_c (above 2 the "
                    "explicit compaction step diverged)");
  prm.declare_entry("Max steps", std::to_string(d.compaction.max_steps), Patterns::Integer(1),
                    "cap on the compaction steps");
  prm.declare_entry("Cache directory", "", Patterns::Anything(),
                    "where compacted cubes are kept (empty: $SOFTIMPACT_CACHE or "
                    "~/.cache/softimpact)");
}

void declare_contact(ParameterHandler& prm, const Scene& d) {
  prm.declare_entry("Damping ratio", num(d.contact.alpha), Patterns::Double(0, 0.99),
                    "alpha of eq. 6 (paper: 0.01 or 0.9)");
  prm.declare_entry("Stiffness", num(d.grains.stiffness), Patterns::Double(1e-6, 1e6),
                    "K_i of every grain, in K_moy");
  prm.declare_entry("Repulsive only", "false", Patterns::Bool(),
                    "false: the paper's law as written (the dashpot may pull at the end of a "
                    "damped contact); true: a contact force never pulls");
}

void declare_run(ParameterHandler& prm, const Scene& d) {
  prm.declare_entry("Impact speed", num(d.impact.speed), Patterns::Double(0, 10),
                    "|v0|, in r_moy / T_c (paper: 0.005, 0.013, 0.02)");
  prm.declare_entry("Initial gap", num(d.impact.gap), Patterns::Double(0, 1e6),
                    "h0 = R + gap: height of the bag centre at t = 0, in r_moy");
  prm.declare_entry("Time step", num(d.impact.dt), Patterns::Double(1e-6, 10), "dt, in T_c");
  prm.declare_entry("Allow unstable time step", "false", Patterns::Bool(),
                    "run even when dt exceeds the estimated critical step (to study failure)");
  prm.declare_entry("Force window", num(d.impact.window), Patterns::Double(1e-6, 1e9),
                    "Delta T of the force average, in T_c; a whole multiple of the time step");
  prm.declare_entry("Stop time after release", num(d.impact.stop_after_release),
                    Patterns::Double(1e-6, 1e9),
                    "Delta T_arret: stop once the target felt no force for this long");
  prm.declare_entry("Stop force fraction", num(d.impact.stop_force_fraction),
                    Patterns::Double(0, 0.999999),
                    "0: the paper's rule (no force at all for Delta T_arret); f > 0: also stop "
                    "once the windows of a span Delta T_arret carry at most f times the peak");
  prm.declare_entry("Max steps", std::to_string(d.impact.max_steps), Patterns::Integer(1),
                    "cap on the impact steps");
  prm.declare_entry("Output directory", d.output_directory, Patterns::Anything(),
                    "where the run writes its files");
  prm.declare_entry("Snapshots", d.snapshots ? "true" : "false", Patterns::Bool(),
                    "run: write impact.pvd, the ParaView time series of the grains, the load "
                    "on the target and the plate, one frame per force window (vtk/)");
}

void declare_target(ParameterHandler& prm, const Scene& d) {
  prm.declare_entry("Type", d.target.type, Patterns::Selection(coupling::target_types_joined("|")),
                    "what the bag hits: the paper's rigid plane z = 0, a plane on a spring and "
                    "mass (the plate's first mode), the plate's modes below the plate file's "
                    "cut-off with the residual flexibility of the rest, the full deal.II plate, "
                    "or auto: the cheapest rung expected within Tolerance (all but the first "
                    "need Units)");
  prm.declare_entry("Plate file", "", Patterns::Anything(),
                    "the plate's parameter file (softimpact plate --print-parameters); empty: "
                    "the default composite coupon");
  prm.declare_entry("Spring stiffness", "0", Patterns::Double(0, big),
                    "spring mass: k in N/m; 0: the plate's static centre stiffness");
  prm.declare_entry("Spring mass", "0", Patterns::Double(0, big),
                    "spring mass: m in kg; 0: k / (2 pi f1)^2, f1 the plate's first frequency");
  prm.declare_entry("Coupling rate", "1", Patterns::Integer(1, 100000),
                    "DEM steps per step of the target (the plate's step is this many DEM steps)");
  prm.declare_entry("Tolerance", "0.01", Patterns::Double(1e-6, 1),
                    "auto: the relative error of the peak force the scene accepts against the "
                    "full plate");
}

void declare_load_map(ParameterHandler& prm, const Scene& d) {
  prm.declare_entry("Ring width", num(d.loads.ring_width), Patterns::Double(1e-3, 1e6),
                    "width of the rings around the impact axis, in r_moy");
  prm.declare_entry("Rings", "0", Patterns::Integer(0, 100000),
                    "number of rings (0: enough to cover 2 (R + e))");
  prm.declare_entry("Cell size", num(d.loads.cell), Patterns::Double(1e-3, 1e6),
                    "side of the x-y grid cells, in r_moy");
  prm.declare_entry("Cells per side", "0", Patterns::Integer(0, 10000),
                    "grid cells per side (0: enough to cover 4 (R + e))");
}

void declare_units(ParameterHandler& prm) {
  prm.declare_entry("Length", "0", Patterns::Double(0, big),
                    "r_moy in m; 0 for a non-dimensional run (then all three are 0)");
  prm.declare_entry("Mass", "0", Patterns::Double(0, big), "M_moy in kg");
  prm.declare_entry("Stiffness", "0", Patterns::Double(0, big), "K_moy in N/m");
}

// One section a function, in the order `softimpact parameters` lists them.
void declare(ParameterHandler& prm) {
  const Scene d;
  prm.enter_subsection("Impactor");
  declare_impactor(prm, d);
  prm.leave_subsection();
  prm.enter_subsection("Compaction");
  declare_compaction(prm, d);
  prm.leave_subsection();
  prm.enter_subsection("Contact");
  declare_contact(prm, d);
  prm.leave_subsection();
  prm.enter_subsection("Run");
  declare_run(prm, d);
  prm.leave_subsection();
  prm.enter_subsection("Target");
  declare_target(prm, d);
  prm.leave_subsection();
  prm.enter_subsection("Load map");
  declare_load_map(prm, d);
  prm.leave_subsection();
  prm.enter_subsection("Units");
  declare_units(prm);
  prm.leave_subsection();
}

std::string info_of(const dealii::ExceptionBase& e) {
  std::ostringstream o;
  e.print_info(o);
  // deal.II spreads the message over indented lines; one line reads better in a terminal.
  std::string s, word;
  std::istringstream in(o.str());
  while (in >> word)
    s += (s.empty() ? "" : " ") + word;
  return s;
}

Scene extract(ParameterHandler& prm) {
  Scene s;
  prm.enter_subsection("Impactor");
  s.carve.radius = prm.get_double("Radius");
  s.carve.shell_half_width = prm.get_double("Shell half width");
  s.carve.joint_tolerance = prm.get_double("Joint tolerance");
  s.grains.radius_spread = prm.get_double("Radius spread");
  s.grains.radius_truncation = prm.get_double("Radius truncation");
  s.grains.seed = static_cast<std::uint64_t>(prm.get_integer("Seed"));
  s.particles_file = prm.get("Particles file");
  s.joints_file = prm.get("Joints file");
  prm.leave_subsection();
  prm.enter_subsection("Compaction");
  s.compaction.grains_per_side = prm.get_integer("Grains per side");
  s.compaction.target_overlap = prm.get_double("Target overlap");
  s.compaction.alpha = prm.get_double("Damping ratio");
  s.compaction.drag = prm.get_double("Drag");
  s.compaction.max_steps = prm.get_integer("Max steps");
  s.cache_directory = prm.get("Cache directory");
  prm.leave_subsection();
  prm.enter_subsection("Contact");
  s.contact.alpha = prm.get_double("Damping ratio");
  s.grains.stiffness = prm.get_double("Stiffness");
  s.contact.min_force =
      prm.get_bool("Repulsive only") ? 0.0 : -std::numeric_limits<double>::infinity();
  prm.leave_subsection();
  prm.enter_subsection("Run");
  s.impact.speed = prm.get_double("Impact speed");
  s.impact.gap = prm.get_double("Initial gap");
  s.impact.dt = prm.get_double("Time step");
  s.impact.allow_unstable_dt = prm.get_bool("Allow unstable time step");
  s.impact.window = prm.get_double("Force window");
  s.impact.stop_after_release = prm.get_double("Stop time after release");
  s.impact.stop_force_fraction = prm.get_double("Stop force fraction");
  s.impact.max_steps = prm.get_integer("Max steps");
  s.output_directory = prm.get("Output directory");
  s.snapshots = prm.get_bool("Snapshots");
  prm.leave_subsection();
  prm.enter_subsection("Target");
  s.target.type = prm.get("Type");
  s.target.plate_file = prm.get("Plate file");
  s.target.spring_stiffness = prm.get_double("Spring stiffness");
  s.target.spring_mass = prm.get_double("Spring mass");
  s.target.rate = prm.get_integer("Coupling rate");
  s.target.tolerance = prm.get_double("Tolerance");
  prm.leave_subsection();
  prm.enter_subsection("Load map");
  s.loads.ring_width = prm.get_double("Ring width");
  s.loads.rings = prm.get_integer("Rings");
  s.loads.cell = prm.get_double("Cell size");
  s.loads.cells_per_side = prm.get_integer("Cells per side");
  prm.leave_subsection();
  prm.enter_subsection("Units");
  s.units.length = prm.get_double("Length");
  s.units.mass = prm.get_double("Mass");
  s.units.stiffness = prm.get_double("Stiffness");
  prm.leave_subsection();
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
  ParameterHandler prm;
  declare(prm);
  Scene s = extract(prm);
  s.threads = default_threads();
  return s;
}

Scene read_scene(const std::string& path) {
  const SceneText scene = scene_text(path);
  ParameterHandler prm;
  declare(prm);
  try {
    std::istringstream in(scene.text);
    prm.parse_input(in, scene.label);
  } catch (const UsageError&) {
    throw;
  } catch (const dealii::ExceptionBase& e) {
    throw UsageError("in parameter file '" + path + "': " + info_of(e) +
                     "\n(`softimpact parameters` lists every entry with its allowed values)");
  } catch (const std::exception& e) {
    throw UsageError("in parameter file '" + path + "': " + e.what());
  }
  Scene s = extract(prm);
  s.threads = default_threads();
  cross_check(s, "in parameter file '" + path + "'");
  return s;
}

namespace {

// deal.II's XML output spells an entry's name with every character but letters and digits as
// _XX (hex): the name back.
std::string demangled(const std::string& name) {
  std::string out;
  for (std::size_t k = 0; k < name.size(); ++k)
    if (name[k] == '_' && k + 2 < name.size() && std::isxdigit(name[k + 1]) &&
        std::isxdigit(name[k + 2])) {
      out += static_cast<char>(std::stoi(name.substr(k + 1, 2), nullptr, 16));
      k += 2;
    } else {
      out += name[k];
    }
  return out;
}

// A section of the XML tree as .prm text: each entry with its meaning, its type and range,
// and its default; subsections nested.
void write_section(std::ostream& o, const boost::property_tree::ptree& node,
                   const std::string& indent) {
  for (const auto& [key, child] : node) {
    if (child.count("value")) {
      o << indent << "# " << child.get<std::string>("documentation") << "\n"
        << indent << "# allowed: " << child.get<std::string>("pattern_description") << "\n"
        << indent << "set " << demangled(key) << " = " << child.get<std::string>("default_value")
        << "\n\n";
    } else {
      o << indent << "subsection " << demangled(key) << "\n";
      write_section(o, child, indent + "  ");
      o << indent << "end\n\n";
    }
  }
}

} // namespace

std::string documented_parameters() {
  ParameterHandler prm;
  declare(prm);
  std::stringstream xml;
  prm.print_parameters(xml, ParameterHandler::OutputStyle::XML);
  boost::property_tree::ptree tree;
  boost::property_tree::read_xml(xml, tree);
  std::ostringstream o;
  o << "# Every entry of a scene file: its meaning, type and range, and its default.\n\n";
  write_section(o, tree.get_child("ParameterHandler"), "");
  return o.str();
}

} // namespace softimpact::app
