#include "coupling/plate_rungs.h"

#include "coupling/modal_damage.h"
#include "coupling/modal_plate.h"
#include "coupling/plate_body.h"
#include "coupling/plate_damage.h"
#include "coupling/reduction_cache.h"
#include "fem/mesh_steps.h"
#include "fem/plate_model.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace softimpact::coupling {

class PlateFile {
public:
  std::string text; // what the parameters were read from: the reduction cache's key
  fem::PlateParameters parameters;
};

namespace {

// The modal rung: the plate reduced on its top face (coupling/modal_plate.h); the deal.II
// plate is needed only to make the reduction.
class BuiltModal final : public BuiltTarget {
public:
  BuiltModal(const PlateFile& plate, const TargetChoice& c, const PhysicalScales& u)
      : body_(reduce(plate, c, note_, damage_plate_)), target_(body_, u, c.rate) {
    const fem::PlateParameters& p = plate.parameters;
    damage_plate_.parameters = p;
    damage_plate_.text = plate.text;
    damage_plate_.origin =
        impact_point_on_face(damage_plate_.x_vertices, damage_plate_.y_vertices, c.impact_point);
    damage_plate_.cache_directory = c.cache_directory;
    std::ostringstream o;
    const double top_hz = body_.highest_frequency() / (2 * M_PI);
    o << "modal plate: " << body_.modes() << " modes up to " << top_hz / 1e3 << " kHz (cut-off "
      << p.frequency_cutoff / 1e3 << " kHz) and the residual flexibility of the rest on "
      << body_.interface().size() << " top-face nodes (" << note_ << "), " << body_.mass()
      << " kg, stepping every " << c.rate << " DEM step(s)";
    // The modes come in batches up to 256, and at least one is kept: say when the set is not
    // the cut-off's.
    if (top_hz > p.frequency_cutoff)
      o << "; warning: the first mode lies above the cut-off, and is kept alone";
    else if (body_.modes() >= 256)
      o << "; warning: 256 modes (the most the solver computes) end below the cut-off: the "
           "modes between go to the residual flexibility";
    // A unit grain's contact rings at 1 / (2 pi T_c); modes above the cut-off answer it
    // quasi-statically, without inertia (docs/coupling.md: the modal rung's force error).
    const double contact_hz = 1.0 / (2 * M_PI * u.time());
    if (contact_hz > p.frequency_cutoff)
      o << "; a grain's contact rings at " << contact_hz / 1e3
        << " kHz, above the cut-off: the face has no inertia there";
    if (stiffer_than_studied(u.stiffness))
      o << "; warning: the grains' contacts (" << u.stiffness
        << " N/m) are stiffer than the paper's, with which the modal rung's error was measured "
           "(docs/coupling.md); its exchange relaxes the residual flexibility's answer where "
           "they would make it diverge";
    what_ = o.str();
  }
  Target& target() override { return target_; }
  ElasticTarget* elastic() override { return &target_; }
  std::string describe() const override { return what_; }
  unsigned long degrees_of_freedom() const override { return body_.modes(); }
  std::unique_ptr<DamageWatch> watch_damage(double reach) override {
    return modal_damage_watch(damage_plate_, body_, reach);
  }

private:
  static ModalPlate reduce(const PlateFile& plate, const TargetChoice& c, std::string& note,
                           ModalDamagePlate& damage) {
    fem::TopFaceModes m = obtain_reduction(plate.parameters, plate.text, c.cache_directory, note);
    damage.x_vertices = m.x_vertices;
    damage.y_vertices = m.y_vertices;
    return ModalPlate(centred_face(m.x_vertices, m.y_vertices, c.impact_point), std::move(m.omega),
                      std::move(m.shape), std::move(m.flexibility), m.mass);
  }
  std::string note_; // before body_: reduce() writes them
  ModalDamagePlate damage_plate_;
  ModalPlate body_;
  ElasticTarget target_;
  std::string what_;
};

class BuiltPlate final : public BuiltTarget {
public:
  // dt: the scene's DEM step; the plate steps every c.rate of its parts, by the step
  // ElasticTarget will advance it by (the same double: a checkpoint holds the step).
  BuiltPlate(const fem::PlateParameters& p, const TargetChoice& c, const PhysicalScales& u,
             double dt)
      : plate_(p), parts_(exchange_step_parts(plate_, c.rate * dt * u.time())),
        step_(c.rate * (dt / parts_) * u.time()), body_(plate_, step_, c.impact_point),
        target_(body_, u, c.rate) {
    std::ostringstream o;
    o << "plate: " << plate_.mass() << " kg, stepping every " << c.rate << " DEM step(s) (" << step_
      << " s)";
    if (parts_ > 1)
      o << "; Run/Time step = " << dt << " cut in " << parts_ << " (" << dt / parts_
        << "), the plate exchanged at every explicit step (auto, coupled: its step "
        << c.rate * dt * u.time() << " s was past the explicit critical step "
        << plate_.critical_time_step()
        << " s; Newmark's fast modes, and explicit sub-steps under one force, make the exchange "
           "drift)";
    what_ = o.str();
  }
  Target& target() override { return target_; }
  ElasticTarget* elastic() override { return &target_; }
  std::string describe() const override { return what_ + "; " + body_.stepping(); }
  unsigned long degrees_of_freedom() const override { return plate_.degrees_of_freedom(); }
  long step_parts() const override { return parts_; }
  std::unique_ptr<DamageWatch> watch_damage(double reach) override {
    return plate_damage_watch(plate_, body_.face_origin(), reach);
  }

private:
  fem::PlateModel plate_;
  long parts_;
  double step_; // the body's [s]
  PlateBody body_;
  ElasticTarget target_;
  std::string what_;
};

} // namespace

std::shared_ptr<const PlateFile> read_plate_file(const TargetChoice& c) {
  auto plate = std::make_shared<PlateFile>();
  if (c.plate_file.empty()) {
    plate->text = fem::default_plate_parameters_text();
    return plate;
  }
  try {
    plate->parameters = fem::read_plate_parameters(c.plate_file);
  } catch (const std::exception& e) {
    throw std::invalid_argument("Target/Plate file = " + c.plate_file + ": " + e.what());
  }
  std::ifstream in(c.plate_file);
  std::ostringstream text;
  text << in.rdbuf();
  plate->text = text.str();
  return plate;
}

PlateFigures plate_figures(const PlateFile& plate, std::array<double, 2> impact_point) {
  const fem::PlateParameters& p = plate.parameters;
  const fem::SpringEquivalent e = fem::spring_equivalent(p, impact_point[0], impact_point[1]);
  return {e.stiffness, e.frequency, e.free_mass, p.frequency_cutoff};
}

std::array<double, 2> plate_free_span(const PlateFile& plate) {
  const fem::PlateParameters& p = plate.parameters;
  if (p.support == fem::SupportType::clamped_window)
    return {{p.window_x, p.window_y}};
  return {{p.length_x, p.length_y}};
}

unsigned long plate_unknowns(const PlateFile& plate) {
  return fem::degrees_of_freedom(plate.parameters);
}

PlateMesh plate_mesh(const PlateFile& plate) {
  const fem::PlateParameters& p = plate.parameters;
  return {p.cells_x, p.cells_y, fem::element_layer_count(p), p.grading};
}

const std::string& plate_text(const PlateFile& plate) {
  return plate.text;
}

std::shared_ptr<const PlateFile> with_mesh(const PlateFile& plate, const PlateMesh& mesh,
                                           const std::string& entry) {
  const bool laminate = plate.parameters.material == fem::MaterialType::orthotropic;
  std::ostringstream o;
  o << plate.text << "\n# The mesh of " << entry
    << ":\nsubsection Mesh\n  set Cells x = " << mesh.cells_x
    << "\n  set Cells y = " << mesh.cells_y << "\n  set "
    << (laminate ? "Element layers" : "Layers") << " = " << mesh.layers << '\n';
  if (mesh.grading != plate.parameters.grading)
    o << "  set Grading = " << std::setprecision(17) << mesh.grading << '\n';
  o << "end\n";
  auto variant = std::make_shared<PlateFile>();
  variant->text = o.str();
  try {
    variant->parameters = fem::parse_plate_parameters(variant->text);
  } catch (const std::exception& e) {
    throw std::invalid_argument(entry + ": " + e.what());
  }
  return variant;
}

bool same_plate(const std::string& text_a, const std::string& text_b) {
  try {
    return fem::canonical_plate_text(text_a) == fem::canonical_plate_text(text_b);
  } catch (const std::exception&) {
    return false;
  }
}

std::vector<std::string> plate_damage_modes(const PlateFile& plate) {
  std::vector<std::string> names;
  for (const fem::DamageMode m : fem::damage_modes(plate.parameters))
    names.push_back(fem::mode_name(m));
  return names;
}

int plate_rank() {
  return fem::process_rank();
}

std::unique_ptr<BuiltTarget> build_plate_rung(const PlateFile& plate, const TargetChoice& c,
                                              const PhysicalScales& u, double dt) {
  if (c.type == TargetType::modal_plate)
    return std::make_unique<BuiltModal>(plate, c, u);
  try {
    return std::make_unique<BuiltPlate>(plate.parameters, c, u, dt);
  } catch (const fem::UnstableStep& e) {
    // The plate's step is the scene's: name the entries that make it.
    const long most = static_cast<long>(std::floor(e.critical_step / (dt * u.time())));
    std::ostringstream o;
    o << "Target/Coupling rate = " << c.rate << " with Run/Time step = " << dt
      << " (a plate step of " << c.rate * dt * u.time() << " s) is past the explicit plate's "
      << "critical step " << e.critical_step << " s (" << plate_file_entry(c) << "); allowed: "
      << (most >= 1 ? "a coupling rate up to " + std::to_string(most) + ", or "
                    : std::string("a smaller time step, or "))
      << "Transient/Method = newmark or auto in the plate file";
    throw std::invalid_argument(o.str());
  }
}

} // namespace softimpact::coupling
