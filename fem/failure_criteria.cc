#include "fem/failure_criteria.h"

#include <algorithm>
#include <cmath>

namespace softimpact::fem {

namespace {

constexpr double never = std::numeric_limits<double>::infinity();

// Index and factor of a criterion homogeneous of degree d.
Onset homogeneous(double index, int degree) {
  if (!(index > 0))
    return {std::max(index, 0.0), never};
  return {index, std::pow(index, -1.0 / degree)};
}

// The factor lambda > 0 with a lambda^2 + b lambda = 1 (a criterion with a linear and a
// quadratic part); its index is the criterion at the stress itself, a + b.
Onset quadratic_with_linear(double a, double b) {
  double lambda = never;
  if (a > 0)
    lambda = 2.0 / (b + std::sqrt(b * b + 4 * a)); // the positive root, without cancellation
  else if (b > 0)
    lambda = 1.0 / b;
  return {a + b, lambda};
}

double squared(double x) {
  return x * x;
}

} // namespace

HashinModes hashin(const PlyStress& s, const PlyStrengths& k) {
  const double s11 = s[0], s22 = s[1], s33 = s[2], t23 = s[3], t13 = s[4], t12 = s[5];
  const double axial_shear = (t12 * t12 + t13 * t13) / squared(k.S12);
  const double transverse_shear = (t23 * t23 - s22 * s33) / squared(k.S23);
  const double transverse = s22 + s33;
  HashinModes m;
  if (s11 >= 0)
    m.fibre_tension = homogeneous(squared(s11 / k.Xt) + axial_shear, 2);
  else
    m.fibre_compression = homogeneous(-s11 / k.Xc, 1);
  if (transverse >= 0) {
    m.matrix_tension = homogeneous(squared(transverse / k.Yt) + transverse_shear + axial_shear, 2);
  } else {
    const double linear = (squared(k.Yc / (2 * k.S23)) - 1) * transverse / k.Yc;
    const double quadratic =
        squared(transverse) / (4 * squared(k.S23)) + transverse_shear + axial_shear;
    m.matrix_compression = quadratic_with_linear(quadratic, linear);
  }
  return m;
}

Onset tsai_wu(const PlyStress& s, const PlyStrengths& k) {
  const double tension[3] = {k.Xt, k.Yt, k.Zt}, compression[3] = {k.Xc, k.Yc, k.Yc};
  const double shear[3] = {k.S23, k.S13, k.S12};
  double linear = 0, quadratic = 0;
  for (int i = 0; i < 3; ++i) {
    const double Fi = 1 / tension[i] - 1 / compression[i], Fii = 1 / (tension[i] * compression[i]);
    linear += Fi * s[i];
    quadratic += Fii * s[i] * s[i] + squared(s[3 + i] / shear[i]);
    for (int j = i + 1; j < 3; ++j) {
      const double Fjj = 1 / (tension[j] * compression[j]);
      quadratic += 2 * (-0.5 * std::sqrt(Fii * Fjj)) * s[i] * s[j];
    }
  }
  Onset o = quadratic_with_linear(quadratic, linear);
  o.index = 1 / o.load_factor; // the criterion's sum is not a ratio; its inverse factor is
  return o;
}

Onset max_stress(const PlyStress& s, const PlyStrengths& k) {
  const double ratios[] = {s[0] >= 0 ? s[0] / k.Xt : -s[0] / k.Xc,
                           s[1] >= 0 ? s[1] / k.Yt : -s[1] / k.Yc,
                           s[2] >= 0 ? s[2] / k.Zt : -s[2] / k.Yc,
                           std::abs(s[3]) / k.S23,
                           std::abs(s[4]) / k.S13,
                           std::abs(s[5]) / k.S12};
  return homogeneous(*std::max_element(std::begin(ratios), std::end(ratios)), 1);
}

Onset delamination(const PlyStress& s, const PlyStrengths& k) {
  return homogeneous(
      squared(std::max(s[2], 0.0) / k.Zt) + squared(s[4] / k.S13) + squared(s[3] / k.S23), 2);
}

Onset von_mises(const PlyStress& s, double yield) {
  const double deviatoric =
      0.5 * (squared(s[0] - s[1]) + squared(s[1] - s[2]) + squared(s[2] - s[0])) +
      3 * (squared(s[3]) + squared(s[4]) + squared(s[5]));
  return homogeneous(std::sqrt(deviatoric) / yield, 1);
}

Onset max_principal(const PlyStress& s, double tensile) {
  // Cyclic Jacobi rotations: accurate to rounding near repeated roots, where the cubic's
  // trigonometric solution loses half the digits.
  double a[3][3] = {{s[0], s[5], s[4]}, {s[5], s[1], s[3]}, {s[4], s[3], s[2]}};
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = squared(a[0][1]) + squared(a[0][2]) + squared(a[1][2]);
    if (off <= 1e-30 * (squared(a[0][0]) + squared(a[1][1]) + squared(a[2][2])) || off == 0)
      break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0)
          continue;
        const double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const double t = (theta >= 0 ? 1 : -1) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), n = t * c;
        for (int k = 0; k < 3; ++k) { // columns p, q
          const double kp = a[k][p], kq = a[k][q];
          a[k][p] = c * kp - n * kq;
          a[k][q] = n * kp + c * kq;
        }
        for (int k = 0; k < 3; ++k) { // rows p, q
          const double pk = a[p][k], qk = a[q][k];
          a[p][k] = c * pk - n * qk;
          a[q][k] = n * pk + c * qk;
        }
      }
  }
  return homogeneous(std::max({a[0][0], a[1][1], a[2][2]}) / tensile, 1);
}

PlyStress to_ply_axes(const PlyStress& g, double angle_deg) {
  const double t = angle_deg * M_PI / 180, c = std::cos(t), n = std::sin(t);
  const double sx = g[0], sy = g[1], sz = g[2], tyz = g[3], txz = g[4], txy = g[5];
  return {{c * c * sx + n * n * sy + 2 * c * n * txy, n * n * sx + c * c * sy - 2 * c * n * txy, sz,
           -n * txz + c * tyz, c * txz + n * tyz,
           -c * n * sx + c * n * sy + (c * c - n * n) * txy}};
}

} // namespace softimpact::fem
