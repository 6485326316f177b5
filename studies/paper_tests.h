#pragma once
// The paper's seven rigid-target runs (French 2009, Table 1; docs/model.md): each test's
// speed, bag radius, damping, and the bag mass and incident energy the paper gives.
#include "coupling/scene.h"

namespace softimpact::studies {

// One row of the paper's Table 1 (the mass of test 2 is read as 9301.3: docs/model.md).
struct PaperTest {
  int id;
  double speed, radius, alpha, mass, energy;
};
// Test id 1..7; UsageError for another.
const PaperTest& paper_test(int id);
// The scene of a paper test: `base` with its radius, speed and damping.
coupling::Scene paper_scene(const coupling::Scene& base, int id);

} // namespace softimpact::studies
