#include "fem/plate_parameters.h"

#include <deal.II/base/parameter_handler.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "fem/laminate.h"
#include "fem/library_messages.h"

namespace softimpact::fem {
namespace {
using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

std::string num(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

// Every entry carries its pattern: ParameterHandler then rejects an out-of-range value with a
// message that names the entry, the value and the pattern.
void declare(ParameterHandler& prm) {
  const PlateParameters d;
  const auto positive = Patterns::Double(1e-300);
  prm.enter_subsection("Geometry");
  prm.declare_entry("Length x", num(d.length_x), positive, "Plate length along x [m]");
  prm.declare_entry("Length y", num(d.length_y), positive, "Plate length along y [m]");
  prm.declare_entry("Thickness", num(d.thickness), positive, "Thickness [m]; top face at z = 0");
  prm.leave_subsection();

  prm.enter_subsection("Material");
  prm.declare_entry("Type", "orthotropic", Patterns::Selection("isotropic|orthotropic"),
                    "isotropic: Young modulus/Poisson ratio/Density; orthotropic: ply constants "
                    "and Layup");
  prm.declare_entry("Young modulus", num(d.young), positive, "[Pa]");
  prm.declare_entry("Poisson ratio", num(d.poisson), Patterns::Double(-0.999, 0.499), "[-]");
  prm.declare_entry("Density", num(d.density_isotropic), positive, "[kg/m^3] (isotropic)");
  prm.declare_entry("E11", num(d.E11), positive, "Ply modulus along the fibre [Pa]");
  prm.declare_entry("E22", num(d.E22), positive, "Ply in-plane transverse modulus [Pa]");
  prm.declare_entry("E33", num(d.E33), positive, "Ply through-thickness modulus [Pa]");
  prm.declare_entry("G12", num(d.G12), positive, "[Pa]");
  prm.declare_entry("G13", num(d.G13), positive, "[Pa]");
  prm.declare_entry("G23", num(d.G23), positive, "[Pa]");
  prm.declare_entry("nu12", num(d.nu12), Patterns::Double(-0.999, 0.999), "[-]");
  prm.declare_entry("nu13", num(d.nu13), Patterns::Double(-0.999, 0.999), "[-]");
  prm.declare_entry("nu23", num(d.nu23), Patterns::Double(-0.999, 0.999), "[-]");
  prm.declare_entry("Ply density", num(d.density_ply), positive, "[kg/m^3]");
  prm.declare_entry("Layup", d.layup, Patterns::Anything(),
                    "Angles in degrees from the top ply down, e.g. [45/0/-45/90]_2s; equal ply "
                    "thicknesses");
  prm.leave_subsection();

  prm.enter_subsection("Mesh");
  prm.declare_entry("Cells x", std::to_string(d.cells_x), Patterns::Integer(1, 400),
                    "Q2 hexahedra along x (across the window for the clamped-window support; "
                    "the rims get cells of about the same width)");
  prm.declare_entry("Cells y", std::to_string(d.cells_y), Patterns::Integer(1, 400),
                    "Q2 hexahedra along y (across the window, as for x)");
  prm.declare_entry("Layers per ply group", std::to_string(d.layers_per_group),
                    Patterns::Integer(1, 20),
                    "Element layers per group of consecutive equal-angle plies (orthotropic)");
  prm.declare_entry("Layers", std::to_string(d.layers_isotropic), Patterns::Integer(1, 50),
                    "Element layers through the thickness (isotropic)");
  prm.declare_entry("Element layers", std::to_string(d.element_layers), Patterns::Integer(0, 50),
                    "Orthotropic: 0 = 'Layers per ply group' layers in every ply group; N > 0 = "
                    "N equal element layers through the thickness, each integrated ply by ply");
  prm.leave_subsection();

  prm.enter_subsection("Support");
  prm.declare_entry("Type", "clamped window",
                    Patterns::Selection("clamped|simply supported|clamped window"),
                    "clamped: side faces fixed; simply supported: side faces keep w = 0 and the "
                    "tangential displacement 0; clamped window: bottom face fixed outside a "
                    "centred window");
  prm.declare_entry("Window x", num(d.window_x), positive, "Window length along x [m]");
  prm.declare_entry("Window y", num(d.window_y), positive, "Window length along y [m]");
  prm.leave_subsection();

  prm.enter_subsection("Run");
  prm.declare_entry("Analysis", "static", Patterns::Selection("static|modal|transient"), "");
  prm.declare_entry("Output directory", d.output_directory, Patterns::Anything(), "");
  prm.declare_entry("Output every", std::to_string(d.output_every), Patterns::Integer(0),
                    "Write VTU every N time steps (0: only the final state)");
  prm.leave_subsection();

  prm.enter_subsection("Static load");
  prm.declare_entry("Type", "uniform", Patterns::Selection("uniform|sinusoidal|point"),
                    "uniform pressure q, sinusoidal q sin(pi x/a) sin(pi y/b), or a central "
                    "point force, all along -z on the top face");
  prm.declare_entry("Magnitude", num(d.load_magnitude), Patterns::Double(), "[Pa] or [N]");
  prm.leave_subsection();

  prm.enter_subsection("Modal");
  prm.declare_entry("Number of modes", std::to_string(d.n_modes), Patterns::Integer(1, 500), "");
  prm.declare_entry("Frequency cut-off", num(d.frequency_cutoff), positive,
                    "[Hz] modal superposition keeps every mode below this");
  prm.leave_subsection();

  prm.enter_subsection("Transient");
  prm.declare_entry("Method", "auto", Patterns::Selection("auto|explicit|newmark|modal"), "");
  prm.declare_entry("Time step", num(d.time_step), Patterns::Double(0),
                    "[s]; 0: 0.9 x the explicit critical step");
  prm.declare_entry("End time", num(d.end_time), positive, "[s]");
  prm.declare_entry("Pulse force", num(d.pulse_force), Patterns::Double(),
                    "Peak of the Gaussian force at the top-face centre, along -z [N]");
  prm.declare_entry("Pulse centre", num(d.pulse_centre), Patterns::Double(0), "[s]");
  prm.declare_entry("Pulse width", num(d.pulse_width), positive, "Standard deviation [s]");
  prm.declare_entry("Enforce critical step", "true", Patterns::Bool(),
                    "Refuse explicit steps above the estimated critical step");
  prm.leave_subsection();
}

PlateParameters extract(ParameterHandler& prm) {
  PlateParameters p;
  prm.enter_subsection("Geometry");
  p.length_x = prm.get_double("Length x");
  p.length_y = prm.get_double("Length y");
  p.thickness = prm.get_double("Thickness");
  prm.leave_subsection();

  prm.enter_subsection("Material");
  p.material = prm.get("Type") == "isotropic" ? MaterialType::isotropic : MaterialType::orthotropic;
  p.young = prm.get_double("Young modulus");
  p.poisson = prm.get_double("Poisson ratio");
  p.density_isotropic = prm.get_double("Density");
  p.E11 = prm.get_double("E11");
  p.E22 = prm.get_double("E22");
  p.E33 = prm.get_double("E33");
  p.G12 = prm.get_double("G12");
  p.G13 = prm.get_double("G13");
  p.G23 = prm.get_double("G23");
  p.nu12 = prm.get_double("nu12");
  p.nu13 = prm.get_double("nu13");
  p.nu23 = prm.get_double("nu23");
  p.density_ply = prm.get_double("Ply density");
  p.layup = prm.get("Layup");
  prm.leave_subsection();

  prm.enter_subsection("Mesh");
  p.cells_x = prm.get_integer("Cells x");
  p.cells_y = prm.get_integer("Cells y");
  p.layers_per_group = prm.get_integer("Layers per ply group");
  p.layers_isotropic = prm.get_integer("Layers");
  p.element_layers = prm.get_integer("Element layers");
  prm.leave_subsection();

  prm.enter_subsection("Support");
  const std::string support = prm.get("Type");
  p.support = support == "clamped"            ? SupportType::clamped
              : support == "simply supported" ? SupportType::simply_supported
                                              : SupportType::clamped_window;
  p.window_x = prm.get_double("Window x");
  p.window_y = prm.get_double("Window y");
  prm.leave_subsection();

  prm.enter_subsection("Run");
  const std::string analysis = prm.get("Analysis");
  p.analysis = analysis == "static"  ? AnalysisType::static_load
               : analysis == "modal" ? AnalysisType::modal
                                     : AnalysisType::transient;
  p.output_directory = prm.get("Output directory");
  p.output_every = prm.get_integer("Output every");
  prm.leave_subsection();

  prm.enter_subsection("Static load");
  const std::string load = prm.get("Type");
  p.static_load = load == "uniform"      ? StaticLoadType::uniform
                  : load == "sinusoidal" ? StaticLoadType::sinusoidal
                                         : StaticLoadType::point;
  p.load_magnitude = prm.get_double("Magnitude");
  prm.leave_subsection();

  prm.enter_subsection("Modal");
  p.n_modes = prm.get_integer("Number of modes");
  p.frequency_cutoff = prm.get_double("Frequency cut-off");
  prm.leave_subsection();

  prm.enter_subsection("Transient");
  const std::string method = prm.get("Method");
  p.method = method == "explicit"  ? TimeMethod::explicit_central_difference
             : method == "newmark" ? TimeMethod::newmark
             : method == "modal"   ? TimeMethod::modal
                                   : TimeMethod::automatic;
  p.time_step = prm.get_double("Time step");
  p.end_time = prm.get_double("End time");
  p.pulse_force = prm.get_double("Pulse force");
  p.pulse_centre = prm.get_double("Pulse centre");
  p.pulse_width = prm.get_double("Pulse width");
  p.enforce_critical_step = prm.get_bool("Enforce critical step");
  prm.leave_subsection();
  validate(p);
  return p;
}

// ParameterHandler's own exceptions print a long banner; keep the part that names the entry
// ("... entry value 0 for the entry named Cells x ... [range]").
[[noreturn]] void rethrow_clear(const std::exception& e, const std::string& where) {
  throw std::runtime_error("Invalid parameter file " + where + ": " + one_line(e.what()));
}

} // namespace

void validate(const PlateParameters& p) {
  auto fail = [](const std::string& name, double value, const std::string& range) {
    std::ostringstream s;
    s << "Parameter '" << name << "' = " << value << " is out of range: " << range;
    throw std::runtime_error(s.str());
  };
  if (p.support == SupportType::clamped_window) {
    if (!(p.window_x < p.length_x))
      fail("Support/Window x", p.window_x, "must be < Geometry/Length x");
    if (!(p.window_y < p.length_y))
      fail("Support/Window y", p.window_y, "must be < Geometry/Length y");
  }
  if (p.material == MaterialType::orthotropic) {
    try {
      parse_layup(p.layup);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("Parameter 'Material/Layup': ") + e.what());
    }
    // Positive definite ply compliance (nu_ij^2 < E_i/E_j and det > 0).
    const double nu21 = p.nu12 * p.E22 / p.E11, nu31 = p.nu13 * p.E33 / p.E11,
                 nu32 = p.nu23 * p.E33 / p.E22;
    const double det = 1 - p.nu12 * nu21 - p.nu23 * nu32 - p.nu13 * nu31 - 2 * nu21 * nu32 * p.nu13;
    if (!(det > 0))
      fail("Material/nu12, nu13, nu23", det, "ply compliance must be positive definite");
  }
  if (p.analysis == AnalysisType::transient && p.time_step > p.end_time)
    fail("Transient/Time step", p.time_step, "must be <= Transient/End time");
}

namespace {

// deal.II follows `include` lines by recursion (a file that includes itself overflows the
// stack): a plate file has no use for them, so none is read.
void refuse_includes(const std::string& text, const std::string& name) {
  std::istringstream lines(text);
  std::string line;
  for (int n = 1; std::getline(lines, line); ++n) {
    const std::size_t a = line.find_first_not_of(" \t");
    if (a != std::string::npos && line.compare(a, 7, "include") == 0)
      throw std::runtime_error(name + " line " + std::to_string(n) +
                               ": 'include' is not read in a plate file (allowed: the "
                               "plate's entries, docs/plate.md)");
  }
}

// file: the name deal.II's messages give the text; where: how ours name it.
PlateParameters parse_named(const std::string& prm_text, const std::string& file,
                            const std::string& where) {
  refuse_includes(prm_text, where);
  ParameterHandler prm;
  declare(prm);
  try {
    std::istringstream in(prm_text);
    prm.parse_input(in, file);
  } catch (const std::exception& e) {
    rethrow_clear(e, where);
  }
  return extract(prm);
}

} // namespace

PlateParameters parse_plate_parameters(const std::string& prm_text) {
  return parse_named(prm_text, "text", "(text)");
}

PlateParameters read_plate_parameters(const std::string& prm_file) {
  // A device or a pipe would be read without end; a plate file has a few hundred bytes.
  std::error_code ec;
  if (std::filesystem::exists(prm_file, ec) && !std::filesystem::is_regular_file(prm_file, ec))
    throw std::runtime_error("'" + prm_file + "' is not a regular file (allowed: a .prm file)");
  if (std::filesystem::exists(prm_file, ec) && std::filesystem::file_size(prm_file, ec) > (1 << 20))
    throw std::runtime_error("'" + prm_file +
                             "' is over 1 MiB (allowed: a .prm file of at most 1 MiB)");
  std::ifstream in(prm_file, std::ios::binary);
  if (!in)
    throw std::runtime_error("Cannot open parameter file '" + prm_file + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_named(text.str(), prm_file, "'" + prm_file + "'");
}

std::string default_plate_parameters_text() {
  ParameterHandler prm;
  declare(prm);
  std::ostringstream s;
  prm.print_parameters(s, ParameterHandler::PRM);
  return s.str();
}

const char* to_string(TimeMethod m) {
  switch (m) {
  case TimeMethod::explicit_central_difference:
    return "explicit";
  case TimeMethod::newmark:
    return "newmark";
  case TimeMethod::modal:
    return "modal";
  default:
    return "auto";
  }
}

} // namespace softimpact::fem

namespace softimpact::fem {
TimeMethod choose_time_method(const PlateParameters& p, double dt, double dt_critical,
                              std::string* reason) {
  std::ostringstream why;
  TimeMethod m = p.method;
  if (m != TimeMethod::automatic) {
    why << "method '" << to_string(m) << "' requested in the parameter file";
  } else if (dt <= dt_critical) {
    m = TimeMethod::explicit_central_difference;
    why << "auto: dt = " << dt << " s is within the explicit critical step " << dt_critical
        << " s, so central difference with the lumped mass is cheapest (no factorisation)";
  } else {
    m = TimeMethod::newmark;
    why << "auto: dt = " << dt << " s exceeds the explicit critical step " << dt_critical
        << " s, so Newmark average acceleration (unconditionally stable, factorised once)";
  }
  if (reason)
    *reason = why.str();
  return m;
}
} // namespace softimpact::fem
