#include "fem/mesh_steps.h"

#include "fem/laminate.h"

#include <algorithm>
#include <cmath>

namespace softimpact::fem {

std::vector<double> graded_steps(double length, unsigned int n, double grading) {
  // Each cell's distance from the middle in cells: 0, 1, 2 .. (n odd), 0.5, 1.5 .. (n even).
  const double middle = 0.5 * (n - 1.0);
  const double far = middle - std::floor(middle); // the innermost cells' distance
  const double q = middle > far ? std::pow(grading, 1.0 / (middle - far)) : 1.0;
  std::vector<double> w(n);
  double sum = 0;
  for (unsigned int i = 0; i < n; ++i)
    sum += w[i] = std::pow(q, std::fabs(i - middle) - far);
  for (double& x : w)
    x *= length / sum;
  return w;
}

unsigned int element_layer_count(const PlateParameters& p) {
  if (p.material != MaterialType::orthotropic)
    return p.layers_isotropic;
  if (p.element_layers > 0)
    return p.element_layers;
  return p.layers_per_group *
         static_cast<unsigned int>(group_plies(parse_layup(p.layup), p.thickness).size());
}

std::vector<double> in_plane_steps(const PlateParameters& p, int axis) {
  const double length = axis == 0 ? p.length_x : p.length_y;
  const unsigned int n = axis == 0 ? p.cells_x : p.cells_y;
  if (p.support != SupportType::clamped_window)
    return graded_steps(length, n, p.grading);
  const double window = axis == 0 ? p.window_x : p.window_y;
  const std::vector<double> mid = graded_steps(window, n, p.grading);
  const double rim = 0.5 * (length - window);
  const unsigned int n_rim =
      std::max(1u, static_cast<unsigned int>(std::lround(rim / mid.front())));
  std::vector<double> steps(n_rim, rim / n_rim);
  steps.insert(steps.end(), mid.begin(), mid.end());
  steps.insert(steps.end(), n_rim, rim / n_rim);
  return steps;
}

} // namespace softimpact::fem
