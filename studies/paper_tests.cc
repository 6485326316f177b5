#include "studies/paper_tests.h"

#include <string>

namespace softimpact::studies {

using namespace coupling;

using coupling::Scene;
using coupling::UsageError;

const PaperTest& paper_test(int id) {
  static const PaperTest table1[] = {
      {1, 0.005, 23, 0.01, 9301.3, 0.116}, {2, 0.013, 23, 0.01, 9301.3, 0.786},
      {3, 0.02, 23, 0.01, 9301.3, 1.86},   {4, 0.02, 9, 0.01, 714.8, 0.143},
      {5, 0.02, 17, 0.01, 4111.7, 0.82},   {6, 0.005, 23, 0.9, 9301.3, 0.116},
      {7, 0.02, 9, 0.9, 714.8, 0.143}};
  if (id < 1 || id > 7)
    throw UsageError("paper test " + std::to_string(id) + " does not exist (1 to 7)");
  return table1[id - 1];
}

Scene paper_scene(const Scene& base, int id) {
  const PaperTest& t = paper_test(id);
  Scene s = base;
  s.carve.radius = t.radius;
  s.impact.speed = t.speed;
  s.contact.alpha = t.alpha;
  return s;
}

} // namespace softimpact::studies
