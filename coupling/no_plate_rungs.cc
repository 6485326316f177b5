// The plate's services in a build without deal.II (SOFTIMPACT_WITH_FEM=OFF): the rigid plane
// and a spring mass with both constants given still run; whatever needs the plate is refused.
#include "coupling/plate_rungs.h"

#include <stdexcept>

namespace softimpact::coupling {

namespace {
[[noreturn]] void refuse(const TargetChoice& c, const std::string& what) {
  throw std::invalid_argument("Target/Type = " + c.type + " needs " + what +
                              ", and this build has no deal.II plate (SOFTIMPACT_WITH_FEM=OFF)");
}
} // namespace

PlateFigures plate_figures(const TargetChoice& c) {
  refuse(c, "the plate's stiffness and first frequency (set Spring stiffness and Spring mass)");
}
std::array<double, 2> plate_free_span(const TargetChoice& c) {
  refuse(c, "the plate's geometry");
}
unsigned long plate_unknowns(const TargetChoice& c) {
  refuse(c, "the plate's mesh");
}
void check_plate_file(const TargetChoice& c) {
  refuse(c, "the plate file " + c.plate_file);
}
int plate_rank() {
  return 0;
}
std::unique_ptr<BuiltTarget> build_plate_rung(const TargetChoice& c, const PhysicalScales&,
                                              double) {
  refuse(c, "the plate");
}

} // namespace softimpact::coupling
