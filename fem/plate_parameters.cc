#include "fem/plate_parameters.h"
#include "fem/mesh_steps.h"

#include <deal.II/base/parameter_handler.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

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

// One entry of a plate file bound to its field, so that each entry is named once: declared with
// the field's default and its pattern (ParameterHandler then rejects an out-of-range value with
// a message that names the entry, the value and the pattern), and read back into the field.
struct Entry {
  const char* section;
  const char* name;
  std::shared_ptr<const Patterns::PatternBase> pattern;
  const char* documentation;
  std::function<std::string(const PlateParameters&)> shown;
  std::function<void(ParameterHandler&, PlateParameters&)> read;
};

template <class Field>
Entry bound(const char* section, const char* name, Field field,
            const Patterns::PatternBase& pattern, const char* documentation) {
  using T = std::remove_reference_t<decltype(field(std::declval<PlateParameters&>()))>;
  Entry e{section, name, pattern.clone(), documentation, nullptr, nullptr};
  e.shown = [field](const PlateParameters& p) {
    PlateParameters copy = p;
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
  e.read = [field, name](ParameterHandler& prm, PlateParameters& p) {
    if constexpr (std::is_same_v<T, double>)
      field(p) = prm.get_double(name);
    else if constexpr (std::is_same_v<T, bool>)
      field(p) = prm.get_bool(name);
    else if constexpr (std::is_same_v<T, std::string>)
      field(p) = prm.get(name);
    else
      field(p) = static_cast<T>(prm.get_integer(name));
  };
  return e;
}

// An entry that names one of an enum's values, each with its name.
template <class Field, class Value>
Entry choice(const char* section, const char* name, Field field,
             std::vector<std::pair<std::string, Value>> names, const char* documentation) {
  std::string allowed;
  for (const auto& [n, v] : names)
    allowed += (allowed.empty() ? "" : "|") + n;
  Entry e{section, name, Patterns::Selection(allowed).clone(), documentation, nullptr, nullptr};
  e.shown = [field, names](const PlateParameters& p) {
    PlateParameters copy = p;
    for (const auto& [n, v] : names)
      if (field(copy) == v)
        return n;
    return names.front().first;
  };
  e.read = [field, names, name](ParameterHandler& prm, PlateParameters& p) {
    const std::string given = prm.get(name);
    for (const auto& [n, v] : names)
      if (given == n)
        field(p) = v;
  };
  return e;
}

const Patterns::Double positive(1e-300);
// Elastic moduli [Pa] a material has: from soft foams to diamond, with margins. Outside them the
// stiffness is no material's, and its solutions are finite but meaningless (a deflection of
// 1e304 m from E = 1e-300 Pa) or misread (a ply compliance refused for another entry).
const Patterns::Double modulus(1e3, 1e13);

std::vector<Entry> geometry_and_material() {
  const char* g = "Geometry";
  const char* m = "Material";
  const Patterns::Double poisson(-0.999, 0.999);
  return {
      bound(
          g, "Length x", [](PlateParameters& p) -> double& { return p.length_x; }, positive,
          "Plate length along x [m]"),
      bound(
          g, "Length y", [](PlateParameters& p) -> double& { return p.length_y; }, positive,
          "Plate length along y [m]"),
      bound(
          g, "Thickness", [](PlateParameters& p) -> double& { return p.thickness; }, positive,
          "Thickness [m]; top face at z = 0"),
      choice(
          m, "Type", [](PlateParameters& p) -> MaterialType& { return p.material; },
          std::vector<std::pair<std::string, MaterialType>>{
              {"isotropic", MaterialType::isotropic}, {"orthotropic", MaterialType::orthotropic}},
          "isotropic: Young modulus/Poisson ratio/Density; orthotropic: ply constants "
          "and Layup"),
      bound(
          m, "Young modulus", [](PlateParameters& p) -> double& { return p.young; }, modulus,
          "[Pa]"),
      bound(
          m, "Poisson ratio", [](PlateParameters& p) -> double& { return p.poisson; },
          Patterns::Double(-0.999, 0.499), "[-]"),
      bound(
          m, "Density", [](PlateParameters& p) -> double& { return p.density_isotropic; }, positive,
          "[kg/m^3] (isotropic)"),
      bound(
          m, "E11", [](PlateParameters& p) -> double& { return p.E11; }, modulus,
          "Ply modulus along the fibre [Pa]"),
      bound(
          m, "E22", [](PlateParameters& p) -> double& { return p.E22; }, modulus,
          "Ply in-plane transverse modulus [Pa]"),
      bound(
          m, "E33", [](PlateParameters& p) -> double& { return p.E33; }, modulus,
          "Ply through-thickness modulus [Pa]"),
      bound(
          m, "G12", [](PlateParameters& p) -> double& { return p.G12; }, modulus, "[Pa]"),
      bound(
          m, "G13", [](PlateParameters& p) -> double& { return p.G13; }, modulus, "[Pa]"),
      bound(
          m, "G23", [](PlateParameters& p) -> double& { return p.G23; }, modulus, "[Pa]"),
      bound(
          m, "nu12", [](PlateParameters& p) -> double& { return p.nu12; }, poisson, "[-]"),
      bound(
          m, "nu13", [](PlateParameters& p) -> double& { return p.nu13; }, poisson, "[-]"),
      bound(
          m, "nu23", [](PlateParameters& p) -> double& { return p.nu23; }, poisson, "[-]"),
      bound(
          m, "Ply density", [](PlateParameters& p) -> double& { return p.density_ply; }, positive,
          "[kg/m^3]"),
      bound(
          m, "Layup", [](PlateParameters& p) -> std::string& { return p.layup; },
          Patterns::Anything(),
          "Angles in degrees from the top ply down, e.g. [45/0/-45/90]_2s; equal ply "
          "thicknesses"),
  };
}

std::vector<Entry> mesh_and_support() {
  const char* m = "Mesh";
  const char* s = "Support";
  return {
      bound(
          m, "Cells x", [](PlateParameters& p) -> unsigned int& { return p.cells_x; },
          Patterns::Integer(1, 400),
          "Q2 hexahedra along x (across the window for the clamped-window support; "
          "the rims get cells of about the same width)"),
      bound(
          m, "Cells y", [](PlateParameters& p) -> unsigned int& { return p.cells_y; },
          Patterns::Integer(1, 400), "Q2 hexahedra along y (across the window, as for x)"),
      bound(
          m, "Grading", [](PlateParameters& p) -> double& { return p.grading; },
          Patterns::Double(1, 100),
          "The free span's outermost cells' width over its central cells' (1: uniform), growing "
          "geometrically from the centre, where the bag strikes"),
      bound(
          m, "Layers per ply group",
          [](PlateParameters& p) -> unsigned int& { return p.layers_per_group; },
          Patterns::Integer(1, 20),
          "Element layers per group of consecutive equal-angle plies (orthotropic)"),
      bound(
          m, "Layers", [](PlateParameters& p) -> unsigned int& { return p.layers_isotropic; },
          Patterns::Integer(1, 50), "Element layers through the thickness (isotropic)"),
      bound(
          m, "Element layers", [](PlateParameters& p) -> unsigned int& { return p.element_layers; },
          Patterns::Integer(0, 50),
          "Orthotropic: 0 = 'Layers per ply group' layers in every ply group; N > 0 = "
          "N equal element layers through the thickness, each integrated ply by ply"),
      choice(
          s, "Type", [](PlateParameters& p) -> SupportType& { return p.support; },
          std::vector<std::pair<std::string, SupportType>>{
              {"clamped", SupportType::clamped},
              {"simply supported", SupportType::simply_supported},
              {"clamped window", SupportType::clamped_window}},
          "clamped: side faces fixed; simply supported: side faces keep w = 0 and the "
          "tangential displacement 0; clamped window: bottom face fixed outside a "
          "centred window"),
      bound(
          s, "Window x", [](PlateParameters& p) -> double& { return p.window_x; }, positive,
          "Window length along x [m]"),
      bound(
          s, "Window y", [](PlateParameters& p) -> double& { return p.window_y; }, positive,
          "Window length along y [m]"),
  };
}

std::vector<Entry> run_static_and_modal() {
  return {
      choice(
          "Run", "Analysis", [](PlateParameters& p) -> AnalysisType& { return p.analysis; },
          std::vector<std::pair<std::string, AnalysisType>>{{"static", AnalysisType::static_load},
                                                            {"modal", AnalysisType::modal},
                                                            {"transient", AnalysisType::transient}},
          ""),
      bound(
          "Run", "Output directory",
          [](PlateParameters& p) -> std::string& { return p.output_directory; },
          Patterns::Anything(), ""),
      bound(
          "Run", "Output every", [](PlateParameters& p) -> unsigned int& { return p.output_every; },
          Patterns::Integer(0), "Write VTU every N time steps (0: only the final state)"),
      choice(
          "Static load", "Type",
          [](PlateParameters& p) -> StaticLoadType& { return p.static_load; },
          std::vector<std::pair<std::string, StaticLoadType>>{
              {"uniform", StaticLoadType::uniform},
              {"sinusoidal", StaticLoadType::sinusoidal},
              {"point", StaticLoadType::point}},
          "uniform pressure q, sinusoidal q sin(pi x/a) sin(pi y/b), or a central "
          "point force, all along -z on the top face"),
      bound(
          "Static load", "Magnitude",
          [](PlateParameters& p) -> double& { return p.load_magnitude; }, Patterns::Double(),
          "[Pa] or [N]"),
      bound(
          "Modal", "Number of modes", [](PlateParameters& p) -> unsigned int& { return p.n_modes; },
          Patterns::Integer(1, 500), ""),
      bound(
          "Modal", "Frequency cut-off",
          [](PlateParameters& p) -> double& { return p.frequency_cutoff; }, positive,
          "[Hz] modal superposition keeps every mode below this"),
  };
}

std::vector<Entry> transient() {
  const char* t = "Transient";
  return {
      choice(
          t, "Method", [](PlateParameters& p) -> TimeMethod& { return p.method; },
          std::vector<std::pair<std::string, TimeMethod>>{
              {"auto", TimeMethod::automatic},
              {"explicit", TimeMethod::explicit_central_difference},
              {"newmark", TimeMethod::newmark},
              {"modal", TimeMethod::modal}},
          ""),
      bound(
          t, "Time step", [](PlateParameters& p) -> double& { return p.time_step; },
          Patterns::Double(0), "[s]; 0: 0.9 x the explicit critical step"),
      bound(
          t, "End time", [](PlateParameters& p) -> double& { return p.end_time; }, positive, "[s]"),
      bound(
          t, "Pulse force", [](PlateParameters& p) -> double& { return p.pulse_force; },
          Patterns::Double(), "Peak of the Gaussian force at the top-face centre, along -z [N]"),
      bound(
          t, "Pulse centre", [](PlateParameters& p) -> double& { return p.pulse_centre; },
          Patterns::Double(0), "[s]"),
      bound(
          t, "Pulse width", [](PlateParameters& p) -> double& { return p.pulse_width; }, positive,
          "Standard deviation [s]"),
      choice(
          t, "Explicit stiffness values",
          [](PlateParameters& p) -> StiffnessValues& { return p.explicit_values; },
          std::vector<std::pair<std::string, StiffnessValues>>{
              {"double", StiffnessValues::double_precision}, {"single", StiffnessValues::single}},
          "The explicit step's K u with the stiffness's values in double, or rounded to float "
          "(each within 2^-24 of itself, sums in double: the product's traffic halved, but a "
          "bending response moves by about 2^-24 (L/h)^2 of itself, L the length, h the "
          "thickness: 2.5e-4 on the 4 mm coupon, 3e-3 at 2 mm; docs/plate.md)"),
      bound(
          t, "Enforce critical step",
          [](PlateParameters& p) -> bool& { return p.enforce_critical_step; }, Patterns::Bool(),
          "Refuse explicit steps above the estimated critical step"),
  };
}

// Strengths for the failure criteria (fem/failure_criteria.h), IM7/8552 and 7075-T6 defaults.
std::vector<Entry> strength() {
  const char* k = "Strength";
  const Patterns::Double stress(1e3, 1e12); // Pa: from foams to the strongest fibres
  auto ply = [&](const char* name, double PlyStrengths::*field, const char* documentation) {
    return bound(
        k, name, [field](PlateParameters& p) -> double& { return p.strengths.*field; }, stress,
        documentation);
  };
  return {
      ply("Xt", &PlyStrengths::Xt, "Ply tensile strength along the fibre [Pa]"),
      ply("Xc", &PlyStrengths::Xc, "Ply compressive strength along the fibre [Pa], > 0"),
      ply("Yt", &PlyStrengths::Yt, "Ply transverse tensile strength [Pa]"),
      ply("Yc", &PlyStrengths::Yc, "Ply transverse compressive strength [Pa], > 0"),
      ply("S12", &PlyStrengths::S12, "Ply in-plane (axial) shear strength [Pa]"),
      ply("S23", &PlyStrengths::S23,
          "Ply transverse shear strength [Pa]; default Yc / (2 tan 53 deg), the fracture angle"),
      ply("Zt", &PlyStrengths::Zt, "Through-thickness tensile strength [Pa] (interfaces too)"),
      ply("S13", &PlyStrengths::S13, "Interlaminar (axial) shear strength [Pa]"),
      bound(
          k, "G_IIc", [](PlateParameters& p) -> double& { return p.strengths.G_IIc; },
          Patterns::Double(1e-3, 1e6), "Mode II interlaminar toughness [N/m]"),
      bound(
          k, "Yield strength", [](PlateParameters& p) -> double& { return p.yield_strength; },
          stress, "Isotropic: von Mises onset [Pa]"),
      bound(
          k, "Tensile strength", [](PlateParameters& p) -> double& { return p.tensile_strength; },
          stress, "Isotropic: largest principal stress at fracture [Pa], >= the yield strength"),
  };
}

// Every entry of a plate file, each bound once.
const std::vector<Entry>& entries() {
  static const std::vector<Entry> all = [] {
    std::vector<Entry> e;
    for (auto* section :
         {geometry_and_material, mesh_and_support, run_static_and_modal, transient, strength})
      for (Entry& x : section())
        e.push_back(std::move(x));
    return e;
  }();
  return all;
}

void declare(ParameterHandler& prm) {
  const PlateParameters d;
  for (const Entry& e : entries()) {
    prm.enter_subsection(e.section);
    prm.declare_entry(e.name, e.shown(d), *e.pattern, e.documentation);
    prm.leave_subsection();
  }
}

PlateParameters extract(ParameterHandler& prm) {
  PlateParameters p;
  for (const Entry& e : entries()) {
    prm.enter_subsection(e.section);
    e.read(prm, p);
    prm.leave_subsection();
  }
  validate(p);
  return p;
}

// ParameterHandler's own exceptions print a long banner; keep the part that names the entry
// ("... entry value 0 for the entry named Cells x ... [range]").
[[noreturn]] void rethrow_clear(const std::exception& e, const std::string& where) {
  throw std::runtime_error("Invalid parameter file " + where + ": " + one_line(e.what()));
}

} // namespace

namespace {
constexpr double flattest_cell = 1e4;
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
  // The thinnest element layer, against which the in-plane cells are measured.
  double layer = p.thickness / p.layers_isotropic;
  if (p.material == MaterialType::orthotropic) {
    std::size_t groups = 0;
    try {
      const std::vector<PlyGroup> g = group_plies(parse_layup(p.layup), p.thickness);
      groups = g.size();
      layer = p.thickness / std::max(1u, p.element_layers);
      if (p.element_layers == 0)
        for (const PlyGroup& group : g)
          layer = std::min(layer, (group.z_top - group.z_bottom) / p.layers_per_group);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("Parameter 'Material/Layup': ") + e.what());
    }
    // The mesh takes an element layer per group of equal plies at least.
    if (groups > 250)
      fail("Material/Layup (its groups of equal plies)", static_cast<double>(groups),
           "at most 250 groups");
    // Positive definite ply compliance (nu_ij^2 < E_i/E_j and det > 0).
    const double nu21 = p.nu12 * p.E22 / p.E11, nu31 = p.nu13 * p.E33 / p.E11,
                 nu32 = p.nu23 * p.E33 / p.E22;
    const double det = 1 - p.nu12 * nu21 - p.nu23 * nu32 - p.nu13 * nu31 - 2 * nu21 * nu32 * p.nu13;
    if (!(det > 0))
      fail("Material/nu12, nu13, nu23", det, "ply compliance must be positive definite");
  }
  // Q2 bricks flatter than this make a stiffness whose conditioning (the square of the ratio)
  // leaves no digits to solve with: modes of 0 Hz and garbage, quietly. The study's plates
  // have ratios of 3 to 200.
  const std::vector<double> sx = in_plane_steps(p, 0), sy = in_plane_steps(p, 1);
  const double cell =
      std::min(*std::min_element(sx.begin(), sx.end()), *std::min_element(sy.begin(), sy.end()));
  if (cell / layer > flattest_cell)
    fail("Geometry/Thickness (over its element layers, against Mesh/Cells x and y)", cell / layer,
         "the in-plane cell size over the thinnest element layer; allowed: at most " +
             std::to_string(static_cast<int>(flattest_cell)));
  if (p.tensile_strength < p.yield_strength)
    fail("Strength/Tensile strength", p.tensile_strength,
         "must be >= Strength/Yield strength = " + num(p.yield_strength));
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

std::string canonical_plate_text(const std::string& text) {
  parse_plate_parameters(text); // its checks, with their messages
  ParameterHandler prm;
  declare(prm);
  std::istringstream in(text);
  prm.parse_input(in, "text");
  std::ostringstream s;
  prm.print_parameters(s, ParameterHandler::ShortPRM);
  return s.str();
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
