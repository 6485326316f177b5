// Parameters of the plate model, all SI. Plain C++ so that plate_model.h can expose it without
// deal.II. Reading from a .prm file (deal.II ParameterHandler) lives in plate_parameters.cc.
#pragma once

#include "fem/failure_criteria.h"

#include <stdexcept>
#include <string>

namespace softimpact::fem {

// The explicit scheme asked for a step past its stability limit (Transient/Enforce critical
// step): a scene the plate cannot take, with the largest step it can.
struct UnstableStep : std::runtime_error {
  UnstableStep(const std::string& what, double critical)
      : std::runtime_error(what), critical_step(critical) {}
  double critical_step; // [s]
};

enum class MaterialType { isotropic, orthotropic };
enum class SupportType { clamped, simply_supported, clamped_window };
enum class AnalysisType { static_load, modal, transient };
enum class StaticLoadType { uniform, sinusoidal, point };
// The precision of the stiffness values the explicit step reads.
enum class StiffnessValues { single, double_precision };

enum class TimeMethod { automatic, explicit_central_difference, newmark, modal };

struct PlateParameters {
  // Geometry: x in [0, length_x], y in [0, length_y], z in [-thickness, 0] (top face z = 0).
  double length_x = 0.150;
  double length_y = 0.100;
  double thickness = 0.004;

  MaterialType material = MaterialType::orthotropic;
  // Isotropic (aluminium 7075 defaults).
  double young = 71.7e9, poisson = 0.33, density_isotropic = 2810.0;
  // Orthotropic ply (IM7/8552 defaults), axes 1 = fibre, 2 = in-plane transverse, 3 = normal.
  double E11 = 171.4e9, E22 = 9.08e9, E33 = 9.08e9;
  double G12 = 5.29e9, G13 = 5.29e9, G23 = 3.92e9;
  double nu12 = 0.32, nu13 = 0.32, nu23 = 0.5;
  double density_ply = 1590.0;
  std::string layup = "[45/0/-45/90]_2s";
  // Strengths for damage onset (fem/failure_criteria.h): the ply's, and the isotropic
  // material's (aluminium 7075-T6, ASM handbook: yield 503 MPa, ultimate 572 MPa).
  PlyStrengths strengths;
  double yield_strength = 503e6, tensile_strength = 572e6;

  // Mesh: Q2 hexahedra. In-plane cells; through the thickness, element layers per ply group
  // (orthotropic) or in total (isotropic).
  unsigned int cells_x = 12, cells_y = 8;
  unsigned int layers_per_group = 1;
  unsigned int layers_isotropic = 1;
  // Orthotropic: 0 = layers_per_group element layers in every ply group; N > 0 = N equal
  // element layers through the thickness, each integrated ply by ply (cheaper for many plies).
  unsigned int element_layers = 4;
  // In-plane grading: the width of the free span's outermost cells over its central ones (1:
  // uniform), in a geometric progression from the centre of the span, where the bag strikes.
  double grading = 1.0;

  SupportType support = SupportType::clamped_window;
  double window_x = 0.125, window_y = 0.075; // clamped window, centred

  AnalysisType analysis = AnalysisType::static_load;
  std::string output_directory = "plate-output";
  unsigned int output_every = 0; // VTU every N steps; 0: none

  StaticLoadType static_load = StaticLoadType::uniform;
  double load_magnitude = 1.0e3; // Pa (uniform, sinusoidal peak) or N (point)

  unsigned int n_modes = 6;         // modal analysis: modes printed
  double frequency_cutoff = 50.0e3; // Hz, modal superposition keeps modes below this

  TimeMethod method = TimeMethod::automatic;
  double time_step = 0.0; // s; 0: 0.9 x the explicit critical step
  double end_time = 2.0e-4;
  double pulse_force = 1.0e3;        // N, peak, along -z at the top-face centre
  double pulse_centre = 5.0e-5;      // s
  double pulse_width = 1.0e-5;       // s, standard deviation of the Gaussian
  bool enforce_critical_step = true; // refuse explicit steps above the estimate
  // The explicit step's stiffness values: double, or float (half the bytes of its bound
  // product; a bending response moves by about 2^-24 (L/h)^2 of itself: docs/plate.md).
  StiffnessValues explicit_values = StiffnessValues::double_precision;
};

// Reads a .prm file; throws std::runtime_error naming the parameter, value and allowed range.
PlateParameters read_plate_parameters(const std::string& prm_file);
// Same from text (tests).
PlateParameters parse_plate_parameters(const std::string& prm_text);
// The documented defaults in .prm syntax.
std::string default_plate_parameters_text();
// Every entry's value as `text` sets it (the defaults where it does not), in one fixed form:
// two texts that give the same plate give the same canonical text. Throws as parsing does.
std::string canonical_plate_text(const std::string& text);
// The plate's unknowns on its Q2 mesh, counted from the parameters before anything is built.
unsigned long degrees_of_freedom(const PlateParameters& p);
// Cross-parameter checks (window inside plate, ...); throws std::runtime_error.
void validate(const PlateParameters& p);

const char* to_string(TimeMethod m);

} // namespace softimpact::fem

namespace softimpact::fem {
// The method a transient uses when the file says 'auto', and why: explicit when the step is
// within the explicit critical step (one mat-vec per step, no factorisation), Newmark
// otherwise (unconditionally stable, one factorisation). Explicit choices are kept.
TimeMethod choose_time_method(const PlateParameters& p, double dt, double dt_critical,
                              std::string* reason);
} // namespace softimpact::fem
