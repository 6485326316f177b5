// A coupled impact driven by a program of its own, through the installed SoftImpact: the scene
// file (`softimpact parameters` documents its entries) names the bag and the plate; the bag is
// carved from the cached cube, the target is the plate's modal rung (its modes below the
// cut-off and the residual flexibility of the rest), and the run prints the peak force.
//   modal_plate_impact SCENE.prm
#include "coupling/bags.h"
#include "coupling/impact_run.h"
#include "coupling/scene.h"
#include "coupling/scene_run.h"
#include "dem/system.h"

#include <cmath>
#include <cstdio>
#include <exception>

using namespace softimpact;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: modal_plate_impact SCENE.prm\n");
    return 2;
  }
  try {
    coupling::Scene scene = coupling::read_scene(argv[1]);
    scene.target.type = coupling::TargetType::modal_plate;
    dem::DemSystem bag;
    const dem::Impactor carved = coupling::scene_bag(scene);
    bag.particles = carved.particles;
    bag.joints = carved.joints;
    bag.model = scene.contact;
    const auto target = coupling::scene_target(scene, bag.particles);
    // The target's own step (a plate on auto may cut the scene's: coupling/scene_run.h).
    const coupling::Scene stepped = coupling::stepped_for(scene, *target);
    coupling::ImpactRun run(bag, target->target(), stepped.impact, scene.carve.radius);
    const coupling::ImpactResult r = run.run();
    const double peak = r.peak_force * scene.units.force();
    std::printf("%s: %zu grains, peak force %.6g N, impulse %.6g N s (momentum change %.6g)\n",
                target->describe().c_str(), bag.particles.size(), peak,
                r.target_impulse * scene.units.force() * scene.units.time(),
                r.momentum_change * scene.units.force() * scene.units.time());
    // What the run hands over must balance: the target's impulse is the bag's momentum change.
    const bool balanced =
        std::abs(r.target_impulse - r.momentum_change) <= 1e-9 * std::abs(r.momentum_change);
    return std::isfinite(peak) && peak > 0 && balanced ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "modal_plate_impact: %s\n", e.what());
    return 2;
  }
}
