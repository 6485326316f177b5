// The plate's services in a build without deal.II (SOFTIMPACT_WITH_FEM=OFF): the rigid plane
// and a spring mass with both constants given still run; whatever needs the plate is refused.
#include "coupling/plate_rungs.h"

#include <stdexcept>

namespace softimpact::coupling {

namespace {
[[noreturn]] void refuse(const TargetChoice& c, const std::string& what) {
  throw std::invalid_argument("Target/Type = " + name_of(c.type) + " needs " + what +
                              ", and this build has no deal.II plate (SOFTIMPACT_WITH_FEM=OFF)");
}
// No PlateFile can be had here, so the calls that take one are never reached.
[[noreturn]] void unreachable() {
  throw std::logic_error("a plate file in a build without the plate");
}
} // namespace

class PlateFile {};

std::shared_ptr<const PlateFile> read_plate_file(const TargetChoice& c) {
  if (c.type == TargetType::spring_mass)
    refuse(c, "the plate's stiffness and first frequency (set Spring stiffness and Spring mass)");
  refuse(c, c.plate_file.empty() ? std::string("the plate") : "the plate file " + c.plate_file);
}
PlateFigures plate_figures(const PlateFile&, std::array<double, 2>) {
  unreachable();
}
std::array<double, 2> plate_free_span(const PlateFile&) {
  unreachable();
}
unsigned long plate_unknowns(const PlateFile&) {
  unreachable();
}
PlateMesh plate_mesh(const PlateFile&) {
  unreachable();
}
const std::string& plate_text(const PlateFile&) {
  unreachable();
}
std::shared_ptr<const PlateFile> with_mesh(const PlateFile&, const PlateMesh&, const std::string&) {
  unreachable();
}
bool same_plate(const std::string& text_a, const std::string& text_b) {
  return text_a == text_b;
}
std::vector<std::string> plate_damage_modes(const PlateFile&) {
  unreachable();
}
int plate_rank() {
  return 0;
}
std::unique_ptr<BuiltTarget> build_plate_rung(const PlateFile&, const TargetChoice&,
                                              const PhysicalScales&, double) {
  unreachable();
}

} // namespace softimpact::coupling
